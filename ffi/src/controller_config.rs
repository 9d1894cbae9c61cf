//! `strato_controller_config`: the observer, every gain, limit, switching setting, the nominal
//! model, the sample time of `strato_controller_step` and the reference to follow, as one plain
//! C struct led by its size (the versioning rule of strato.h). Integer codes (law, observer,
//! switching, reference source) are checked here, everything else by core.
use crate::boundary::{boundary, write_config, SizedConfig};
use crate::mirror::{self, mirror};
use crate::model::strato_model_params;
use crate::status::strato_status;
use strato_core::reference::{Hold, Route, MAX_WAYPOINTS};
use strato_core::schema;
use strato_core::{ConfigError, ControllerConfig, Helix, ReferenceSource};

/// Major version of the layout of `strato_controller_config`. Version 4 (this header) added
/// `hold` and `route` after `helix` (the references STRATO_REFERENCE_HOLD and _ROUTE), and
/// `disturbance_model` and `disturbance_rate_change` after `disturbance_rate`;
/// version 3 had added `measurement_noise` and `disturbance_rate` after `omega_o`, and
/// `error_source` after `switching`; version 2 the leading `size` field, `observer` and
/// `omega_o`. Configs of versions 1 to 3 are refused (`STRATO_STATUS_VERSION_MISMATCH`).
pub const STRATO_CONTROLLER_CONFIG_VERSION: u32 = 4;

/// `law`: the paper's BNFTSMC with anti-windup (the default).
pub const STRATO_LAW_BNFTSMC: i32 = 1;
/// `law`: the BSMC baseline.
pub const STRATO_LAW_BSMC: i32 = 2;
/// `observer`: the paper's continuous-time ESO (gains l, h, a1..a3) integrated over each sample;
/// biased unless h l sample_time <= 0.1.
pub const STRATO_OBSERVER_ESO: i32 = 1;
/// `observer`: the discrete-time ESO with bandwidth `omega_o` (the default; exact for any
/// sample time up to 0.1 s).
pub const STRATO_OBSERVER_DISCRETE: i32 = 2;
/// `disturbance_model`: D a random walk, the three-state observer of the spec (the default).
pub const STRATO_DISTURBANCE_MODEL_CONSTANT: i32 = 1;
/// `disturbance_model`: D a ramp whose rate is estimated too (docs/control.md, "Ramp disturbance
/// model"); applies to channels with a declared measurement_noise.
pub const STRATO_DISTURBANCE_MODEL_RAMP: i32 = 2;
/// `switching`: sign(s), the paper's reaching law (the default).
pub const STRATO_SWITCHING_SIGN: i32 = 1;
/// `switching`: sat(s / boundary_layer).
pub const STRATO_SWITCHING_SAT: i32 = 2;
/// `switching`: tanh(s / boundary_layer).
pub const STRATO_SWITCHING_TANH: i32 = 3;
/// `error_source`: e1 = y - x1_d, from the measurement (the paper's law, the default).
pub const STRATO_ERROR_SOURCE_MEASUREMENT: i32 = 1;
/// `error_source`: e1 = x1_hat - x1_d, from the observer's corrected estimate (filters sensor
/// noise; docs/control.md, "Why BNFTSMC amplifies noise").
pub const STRATO_ERROR_SOURCE_ESTIMATE: i32 = 2;
/// `reference_source`: the paper's helix with the parameters in `helix` (the default).
pub const STRATO_REFERENCE_HELIX: i32 = 1;
/// `reference_source`: points given with `strato_controller_set_reference`.
pub const STRATO_REFERENCE_EXTERNAL: i32 = 2;
/// `reference_source`: station keeping at `hold.point`, heading `hold.heading`, level.
pub const STRATO_REFERENCE_HOLD: i32 = 3;
/// `reference_source`: the waypoint route in `route` (docs/scenario.md, "Reference: route").
pub const STRATO_REFERENCE_ROUTE: i32 = 4;
/// The most waypoints of a `strato_route` (core's `MAX_WAYPOINTS`).
pub const STRATO_MAX_WAYPOINTS: usize = 8;

