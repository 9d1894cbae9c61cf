//! The C calls of declared measurement noise and sensor freshness, and what they refuse: the
//! config fields `measurement_noise` and `disturbance_rate` (refused with their field, channel
//! and range, nothing written), `strato_controller_step_fresh`'s mask (refused with
//! INVALID_ARGUMENT and a last_error naming it, nothing changed), the observer-gains report
//! (core's numbers; NULL, a wrong size and a bad sample time refused without writing), and the
//! RMS start of the metrics.
mod common;
use common::{bits, ok};
use std::ffi::CStr;
use std::mem::{size_of, size_of_val, zeroed};
use std::ptr::{null, null_mut};
use strato::*;
use strato_core::{ControllerConfig, TrackingController};

fn default_config() -> strato_controller_config {
    let mut cfg = unsafe { zeroed::<strato_controller_config>() };
    ok(unsafe { strato_controller_config_default(&mut cfg, size_of_val(&cfg)) });
    cfg.sample_time = 0.01;
    cfg
}

fn text(buf: &[core::ffi::c_char]) -> String {
    unsafe { CStr::from_ptr(buf.as_ptr()) }.to_str().unwrap().to_owned()
}

fn new_controller(cfg: &strato_controller_config) -> *mut strato_controller {
    let mut c = null_mut();
    ok(unsafe { strato_controller_new(cfg, &mut c, null_mut()) });
    c
}

#[test]
fn bad_noise_and_rate_are_refused_with_their_field() {
    type Set = fn(&mut strato_controller_config, usize, f64);
    let cases: [(&str, usize, f64, Set); 7] = [
        ("measurement_noise", 0, -0.1, |c, i, v| c.measurement_noise[i] = v),
        ("measurement_noise", 4, f64::NAN, |c, i, v| c.measurement_noise[i] = v),
        ("measurement_noise", 5, f64::INFINITY, |c, i, v| c.measurement_noise[i] = v),
        ("disturbance_rate", 1, 0.0, |c, i, v| c.disturbance_rate[i] = v),
        ("disturbance_rate", 3, -8e-4, |c, i, v| c.disturbance_rate[i] = v),
        ("disturbance_rate", 2, f64::NAN, |c, i, v| c.disturbance_rate[i] = v),
        ("error_source", usize::MAX, 3.0, |c, _, v| c.error_source = v as i32),
    ];
    for (field, index, value, set) in cases {
        let mut cfg = default_config();
        set(&mut cfg, index, value);
        let sentinel = 8usize as *mut strato_controller;
        let mut out = sentinel;
        let mut err = unsafe { zeroed::<strato_config_error>() };
        let s = unsafe { strato_controller_new(&cfg, &mut out, &mut err) };
        assert_eq!(s, strato_status::InvalidConfig, "{field}");
        assert_eq!(out, sentinel, "{field}: *out written on a refusal");
        let message = text(&err.message);
        assert_eq!(text(&err.field), field, "{message}");
        assert_eq!(err.index, if index == usize::MAX { -1 } else { index as i32 }, "{message}");
        assert!(message.starts_with(&format!("invalid {field}")), "{message}");
        assert!(err.value.to_bits() == value.to_bits() || value.is_nan() && err.value.is_nan(), "{message}");
        println!("{message}");
    }
    // 0 is "not declared", and a declared noise with the default rate is a valid config.
    let mut cfg = default_config();
    cfg.measurement_noise = [0.02, 0.0, 0.4, 0.0035, 0.0, 0.017];
    unsafe { strato_controller_free(new_controller(&cfg)) };
}

