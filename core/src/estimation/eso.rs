//! Third-order extended state observer (docs/control.md, "Extended state observer"; paper eqs. 16-19
//! corrected): with e0 = y - x1_hat,
//!
//! ```text
//! x1_hat_dot = x2_hat + beta1 e0
//! x2_hat_dot = F(y, x2_hat) + B(y) sat(u) + D_hat + beta2 e0
//! D_hat_dot  = beta3 e0,     beta1 = a1 h l, beta2 = a2 (h l)^2, beta3 = a3 (h l)^3
//! ```
//!
//! The yaw component of e0 is wrapped to [-pi, pi) (the identity for |e0| < pi), so a yaw
//! measurement wrapped by the sensor does not kick the observer by 2 pi.
use crate::config::controller::ControllerConfig;
use crate::estimation::sampled_observer::{Estimate, HeldInputs, ObserverKind, SampledObserver, SamplingAdvice};
use crate::numerics::rk4::rk4_from;
use crate::Vector6;

/// The paper's extended state observer (ESO): its gains l, h, a1, a2, a3 as the derived betas.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eso {
    /// beta1 = a1 h l.
    pub beta1: f64,
    /// beta2 = a2 (h l)^2.
    pub beta2: f64,
    /// beta3 = a3 (h l)^3.
    pub beta3: f64,
    bandwidth: f64,
}

pub use crate::estimation::sampled_observer::MAX_SAMPLED_BANDWIDTH_STEP;

/// The earlier name of [`Eso`], the paper's extended state observer.
#[deprecated(note = "renamed Eso: the paper's extended state observer specifically")]
pub type Observer = Eso;

impl Eso {
    /// The observer of validated gains (A Hurwitz: a1, a2, a3 > 0 and a1 a2 > a3; h > l > 0:
    /// the ranges `ControllerConfig::validate` checks).
    pub fn new(l: f64, h: f64, a1: f64, a2: f64, a3: f64) -> Self {
        let hl = h * l;
        Self { beta1: a1 * hl, beta2: a2 * hl * hl, beta3: a3 * hl * hl * hl, bandwidth: hl }
    }

    /// The observer of a validated configuration (its l, h, a1, a2, a3).
    pub fn of(c: &ControllerConfig) -> Self {
        Self::new(c.l, c.h, c.a1, c.a2, c.a3)
    }

    /// The observer bandwidth h l [rad/s].
    pub fn bandwidth(&self) -> f64 {
        self.bandwidth
    }

    /// The longest sample time for which h l dt <= 0.1 \[s\].
    pub fn max_sample_time(&self) -> f64 {
        MAX_SAMPLED_BANDWIDTH_STEP / self.bandwidth
    }

    /// True when sampling at dt biases the observer (h l dt > 0.1, docs/scenario.md).
    pub fn sample_time_too_long(&self, dt: f64) -> bool {
        self.bandwidth * dt > MAX_SAMPLED_BANDWIDTH_STEP
    }

    /// Output error e0 = y - x1_hat, yaw wrapped.
    #[inline]
    pub fn output_error(y: &Vector6, x1_hat: &Vector6) -> Vector6 {
        let mut e0 = y - x1_hat;
        e0[5] = crate::wrap_angle(e0[5]);
        e0
    }

    /// (x1_hat_dot, x2_hat_dot, D_hat_dot) given e0, F(y, x2_hat) and B(y) sat(u).
    #[inline]
    pub fn derivative(
        &self,
        e0: &Vector6,
        x2_hat: &Vector6,
        d_hat: &Vector6,
        drift: &Vector6,
        b_usat: &Vector6,
    ) -> (Vector6, Vector6, Vector6) {
        (x2_hat + e0 * self.beta1, drift + b_usat + d_hat + e0 * self.beta2, e0 * self.beta3)
    }
}

impl SampledObserver for Eso {
    /// The continuous observer corrects continuously, inside its derivative: nothing at a sample.
    fn correct(&self, prior: &Estimate, _y: &Vector6, _interval: f64) -> Estimate {
        *prior
    }