/// The paper's helix: x_d = R sin(wt), y_d = R cos(wt), z_d = -c t - altitude, psi_d = -w t.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct strato_helix {
    /// Radius R [m] (500).
    pub radius: f64,
    /// Angular rate w [rad/s] (0.01).
    pub omega: f64,
    /// Climb rate c [m/s] (1).
    pub climb_rate: f64,
    /// Altitude at t = 0 [m] (20000).
    pub altitude: f64,
}

/// Station keeping: x1_d = (point, 0, 0, heading), at rest.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct strato_hold {
    /// Hold: the point (north, east, down) [m]. Allowed: a finite number. Default: 0, 0, -20000.
    /// NED: down = -altitude.
    pub point: [f64; 3],
    /// Hold: the heading (or "into_wind": the nose into the steady wind at the point) [rad].
    /// Allowed: a finite number [rad] or "into_wind". Default: 0. In C give the angle: into a
    /// wind blowing to (north, east) is atan2(-east, -north).
    pub heading: f64,
}

/// A waypoint route: straight legs flown at `speed`, joined by velocity blends of `blend_time`,
/// starting at rest at the first waypoint and holding the last (docs/scenario.md).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct strato_route {
    /// The waypoints (north, east, down) [m]; the first `waypoint_count` are used.
    pub waypoints: [[f64; 3]; STRATO_MAX_WAYPOINTS],
    /// Route: cruise speed along the legs [m/s]. Allowed: speed > 0 m/s (and finite). Default: 5.
    pub speed: f64,
    /// Route: duration of the velocity blend at each corner [s]. Allowed: blend_time > 0 s (and
    /// finite). Default: 60.
    pub blend_time: f64,
    /// How many waypoints: 2 to STRATO_MAX_WAYPOINTS. Each leg at least speed x blend_time long,
    /// with horizontal extent; no corner sharper than about 150 deg.
    pub waypoint_count: u32,
}