#[test]
fn the_new_fields_reach_core() {
    // What the C struct carries is what the controller is built with.
    let mut cfg = default_config();
    cfg.measurement_noise = [0.4, 0.4, 0.4, 0.0035, 0.0035, 0.017];
    cfg.disturbance_rate = [0.05, 0.04, 0.03, 1e-3, 8e-4, 6e-4];
    cfg.error_source = STRATO_ERROR_SOURCE_ESTIMATE;
    let c = new_controller(&cfg);
    let core = ControllerConfig {
        measurement_noise: cfg.measurement_noise,
        disturbance_rate: cfg.disturbance_rate,
        error_source: strato_core::ErrorSource::Estimate,
        ..ControllerConfig::default()
    };
    let native = TrackingController::new(&core).unwrap().observer_report(0.01);
    let mut g = unsafe { zeroed::<strato_observer_gains>() };
    ok(unsafe { strato_controller_observer_gains(c, 0.01, &mut g, size_of_val(&g)) });
    assert_eq!(bits(&g.l1), bits(native.gains.l1.as_slice()));
    assert_eq!(bits(&g.l2), bits(native.gains.l2.as_slice()));
    assert_eq!(bits(&g.l3), bits(native.gains.l3.as_slice()));
    unsafe { strato_controller_free(c) };
}

#[test]
fn observer_gains_are_cores_report() {
    let mut cfg = default_config();
    cfg.measurement_noise = [0.02, 0.02, 0.02, 0.0, 0.0, 0.0];
    let c = new_controller(&cfg);
    let mut g = unsafe { zeroed::<strato_observer_gains>() };
    ok(unsafe { strato_controller_observer_gains(c, 0.01, &mut g, size_of::<strato_observer_gains>()) });
    assert_eq!(g.sample_time, 0.01);
    assert_eq!(g.observer, STRATO_OBSERVER_DISCRETE);
    assert_eq!(g.declared, [1, 1, 1, 0, 0, 0]);
    let core = ControllerConfig { measurement_noise: cfg.measurement_noise, ..ControllerConfig::default() };
    let report = TrackingController::new(&core).unwrap().observer_report(0.01);
    for i in 0..6 {
        for j in 0..3 {
            let p = report.poles[i][j];
            assert_eq!((g.pole_re[i][j].to_bits(), g.pole_im[i][j].to_bits()), (p.re.to_bits(), p.im.to_bits()));
            assert_eq!(g.pole_rate[i][j].to_bits(), p.rate(0.01).to_bits());
            assert!(p.magnitude() < 1.0, "stable");
        }
    }
    // The undeclared channels keep omega_o's triple pole: its rate is omega_o (to the rounding
    // of a triple root), and the declared ones are slower for 2 cm of noise at 100 Hz.
    for i in 3..6 {
        for j in 0..3 {
            assert!((g.pole_rate[i][j] - 20.0).abs() < 0.1, "{:?}", g.pole_rate[i]);
        }
    }
    assert!(g.pole_rate[0].iter().all(|r| *r < 20.0), "{:?}", g.pole_rate[0]);
    // With the ESO the report says so.
    let mut eso = default_config();
    eso.observer = STRATO_OBSERVER_ESO;
    let e = new_controller(&eso);
    ok(unsafe { strato_controller_observer_gains(e, 1e-3, &mut g, size_of_val(&g)) });
    assert_eq!(g.observer, STRATO_OBSERVER_ESO);
    unsafe { strato_controller_free(e) };
    unsafe { strato_controller_free(c) };
}

