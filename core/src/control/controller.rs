//! The sampled-data tracking controller (docs/scenario.md, "Simulation semantics"; docs/control.md).
//! One sample is two calls, shaped for a co-simulation's lazy outputs:
//!
//! * [`TrackingController::output`]`(t_k, y_k)`: the observer's correction with y_k (discrete
//!   observer) and the law: u_k, sat(u_k), e1, s. Cached until t or y changes, so an importer
//!   that sets y again at the same t_k recomputes from the a-priori estimate, never on top of
//!   an earlier correction.
//! * [`TrackingController::commit`]`(h)`: the observer's prediction and the auxiliary system over
//!   [t_k, t_k + h) with y_k and sat(u_k) held, in substeps of at most `max_step`. Atomic: a
//!   refused commit (non-finite or diverged state) changes nothing.
//!
//! Every sampled run (the native `sampled` simulation, the FMU, the C ABI, wasm) calls exactly
//! these two. The law and the state derivative are also what the `continuous` simulation
//! integrates jointly with the plant. Never allocates, never panics on finite input.
use crate::config::controller::ControllerConfig;
use crate::control::output::ControlOutput;
use crate::control::state::ControllerState;
use crate::error::{ConfigError, StepError};
use crate::estimation::discrete_observer::{DiscreteObserver, ObserverReport};
use crate::estimation::eso::Eso;
use crate::estimation::sampled_observer::{
    Estimate, Freshness, HeldInputs, ObserverKind, SampledObserver, SamplingAdvice,
};
use crate::law::auxiliary::AuxState;
use crate::law::bnftsmc::LawInput;
use crate::law::control_law::ControlLaw;
use crate::law::error_source::ErrorSource;
use crate::law::saturation::Saturation;
use crate::model::dynamics::Airship;
use crate::model::kinematics::Kinematics;
use crate::numerics::guard::{check_bounded, check_finite, DIVERGENCE_BOUNDS};
use crate::numerics::step_policy::{substeps, valid_step};
use crate::reference::{Reference, ReferenceSource};
use crate::{all_finite, Vector6};

/// A measurement farther than this from the position estimate, on any axis, restarts the
/// controller from it \[m\] (docs/control.md, "Initial state and the first sample").
pub const REACQUIRE_DISTANCE: f64 = 1e3;

/// The sample in progress: its output and what its commit needs.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Pending {
    out: ControlOutput,
    post: Estimate,
    /// The auxiliary state the law used (zero after a restart).
    lambda: AuxState,
    kin: Kinematics,
    drift: Vector6,
    /// y where fresh, the a-priori x1_hat where stale: what the law and the prediction used.
    y_used: Vector6,
    /// The intervals since each group's last correction, before this sample.
    interval: [f64; 2],
}

/// The sampled-data tracking controller.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackingController {
    config: ControllerConfig,
    model: Airship,
    eso: Eso,
    /// The discrete observer, with its gain memo.
    discrete: DiscreteObserver,
    law: ControlLaw,
    saturation: Saturation,
    reference: ReferenceSource,
    state: ControllerState,
    initialized: bool,
    pending: Option<Pending>,
}

impl TrackingController {
    /// Validates the configuration; follows the paper's helix.
    pub fn new(config: &ControllerConfig) -> Result<Self, ConfigError> {
        Self::with_reference(config, ReferenceSource::default())
    }

    /// Validates the configuration; follows `reference`.
    pub fn with_reference(config: &ControllerConfig, reference: ReferenceSource) -> Result<Self, ConfigError> {
        config.validate()?;
        let mut c = Self {
            config: *config,
            model: Airship::new(config.nominal)?,
            eso: Eso::of(config),
            discrete: DiscreteObserver::of(config),
            law: ControlLaw::of(config),
            saturation: config.saturation(),
            reference,
            state: ControllerState::default(),
            initialized: false,
            pending: None,
        };
        c.reset();
        Ok(c)
    }

    /// Back to the state of a fresh instance (x1_hat is taken from the next measurement).
    pub fn reset(&mut self) {
        self.state = self.fresh_state();
        self.initialized = false;
        self.pending = None;
    }

