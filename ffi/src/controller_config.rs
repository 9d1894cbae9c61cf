//! `strato_controller_config`: every gain, limit, switching setting, the nominal model, the
//! sample time of `strato_controller_step` and the reference to follow, as one plain C struct.
//! Integer codes (law, switching, reference source) are checked here, everything else by core.
use crate::boundary::{boundary, try_out};
use crate::config_error::Refusal;
use crate::model::strato_model_params;
use crate::status::strato_status;
use strato_core::{ControllerConfig, Helix, Law, ReferenceSource, SampledReference, Switching};

/// `law`: the paper's BNFTSMC with anti-windup (the default).
pub const STRATO_LAW_BNFTSMC: i32 = 1;
/// `law`: the BSMC baseline.
pub const STRATO_LAW_BSMC: i32 = 2;
/// `switching`: sign(s), the paper's reaching law (the default).
pub const STRATO_SWITCHING_SIGN: i32 = 1;
/// `switching`: sat(s / boundary_layer).
pub const STRATO_SWITCHING_SAT: i32 = 2;
/// `switching`: tanh(s / boundary_layer).
pub const STRATO_SWITCHING_TANH: i32 = 3;
/// `reference_source`: the paper's helix with the parameters in `helix` (the default).
pub const STRATO_REFERENCE_HELIX: i32 = 1;
/// `reference_source`: points given with `strato_controller_set_reference`.
pub const STRATO_REFERENCE_EXTERNAL: i32 = 2;

/// The paper's helix: x_d = R sin(wt), y_d = R cos(wt), z_d = -c t - altitude, psi_d = -w t.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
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

/// Everything a controller is built from. Start from `strato_controller_config_default` and
/// change what you need; arrays are per channel (x, y, z, phi, theta, psi).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct strato_controller_config {
    /// STRATO_LAW_BNFTSMC or STRATO_LAW_BSMC.
    pub law: i32,
    /// ESO scaling gain l (> 0).
    pub l: f64,
    /// ESO gain h (> l).
    pub h: f64,
    /// ESO a1 (> 0).
    pub a1: f64,
    /// ESO a2 (> 0).
    pub a2: f64,
    /// ESO a3 (0 < a3 < a1 a2).
    pub a3: f64,
    /// Surface exponent k1 (>= k2).
    pub k1: f64,
    /// Surface exponent k2 (1 < k2 < 2).
    pub k2: f64,
    /// r1 (> 0).
    pub r1: [f64; 6],
    /// r2 (> 0).
    pub r2: [f64; 6],
    /// c1 (> 0).
    pub c1: [f64; 6],
    /// c2 (> 0).
    pub c2: [f64; 6],
    /// rho_s, the paper's rho (> 0).
    pub rho_s: [f64; 6],
    /// eta (>= 0).
    pub eta: [f64; 6],
    /// STRATO_SWITCHING_SIGN, _SAT or _TANH.
    pub switching: i32,
    /// Boundary layer of sat/tanh switching (> 0 unless switching is sign).
    pub boundary_layer: f64,
    /// Upper actuator limits [N, N m].
    pub u_max: [f64; 6],
    /// Lower actuator limits [N, N m].
    pub u_min: [f64; 6],
    /// Time between two calls of strato_controller_step [s] (1e-3): each call advances the
    /// controller state by this much.
    pub sample_time: f64,
    /// Longest RK4 substep of the controller state [s] (1e-3).
    pub max_step: f64,
    /// STRATO_REFERENCE_HELIX or STRATO_REFERENCE_EXTERNAL.
    pub reference_source: i32,
    /// The helix followed when reference_source is STRATO_REFERENCE_HELIX.
    pub helix: strato_helix,
    /// The controller's nominal model of the airship.
    pub nominal: strato_model_params,
    /// Initial observer estimate x2_hat.
    pub x2_hat0: [f64; 6],
    /// Initial observer estimate D_hat.
    pub d_hat0: [f64; 6],
}

/// The sample time of the paper's scenario [s].
const DEFAULT_SAMPLE_TIME: f64 = 1e-3;

impl strato_controller_config {
    /// The spec's defaults (control.md; paper Table 1) following the paper's helix at 1 kHz.
    pub fn spec_default() -> Self {
        let c = ControllerConfig::default();
        let h = Helix::default();
        Self {
            law: c.law.code(),
            l: c.l,
            h: c.h,
            a1: c.a1,
            a2: c.a2,
            a3: c.a3,
            k1: c.k1,
            k2: c.k2,
            r1: c.r1,
            r2: c.r2,
            c1: c.c1,
            c2: c.c2,
            rho_s: c.rho_s,
            eta: c.eta,
            switching: c.switching.code(),
            boundary_layer: c.boundary_layer,
            u_max: c.u_max,
            u_min: c.u_min,
            sample_time: DEFAULT_SAMPLE_TIME,
            max_step: c.max_step,
            reference_source: STRATO_REFERENCE_HELIX,
            helix: strato_helix { radius: h.radius, omega: h.omega, climb_rate: h.climb_rate, altitude: h.altitude },
            nominal: c.nominal.into(),
            x2_hat0: c.x2_hat0,
            d_hat0: c.d_hat0,
        }
    }