#[test]
fn observer_gains_refusals_write_nothing() {
    let c = new_controller(&default_config());
    let mut g = unsafe { zeroed::<strato_observer_gains>() };
    g.sample_time = 123.0;
    let size = size_of_val(&g);
    type Call<'a> = &'a dyn Fn(&mut strato_observer_gains) -> strato_status;
    let calls: [(strato_status, Call); 9] = [
        (strato_status::NullArgument, &|g| unsafe { strato_controller_observer_gains(null(), 0.01, g, size) }),
        (strato_status::NullArgument, &|_| unsafe { strato_controller_observer_gains(c, 0.01, null_mut(), size) }),
        (strato_status::VersionMismatch, &|g| unsafe { strato_controller_observer_gains(c, 0.01, g, size - 8) }),
        (strato_status::VersionMismatch, &|g| unsafe { strato_controller_observer_gains(c, 0.01, g, 0) }),
        (strato_status::InvalidStep, &|g| unsafe { strato_controller_observer_gains(c, 0.0, g, size) }),
        (strato_status::InvalidStep, &|g| unsafe { strato_controller_observer_gains(c, -0.01, g, size) }),
        (strato_status::InvalidStep, &|g| unsafe { strato_controller_observer_gains(c, f64::NAN, g, size) }),
        (strato_status::InvalidStep, &|g| unsafe { strato_controller_observer_gains(c, f64::INFINITY, g, size) }),
        // So short that L3 = (1 - beta)^3 / T^2 is 0 / 0.
        (strato_status::InvalidStep, &|g| unsafe { strato_controller_observer_gains(c, 4.9e-324, g, size) }),
    ];
    for (want, call) in calls {
        assert_eq!(call(&mut g), want);
        assert_eq!(g.sample_time, 123.0, "written on a refusal");
    }
    unsafe { strato_controller_free(c) };
}

#[test]
fn a_bad_mask_is_refused_names_itself_and_changes_nothing() {
    let cfg = default_config();
    let (c, twin) = (new_controller(&cfg), new_controller(&cfg));
    let y = [-40.0, 460.0, -19960.0, 0.0, 0.0, 0.0];
    let (mut u, mut v) = ([7.0; 6], [0.0; 6]);
    let mut buf = [0 as core::ffi::c_char; 256];
    unsafe {
        ok(strato_controller_step_fresh(c, 0.0, y.as_ptr(), STRATO_FRESH_ALL, u.as_mut_ptr()));
        ok(strato_controller_step(twin, 0.0, y.as_ptr(), v.as_mut_ptr()));
        assert_eq!(bits(&u), bits(&v), "STRATO_FRESH_ALL is strato_controller_step");
        let mut x1 = [0.0; 6];
        ok(strato_controller_x1_hat(c, x1.as_mut_ptr()));
        for mask in [4u32, 8, 0x80000000, 7, u32::MAX] {
            u = [7.0; 6];
            let s = strato_controller_step_fresh(c, 0.01, y.as_ptr(), mask, u.as_mut_ptr());
            assert_eq!(s, strato_status::InvalidArgument, "{mask:#x}");
            assert_eq!(u, [7.0; 6], "u written on a refusal");
            let s = strato_controller_step_fresh_at(c, 0.01, 0.01, y.as_ptr(), mask, u.as_mut_ptr());
            assert_eq!(s, strato_status::InvalidArgument);
            ok(strato_controller_last_error(c, buf.as_mut_ptr(), buf.len()));
            let why = text(&buf);
            assert!(why.starts_with(&format!("invalid fresh_mask = {mask:#x}")), "{why}");
            assert!(why.contains("STRATO_FRESH_POSITION") && why.contains("STRATO_FRESH_ATTITUDE"), "{why}");
        }
        println!("{}", text(&buf));
        // NULL still comes first, and a stale group's y must be finite like any other.
        assert_eq!(strato_controller_step_fresh(c, 0.01, null(), 4, u.as_mut_ptr()), strato_status::NullArgument);
        assert_eq!(
            strato_controller_step_fresh(null_mut(), 0.01, y.as_ptr(), 1, u.as_mut_ptr()),
            strato_status::NullArgument
        );
        assert_eq!(strato_controller_step_fresh(c, 0.01, y.as_ptr(), 1, null_mut()), strato_status::NullArgument);
        let mut stale_nan = y;
        stale_nan[4] = f64::NAN;
        let s = strato_controller_step_fresh(c, 0.01, stale_nan.as_ptr(), STRATO_FRESH_POSITION, u.as_mut_ptr());
        assert_eq!(s, strato_status::NonFiniteInput);
        assert_eq!(
            strato_controller_step_fresh_at(c, 0.01, 0.0, y.as_ptr(), 1, u.as_mut_ptr()),
            strato_status::InvalidStep
        );
        // Nothing changed: the next step equals the twin's, which never saw the refusals.
        let mut after = [0.0; 6];
        ok(strato_controller_x1_hat(c, after.as_mut_ptr()));
        assert_eq!(bits(&after), bits(&x1));
        ok(strato_controller_step_fresh(c, 0.01, y.as_ptr(), STRATO_FRESH_ATTITUDE, u.as_mut_ptr()));
        ok(strato_controller_step_fresh(twin, 0.01, y.as_ptr(), STRATO_FRESH_ATTITUDE, v.as_mut_ptr()));
        assert_eq!(bits(&u), bits(&v));
        ok(strato_controller_last_error(c, buf.as_mut_ptr(), buf.len()));
        assert_eq!(text(&buf), "", "an accepted step clears last_error");
        strato_controller_free(c);
        strato_controller_free(twin);
    }
}

