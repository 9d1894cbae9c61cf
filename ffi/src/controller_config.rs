//! `strato_controller_config`: the observer, every gain, limit, switching setting, the nominal
//! model, the sample time of `strato_controller_step` and the reference to follow, as one plain
//! C struct led by its size (the versioning rule of strato.h). Integer codes (law, observer,
//! switching, reference source) are checked here, everything else by core.
use crate::boundary::{boundary, write_config, SizedConfig};
use crate::mirror::{self, mirror};
use crate::model::strato_model_params;
use crate::status::strato_status;
use strato_core::schema;
use strato_core::{ConfigError, ControllerConfig, Helix, ReferenceSource, SampledReference};

/// Major version of the layout of `strato_controller_config`. Version 3 (this header) added
/// `measurement_noise` and `disturbance_rate` after `omega_o`, and `error_source` after
/// `switching`; version 2 had added the leading
/// `size` field, `observer` and `omega_o`. Configs of versions 1 and 2 are refused
/// (`STRATO_STATUS_VERSION_MISMATCH`).
pub const STRATO_CONTROLLER_CONFIG_VERSION: u32 = 3;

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

/// Everything a controller is built from. Start from `strato_controller_config_default(&cfg,
/// sizeof cfg)` and change what you need; arrays are per channel (x, y, z, phi, theta, psi).
/// Layout version 3 (`STRATO_CONTROLLER_CONFIG_VERSION`): not compatible with versions 1 and 2.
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
    /// STRATO_REFERENCE_HELIX or STRATO_REFERENCE_EXTERNAL.
    pub reference_source: i32,
    /// The helix followed when reference_source is STRATO_REFERENCE_HELIX.
    pub helix: strato_helix,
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
        let reference = match self.reference_source {
            STRATO_REFERENCE_HELIX => {
                let strato_helix { radius, omega, climb_rate, altitude } = self.helix;
                let helix = Helix { radius, omega, climb_rate, altitude };
                for (name, v) in
                    [("radius", radius), ("omega", omega), ("climb_rate", climb_rate), ("altitude", altitude)]
                {
                    if !v.is_finite() {
                        return Err(ConfigError::new(name, v, "a finite number").in_section("helix"));
                    }
                }
                ReferenceSource::Helix(helix)
            }
            STRATO_REFERENCE_EXTERNAL => ReferenceSource::External(SampledReference::default()),
            other => return Err(ConfigError::new("reference_source", other as f64, REFERENCE_SOURCE_ALLOWED)),
        };
        Ok((config, reference, self.sample_time))
    }
}

/// The allowed values of `reference_source`, in the words of core's `schema::REFERENCE_SOURCE_CODES`
/// (a test compares them).
pub(crate) const REFERENCE_SOURCE_ALLOWED: &str = "1 (helix) or 2 (external)";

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
    use strato_core::ObserverKind;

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
        let mut c = strato_controller_config::spec_default();
        c.reference_source = 3;
        assert_eq!(c.validated().unwrap_err().field, "reference_source");
        // The words of the reference codes are core's table's.
        let words: Vec<String> = schema::REFERENCE_SOURCE_CODES.iter().map(|(c, n)| format!("{c} ({n})")).collect();
        assert_eq!(REFERENCE_SOURCE_ALLOWED, words.join(" or "));
        let mut c = strato_controller_config::spec_default();
        c.sample_time = 0.0;
        assert_eq!(c.validated().unwrap_err().field, "sample_time");
        let mut c = strato_controller_config::spec_default();
        c.helix.omega = f64::NAN;
        let e = c.validated().unwrap_err();
        assert_eq!((e.section, e.field), (Some("helix"), "omega"));
    }
}
