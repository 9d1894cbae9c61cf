//! The discrete-time extended state observer of sampled controllers (docs/control.md,
//! "Discrete-time ESO"). Per channel, at sample k with the measurement y_k:
//!
//! ```text
//! correct:  e = y_k - x1_hat-          (yaw: e wrapped to [-pi, pi))
//!           x1_hat = x1_hat- + L1 e,  x2_hat = x2_hat- + L2 e,  D_hat = D_hat- + L3 e
//! predict:  a = F(y_k, x2_hat) + B(y_k) sat(u_k) + D_hat
//!           x1_hat- = x1_hat + T x2_hat + T^2/2 a,  x2_hat- = x2_hat + T a,  D_hat- = D_hat
//! gains:    beta = exp(-omega_o T),  L1 = 1 - beta^3,
//!           L2 = 3 (1 - beta)^2 (1 + beta) / (2 T),  L3 = (1 - beta)^3 / T^2
//! ```
//!
//! The prediction is the exact zero-order-hold solution of the double integrator with a
//! constant acceleration, and the gains place the error system's three poles at beta, so the
//! estimate has no sampling bias at any T: one bandwidth omega_o serves 10 Hz and 1 kHz alike.
//!
//! A channel with a declared measurement noise std sigma > 0 uses instead the steady-state
//! Kalman gains of the same model ([`crate::estimation::kalman`]; docs/control.md, "Declared measurement
//! noise"), with its disturbance rate q as the process noise. Under `disturbance_model = "ramp"`
//! such a channel also estimates D's rate D_dot (docs/control.md, "Ramp disturbance model"):
//!
//! ```text
//! correct:  ... and D_dot_hat = D_dot_hat- + L4 e
//! predict:  x1_hat- += T^3/6 D_dot_hat,  x2_hat- += T^2/2 D_dot_hat,  D_hat- = D_hat + T D_dot_hat
//! gains:    (L1, L2, L3, L4) the steady-state Kalman gains of the four-state model
//! ```
use crate::config::controller::{ControllerConfig, DisturbanceModel};
use crate::estimation::kalman::{self, Pole};
use crate::estimation::sampled_observer::{
    Estimate, Freshness, HeldInputs, ObserverKind, SampledObserver, SamplingAdvice,
};
use crate::{Vector3, Vector6};

/// The slowest sample time the discrete observer is meant for \[s\] (docs/control.md).
pub const MAX_SAMPLE_TIME: f64 = 0.1;

/// The per-channel bandwidth omega_o [rad/s] of the discrete observer, or, where a measurement
/// noise is declared, that noise std and the disturbance rate of the Kalman gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteObserver {
    omega_o: Vector6,
    noise: Vector6,
    rate: Vector6,
    model: DisturbanceModel,
    rate_change: Vector6,
    /// The gains per measurement group and interval.
    cache: GainCache,
}

/// Per group, the gains for the last interval it was corrected after: computed once per
/// interval length, not per sample (six `exp`, or the Riccati solution of a declared noise). A
/// memo of a pure function of the observer and the interval, filled at the sample that first
/// needs an interval: two observers that differ only in it behave alike, so it takes no part in
/// equality (a refused step that filled it still "changed nothing").
#[derive(Debug, Clone, Copy, Default)]
struct GainCache([Option<(f64, CorrectionGains)>; 2]);

impl PartialEq for GainCache {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// Correction gains of one sample interval T (per channel).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorrectionGains {
    /// L1 = 1 - beta^3.
    pub l1: Vector6,
    /// L2 = 3 (1 - beta)^2 (1 + beta) / (2 T) [1/s].
    pub l2: Vector6,
    /// L3 = (1 - beta)^3 / T^2 [1/s^2].
    pub l3: Vector6,
    /// L4 [1/s^3]: the gain of D's rate under the ramp model (zero elsewhere).
    pub l4: Vector6,
}

impl DiscreteObserver {
    /// The observer of validated bandwidths omega_o > 0 (finite); no measurement noise declared.
    pub fn new(omega_o: &[f64; 6]) -> Self {
        Self::of(&ControllerConfig { omega_o: *omega_o, ..Default::default() })
    }

