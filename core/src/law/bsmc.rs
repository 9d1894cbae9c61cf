//! The backstepping sliding-mode baseline the paper compares against (docs/control.md, "BSMC
//! baseline"): same observer and gains, no disturbance feed-forward, no auxiliary system:
//!
//! ```text
//! s = e2_hat + c1 e1
//! B u = -F(y, x2_hat) + x1_d_ddot - c1 e2_hat - e1 - rho_s s - eta sw(s)
//! ```
use crate::law::bnftsmc::{LawInput, LawOutput};
use crate::law::switching::Switching;
use crate::Vector6;

/// The BSMC gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bsmc {
    /// c1 (diagonal).
    pub c1: Vector6,
    /// rho_s (diagonal).
    pub rho_s: Vector6,
    /// eta (diagonal).
    pub eta: Vector6,
    /// Switching function.
    pub switching: Switching,
    /// Boundary layer eps.
    pub boundary_layer: f64,
}

impl Bsmc {
    /// The law in x2 coordinates; lambda and D_hat in `x` are ignored.
    #[inline]
    pub fn law(&self, x: &LawInput) -> LawOutput {
        let s = x.e2_hat + self.c1.component_mul(&x.e1);
        let sw = self.switching.apply(&s, self.boundary_layer);
        let accel = -x.drift + x.acc_d
            - self.c1.component_mul(&x.e2_hat)
            - x.e1
            - self.rho_s.component_mul(&s)
            - self.eta.component_mul(&sw);
        LawOutput { accel, s }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_dynamics_are_stable_without_disturbance() {
        // With e2_dot = B u + F exactly, V = e1^2/2 + s^2/2 decreases: V_dot = -c1 e1^2 - rho s^2 - eta|s|.
        let b = Bsmc {
            c1: Vector6::repeat(0.2),
            rho_s: Vector6::repeat(0.2),
            eta: Vector6::repeat(0.2),
            switching: Switching::Sign,
            boundary_layer: 0.05,
        };
        let z = Vector6::zeros();
        let (mut e1, mut e2) = (Vector6::repeat(10.0), Vector6::repeat(-1.0));
        let v = |e1: &Vector6, e2: &Vector6| e1.norm_squared() + (e2 + e1 * 0.2).norm_squared();
        let v0 = v(&e1, &e2);
        for _ in 0..100_000 {
            let x = LawInput { e1, e2_hat: e2, drift: z, d_hat: z, acc_d: z, lambda1: z, lambda2: z };
            let a = b.law(&x).accel;
            e1 += e2 * 1e-3;
            e2 += a * 1e-3;
        }
        assert!(v(&e1, &e2) < 1e-6 * v0);
    }
}