    /// The observer equations with y held, in `substeps` equal RK4 steps over h.
    fn predict(&self, post: &Estimate, held: &HeldInputs<'_>, h: f64, substeps: u32) -> Estimate {
        let all = held.fresh == crate::estimation::sampled_observer::Freshness::ALL;
        let f = |s: &Estimate, drift: Vector6| {
            let mut e0 = Self::output_error(held.y, &s.x1);
            if !all {
                // A stale group is only predicted: no output error drives it.
                for i in 0..6 {
                    if !held.fresh.channel(i) {
                        e0[i] = 0.0;
                    }
                }
            }
            let (x1, x2, d) = self.derivative(&e0, &s.x2, &s.d, &drift, &held.b_usat);
            Estimate { x1, x2, d, d_rate: Vector6::zeros() }
        };
        let hs = h / substeps as f64;
        let mut x = *post;
        for i in 0..substeps {
            // The law already evaluated F(y, x2_hat) at the corrected estimate.
            let drift0 = if i == 0 { held.drift } else { held.model.drift(held.kin, &x.x2) };
            let k1 = f(&x, drift0);
            x = rk4_from(0.0, &x, hs, k1, |_, s: &Estimate| {
                Ok::<_, core::convert::Infallible>(f(s, held.model.drift(held.kin, &s.x2)))
            })
            .unwrap_or_else(|e| match e {});
        }
        x
    }

    fn sampling_advice(&self, h: f64) -> Option<SamplingAdvice> {
        self.sample_time_too_long(h).then(|| SamplingAdvice {
            observer: ObserverKind::Eso,
            sample_time: h,
            max_sample_time: self.max_sample_time(),
            bandwidth: self.bandwidth,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_gains_give_the_spec_betas_and_poles() {
        // docs/control.md: h l = 500, poles h l eig(A).
        let o = Eso::new(10.0, 50.0, 3.0, 3.0, 0.005);
        assert_eq!((o.beta1, o.beta2, o.beta3), (1500.0, 750000.0, 625000.0));
        assert!((o.max_sample_time() - 2e-4).abs() < 1e-18);
        assert!(o.sample_time_too_long(1e-3) && !o.sample_time_too_long(1e-4));
    }

    #[test]
    fn non_hurwitz_gains_are_refused() {
        // The observer takes validated gains: the configuration refuses a non-Hurwitz A.
        let bad = |c: ControllerConfig| c.validate().unwrap_err().field;
        assert_eq!(bad(ControllerConfig { h: 5.0, ..Default::default() }), "h");
        assert_eq!(bad(ControllerConfig { a1: 1.0, a2: 1.0, a3: 2.0, ..Default::default() }), "a3");
        assert_eq!(bad(ControllerConfig { a1: -1.0, a2: 1.0, a3: 0.1, ..Default::default() }), "a1");
    }

    #[test]
    fn estimates_a_constant_disturbance() {
        // A double integrator driven by a constant D: the linear ESO error system is Hurwitz with a
        // constant input, so D_hat -> D and x2_hat -> x2 (F = 0, B = 0 here to isolate the observer).
        let o = Eso::new(10.0, 50.0, 3.0, 3.0, 0.005);
        let d = Vector6::new(0.1, -0.2, 0.3, 1e-3, -2e-3, 5e-4);
        let (mut x1, mut x2) = (Vector6::zeros(), Vector6::repeat(1.0));
        let (mut x1h, mut x2h, mut dh) = (x1, Vector6::zeros(), Vector6::zeros());
        let dt = 1e-5;
        for _ in 0..4_000_000 {
            let e0 = Eso::output_error(&x1, &x1h);
            let (a, b, c) = o.derivative(&e0, &x2h, &dh, &Vector6::zeros(), &Vector6::zeros());
            x1h += a * dt;
            x2h += b * dt;
            dh += c * dt;
            x1 += x2 * dt;
            x2 += d * dt;
        }
        // Slowest pole -0.835 rad/s: after 40 s the transient is e^-33 of its start.
        assert!((dh - d).abs().max() < 1e-6, "{dh:?}");
        assert!((x2h - x2).abs().max() < 1e-6);
    }
}