#[test]
fn the_mask_bits_are_cores() {
    // Bit 0 position, bit 1 attitude: core's Freshness::bits, which the FMU state uses too.
    use strato_core::Freshness;
    assert_eq!(STRATO_FRESH_POSITION, Freshness { position: true, attitude: false }.bits());
    assert_eq!(STRATO_FRESH_ATTITUDE, Freshness { position: false, attitude: true }.bits());
    assert_eq!(STRATO_FRESH_ALL, Freshness::ALL.bits());
}

#[test]
fn rms_from_is_checked_and_counts_from_its_start() {
    unsafe {
        let mut m = 8usize as *mut strato_metrics_accumulator;
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(strato_metrics_new_rms_from(0.5, bad, &mut m), strato_status::NonFiniteInput);
            assert_eq!(m as usize, 8, "written on a refusal");
        }
        assert_eq!(strato_metrics_new_rms_from(0.0, 1.0, &mut m), strato_status::InvalidStep);
        assert_eq!(strato_metrics_new_rms_from(0.5, 1.0, null_mut()), strato_status::NullArgument);
        let mut storage = strato_metrics_storage { words: [0; STRATO_METRICS_STORAGE_WORDS] };
        let p = (&mut storage as *mut strato_metrics_storage).cast();
        let n = size_of_val(&storage);
        assert_eq!(strato_metrics_init_rms_from(p, n, 0.5, f64::NAN, &mut m), strato_status::NonFiniteInput);
        assert_eq!(strato_metrics_init_rms_from(p, 8, 0.5, 1.0, &mut m), strato_status::BadStorage);
        assert_eq!(m as usize, 8);
        // |zeta_e| = 4 before t = 1 s and 1 after: from 1 s the RMS is 1; over the whole run
        // (strato_metrics_new) sqrt((16 + 1) / 2). The attitude error is twice the position's.
        let mut whole = null_mut();
        ok(strato_metrics_new(0.5, &mut whole));
        ok(strato_metrics_init_rms_from(p, n, 0.5, 1.0, &mut m));
        for k in 0..4 {
            let e = if k < 2 { 4.0 } else { 1.0 };
            let err = [0.0, e, 0.0, 0.0, 0.0, 2.0 * e];
            for acc in [m, whole] {
                ok(strato_metrics_record(acc, k as f64 * 0.5, err.as_ptr(), [0.0; 6].as_ptr()));
            }
        }
        let (mut a, mut b) = (zeroed::<strato_metrics>(), zeroed::<strato_metrics>());
        ok(strato_metrics_finish(m, 2.0, [0.0; 6].as_ptr(), &mut a));
        ok(strato_metrics_finish(whole, 2.0, [0.0; 6].as_ptr(), &mut b));
        assert_eq!((a.rms_pos, a.rms_att), (1.0, 2.0));
        assert!((b.rms_pos - 8.5f64.sqrt()).abs() < 1e-12);
        strato_metrics_free(m);
        strato_metrics_free(whole);
    }
}