    /// The configuration.
    pub fn config(&self) -> &ControllerConfig {
        &self.config
    }
    /// The nominal model.
    pub fn model(&self) -> &Airship {
        &self.model
    }
    /// The paper's ESO gains (used by `observer = eso` and by continuous measurement).
    pub fn eso(&self) -> &Eso {
        &self.eso
    }
    /// The discrete observer.
    pub fn discrete_observer(&self) -> &DiscreteObserver {
        &self.discrete
    }
    /// The discrete observer's effective gains at sample time h and the poles of each channel's
    /// error system (reported by `strato simulate --json`, the C ABI and the FMU log).
    pub fn observer_report(&self, h: f64) -> ObserverReport {
        self.discrete.report(h)
    }
    /// The observer this controller samples with.
    pub fn sampled_observer(&self) -> &dyn SampledObserver {
        match self.config.observer {
            ObserverKind::Eso => &self.eso,
            ObserverKind::Discrete => &self.discrete,
        }
    }
    /// Advice when sampling at h degrades the configured observer (h l h > 0.1 for the paper's
    /// ESO, h > 0.1 s for the discrete one), else None.
    pub fn sampling_advice(&self, h: f64) -> Option<SamplingAdvice> {
        self.sampled_observer().sampling_advice(h)
    }
    /// The actuator limits.
    pub fn saturation(&self) -> &Saturation {
        &self.saturation
    }
    /// The state between samples (a-priori estimate, auxiliary system).
    pub fn state(&self) -> &ControllerState {
        &self.state
    }
    /// Whether x1_hat has been initialised from a measurement.
    pub fn is_initialized(&self) -> bool {
        self.initialized
    }
    /// Replaces the state (FMU set-state, continuous simulation). Refuses a non-finite state.
    pub fn set_state(&mut self, state: ControllerState, initialized: bool) -> Result<(), StepError> {
        if !state.is_finite() {
            return Err(StepError::NonFiniteInput { what: "controller state" });
        }
        self.state = state;
        self.initialized = initialized;
        self.pending = None;
        Ok(())
    }
    /// The reference source.
    pub fn reference(&self) -> &ReferenceSource {
        &self.reference
    }
    /// Replaces the reference source or the external point.
    pub fn set_reference(&mut self, reference: ReferenceSource) -> Result<(), StepError> {
        if let ReferenceSource::External(s) = &reference {
            if !s.point.is_finite() {
                return Err(StepError::NonFiniteInput { what: "reference" });
            }
        }
        if reference != self.reference {
            self.reference = reference;
            self.pending = None;
        }
        Ok(())
    }

    /// Observer estimate x2_hat between samples (a priori).
    pub fn x2_hat(&self) -> &Vector6 {
        &self.state.x2_hat
    }
    /// Observer estimate D_hat between samples (a priori).
    pub fn d_hat(&self) -> &Vector6 {
        &self.state.d_hat
    }

    /// The state as a sample at y sees it: before the first measurement x1_hat- = y (so the
    /// first correction has e = 0), else the state itself.
    ///
    /// A measurement farther than [`REACQUIRE_DISTANCE`] from the position estimate restarts the
    /// controller from it, as after [`Self::reset`]: no airship moves a kilometre between two
    /// samples, so such a jump is a new start (an importer that feeds zeros before the first
    /// exchange, a relocated sensor), and correcting from it would only diverge.
    pub fn state_seen_from(&self, y: &Vector6) -> ControllerState {
        self.seen_from(y, Freshness::ALL).0
    }

    /// [`Self::state_seen_from`], and whether y restarted the controller. Only a fresh position
    /// can restart it (a stale one is not a measurement).
    fn seen_from(&self, y: &Vector6, fresh: Freshness) -> (ControllerState, bool) {
        if !self.initialized {
            return (ControllerState { x1_hat: *y, ..self.state }, false);
        }
        let far = fresh.position && (0..3).any(|i| !((y[i] - self.state.x1_hat[i]).abs() <= REACQUIRE_DISTANCE));
        if far {
            (ControllerState { x1_hat: *y, ..self.fresh_state() }, true)
        } else {
            (self.state, false)
        }
    }

    fn fresh_state(&self) -> ControllerState {
        ControllerState {
            x2_hat: Vector6::from_row_slice(&self.config.x2_hat0),
            d_hat: Vector6::from_row_slice(&self.config.d_hat0),
            ..ControllerState::default()
        }
    }

    /// The tracking error e1 = y - x1_d(t) (yaw wrapped). Changes nothing.
    pub fn tracking_error(&self, t: f64, y: &Vector6) -> Result<Vector6, StepError> {
        check_inputs(t, y)?;
        Ok(self.reference.at(t).error_of(y))
    }

    /// The output at sample (t, y): the correction of the a-priori estimate with y, then the law.
    /// Computed once and cached until t or y (or the reference, or the state) changes.
    pub fn output(&mut self, t: f64, y: &Vector6) -> Result<&ControlOutput, StepError> {
        self.output_fresh(t, y, Freshness::ALL)
    }