    /// The observer of a validated configuration: its omega_o, measurement_noise and
    /// disturbance_rate (the ranges `ControllerConfig::validate` checks).
    pub fn of(c: &ControllerConfig) -> Self {
        let v = Vector6::from_row_slice;
        Self {
            omega_o: v(&c.omega_o),
            noise: v(&c.measurement_noise),
            rate: v(&c.disturbance_rate),
            model: c.disturbance_model,
            rate_change: v(&c.disturbance_rate_change),
            cache: GainCache::default(),
        }
    }

    /// The bandwidths [rad/s] (used on the channels without declared noise).
    pub fn omega_o(&self) -> &Vector6 {
        &self.omega_o
    }

    /// The declared measurement noise std per channel [m, rad] (0 = not declared).
    pub fn measurement_noise(&self) -> &Vector6 {
        &self.noise
    }

    /// The gains of an interval T > 0: on a channel with declared noise the steady-state Kalman
    /// gains, elsewhere the triple discrete pole at exp(-omega_o T).
    pub fn correction_gains(&self, t: f64) -> CorrectionGains {
        let beta = self.omega_o.map(|w| libm::exp(-w * t));
        let one_minus = beta.map(|b| 1.0 - b);
        let mut g = CorrectionGains {
            l1: beta.map(|b| 1.0 - b * b * b),
            l2: Vector6::from_fn(|i, _| 3.0 * one_minus[i] * one_minus[i] * (1.0 + beta[i]) / (2.0 * t)),
            l3: one_minus.map(|m| m * m * m / (t * t)),
            l4: Vector6::zeros(),
        };
        for i in 0..6 {
            if self.noise[i] > 0.0 && self.model == DisturbanceModel::Ramp {
                if let Some(k) = kalman::ramp_steady_state_gain(t, self.noise[i], self.rate_change[i]) {
                    (g.l1[i], g.l2[i], g.l3[i], g.l4[i]) = (k[0], k[1], k[2], k[3]);
                }
            } else if self.noise[i] > 0.0 {
                // Validated sigma, q > 0 and T > 0 always have a solution; were the doubling ever
                // to fail, the channel keeps its pole-placement gains rather than no correction.
                if let Some(k) = kalman::steady_state_gain(t, self.noise[i], self.rate[i]) {
                    (g.l1[i], g.l2[i], g.l3[i]) = (k[0], k[1], k[2]);
                }
            }
        }
        g
    }

    /// The effective gains over T and the poles of each channel's error system
    /// e+ = (I - K H) A e+ (docs/control.md): what the boundaries report.
    pub fn report(&self, t: f64) -> ObserverReport {
        let gains = self.correction_gains(t);
        // The ramp model's four poles, once per ramp channel (the report takes three and the fourth).
        let ramp: [Option<[Pole; 4]>; 6] = core::array::from_fn(|i| {
            (self.noise[i] > 0.0 && self.model == DisturbanceModel::Ramp).then(|| {
                let k = kalman::Vector4::new(gains.l1[i], gains.l2[i], gains.l3[i], gains.l4[i]);
                kalman::eigenvalues4(&kalman::ramp_error_transition(t, &k))
            })
        });
        let poles = core::array::from_fn(|i| match ramp[i] {
            Some(p) => [p[0], p[1], p[2]],
            None => {
                kalman::eigenvalues(&kalman::error_transition(t, &Vector3::new(gains.l1[i], gains.l2[i], gains.l3[i])))
            }
        });
        let fourth_pole = ramp.map(|p| p.map(|p| p[3]));
        ObserverReport {
            sample_time: t,
            declared: core::array::from_fn(|i| self.noise[i] > 0.0),
            gains,
            poles,
            fourth_pole,
        }
    }

    /// The gains of group g (0 position, 1 attitude) for `interval`, from the memo, computed
    /// into it when it holds another interval.
    fn cached_gains(&mut self, g: usize, interval: f64) -> CorrectionGains {
        if let Some((i, gains)) = self.cache.0[g] {
            if i == interval {
                return gains;
            }
        }
        let gains = self.correction_gains(interval);
        self.cache.0[g] = Some((interval, gains));
        gains
    }