/// Everything a controller is built from. Start from `strato_controller_config_default(&cfg,
/// sizeof cfg)` and change what you need; arrays are per channel (x, y, z, phi, theta, psi).
/// Layout version 4 (`STRATO_CONTROLLER_CONFIG_VERSION`): not compatible with versions 1 to 3.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct strato_controller_config {
    /// sizeof(strato_controller_config) of the header the program was compiled with; set by
    /// strato_controller_config_default, checked by the constructors. Do not change it.
    pub size: u32,
    /// Control law: 1 = BNFTSMC (the paper's), 2 = BSMC (the baseline). Allowed: 1 (bnftsmc) or 2
    /// (bsmc). Default: 1 (bnftsmc). Macros: STRATO_LAW_BNFTSMC, STRATO_LAW_BSMC.
    pub law: i32,
    /// Observer of sampled runs: 1 = the paper's ESO, 2 = the discrete-time ESO (continuous
    /// measurement always integrates the paper's ESO). Allowed: 1 (eso) or 2 (discrete). Default: 2
    /// (discrete). Macros: STRATO_OBSERVER_ESO, STRATO_OBSERVER_DISCRETE. The ESO is biased unless
    /// h l sample_time <= 0.1.
    pub observer: i32,
    /// Discrete-observer bandwidth, per channel [rad/s]. Allowed: omega_o > 0 rad/s (and finite).
    /// Default: 20 on every channel. Lower it on channels with a noisy measurement
    /// (docs/control.md).
    pub omega_o: [f64; 6],
    /// Declared measurement noise std of y (0 = not declared: omega_o sets the gains; > 0: the
    /// discrete observer's steady-state Kalman gains), per channel [m, m, m, rad, rad, rad].
    /// Allowed: >= 0 and finite. Default: 0 on every channel. Set it from the sensors'
    /// datasheets (docs/control.md, "Declared measurement noise");
    /// strato_controller_observer_gains shows the gains it gives.
    pub measurement_noise: [f64; 6],
    /// Rate of change of the lumped disturbance D (random-walk intensity q of the Kalman gains),
    /// per channel [m/s2.5, m/s2.5, m/s2.5, rad/s2.5, rad/s2.5, rad/s2.5]. Allowed:
    /// disturbance_rate > 0 (and finite). Default: 0.04, 0.04, 0.04, 0.0008, 0.0008, 0.0008.
    /// Used only on channels with a declared measurement_noise.
    pub disturbance_rate: [f64; 6],
    /// Model of D on declared-noise channels: 1 = constant (a random walk: three states per
    /// channel), 2 = ramp (a fourth state estimates D's rate). Allowed: 1 (constant) or 2 (ramp).
    /// Default: 1 (constant). Macros: STRATO_DISTURBANCE_MODEL_CONSTANT, _RAMP.
    pub disturbance_model: i32,
    /// Rate of change of D's rate under the ramp model (random-walk intensity q_r of its Kalman
    /// gains), per channel [m/s3.5, m/s3.5, m/s3.5, rad/s3.5, rad/s3.5, rad/s3.5]. Allowed:
    /// disturbance_rate_change > 0 (and finite). Default: 0.002, 0.002, 0.002, 0.0001, 0.0001,
    /// 0.0001. Used only with disturbance_model = 2, on channels with a declared measurement_noise.
    pub disturbance_rate_change: [f64; 6],
    /// ESO scaling gain l [1]. Allowed: l > 0. Default: 10.
    pub l: f64,
    /// ESO gain h [1]. Allowed: h > l. Default: 50.
    pub h: f64,
    /// ESO gain a1 [1]. Allowed: a1 > 0 (A Hurwitz). Default: 3.
    pub a1: f64,
    /// ESO gain a2 [1]. Allowed: a2 > 0 (A Hurwitz). Default: 3.
    pub a2: f64,
    /// ESO gain a3 [1]. Allowed: 0 < a3 < a1 a2 (A Hurwitz). Default: 0.005.
    pub a3: f64,
    /// Surface exponent k1 [1]. Allowed: k1 >= k2 (and finite). Default: 1.2.
    pub k1: f64,
    /// Surface exponent k2 [1]. Allowed: 1 < k2 < 2. Default: 1.0885.
    pub k2: f64,
    /// BNFTSMC gain r1, per channel [1]. Allowed: > 0. Default: 8.7, 8.7, 8.7, 0.03, 0.03, 0.03.
    pub r1: [f64; 6],
    /// BNFTSMC gain r2, per channel [1]. Allowed: > 0. Default: 0.5, 0.5, 0.5, 0.8, 0.8, 0.8.
    pub r2: [f64; 6],
    /// Auxiliary-system / BSMC gain c1, per channel [1/s]. Allowed: > 0. Default: 0.2 on every
    /// channel.
    pub c1: [f64; 6],
    /// Auxiliary-system gain c2, per channel [1/s]. Allowed: > 0. Default: 0.2 on every channel.
    pub c2: [f64; 6],
    /// Reaching-law gain rho_s, per channel [1/s]. Allowed: > 0. Default: 0.2 on every channel.
    pub rho_s: [f64; 6],
    /// Switching gain eta, per channel [m/s2, m/s2, m/s2, rad/s2, rad/s2, rad/s2]. Allowed: >= 0.
    /// Default: 0.2 on every channel.
    pub eta: [f64; 6],
    /// Switching function: 1 = sign (the paper's), 2 = sat(s/eps), 3 = tanh(s/eps). Allowed: 1
    /// (sign), 2 (sat) or 3 (tanh). Default: 1 (sign). Macros: STRATO_SWITCHING_SIGN, _SAT, _TANH.
    pub switching: i32,
    /// What the tracking error e1 is formed from: 1 = the measurement y (the paper's), 2 = the
    /// observer's estimate x1_hat (filters sensor noise). Allowed: 1 (measurement) or 2
    /// (estimate). Default: 1 (measurement). Macros: STRATO_ERROR_SOURCE_MEASUREMENT, _ESTIMATE.
    pub error_source: i32,
    /// Boundary layer eps of sat/tanh switching [1]. Allowed: finite, and boundary_layer > 0 unless
    /// switching = sign. Default: 0.05.
    pub boundary_layer: f64,
    /// Upper actuator limit, per channel [N, N, N, N.m, N.m, N.m]. Allowed: finite, u_min < u_max.
    /// Default: 50000, 50000, 50000, 500000, 500000, 500000.
    pub u_max: [f64; 6],
    /// Lower actuator limit, per channel [N, N, N, N.m, N.m, N.m]. Allowed: finite, u_min < u_max.
    /// Default: -50000, -50000, -50000, -500000, -500000, -500000.
    pub u_min: [f64; 6],
    /// Time between two calls of strato_controller_step [s] (1e-3): each call advances the
    /// controller state by this much.
    pub sample_time: f64,
    /// Longest RK4 substep of the controller state within one sample [s]. Allowed: max_step > 0.
    /// Default: 0.001.
    pub max_step: f64,
    /// STRATO_REFERENCE_HELIX (1), _EXTERNAL (2), _HOLD (3) or _ROUTE (4).
    pub reference_source: i32,
    /// The helix followed when reference_source is STRATO_REFERENCE_HELIX.
    pub helix: strato_helix,
    /// The point held when reference_source is STRATO_REFERENCE_HOLD.
    pub hold: strato_hold,
    /// The route flown when reference_source is STRATO_REFERENCE_ROUTE.
    pub route: strato_route,
    /// The controller's nominal model of the airship.
    pub nominal: strato_model_params,
    /// Initial observer velocity x2_hat, per channel [m/s, m/s, m/s, rad/s, rad/s, rad/s]. Allowed:
    /// a finite number. Default: 0 on every channel.
    pub x2_hat0: [f64; 6],
    /// Initial disturbance estimate D_hat, per channel [m/s2, m/s2, m/s2, rad/s2, rad/s2, rad/s2].
    /// Allowed: a finite number. Default: 0 on every channel.
    pub d_hat0: [f64; 6],
}