    /// [`Self::output`] where only the `fresh` groups of y are new measurements (a GNSS slower
    /// than the loop, an outage): a stale group is not corrected, and its a-priori estimate
    /// stands in for its y in the law. Cached until t, y or `fresh` changes.
    pub fn output_fresh(&mut self, t: f64, y: &Vector6, fresh: Freshness) -> Result<&ControlOutput, StepError> {
        let cached = matches!(&self.pending, Some(p) if p.out.t.to_bits() == t.to_bits()
            && p.out.fresh == fresh
            && p.out.y.iter().zip(y.iter()).all(|(a, b)| a.to_bits() == b.to_bits()));
        if !cached {
            self.pending = None;
            self.pending = Some(self.sample(t, y, fresh)?);
        }
        match &self.pending {
            Some(p) => Ok(&p.out),
            None => Err(StepError::NoSample),
        }
    }

    fn sample(&mut self, t: f64, y: &Vector6, fresh: Freshness) -> Result<Pending, StepError> {
        check_inputs(t, y)?;
        let (base, restarted) = self.seen_from(y, fresh);
        let prior = base.estimate();
        let mut y_used = *y;
        if fresh != Freshness::ALL {
            for i in (0..6).filter(|&i| !fresh.channel(i)) {
                y_used[i] = prior.x1[i];
            }
        }
        let kin = Kinematics::of_x1(&y_used)?;
        let post = match self.config.observer {
            ObserverKind::Discrete => self.discrete.correct_fresh(&prior, y, fresh, base.interval),
            // The paper's ESO corrects inside its derivative, over the interval.
            ObserverKind::Eso => self.eso.correct(&prior, y, base.interval[0]),
        };
        let reference = self.reference.at(t);
        let e1 = match self.config.error_source {
            ErrorSource::Measurement => reference.error_of(&y_used),
            ErrorSource::Estimate => reference.error_of(&post.x1),
        };
        let e2_hat = post.x2 - reference.vel;
        let drift = self.model.drift(&kin, &post.x2);
        let input = LawInput {
            e1,
            e2_hat,
            drift,
            d_hat: post.d,
            acc_d: reference.acc,
            lambda1: base.lambda1,
            lambda2: base.lambda2,
        };
        let law = self.law.law(&input);
        let u_raw = self.model.input_gain_inv(&kin, &law.accel);
        check_finite("u", &u_raw)?;
        let out = ControlOutput {
            t,
            y: *y,
            u: self.saturation.apply(&u_raw),
            u_raw,
            e1,
            e2_hat,
            s: law.s,
            reference,
            x2_hat: post.x2,
            d_hat: post.d,
            restarted,
            fresh,
        };
        let lambda = AuxState { lambda1: base.lambda1, lambda2: base.lambda2 };
        Ok(Pending { out, post, lambda, kin, drift, y_used, interval: base.interval })
    }

    /// Advances over [t_k, t_k + h) from the output of the current sample, with y_k and sat(u_k)
    /// held: the observer's prediction, and the auxiliary system in RK4 substeps of at most
    /// `max_step`. Refused, changing nothing, when h is not > 0, when no output was computed
    /// since the last commit, or when the new state is non-finite or beyond the divergence bounds.
    pub fn commit(&mut self, h: f64) -> Result<(), StepError> {
        if !valid_step(h, self.config.max_step) {
            return Err(StepError::InvalidStep { dt: h });
        }
        let p = self.pending.as_ref().ok_or(StepError::NoSample)?;
        let n = substeps(h, self.config.max_step);
        let held = HeldInputs {
            model: &self.model,
            kin: &p.kin,
            y: &p.y_used,
            b_usat: self.model.input_gain(&p.kin, &p.out.u),
            drift: p.drift,
            fresh: p.out.fresh,
        };
        let est = self.sampled_observer().predict(&p.post, &held, h, n);
        let b_du = || self.model.input_gain(&p.kin, &(p.out.u - p.out.u_raw));
        let aux = self.law.advance_auxiliary(&p.lambda, b_du, h, n);
        check_finite("x1_hat", &est.x1)?;
        check_finite("d_rate_hat", &est.d_rate)?;
        for ((name, bound), v) in DIVERGENCE_BOUNDS.iter().zip([&est.x2, &est.d]) {
            check_bounded(name, v, *bound)?;
        }
        check_finite("lambda1", &aux.lambda1)?;
        check_finite("lambda2", &aux.lambda2)?;
        self.state = ControllerState {
            x1_hat: est.x1,
            x2_hat: est.x2,
            d_hat: est.d,
            lambda1: aux.lambda1,
            lambda2: aux.lambda2,
            interval: core::array::from_fn(|g| if p.out.fresh.group(g) { h } else { p.interval[g] + h }),
            d_rate_hat: est.d_rate,
        };
        self.initialized = true;
        self.pending = None;
        Ok(())
    }

