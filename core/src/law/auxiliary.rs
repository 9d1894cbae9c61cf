//! The anti-windup auxiliary system (docs/control.md; paper eq. 40):
//! lambda1_dot = -c1 lambda1 + lambda2, lambda2_dot = -c2 lambda2 + B(y) du, du = sat(u) - u.
//! It turns the part of the command the actuators could not deliver into a shift of the error
//! coordinates phi1 = e1 - lambda1, phi2 = e2_hat - alpha - lambda2.
use crate::Vector6;
use serde::{Deserialize, Serialize};

/// The auxiliary state (lambda1, lambda2), zero at the start.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct AuxState {
    /// lambda1.
    pub lambda1: Vector6,
    /// lambda2.
    pub lambda2: Vector6,
}

crate::ode_state!(AuxState { lambda1, lambda2 });

/// The gains c1, c2 of the auxiliary system (also the backstepping gains).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuxiliarySystem {
    /// c1 (diagonal).
    pub c1: Vector6,
    /// c2 (diagonal).
    pub c2: Vector6,
}

impl AuxiliarySystem {
    /// (lambda1_dot, lambda2_dot) given B(y) du.
    #[inline]
    pub fn derivative(&self, lambda1: &Vector6, lambda2: &Vector6, b_du: &Vector6) -> (Vector6, Vector6) {
        (lambda2 - self.c1.component_mul(lambda1), b_du - self.c2.component_mul(lambda2))
    }

    /// Advances (lambda1, lambda2) over h with B(y) du held, in `n` equal RK4 substeps.
    pub fn advance(&self, x: &AuxState, b_du: &Vector6, h: f64, n: u32) -> AuxState {
        let hs = h / n as f64;
        let f = |s: &AuxState| {
            let (lambda1, lambda2) = self.derivative(&s.lambda1, &s.lambda2, b_du);
            AuxState { lambda1, lambda2 }
        };
        let mut s = *x;
        for _ in 0..n {
            s = crate::numerics::rk4::rk4(0.0, &s, hs, |_, s| Ok::<_, core::convert::Infallible>(f(s)))
                .unwrap_or_else(|e| match e {});
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decays_without_saturation() {
        // du = 0: the system is linear with poles -c1, -c2, so lambda decays to zero.
        let a = AuxiliarySystem { c1: Vector6::repeat(0.2), c2: Vector6::repeat(0.2) };
        let (mut l1, mut l2) = (Vector6::repeat(1.0), Vector6::repeat(-1.0));
        for _ in 0..200_000 {
            let (d1, d2) = a.derivative(&l1, &l2, &Vector6::zeros());
            l1 += d1 * 1e-3;
            l2 += d2 * 1e-3;
        }
        assert!(l1.abs().max() < 1e-14 && l2.abs().max() < 1e-14);
    }
}