    /// The correction of a sample where the `fresh` groups of y are new measurements, each after
    /// its own interval since its last correction (`interval`, 0 before the first: nothing to
    /// correct). A stale group keeps its a-priori estimate.
    pub fn correct_fresh(&mut self, prior: &Estimate, y: &Vector6, fresh: Freshness, interval: [f64; 2]) -> Estimate {
        let due = |g: usize| fresh.group(g) && interval[g] > 0.0;
        if due(0) && due(1) && interval[0] == interval[1] {
            // Both groups fresh after the same interval (every sample, without multi-rate
            // sensors): one set of gains for all six channels.
            return Self::correct_with(&self.cached_gains(0, interval[0]), prior, y);
        }
        let mut post = *prior;
        for g in (0..2).filter(|&g| due(g)) {
            let full = Self::correct_with(&self.cached_gains(g, interval[g]), prior, y);
            for i in 3 * g..3 * g + 3 {
                (post.x1[i], post.x2[i], post.d[i], post.d_rate[i]) =
                    (full.x1[i], full.x2[i], full.d[i], full.d_rate[i]);
            }
        }
        post
    }

    /// The correction with gains already computed for the interval.
    pub fn correct_with(g: &CorrectionGains, prior: &Estimate, y: &Vector6) -> Estimate {
        let e = crate::estimation::eso::Eso::output_error(y, &prior.x1);
        Estimate {
            x1: prior.x1 + g.l1.component_mul(&e),
            x2: prior.x2 + g.l2.component_mul(&e),
            d: prior.d + g.l3.component_mul(&e),
            d_rate: prior.d_rate + g.l4.component_mul(&e),
        }
    }
}

/// The discrete observer's gains at one sample time, and its error system's poles per channel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObserverReport {
    /// The sample time T \[s\].
    pub sample_time: f64,
    /// Per channel: true where the gains are the Kalman gains of a declared noise.
    pub declared: [bool; 6],
    /// L1, L2, L3 per channel.
    pub gains: CorrectionGains,
    /// The three discrete poles per channel (equivalent rate: [`Pole::rate`]); under the ramp
    /// model the three largest of its four.
    pub poles: [[Pole; 3]; 6],
    /// The ramp model's fourth (smallest) pole per channel; None under the constant model.
    pub fourth_pole: [Option<Pole>; 6],
}

impl SampledObserver for DiscreteObserver {
    /// With no interval yet (the first sample, where x1_hat- = y) the estimate is left as it is.
    fn correct(&self, prior: &Estimate, y: &Vector6, interval: f64) -> Estimate {
        if !(interval > 0.0) {
            return *prior;
        }
        Self::correct_with(&self.correction_gains(interval), prior, y)
    }

    /// One evaluation of a = F(y, x2_hat) + B(y) sat(u) + D_hat, held over h; `substeps` is
    /// not needed (the prediction is exact for a held acceleration).
    fn predict(&self, post: &Estimate, held: &HeldInputs<'_>, h: f64, _substeps: u32) -> Estimate {
        let accel = held.drift + held.b_usat + post.d;
        match self.model {
            DisturbanceModel::Constant => predict_held(post, &accel, h),
            DisturbanceModel::Ramp => predict_ramp(post, &accel, h),
        }
    }

    fn sampling_advice(&self, h: f64) -> Option<SamplingAdvice> {
        (h > MAX_SAMPLE_TIME).then(|| SamplingAdvice {
            observer: ObserverKind::Discrete,
            sample_time: h,
            max_sample_time: MAX_SAMPLE_TIME,
            bandwidth: self.omega_o.max(),
        })
    }
}

/// The zero-order-hold solution over t of x1'' = accel: x1 + t x2 + t^2/2 a, x2 + t a, D.
pub fn predict_held(post: &Estimate, accel: &Vector6, t: f64) -> Estimate {
    Estimate { x1: post.x1 + post.x2 * t + accel * (0.5 * t * t), x2: post.x2 + accel * t, ..*post }
}

