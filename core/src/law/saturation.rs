//! Actuator saturation sat(u), clipping each channel to [u_min, u_max] (docs/control.md,
//! "Saturation"; paper eq. 2).
use crate::Vector6;
use serde::{Deserialize, Serialize};

/// Per-channel actuator limits: forces \[N\] then torques [N m].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Saturation {
    /// Upper limits.
    pub u_max: [f64; 6],
    /// Lower limits.
    pub u_min: [f64; 6],
}

impl Default for Saturation {
    fn default() -> Self {
        Self { u_max: [5e4, 5e4, 5e4, 5e5, 5e5, 5e5], u_min: [-5e4, -5e4, -5e4, -5e5, -5e5, -5e5] }
    }
}

impl Saturation {
    /// sat(u).
    #[inline]
    pub fn apply(&self, u: &Vector6) -> Vector6 {
        Vector6::from_fn(|i, _| {
            let x = u[i];
            // Comparisons instead of clamp: never panics. A NaN passes through unchanged; the
            // controller refuses a non-finite u before it gets here.
            if x > self.u_max[i] {
                self.u_max[i]
            } else if x < self.u_min[i] {
                self.u_min[i]
            } else {
                x
            }
        })
    }

    /// Limits scaled by a factor (campaigns, the demo's limit slider).
    pub fn scaled(&self, k: f64) -> Self {
        Self { u_max: self.u_max.map(|x| x * k), u_min: self.u_min.map(|x| x * k) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saturation_is_never_exceeded() {
        // Whatever the command, what reaches the actuators lies inside the limits.
        let s = Saturation::default();
        for k in [-1e12, -6e5, -1.0, 0.0, 3.0, 4.9e4, 1e9, f64::INFINITY, f64::NEG_INFINITY] {
            let u = s.apply(&Vector6::repeat(k));
            for i in 0..6 {
                assert!(u[i] <= s.u_max[i] && u[i] >= s.u_min[i]);
            }
        }
        assert_eq!(s.apply(&Vector6::repeat(10.0)), Vector6::repeat(10.0));
    }
}
