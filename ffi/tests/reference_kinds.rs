//! The hold and route references of the C config (`STRATO_REFERENCE_HOLD`, `_ROUTE`) drive the
//! controller exactly as core's `Hold` and `Route` do: the boundary only translates the fields,
//! so the commands of the two must be equal bit for bit at every step.
use strato::*;
use strato_core::reference::{Hold, Route};
use strato_core::{ControllerConfig, ObserverKind, ReferenceSource, TrackingController, Vector6};

/// Commands of 2000 steps at 100 Hz of a C controller built from `cfg` and of core's controller
/// following `reference`, both fed the same measurement sequence.
fn both(cfg: &strato_controller_config, reference: ReferenceSource) -> (Vec<[f64; 6]>, Vec<[f64; 6]>) {
    let mut c: *mut strato_controller = std::ptr::null_mut();
    let mut err = unsafe { std::mem::zeroed::<strato_config_error>() };
    assert_eq!(unsafe { strato_controller_new(cfg, &mut c, &mut err) }, strato_status::Ok);
    let core_cfg =
        ControllerConfig { observer: ObserverKind::Discrete, max_step: cfg.max_step, ..ControllerConfig::default() };
    let mut native = TrackingController::with_reference(&core_cfg, reference).unwrap();
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for k in 0..2000u32 {
        let t = f64::from(k) * cfg.sample_time;
        // A measurement that wanders around the start (not the reference): the laws act.
        let y = [
            0.5 * (0.01 * t).sin(),
            -0.3 * (0.02 * t).cos(),
            -20_000.0 + 0.1 * t.sin(),
            0.001,
            -0.002,
            0.05 * (0.03 * t).sin(),
        ];
        let mut u = [0.0; 6];
        assert_eq!(unsafe { strato_controller_step(c, t, y.as_ptr(), u.as_mut_ptr()) }, strato_status::Ok);
        a.push(u);
        let out = native.step(t, &Vector6::from_row_slice(&y), cfg.sample_time).unwrap();
        b.push(out.u.into());
    }
    unsafe { strato_controller_free(c) };
    (a, b)
}

fn config(source: i32) -> strato_controller_config {
    let mut cfg = strato_controller_config::default();
    assert_eq!(
        unsafe { strato_controller_config_default(&mut cfg, std::mem::size_of::<strato_controller_config>()) },
        strato_status::Ok
    );
    cfg.reference_source = source;
    cfg.sample_time = 0.01;
    cfg.max_step = 0.01;
    cfg
}

#[test]
fn a_c_hold_is_core_s_hold() {
    let mut cfg = config(STRATO_REFERENCE_HOLD);
    cfg.hold = strato_hold { point: [3.0, -2.0, -20_001.0], heading: -1.2 };
    let (a, b) = both(&cfg, ReferenceSource::Hold(Hold::new([3.0, -2.0, -20_001.0], -1.2).unwrap()));
    assert!(a.iter().flatten().any(|u| *u != 0.0), "the controller acts");
    assert!(a == b, "first difference at step {:?}", a.iter().zip(&b).position(|(x, y)| x != y));
}

#[test]
fn a_c_route_is_core_s_route() {
    let mut cfg = config(STRATO_REFERENCE_ROUTE);
    let pts = [[0.0, 0.0, -20_000.0], [60.0, 0.0, -20_000.0], [60.0, 60.0, -20_010.0]];
    cfg.route.waypoints[..3].copy_from_slice(&pts);
    cfg.route.waypoint_count = 3;
    cfg.route.speed = 4.0;
    cfg.route.blend_time = 5.0;
    let (a, b) = both(&cfg, ReferenceSource::Route(Route::new(&pts, 4.0, 5.0).unwrap()));
    assert!(a == b, "first difference at step {:?}", a.iter().zip(&b).position(|(x, y)| x != y));
}

#[test]
fn a_bad_route_is_refused_with_its_field() {
    // Too few waypoints: refused at construction, naming route.waypoint_count, nothing made.
    let mut cfg = config(STRATO_REFERENCE_ROUTE);
    cfg.route.waypoint_count = 1;
    let mut c: *mut strato_controller = std::ptr::null_mut();
    let mut err = unsafe { std::mem::zeroed::<strato_config_error>() };
    assert_eq!(unsafe { strato_controller_new(&cfg, &mut c, &mut err) }, strato_status::InvalidConfig);
    assert!(c.is_null());
    let field = unsafe { std::ffi::CStr::from_ptr(err.field.as_ptr()) }.to_str().unwrap().to_owned();
    assert!(field.contains("waypoint_count"), "{field}");
}