    /// The core configuration and reference, with the codes and the sample time checked. The
    /// gains themselves are validated by core when the controller is built.
    pub(crate) fn validated(&self) -> Result<(ControllerConfig, ReferenceSource, f64), Refusal> {
        let law = Law::from_code(self.law)
            .ok_or(Refusal::new("law", self.law as f64, "1 (STRATO_LAW_BNFTSMC) or 2 (STRATO_LAW_BSMC)"))?;
        let switching = Switching::from_code(self.switching)
            .ok_or(Refusal::new("switching", self.switching as f64, "1 (sign), 2 (sat) or 3 (tanh)"))?;
        if !(self.sample_time > 0.0 && self.sample_time.is_finite()) {
            return Err(Refusal::new("sample_time", self.sample_time, "sample_time > 0 and finite"));
        }
        let reference = match self.reference_source {
            STRATO_REFERENCE_HELIX => {
                let h = self.helix;
                for (name, v) in
                    [("radius", h.radius), ("omega", h.omega), ("climb_rate", h.climb_rate), ("altitude", h.altitude)]
                {
                    if !v.is_finite() {
                        return Err(Refusal::new(name, v, "a finite number").in_section("helix"));
                    }
                }
                ReferenceSource::Helix(Helix { radius: h.radius, omega: h.omega, climb_rate: h.climb_rate, altitude: h.altitude })
            }
            STRATO_REFERENCE_EXTERNAL => ReferenceSource::External(SampledReference::default()),
            other => {
                return Err(Refusal::new(
                    "reference_source",
                    other as f64,
                    "1 (STRATO_REFERENCE_HELIX) or 2 (STRATO_REFERENCE_EXTERNAL)",
                ))
            }
        };
        let config = ControllerConfig {
            law,
            l: self.l,
            h: self.h,
            a1: self.a1,
            a2: self.a2,
            a3: self.a3,
            k1: self.k1,
            k2: self.k2,
            r1: self.r1,
            r2: self.r2,
            c1: self.c1,
            c2: self.c2,
            rho_s: self.rho_s,
            eta: self.eta,
            switching,
            boundary_layer: self.boundary_layer,
            u_max: self.u_max,
            u_min: self.u_min,
            max_step: self.max_step,
            nominal: self.nominal.into(),
            x2_hat0: self.x2_hat0,
            d_hat0: self.d_hat0,
        };
        Ok((config, reference, self.sample_time))
    }
}

/// Fills `out` with the spec's defaults: BNFTSMC, paper gains and limits, the strato80 nominal
/// model, the paper's helix, sample_time = max_step = 1e-3 s.
///
/// # Safety
/// `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_config_default(out: *mut strato_controller_config) -> strato_status {
    boundary! {
        let out = try_out!(out);
        // SAFETY: non-NULL, writable by contract.
        unsafe { out.write(strato_controller_config::spec_default()) };
        strato_status::Ok
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_core_defaults() {
        // The C default must build exactly the controller the native simulation uses.
        let (cfg, reference, dt) = strato_controller_config::spec_default().validated().unwrap();
        assert_eq!(cfg, ControllerConfig::default());
        assert_eq!(reference, ReferenceSource::Helix(Helix::default()));
        assert_eq!(dt, 1e-3);
    }

    #[test]
    fn bad_codes_name_their_field() {
        let mut c = strato_controller_config::spec_default();
        c.law = 7;
        assert_eq!(c.validated().unwrap_err().field, "law");
        let mut c = strato_controller_config::spec_default();
        c.switching = 0;
        assert_eq!(c.validated().unwrap_err().field, "switching");
        let mut c = strato_controller_config::spec_default();
        c.reference_source = 3;
        assert_eq!(c.validated().unwrap_err().field, "reference_source");
        let mut c = strato_controller_config::spec_default();
        c.sample_time = 0.0;
        assert_eq!(c.validated().unwrap_err().field, "sample_time");
        let mut c = strato_controller_config::spec_default();
        c.helix.omega = f64::NAN;
        let e = c.validated().unwrap_err();
        assert_eq!((e.section, e.field), (Some("helix"), "omega"));
    }
}
