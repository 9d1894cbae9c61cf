//! Desired trajectories x1_d(t) with analytic first and second derivatives: the paper's helix
//! (docs/scenario.md; paper eqs. 61-62) and a reference sampled by the caller.
use crate::Vector6;
use libm::{atan2, sincos};
use serde::{Deserialize, Serialize};

/// x1_d, x1_d_dot and x1_d_ddot at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ReferencePoint {
    /// Desired (zeta, gamma).
    pub pos: Vector6,
    /// Its first time derivative.
    pub vel: Vector6,
    /// Its second time derivative.
    pub acc: Vector6,
}

impl ReferencePoint {
    /// Every component finite.
    pub fn is_finite(&self) -> bool {
        crate::all_finite(&self.pos) && crate::all_finite(&self.vel) && crate::all_finite(&self.acc)
    }

    /// The tracking error e1 = x1 - x1_d, yaw wrapped to [-pi, pi) (docs/control.md).
    pub fn error_of(&self, x1: &Vector6) -> Vector6 {
        let mut e1 = x1 - self.pos;
        e1[5] = crate::wrap_angle(e1[5]);
        e1
    }
}

/// A desired trajectory.
pub trait Reference {
    /// The reference at time t \[s\].
    fn at(&self, t: f64) -> ReferencePoint;
}

/// The paper's helix: zeta_d = (R sin wt, R cos wt, -c t - h0), phi_d = theta_d = 0,
/// psi_d = atan2(y_d_dot, x_d_dot) made continuous in time.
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

/// A reference given point by point by the caller (an FMU input, a C array, a JS object).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SampledReference {
    /// The most recent point; held until the caller sets another.
    pub point: ReferencePoint,
}

impl Reference for SampledReference {
    fn at(&self, _t: f64) -> ReferencePoint {
        self.point
    }
}

/// The reference a controller follows.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum ReferenceSource {
    /// The paper's helix (FMU reference_source = 1).
    Helix(Helix),
    /// Points given by the caller (FMU reference_source = 2).
    External(SampledReference),
}

impl Default for ReferenceSource {
    fn default() -> Self {
        ReferenceSource::Helix(Helix::default())
    }
}

impl Reference for ReferenceSource {
    fn at(&self, t: f64) -> ReferencePoint {
        match self {
            ReferenceSource::Helix(h) => h.at(t),
            ReferenceSource::External(s) => s.at(t),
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
}