/// The same with D growing at D_dot_hat over t (the ramp model; `accel` holds D_hat at the
/// start): x1 + t x2 + t^2/2 a + t^3/6 D_dot, x2 + t a + t^2/2 D_dot, D + t D_dot, D_dot.
pub fn predict_ramp(post: &Estimate, accel: &Vector6, t: f64) -> Estimate {
    let r = post.d_rate;
    Estimate {
        x1: post.x1 + post.x2 * t + accel * (0.5 * t * t) + r * (t * t * t / 6.0),
        x2: post.x2 + accel * t + r * (0.5 * t * t),
        d: post.d + r * t,
        d_rate: r,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn observer(w: f64) -> DiscreteObserver {
        DiscreteObserver::new(&[w; 6])
    }

    /// A sampled double integrator with constant D, observed from x1 only; the observer sees the
    /// true acceleration model except D. Returns the estimation errors |x2_hat - x2| and
    /// |D_hat - D| of the a-posteriori estimate at each sample.
    fn run(w: f64, t: f64, n: usize, x2_0: f64, d: f64) -> (std::vec::Vec<f64>, std::vec::Vec<f64>) {
        let o = observer(w);
        let (mut x1, mut x2) = (Vector6::repeat(1.0), Vector6::repeat(x2_0));
        let dv = Vector6::repeat(d);
        let mut prior = Estimate { x1, ..Estimate::default() };
        let mut interval = 0.0;
        let (mut ev, mut ed) = (std::vec::Vec::new(), std::vec::Vec::new());
        for _ in 0..n {
            let post = o.correct(&prior, &x1, interval);
            ev.push((post.x2 - x2).abs().max());
            ed.push((post.d - dv).abs().max());
            // The model part of a is zero here: a = D_hat.
            prior = predict_held(&post, &post.d, t);
            interval = t;
            // Exact zero-order-hold solution of x1'' = D.
            x1 += x2 * t + dv * (0.5 * t * t);
            x2 += dv * t;
        }
        (ev, ed)
    }

    /// The a-posteriori D error after `n` samples of a noiseless channel whose D ramps at `rate`
    /// (x1'' = D = rate t), observed with declared noise 0.02 under `model`.
    fn ramp_lag(model: DisturbanceModel, rate: f64, n: usize) -> (f64, f64) {
        let c = ControllerConfig { measurement_noise: [0.02; 6], disturbance_model: model, ..Default::default() };
        let o = DiscreteObserver::of(&c);
        let t = 0.01;
        let (mut x1, mut x2, mut time) = (Vector6::zeros(), Vector6::zeros(), 0.0);
        let mut prior = Estimate::default();
        let mut post = prior;
        for k in 0..n {
            post = o.correct(&prior, &x1, if k == 0 { 0.0 } else { t });
            // The model part of a is zero here: a = D_hat.
            prior = match model {
                DisturbanceModel::Constant => predict_held(&post, &post.d, t),
                DisturbanceModel::Ramp => predict_ramp(&post, &post.d, t),
            };
            // Exact over the sample: x1 gains x2 t + D t^2/2 + rate t^3/6.
            let d = rate * time;
            x1 += Vector6::repeat(x2[0] * t + d * t * t / 2.0 + rate * t * t * t / 6.0);
            x2 += Vector6::repeat(d * t + rate * t * t / 2.0);
            time += t;
        }
        ((post.d[0] - rate * (time - t)).abs(), (post.d_rate[0] - rate).abs())
    }

    #[test]
    fn the_ramp_model_follows_a_ramping_disturbance_without_lag() {
        // A ramp in D is a constant of the ramp model (D_dot is one of its states), so its
        // steady-state error vanishes; the constant model treats the ramp as a random walk and
        // lags it by a constant amount (its D estimate is a type-1 tracker of D).
        let rate = 6.5e-3; // the paper's disturbance rate at t = 120 s [m/s^3]
        let (ramp_d, ramp_rate) = ramp_lag(DisturbanceModel::Ramp, rate, 20_000);
        let (constant_d, _) = ramp_lag(DisturbanceModel::Constant, rate, 20_000);
        assert!(ramp_d < 1e-6 && ramp_rate < 1e-8, "ramp model: D error {ramp_d}, rate error {ramp_rate}");
        assert!(constant_d > 1e-3, "the constant model lags: {constant_d}");
    }

    #[test]
    fn the_ramp_gains_reduce_to_nothing_without_declared_noise() {
        // The ramp model applies only where noise is declared: elsewhere the triple pole of
        // omega_o and no rate state (L4 = 0), so an undeclared channel behaves exactly as before.
        let c = ControllerConfig { disturbance_model: DisturbanceModel::Ramp, ..Default::default() };
        let g = DiscreteObserver::of(&c).correction_gains(0.01);
        assert_eq!(g, DiscreteObserver::new(&[20.0; 6]).correction_gains(0.01));
        assert_eq!(g.l4, Vector6::zeros());
        let r = DiscreteObserver::of(&ControllerConfig { measurement_noise: [0.02; 6], ..c }).report(0.01);
        assert!(r.fourth_pole.iter().all(|p| p.is_some_and(|p| p.magnitude() < 1.0)), "{:?}", r.fourth_pole);
    }

    #[test]
    fn declared_noise_gains_are_finite_for_every_allowed_value() {
        // Every finite sigma >= 0 and q > 0 the table allows, at sample times from 1 ns to an
        // outage of 1000 s: finite gains (the Kalman gains, or the triple pole where the
        // Riccati solution overflows), so a correction never makes the state non-finite.
        for sigma in [1e-300, 1e-12, 0.02, 2.5, 1e12, 1e300] {
            for q in [1e-300, 1e-12, 0.04, 1e12, 1e300] {
                let c =
                    ControllerConfig { measurement_noise: [sigma; 6], disturbance_rate: [q; 6], ..Default::default() };
                let o = DiscreteObserver::of(&c);
                for t in [1e-9, 1e-3, 0.01, 1.0, 1e3] {
                    let g = o.correction_gains(t);
                    assert!(
                        crate::all_finite(&g.l1) && crate::all_finite(&g.l2) && crate::all_finite(&g.l3),
                        "sigma {sigma} q {q} T {t}: {g:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn omega_o_must_be_positive() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let mut w = [20.0; 6];
            w[3] = bad;
            // The observer takes validated bandwidths: the configuration refuses these.
            let e = ControllerConfig { omega_o: w, ..Default::default() }.validate().unwrap_err();
            assert_eq!((e.field, e.index), ("omega_o", Some(3)));
        }
    }

    #[test]
    fn deadbeat_when_the_pole_is_at_zero() {
        // omega_o T = 50: beta = e^-50 ~ 2e-22, so the error system is nilpotent to rounding and
        // the estimate is exact after three corrections (a triple pole at 0).
        let (ev, ed) = run(500.0, 0.1, 8, 3.0, 0.25);
        for k in 3..8 {
            assert!(ev[k] < 1e-12 && ed[k] < 1e-12, "k = {k}: {} {}", ev[k], ed[k]);
        }
        assert!(ev[0] > 1.0, "the initial velocity error is there to be removed");
    }

    #[test]
    fn error_decays_as_the_discrete_pole() {
        // A triple pole at beta: the error is a quadratic polynomial in k times beta^k, so
        // err_k / ((1 + k)^2 beta^k) stays bounded and err_k itself falls below beta^k k^2 scale.
        let (w, t) = (20.0, 0.01);
        let beta = libm::exp(-w * t);
        let (ev, ed) = run(w, t, 400, 3.0, 0.25);
        let scale = |k: usize| (1.0 + k as f64) * (1.0 + k as f64) * libm::pow(beta, k as f64);
        let bound = (0..400).map(|k| ev[k] / scale(k)).fold(0.0, f64::max);
        for k in 50..400 {
            assert!(ev[k] <= bound * scale(k) * (1.0 + 1e-9) + 1e-13);
            assert!(ed[k] <= 1e4 * scale(k) + 1e-12);
        }
        // And it really decays: from 3 m/s to below 1e-9 m/s after 4 s (beta^400 = e^-80).
        assert!(ev[399] < 1e-9 && ed[399] < 1e-9, "{} {}", ev[399], ed[399]);
    }

    #[test]
    fn no_velocity_bias_at_any_sample_time() {
        // Constant-velocity motion (D = 0) is reproduced exactly by the prediction, so once the
        // transient is gone the velocity estimate is exact at every T from 1 ms to 100 ms. This is
        // what the continuous ESO integrated over held samples fails.
        for t in [1e-3, 2e-3, 5e-3, 1e-2, 2e-2, 5e-2, 1e-1] {
            let n = (60.0 / t) as usize;
            let (ev, _) = run(20.0, t, n, 4.5, 0.0);
            assert!(ev[n - 1] < 1e-9, "T = {t}: velocity bias {}", ev[n - 1]);
        }
    }

    #[test]
    fn gains_at_small_t_approach_the_continuous_triple_pole() {
        // beta -> 1 - w T: L1 ~ 3 w T, L2 ~ 3 w^2 T, L3 ~ w^3 T (the continuous observer with all
        // three poles at -w, integrated over T).
        let (w, t) = (20.0, 1e-6);
        let g = observer(w).correction_gains(t);
        assert!((g.l1[0] / (3.0 * w * t) - 1.0).abs() < 1e-4);
        assert!((g.l2[0] / (3.0 * w * w * t) - 1.0).abs() < 1e-4);
        assert!((g.l3[0] / (w * w * w * t) - 1.0).abs() < 1e-4);
    }
}