    /// One whole sample: [`Self::output`] at (t, y), then [`Self::commit`] over h. Returns what
    /// went to the actuators and why; a refused sample changes nothing.
    pub fn step(&mut self, t: f64, y: &Vector6, h: f64) -> Result<ControlOutput, StepError> {
        self.step_fresh(t, y, Freshness::ALL, h)
    }

    /// [`Self::step`] where only the `fresh` groups of y are new measurements
    /// ([`Self::output_fresh`]): the C ABI's step with a freshness mask.
    pub fn step_fresh(&mut self, t: f64, y: &Vector6, fresh: Freshness, h: f64) -> Result<ControlOutput, StepError> {
        if !valid_step(h, self.config.max_step) {
            return Err(StepError::InvalidStep { dt: h });
        }
        let out = *self.output_fresh(t, y, fresh)?;
        if let Err(e) = self.commit(h) {
            self.pending = None;
            return Err(e);
        }
        Ok(out)
    }

    /// d/dt of the controller state when the paper's ESO sees `y` (attitude kinematics `kin`)
    /// and the command `out` is held: the observer equations and the auxiliary system (zero for
    /// BSMC). What `continuous` measurement integrates jointly with the plant.
    pub fn state_derivative(
        &self,
        state: &ControllerState,
        y: &Vector6,
        kin: &Kinematics,
        out: &ControlOutput,
    ) -> ControllerState {
        let b_usat = self.model.input_gain(kin, &out.u);
        let drift = self.model.drift(kin, &state.x2_hat);
        let e0 = Eso::output_error(y, &state.x1_hat);
        let (x1_hat, x2_hat, d_hat) = self.eso.derivative(&e0, &state.x2_hat, &state.d_hat, &drift, &b_usat);
        let lambda = AuxState { lambda1: state.lambda1, lambda2: state.lambda2 };
        let b_du = || self.model.input_gain(kin, &(out.u - out.u_raw));
        let (lambda1, lambda2) = self.law.auxiliary_derivative(&lambda, b_du);
        ControllerState { x1_hat, x2_hat, d_hat, lambda1, lambda2, interval: [0.0; 2], d_rate_hat: Vector6::zeros() }
    }
}