// SAFETY: repr(C), and the first field is `size: u32`.
unsafe impl SizedConfig for strato_controller_config {}

/// The sample time of the paper's scenario [s].
const DEFAULT_SAMPLE_TIME: f64 = 1e-3;

mirror!(
    strato_controller_config,
    ControllerConfig,
    schema::controller_parameters(),
    [
        law,
        observer,
        omega_o,
        measurement_noise,
        disturbance_rate,
        disturbance_model,
        disturbance_rate_change,
        l,
        h,
        a1,
        a2,
        a3,
        k1,
        k2,
        r1,
        r2,
        c1,
        c2,
        rho_s,
        eta,
        switching,
        error_source,
        boundary_layer,
        u_max,
        u_min,
        max_step,
        x2_hat0,
        d_hat0,
    ]
);

impl From<Helix> for strato_helix {
    fn from(Helix { radius, omega, climb_rate, altitude }: Helix) -> Self {
        Self { radius, omega, climb_rate, altitude }
    }
}

impl From<Hold> for strato_hold {
    fn from(Hold { point, heading }: Hold) -> Self {
        Self { point, heading }
    }
}

impl From<Route> for strato_route {
    fn from(r: Route) -> Self {
        let mut out = Self { speed: r.speed(), blend_time: r.blend_time(), ..Self::default() };
        out.waypoints[..r.waypoints().len()].copy_from_slice(r.waypoints());
        out.waypoint_count = r.waypoints().len() as u32;
        out
    }
}

impl strato_controller_config {
    /// The spec's defaults (docs/control.md; paper Table 1) with the discrete observer, following
    /// the paper's helix at 1 kHz.
    pub fn spec_default() -> Self {
        let c = ControllerConfig::default();
        let mut out = Self {
            size: Self::SIZE,
            sample_time: DEFAULT_SAMPLE_TIME,
            reference_source: STRATO_REFERENCE_HELIX,
            helix: Helix::default().into(),
            hold: Hold::default().into(),
            route: Route::default().into(),
            nominal: c.nominal.into(),
            ..Self::default()
        };
        mirror::export(&c, &mut out);
        out
    }

