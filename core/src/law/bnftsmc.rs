//! Backstepping nonsingular fast terminal sliding-mode control (docs/control.md, "BNFTSMC with
//! anti-windup"; paper eqs. 37-50 corrected). With alpha = -c1 e1, alpha_dot = -c1 e2_hat,
//! phi1 = e1 - lambda1, phi2 = e2_hat - alpha - lambda2:
//!
//! ```text
//! s = phi1 + r1 sig^k1(phi1) + r2 sig^k2(phi2)                                   (48)
//! B u = -rho_s s - eta sw(s) - F(y, x2_hat) - D_hat + x1_d_ddot + alpha_dot - c2 lambda2
//!       - (1 / (k2 r2)) |phi2|^(2-k2) (1 + k1 r1 |phi1|^(k1-1)) sign(phi2)        (50)
//! ```
//!
//! Each |phi| costs one power: |phi1|^k1 = |phi1| |phi1|^(k1-1) and
//! |phi2|^(2-k2) = |phi2| / |phi2|^(k2-1), |phi2|^k2 = |phi2| |phi2|^(k2-1). With k1 > 1 and
//! k2 < 2 every term is finite at phi = 0: the law is nonsingular.
use crate::law::auxiliary::AuxiliarySystem;
use crate::law::switching::{sign, Switching};
use crate::Vector6;

/// a^b for a >= 0 and 0 < b < 1 as exp(b ln a), 0 at a = 0: half the cost of libm's general
/// `pow` (which handles every sign and special case), and within (|b ln a| + 2) ulp of it: a
/// few ulp for the |phi| a law meets. The law evaluates twelve per sample.
#[inline]
fn power(a: f64, b: f64) -> f64 {
    if a > 0.0 {
        libm::exp(b * libm::log(a))
    } else {
        0.0
    }
}

/// What both sliding-mode laws read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LawInput {
    /// e1 = y - x1_d (yaw wrapped).
    pub e1: Vector6,
    /// e2_hat = x2_hat - x1_d_dot.
    pub e2_hat: Vector6,
    /// F(y, x2_hat).
    pub drift: Vector6,
    /// D_hat.
    pub d_hat: Vector6,
    /// x1_d_ddot.
    pub acc_d: Vector6,
    /// lambda1.
    pub lambda1: Vector6,
    /// lambda2.
    pub lambda2: Vector6,
}

/// A law's result in x2-acceleration coordinates: u = B^-1 `accel`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LawOutput {
    /// The commanded x2 acceleration B u.
    pub accel: Vector6,
    /// The sliding variable s.
    pub s: Vector6,
}

/// The gains of eqs. 48-50.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bnftsmc {
    /// c1, c2 (shared with the auxiliary system).
    pub aux: AuxiliarySystem,
    /// r1 (diagonal).
    pub r1: Vector6,
    /// r2 (diagonal).
    pub r2: Vector6,
    /// k1 >= k2.
    pub k1: f64,
    /// 1 < k2 < 2.
    pub k2: f64,
    /// rho_s (diagonal).
    pub rho_s: Vector6,
    /// eta (diagonal).
    pub eta: Vector6,
    /// Switching function.
    pub switching: Switching,
    /// Boundary layer eps.
    pub boundary_layer: f64,
}

/// The NFTSM surface of eq. 48 with the powers it shares with the law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlidingSurface {
    /// s.
    pub s: Vector6,
    /// |phi1|^(k1-1).
    pub phi1_pow: Vector6,
    /// |phi2|^(2-k2).
    pub phi2_pow: Vector6,
}

impl Bnftsmc {
    /// Evaluates eq. 48 at (phi1, phi2).
    #[inline]
    pub fn surface(&self, phi1: &Vector6, phi2: &Vector6) -> SlidingSurface {
        let mut s = Vector6::zeros();
        let mut phi1_pow = Vector6::zeros();
        let mut phi2_pow = Vector6::zeros();
        for i in 0..6 {
            let a1 = phi1[i].abs();
            let p1 = power(a1, self.k1 - 1.0); // |phi1|^(k1-1), 0 at 0 since k1 > 1
            let a2 = phi2[i].abs();
            let p2 = power(a2, self.k2 - 1.0); // |phi2|^(k2-1)
                                               // |phi2|^(2-k2) = |phi2| / |phi2|^(k2-1); 0 at phi2 = 0 (the limit, 2 - k2 > 0).
            phi2_pow[i] = if a2 > 0.0 { a2 / p2 } else { 0.0 };
            phi1_pow[i] = p1;
            s[i] = phi1[i] + self.r1[i] * a1 * p1 * sign(phi1[i]) + self.r2[i] * a2 * p2 * sign(phi2[i]);
        }
        SlidingSurface { s, phi1_pow, phi2_pow }
    }

