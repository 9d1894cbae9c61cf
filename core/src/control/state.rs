//! The controller's state between samples (docs/control.md, "Discrete-time ESO" and
//! "Anti-windup auxiliary system"): the a-priori observer estimate, the auxiliary system and the
//! time since each measurement group's last correction. What the FMU saves and the continuous
//! simulation integrates jointly with the plant.
use crate::estimation::sampled_observer::Estimate;
use crate::numerics::rk4::OdeState;
use crate::{all_finite, Vector6};
use serde::{Deserialize, Serialize};

/// The controller's state between samples: the a-priori observer estimate (for the paper's ESO,
/// simply its integrated state), the auxiliary system, and per measurement group the time since
/// its last correction (the discrete observer's gains at that group's next correction follow it).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ControllerState {
    /// Observer estimate of x1.
    pub x1_hat: Vector6,
    /// Observer estimate of x2 = x1_dot.
    pub x2_hat: Vector6,
    /// Observer estimate of the lumped disturbance D.
    pub d_hat: Vector6,
    /// Auxiliary state lambda1.
    pub lambda1: Vector6,
    /// Auxiliary state lambda2.
    pub lambda2: Vector6,
    /// Per group (position, attitude): the time predicted since that group's last correction
    /// \[s\], the interval its next correction's gains follow; 0 before the first. With every
    /// sample fresh, both are the last committed interval.
    pub interval: [f64; 2],
    /// Observer estimate of D's rate (`disturbance_model = "ramp"`; zero otherwise).
    #[serde(default)]
    pub d_rate_hat: Vector6,
}

impl OdeState for ControllerState {
    #[inline]
    fn add_scaled(&self, k: &Self, h: f64) -> Self {
        Self {
            x1_hat: self.x1_hat + k.x1_hat * h,
            x2_hat: self.x2_hat + k.x2_hat * h,
            d_hat: self.d_hat + k.d_hat * h,
            lambda1: self.lambda1 + k.lambda1 * h,
            lambda2: self.lambda2 + k.lambda2 * h,
            interval: self.interval,
            d_rate_hat: self.d_rate_hat + k.d_rate_hat * h,
        }
    }
}

impl ControllerState {
    pub(crate) fn is_finite(&self) -> bool {
        all_finite(&self.x1_hat)
            && all_finite(&self.x2_hat)
            && all_finite(&self.d_hat)
            && all_finite(&self.lambda1)
            && all_finite(&self.lambda2)
            && all_finite(&self.d_rate_hat)
            && self.interval.iter().all(|i| i.is_finite() && *i >= 0.0)
    }

    pub(crate) fn estimate(&self) -> Estimate {
        Estimate { x1: self.x1_hat, x2: self.x2_hat, d: self.d_hat, d_rate: self.d_rate_hat }
    }
}