    /// The core configuration and reference, with the codes and the sample time checked (the
    /// codes' allowed values are core's table's). The gains themselves are validated by core
    /// when the controller is built.
    pub(crate) fn validated(&self) -> Result<(ControllerConfig, ReferenceSource, f64), ConfigError> {
        let mut config = ControllerConfig { nominal: self.nominal.to_core()?, ..ControllerConfig::default() };
        mirror::import(self, &mut config)?;
        if !(self.sample_time > 0.0 && self.sample_time.is_finite()) {
            return Err(ConfigError::new("sample_time", self.sample_time, "sample_time > 0 and finite"));
        }
        // The codes and their allowed-values text are core's (ReferenceKind).
        let reference = match ReferenceSource::from_code(self.reference_source)? {
            ReferenceSource::Helix(_) => {
                let strato_helix { radius, omega, climb_rate, altitude } = self.helix;
                let helix = Helix { radius, omega, climb_rate, altitude };
                helix.validate().map_err(|e| e.in_section("helix"))?;
                ReferenceSource::Helix(helix)
            }
            ReferenceSource::Hold(_) => {
                ReferenceSource::Hold(Hold::new(self.hold.point, self.hold.heading).map_err(|e| e.in_section("hold"))?)
            }
            ReferenceSource::Route(_) => {
                let r = &self.route;
                let n = r.waypoint_count as usize;
                if !(2..=MAX_WAYPOINTS).contains(&n) {
                    return Err(ConfigError::new("waypoint_count", n as f64, "2 to STRATO_MAX_WAYPOINTS (8)")
                        .in_section("route"));
                }
                ReferenceSource::Route(
                    Route::new(&r.waypoints[..n], r.speed, r.blend_time).map_err(|e| e.in_section("route"))?,
                )
            }
            external => external,
        };
        Ok((config, reference, self.sample_time))
    }
}

/// Fills `out` with the spec's defaults: BNFTSMC, the discrete observer with omega_o = 20 rad/s
/// on every channel, paper gains and limits, the strato80 nominal model, the paper's helix,
/// sample_time = max_step = 1e-3 s, and `size`. Pass `size = sizeof *out`:
/// `STRATO_STATUS_VERSION_MISMATCH` (nothing written) when that is not this library's size of
/// the struct, i.e. when the header and the library are of different versions.
///
/// Statuses: OK, NULL_ARGUMENT, VERSION_MISMATCH.
///
/// # Safety
/// `out` is NULL or points to `size` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_config_default(
    out: *mut strato_controller_config,
    size: usize,
) -> strato_status {
    boundary! {
        // SAFETY: NULL or `size` writable bytes by contract.
        unsafe { write_config(out, size, strato_controller_config::spec_default()) }
    }
}

/// This library's sizeof(strato_controller_config), to compare with the header's when a config
/// is refused with `STRATO_STATUS_VERSION_MISMATCH`.
#[no_mangle]
pub extern "C" fn strato_controller_config_size() -> usize {
    boundary! { core::mem::size_of::<strato_controller_config>() }
}

#[cfg(test)]
mod tests {
    use super::*;
    use strato_core::reference::ReferenceKind;
    use strato_core::ObserverKind;

    #[test]
    fn hold_and_route_reach_core() {
        // The C fields build exactly core's hold and route, their defaults are core's, and a
        // bad one is refused in its section with core's words.
        assert_eq!(STRATO_MAX_WAYPOINTS, MAX_WAYPOINTS);
        assert_eq!((STRATO_REFERENCE_HOLD, STRATO_REFERENCE_ROUTE), (3, 4));
        assert_eq!(ReferenceKind::from_code(STRATO_REFERENCE_HOLD).unwrap(), ReferenceKind::Hold);
        assert_eq!(ReferenceKind::from_code(STRATO_REFERENCE_ROUTE).unwrap(), ReferenceKind::Route);
        let mut c = strato_controller_config::spec_default();
        c.reference_source = STRATO_REFERENCE_HOLD;
        c.hold = strato_hold { point: [10.0, -5.0, -20_000.0], heading: 0.5 };
        assert_eq!(c.validated().unwrap().1, ReferenceSource::Hold(Hold::new([10.0, -5.0, -20_000.0], 0.5).unwrap()));
        c.hold.point[2] = f64::NAN;
        let e = c.validated().unwrap_err();
        assert_eq!((e.section, e.field, e.index), (Some("hold"), "point", Some(2)));
        let mut c = strato_controller_config::spec_default();
        c.reference_source = STRATO_REFERENCE_ROUTE;
        assert_eq!(c.validated().unwrap().1, ReferenceSource::Route(Route::default()));
        let pts = [[0.0, 0.0, -20_000.0], [2_000.0, 0.0, -20_000.0], [2_000.0, 2_000.0, -20_000.0]];
        c.route.waypoints[..3].copy_from_slice(&pts);
        c.route.waypoint_count = 3;
        c.route.speed = 8.0;
        assert_eq!(c.validated().unwrap().1, ReferenceSource::Route(Route::new(&pts, 8.0, 60.0).unwrap()));
        c.route.waypoint_count = 9;
        let e = c.validated().unwrap_err();
        assert_eq!((e.section, e.field, e.value), (Some("route"), "waypoint_count", 9.0));
        c.route.waypoint_count = 3;
        c.route.blend_time = 1_000.0;
        let e = c.validated().unwrap_err();
        assert_eq!((e.section, e.field, e.index), (Some("route"), "waypoints", Some(1)), "a leg shorter than 8 km");
    }