fn check_inputs(t: f64, y: &Vector6) -> Result<(), StepError> {
    if !t.is_finite() {
        return Err(StepError::NonFiniteInput { what: "t" });
    }
    if !all_finite(y) {
        return Err(StepError::NonFiniteInput { what: "y" });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::switching::Switching;
    use crate::numerics::step_policy::MAX_SUBSTEPS;

    fn y0() -> Vector6 {
        crate::InitialState::default().state().x1
    }

    #[test]
    fn refused_step_changes_nothing() {
        let mut c = TrackingController::new(&ControllerConfig::default()).unwrap();
        c.step(0.0, &y0(), 1e-3).unwrap();
        let before = c.clone();
        let mut bad = y0();
        bad[1] = f64::NAN;
        assert!(matches!(c.step(1e-3, &bad, 1e-3), Err(StepError::NonFiniteInput { .. })));
        let mut sing = y0();
        sing[4] = core::f64::consts::FRAC_PI_2;
        assert!(matches!(c.step(1e-3, &sing, 1e-3), Err(StepError::SingularAttitude { .. })));
        assert!(matches!(c.step(1e-3, &y0(), -1.0), Err(StepError::InvalidStep { .. })));
        assert_eq!(c, before);
    }

    #[test]
    fn output_is_always_inside_the_limits() {
        // A measurement running away at 50 m/s drives the law far beyond the limits.
        for observer in [ObserverKind::Eso, ObserverKind::Discrete] {
            let mut c = TrackingController::new(&ControllerConfig { observer, ..Default::default() }).unwrap();
            let mut y = y0();
            let mut saturated = false;
            for k in 0..1000 {
                y[0] += 0.05;
                let out = c.step(k as f64 * 1e-3, &y, 1e-3).unwrap();
                let s = c.saturation();
                for i in 0..6 {
                    assert!(out.u[i] <= s.u_max[i] && out.u[i] >= s.u_min[i]);
                    saturated |= out.u_raw[i] != out.u[i];
                }
            }
            assert!(saturated, "{observer:?}: the test must reach the limits");
        }
    }

    #[test]
    fn output_is_cached_until_t_or_y_changes() {
        // An importer iterating an algebraic loop sets y again at the same t: the correction is
        // recomputed from the a-priori estimate, so the last y alone decides the output.
        let mut a = TrackingController::new(&ControllerConfig::default()).unwrap();
        a.step(0.0, &y0(), 1e-2).unwrap();
        let mut b = a.clone();
        let mut y1 = y0();
        y1[0] += 0.05;
        let mut other = y1;
        other[1] += 3.0;
        let direct = *a.output(1e-2, &y1).unwrap();
        b.output(1e-2, &other).unwrap();
        let again = *b.output(1e-2, &y1).unwrap();
        assert_eq!(direct, again);
        a.commit(1e-2).unwrap();
        b.commit(1e-2).unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn a_kilometre_jump_restarts_from_the_measurement() {
        // Beyond REACQUIRE_DISTANCE the sample is a new start: the same output as a fresh
        // controller's at that measurement, and the same state after the commit.
        let mut c = TrackingController::new(&ControllerConfig::default()).unwrap();
        for k in 0..10 {
            c.step(k as f64 * 1e-2, &y0(), 1e-2).unwrap();
        }
        let mut fresh = TrackingController::new(&ControllerConfig::default()).unwrap();
        let mut far = y0();
        far[0] += 1.5e3;
        let out = *c.output(0.1, &far).unwrap();
        assert!(out.restarted);
        let want = *fresh.output(0.1, &far).unwrap();
        assert_eq!(out, ControlOutput { restarted: true, ..want });
        c.commit(1e-2).unwrap();
        fresh.commit(1e-2).unwrap();
        assert_eq!(c.state(), fresh.state());
    }

    #[test]
    fn commit_needs_an_output() {
        let mut c = TrackingController::new(&ControllerConfig::default()).unwrap();
        assert_eq!(c.commit(1e-3), Err(StepError::NoSample));
        c.output(0.0, &y0()).unwrap();
        c.commit(1e-3).unwrap();
        assert_eq!(c.commit(1e-3), Err(StepError::NoSample), "one commit per sample");
    }

    #[test]
    fn divergence_is_refused_and_changes_nothing() {
        // A measurement jumping by 500 m (inside REACQUIRE_DISTANCE) asks the discrete observer
        // for a velocity of about 4.5 km/s: beyond the bound, so the commit is refused and names
        // the channel.
        let mut c = TrackingController::new(&ControllerConfig::default()).unwrap();
        c.step(0.0, &y0(), 1e-2).unwrap();
        let before = c.clone();
        let mut far = y0();
        far[2] += 500.0;
        assert!(!c.output(1e-2, &far).unwrap().restarted);
        match c.commit(1e-2) {
            Err(StepError::Diverged { quantity: "x2_hat", channel: 2, .. }) => {}
            other => panic!("{other:?}"),
        }
        assert_eq!(c.state(), before.state());
    }

    #[test]
    fn gains_are_validated() {
        let bad = |f: fn(&mut ControllerConfig)| {
            let mut c = ControllerConfig::default();
            f(&mut c);
            TrackingController::new(&c).unwrap_err()
        };
        assert_eq!(bad(|c| c.k2 = 2.5).field, "k2");
        assert_eq!(bad(|c| c.k1 = 1.05).field, "k1");
        assert_eq!(bad(|c| c.r1[3] = 0.0).index, Some(3));
        assert_eq!(bad(|c| c.eta[0] = -0.1).field, "eta");
        assert_eq!(bad(|c| c.nominal.m = -1.0).field, "m");
        assert_eq!(bad(|c| c.u_max[2] = -1e5).field, "u_max");
        assert_eq!(
            bad(|c| {
                c.switching = Switching::Tanh;
                c.boundary_layer = 0.0
            })
            .field,
            "boundary_layer"
        );
    }

    #[test]
    fn an_interval_of_more_than_a_million_substeps_is_refused() {
        // A bound on the work of one call: 1e300 s (or sample_time / max_step huge) is refused
        // at once, changing nothing, instead of running for minutes.
        let mut c = TrackingController::new(&ControllerConfig::default()).unwrap();
        c.step(0.0, &y0(), 1e-2).unwrap();
        let before = c.clone();
        assert!(matches!(c.step(1e-2, &y0(), 1e300), Err(StepError::InvalidStep { .. })));
        assert!(matches!(c.step(1e-2, &y0(), 1e-3 * (MAX_SUBSTEPS as f64 + 1.0)), Err(StepError::InvalidStep { .. })));
        assert_eq!(c, before);
    }
}