    /// Eq. 50 in x2 coordinates.
    #[inline]
    pub fn law(&self, x: &LawInput) -> LawOutput {
        let c1 = &self.aux.c1;
        let alpha = -c1.component_mul(&x.e1);
        let alpha_dot = -c1.component_mul(&x.e2_hat);
        let phi1 = x.e1 - x.lambda1;
        let phi2 = x.e2_hat - alpha - x.lambda2;
        let surf = self.surface(&phi1, &phi2);
        let sw = self.switching.apply(&surf.s, self.boundary_layer);
        let terminal = Vector6::from_fn(|i, _| {
            surf.phi2_pow[i] * (1.0 + self.k1 * self.r1[i] * surf.phi1_pow[i]) * sign(phi2[i]) / (self.k2 * self.r2[i])
        });
        let accel =
            -self.rho_s.component_mul(&surf.s) - self.eta.component_mul(&sw) - x.drift - x.d_hat + x.acc_d + alpha_dot
                - self.aux.c2.component_mul(&x.lambda2)
                - terminal;
        LawOutput { accel, s: surf.s }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> Bnftsmc {
        Bnftsmc {
            aux: AuxiliarySystem { c1: Vector6::repeat(0.2), c2: Vector6::repeat(0.2) },
            r1: Vector6::new(8.7, 8.7, 8.7, 0.03, 0.03, 0.03),
            r2: Vector6::new(0.5, 0.5, 0.5, 0.8, 0.8, 0.8),
            k1: 1.2,
            k2: 1.0885,
            rho_s: Vector6::repeat(0.2),
            eta: Vector6::repeat(0.2),
            switching: Switching::Sign,
            boundary_layer: 0.05,
        }
    }

    #[test]
    fn finite_at_phi_zero() {
        // k1 > 1 and k2 < 2 make every power finite at 0: the law is nonsingular (docs/control.md).
        let z = Vector6::zeros();
        let x = LawInput { e1: z, e2_hat: z, drift: z, d_hat: z, acc_d: z, lambda1: z, lambda2: z };
        let out = law().law(&x);
        assert_eq!(out.accel, z);
        assert_eq!(out.s, z);
        // phi1 = 0 with phi2 != 0, and the reverse.
        let x = LawInput { e2_hat: Vector6::repeat(1e-300), ..x };
        assert!(law().law(&x).accel.iter().all(|v| v.is_finite()));
        let x = LawInput { e1: Vector6::repeat(-5e-324), e2_hat: z, ..x };
        assert!(law().law(&x).accel.iter().all(|v| v.is_finite()));
    }

    #[test]
    fn exp_log_power_agrees_with_libm_pow() {
        // exp(b ln a) rounds b ln a once more than pow does: exp turns that absolute rounding
        // error of about |b ln a| eps into a relative one, so the result is within
        // (|b ln a| + 2) eps of pow (a few ulp for the |phi| a law meets, 1e-12 to 1e6).
        for b in [0.2, 0.0885, 0.5, 0.9] {
            let mut a = 1e-300;
            while a < 1e300 {
                let (p, q) = (power(a, b), libm::pow(a, b));
                let bound = (2.0 + (b * libm::log(a)).abs()) * 2.0 * f64::EPSILON * q;
                assert!((p - q).abs() <= bound, "{a}^{b}: {p} vs {q}");
                a *= 3.7;
            }
        }
        assert_eq!(power(0.0, 0.2), 0.0);
    }

    #[test]
    fn shared_powers_equal_direct_powers() {
        // The one-pow-per-|phi| algebra is exact up to rounding.
        let l = law();
        for v in [1e-9, 0.3, 1.0, 7.5, 1e6] {
            let s = l.surface(&Vector6::repeat(v), &Vector6::repeat(-v));
            let direct = v + 8.7 * v.powf(1.2) - 0.5 * v.powf(1.0885);
            assert!((s.s[0] - direct).abs() <= 1e-13 * direct.abs().max(1.0));
            assert!((s.phi2_pow[0] - v.powf(2.0 - 1.0885)).abs() <= 1e-14 * v.powf(0.9115).max(1e-300));
        }
    }

    #[test]
    fn reaching_law_drives_s_toward_zero() {
        // With e2 dynamics exactly as modelled, s_dot has the sign opposite to s (eq. 49 with 50).
        let l = law();
        let z = Vector6::zeros();
        let e1 = Vector6::new(3.0, -2.0, 1.0, 0.1, -0.2, 0.05);
        let e2 = Vector6::new(-0.5, 0.4, 0.2, 0.01, 0.02, -0.03);
        let x = LawInput { e1, e2_hat: e2, drift: z, d_hat: z, acc_d: z, lambda1: z, lambda2: z };
        let out = l.law(&x);
        // e2_dot = accel (F, D, x_d_ddot all zero); integrate s a tiny step ahead.
        let h = 1e-7;
        let x_next = LawInput { e1: e1 + e2 * h, e2_hat: e2 + out.accel * h, ..x };
        let s_next = l.law(&x_next).s;
        for i in 0..6 {
            assert!(s_next[i].abs() < out.s[i].abs(), "channel {i}");
        }
    }
}