    #[test]
    fn every_setting_round_trips() {
        // Each setting must reach core as the C caller wrote it, or a C controller would
        // silently run other gains than the ones configured.
        crate::mirror::tests::round_trips::<strato_controller_config>(ControllerConfig::default());
    }

    #[test]
    fn defaults_are_the_core_defaults() {
        // The C default must build exactly the controller the native simulation uses.
        let (cfg, reference, dt) = strato_controller_config::spec_default().validated().unwrap();
        assert_eq!(cfg, ControllerConfig::default());
        assert_eq!(reference, ReferenceSource::Helix(Helix::default()));
        assert_eq!(dt, 1e-3);
        assert_eq!(cfg.observer, ObserverKind::Discrete);
        assert_eq!(strato_controller_config::spec_default().size as usize, strato_controller_config_size());
    }

    #[test]
    fn default_refuses_another_size_and_writes_nothing() {
        // A header of another version has another sizeof: writing our struct there would overrun
        // the caller's (or leave part of it unset).
        let ours = core::mem::size_of::<strato_controller_config>();
        let mut c = strato_controller_config::spec_default();
        c.law = 99;
        for size in [0, ours - 8, ours + 8] {
            assert_eq!(unsafe { strato_controller_config_default(&mut c, size) }, strato_status::VersionMismatch);
            assert_eq!(c.law, 99);
        }
        assert_eq!(unsafe { strato_controller_config_default(&mut c, ours) }, strato_status::Ok);
        assert_eq!(c, strato_controller_config::spec_default());
        assert_eq!(
            unsafe { strato_controller_config_default(core::ptr::null_mut(), ours) },
            strato_status::NullArgument
        );
    }

    #[test]
    fn bad_codes_name_their_field() {
        let mut c = strato_controller_config::spec_default();
        c.law = 7;
        assert_eq!(c.validated().unwrap_err().field, "law");
        let mut c = strato_controller_config::spec_default();
        c.observer = 3;
        let e = c.validated().unwrap_err();
        assert_eq!((e.field, e.value, e.allowed), ("observer", 3.0, "1 (eso) or 2 (discrete)"));
        let mut c = strato_controller_config::spec_default();
        c.switching = 0;
        assert_eq!(c.validated().unwrap_err().field, "switching");
        for code in [0, 5] {
            // Unknown codes and the table (a scenario file's) are refused in core's words.
            let mut c = strato_controller_config::spec_default();
            c.reference_source = code;
            let e = c.validated().unwrap_err();
            assert_eq!((e.field, e.value, e.allowed), ("reference_source", code as f64, ReferenceKind::ALLOWED));
        }
        let mut c = strato_controller_config::spec_default();
        c.sample_time = 0.0;
        assert_eq!(c.validated().unwrap_err().field, "sample_time");
        let mut c = strato_controller_config::spec_default();
        c.helix.omega = f64::NAN;
        let e = c.validated().unwrap_err();
        assert_eq!((e.section, e.field), (Some("helix"), "omega"));
    }
}
