//! The switching function of the reaching law: the paper's sign(s) (eq. 1, sign(0) = 0) or a
//! boundary layer sat(s / eps) / tanh(s / eps), the standard chattering fix (docs/control.md), and the
//! signed power sig^k(x) = |x|^k sign(x).
use crate::Vector6;
use serde::{Deserialize, Serialize};

/// Which switching function multiplies eta.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Switching {
    /// sign(s) (FMU switching = 1).
    #[default]
    Sign,
    /// sat(s / eps) (2).
    Sat,
    /// tanh(s / eps) (3).
    Tanh,
}

crate::coded_enum!(
    Switching,
    "a switching function",
    [Switching::Sign => (1, "sign"), Switching::Sat => (2, "sat"), Switching::Tanh => (3, "tanh")]
);

impl Switching {
    /// The switching function of s with boundary layer eps.
    #[inline]
    pub fn apply(self, s: &Vector6, eps: f64) -> Vector6 {
        match self {
            Switching::Sign => s.map(sign),
            Switching::Sat => s.map(|x| (x / eps).clamp(-1.0, 1.0)),
            Switching::Tanh => s.map(|x| libm::tanh(x / eps)),
        }
    }
}

/// sign with sign(0) = 0 (paper eq. 1).
#[inline]
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sign_of_zero_is_zero() {
        assert_eq!(sign(0.0), 0.0);
        assert_eq!(sign(-0.0), 0.0);
        assert_eq!(sign(-3.0), -1.0);
    }

    #[test]
    fn boundary_layers_approach_sign_outside() {
        // Outside the layer both smooth switches act like sign(s); inside sat is linear.
        let s = Vector6::new(1.0, -1.0, 0.01, -0.01, 0.0, 5.0);
        let sat = Switching::Sat.apply(&s, 0.05);
        assert_eq!(sat[0], 1.0);
        assert!((sat[2] - 0.2).abs() < 1e-15);
        let th = Switching::Tanh.apply(&s, 0.05);
        assert!((th[0] - 1.0).abs() < 1e-8 && th[4] == 0.0);
    }
}
