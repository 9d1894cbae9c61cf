//! The paper's climbing helix (docs/scenario.md, "Reference"; paper eqs. 61-62):
//! zeta_d = (R sin wt, R cos wt, -c t - h0), phi_d = theta_d = 0, psi_d = atan2(y_d_dot, x_d_dot)
//! made continuous in time.
use super::{Reference, ReferencePoint};
use crate::error::ConfigError;
use crate::Vector6;
use libm::{atan2, sincos};
use serde::{Deserialize, Serialize};

/// The paper's helix.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Helix {
    /// Radius \[m\] (500).
    pub radius: f64,
    /// Angular rate [rad/s] (0.01).
    pub omega: f64,
    /// Climb rate [m/s] (1; NED z decreases).
    pub climb_rate: f64,
    /// Altitude at t = 0 \[m\] (20 000).
    pub altitude: f64,
}

impl Default for Helix {
    fn default() -> Self {
        Self { radius: 500.0, omega: 0.01, climb_rate: 1.0, altitude: 20000.0 }
    }
}

impl Helix {
    /// Every parameter a finite number (any finite helix is followable: a zero radius is a
    /// vertical climb, a zero rate a straight line); the error names the key.
    pub fn validate(&self) -> Result<(), ConfigError> {
        for (name, v) in [
            ("radius", self.radius),
            ("omega", self.omega),
            ("climb_rate", self.climb_rate),
            ("altitude", self.altitude),
        ] {
            if !v.is_finite() {
                return Err(ConfigError::new(name, v, "a finite number"));
            }
        }
        Ok(())
    }
}

impl Reference for Helix {
    fn at(&self, t: f64) -> ReferencePoint {
        let (r, w) = (self.radius, self.omega);
        let (s, c) = sincos(w * t);
        // x_d_dot = R w cos(wt), y_d_dot = -R w sin(wt): the heading is atan2(-sin, cos) = -wt
        // plus the fixed offset of the direction of travel at t = 0, taken with atan2 once so the
        // heading is continuous for all t (for the paper's helix psi_d = -0.01 t exactly).
        let psi0 = atan2(0.0, r * w);
        let psi = psi0 - w * t;
        ReferencePoint {
            pos: Vector6::new(r * s, r * c, -self.climb_rate * t - self.altitude, 0.0, 0.0, psi),
            vel: Vector6::new(r * w * c, -r * w * s, -self.climb_rate, 0.0, 0.0, -w),
            acc: Vector6::new(-r * w * w * s, -r * w * w * c, 0.0, 0.0, 0.0, 0.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn helix_matches_scenario_md() {
        // docs/scenario.md: psi_d = -0.01 t exactly, derivatives as printed there.
        let h = Helix::default();
        for t in [0.0, 1.0, 150.0, 400.0, 10_000.0] {
            let p = h.at(t);
            assert_eq!(p.pos[5], -0.01 * t);
            assert!((p.pos[0] - 500.0 * (0.01 * t).sin()).abs() < 1e-9);
            assert!((p.pos[2] - (-t - 20000.0)).abs() < 1e-9);
            assert!((p.vel[0] - 5.0 * (0.01 * t).cos()).abs() < 1e-12);
            assert!((p.acc[1] + 0.05 * (0.01 * t).cos()).abs() < 1e-12);
        }
    }

    #[test]
    fn helix_derivatives_are_consistent() {
        // The analytic derivatives equal central differences of the positions.
        let h = Helix::default();
        let dt = 1e-3;
        for t in [3.0, 77.0, 320.0] {
            let fd_v = (h.at(t + dt).pos - h.at(t - dt).pos) / (2.0 * dt);
            let fd_a = (h.at(t + dt).vel - h.at(t - dt).vel) / (2.0 * dt);
            assert!((fd_v - h.at(t).vel).abs().max() < 1e-6);
            assert!((fd_a - h.at(t).acc).abs().max() < 1e-6);
            // psi_d is the heading of the reference velocity.
            let v = h.at(t).vel;
            assert!(crate::wrap_angle(libm::atan2(v[1], v[0]) - h.at(t).pos[5]).abs() < 1e-12);
        }
    }

    #[test]
    fn validate_names_the_non_finite_key() {
        // A NaN parameter would make every reference point NaN: refused by name.
        assert!(Helix::default().validate().is_ok());
        let e = Helix { climb_rate: f64::INFINITY, ..Helix::default() }.validate().unwrap_err();
        assert_eq!((e.field, e.allowed), ("climb_rate", "a finite number"));
    }
}
