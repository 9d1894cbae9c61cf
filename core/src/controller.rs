//! The sampled-data tracking controller of scenario.md: at each sample t_k it reads y_k, computes
//! u_k from (t_k, y_k) and its state (observer, auxiliary system), outputs sat(u_k), and advances
//! its state over [t_k, t_k + dt) with one RK4 step (or equal substeps) with y_k and u_k held.
//!
//! The same object exposes its law ([`TrackingController::law`]) and its state derivative
//! ([`TrackingController::state_derivative`]) so that the `continuous` simulation integrates it
//! jointly with the plant without a second copy of any equation. It is what the FMU, the C ABI
//! and the wasm crate wrap. It never allocates and never panics on finite input; a refused step
//! changes nothing.
use crate::auxiliary::AuxiliarySystem;
use crate::bnftsmc::{Bnftsmc, LawInput};
use crate::bsmc::Bsmc;
use crate::dynamics::Airship;
use crate::error::{ConfigError, StepError};
use crate::kinematics::Kinematics;
use crate::observer::Observer;
use crate::params::ModelParams;
use crate::reference::{Reference, ReferencePoint, ReferenceSource};
use crate::rk4::{rk4_from, OdeState};
use crate::saturation::Saturation;
use crate::switching::Switching;
use crate::{all_finite, Vector6};
use serde::{Deserialize, Serialize};

/// Which control law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Law {
    /// The paper's BNFTSMC with anti-windup (FMU law = 1).
    #[default]
    Bnftsmc,
    /// The BSMC baseline (2).
    Bsmc,
}

impl Law {
    /// FMU/C integer code.
    pub fn code(self) -> i32 {
        match self {
            Law::Bnftsmc => 1,
            Law::Bsmc => 2,
        }
    }
    /// From the FMU/C integer code.
    pub fn from_code(c: i32) -> Option<Self> {
        match c {
            1 => Some(Law::Bnftsmc),
            2 => Some(Law::Bsmc),
            _ => None,
        }
    }
    /// `bnftsmc` / `bsmc`.
    pub fn name(self) -> &'static str {
        match self {
            Law::Bnftsmc => "bnftsmc",
            Law::Bsmc => "bsmc",
        }
    }
}

/// Every gain, limit and the nominal model of the controller. Defaults are the spec's
/// (control.md; paper Table 1). Names match the FMU variables and the scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerConfig {
    /// Control law.
    pub law: Law,
    /// ESO scaling gain l.
    pub l: f64,
    /// ESO gain h (> l).
    pub h: f64,
    /// ESO a1.
    pub a1: f64,
    /// ESO a2.
    pub a2: f64,
    /// ESO a3.
    pub a3: f64,
    /// Surface exponent k1 (>= k2).
    pub k1: f64,
    /// Surface exponent k2 (1 < k2 < 2).
    pub k2: f64,
    /// r1 (diagonal).
    pub r1: [f64; 6],
    /// r2 (diagonal).
    pub r2: [f64; 6],
    /// c1 (diagonal).
    pub c1: [f64; 6],
    /// c2 (diagonal).
    pub c2: [f64; 6],
    /// rho_s (diagonal; the paper's rho).
    pub rho_s: [f64; 6],
    /// eta (diagonal).
    pub eta: [f64; 6],
    /// Switching function.
    pub switching: Switching,
    /// Boundary layer eps of sat/tanh switching.
    pub boundary_layer: f64,
    /// Upper actuator limits [N, N m].
    pub u_max: [f64; 6],
    /// Lower actuator limits [N, N m].
    pub u_min: [f64; 6],
    /// Longest RK4 substep of the controller state when one call advances a long interval [s].
    pub max_step: f64,
    /// The controller's own (nominal) model; equals the plant unless a mismatch is wanted.
    /// Not part of the `[controller]` table: a scenario's `[model]` is the nominal model.
    #[serde(skip)]
    pub nominal: ModelParams,
    /// Initial x2_hat.
    pub x2_hat0: [f64; 6],
    /// Initial D_hat.
    pub d_hat0: [f64; 6],
}

impl Default for ControllerConfig {
    fn default() -> Self {
        let sat = Saturation::default();
        Self {
            law: Law::Bnftsmc,
            l: 10.0,
            h: 50.0,
            a1: 3.0,
            a2: 3.0,
            a3: 0.005,
            k1: 1.2,
            k2: 1.0885,
            r1: [8.7, 8.7, 8.7, 0.03, 0.03, 0.03],
            r2: [0.5, 0.5, 0.5, 0.8, 0.8, 0.8],
            c1: [0.2; 6],
            c2: [0.2; 6],
            rho_s: [0.2; 6],
            eta: [0.2; 6],
            switching: Switching::Sign,
            boundary_layer: 0.05,
            u_max: sat.u_max,
            u_min: sat.u_min,
            max_step: 1e-3,
            nominal: ModelParams::strato80(),
            x2_hat0: [0.0; 6],
            d_hat0: [0.0; 6],
        }
    }
}

fn check_vec(name: &'static str, v: &[f64; 6], allow_zero: bool) -> Result<(), ConfigError> {
    for (i, &x) in v.iter().enumerate() {
        if !x.is_finite() {
            return Err(ConfigError::at(name, i, x, "a finite number"));
        }
        if allow_zero && x < 0.0 {
            return Err(ConfigError::at(name, i, x, ">= 0"));
        }
        if !allow_zero && !(x > 0.0) {
            return Err(ConfigError::at(name, i, x, "> 0"));
        }
    }
    Ok(())
}

impl ControllerConfig {
    /// Checks every constraint of control.md and model.md.
    pub fn validate(&self) -> Result<(), ConfigError> {
        Observer::new(self.l, self.h, self.a1, self.a2, self.a3)?;
        self.gains()?;
        self.saturation().validate()?;
        if !(self.max_step > 0.0 && self.max_step.is_finite()) {
            return Err(ConfigError::new("max_step", self.max_step, "max_step > 0"));
        }
        for (name, v) in [("x2_hat0", &self.x2_hat0), ("d_hat0", &self.d_hat0)] {
            for (i, &x) in v.iter().enumerate() {
                if !x.is_finite() {
                    return Err(ConfigError::at(name, i, x, "a finite number"));
                }
            }
        }
        self.nominal.validate()
    }

    fn gains(&self) -> Result<Bnftsmc, ConfigError> {
        check_vec("r1", &self.r1, false)?;
        check_vec("r2", &self.r2, false)?;
        check_vec("c1", &self.c1, false)?;
        check_vec("c2", &self.c2, false)?;
        check_vec("rho_s", &self.rho_s, false)?;
        check_vec("eta", &self.eta, true)?;
        if !(self.k2 > 1.0 && self.k2 < 2.0) {
            return Err(ConfigError::new("k2", self.k2, "1 < k2 < 2"));
        }
        if !(self.k1 >= self.k2 && self.k1.is_finite()) {
            return Err(ConfigError::new("k1", self.k1, "k1 >= k2 (and finite)"));
        }
        if self.switching != Switching::Sign && !(self.boundary_layer > 0.0 && self.boundary_layer.is_finite()) {
            return Err(ConfigError::new("boundary_layer", self.boundary_layer, "boundary_layer > 0"));
        }
        let v = Vector6::from_row_slice;
        Ok(Bnftsmc {
            aux: AuxiliarySystem { c1: v(&self.c1), c2: v(&self.c2) },
            r1: v(&self.r1),
            r2: v(&self.r2),
            k1: self.k1,
            k2: self.k2,
            rho_s: v(&self.rho_s),
            eta: v(&self.eta),
            switching: self.switching,
            boundary_layer: self.boundary_layer,
        })
    }

    /// The actuator limits.
    pub fn saturation(&self) -> Saturation {
        Saturation { u_max: self.u_max, u_min: self.u_min }
    }
}

/// The controller's integrated state: observer (x1_hat, x2_hat, D_hat) and auxiliary system.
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
        }
    }
}

impl ControllerState {
    fn is_finite(&self) -> bool {
        all_finite(&self.x1_hat)
            && all_finite(&self.x2_hat)
            && all_finite(&self.d_hat)
            && all_finite(&self.lambda1)
            && all_finite(&self.lambda2)
    }
}

/// What the controller produced at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControlOutput {
    /// Sample time t_k.
    pub t: f64,
    /// The measurement y_k it used.
    pub y: Vector6,
    /// sat(u_k): what reaches the actuators.
    pub u: Vector6,
    /// The unsaturated u_k.
    pub u_raw: Vector6,
    /// e1 = y - x1_d (yaw wrapped).
    pub e1: Vector6,
    /// e2_hat = x2_hat - x1_d_dot.
    pub e2_hat: Vector6,
    /// The sliding variable s.
    pub s: Vector6,
    /// The reference at t_k.
    pub reference: ReferencePoint,
    /// F(y, x2_hat) (reused as the first RK4 stage of the observer).
    drift: Vector6,
    /// Kinematics of y (reused by the observer step).
    kin: Option<Kinematics>,
}

/// The sampled-data tracking controller (scenario.md).
#[derive(Debug, Clone, PartialEq)]
pub struct TrackingController {
    config: ControllerConfig,
    model: Airship,
    observer: Observer,
    bnftsmc: Bnftsmc,
    bsmc: Bsmc,
    saturation: Saturation,
    reference: ReferenceSource,
    state: ControllerState,
    initialized: bool,
}

impl TrackingController {
    /// Validates the configuration; follows the paper's helix.
    pub fn new(config: &ControllerConfig) -> Result<Self, ConfigError> {
        Self::with_reference(config, ReferenceSource::default())
    }

    /// Validates the configuration; follows `reference`.
    pub fn with_reference(config: &ControllerConfig, reference: ReferenceSource) -> Result<Self, ConfigError> {
        config.validate()?;
        let bnftsmc = config.gains()?;
        let observer = Observer::new(config.l, config.h, config.a1, config.a2, config.a3)?;
        let model = Airship::new(config.nominal)?;
        let mut c = Self {
            config: *config,
            model,
            observer,
            bsmc: Bsmc {
                c1: bnftsmc.aux.c1,
                rho_s: bnftsmc.rho_s,
                eta: bnftsmc.eta,
                switching: bnftsmc.switching,
                boundary_layer: bnftsmc.boundary_layer,
            },
            bnftsmc,
            saturation: config.saturation(),
            reference,
            state: ControllerState::default(),
            initialized: false,
        };
        c.reset();
        Ok(c)
    }

    /// Back to the state of a fresh instance (x1_hat is taken from the next measurement).
    pub fn reset(&mut self) {
        self.state = ControllerState {
            x2_hat: Vector6::from_row_slice(&self.config.x2_hat0),
            d_hat: Vector6::from_row_slice(&self.config.d_hat0),
            ..ControllerState::default()
        };
        self.initialized = false;
    }

    /// The configuration.
    pub fn config(&self) -> &ControllerConfig {
        &self.config
    }
    /// The nominal model.
    pub fn model(&self) -> &Airship {
        &self.model
    }
    /// The observer gains.
    pub fn observer(&self) -> &Observer {
        &self.observer
    }
    /// The actuator limits.
    pub fn saturation(&self) -> &Saturation {
        &self.saturation
    }
    /// The integrated state.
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
        self.reference = reference;
        Ok(())
    }

    /// Observer estimate x2_hat.
    pub fn x2_hat(&self) -> &Vector6 {
        &self.state.x2_hat
    }
    /// Observer estimate D_hat.
    pub fn d_hat(&self) -> &Vector6 {
        &self.state.d_hat
    }

    /// x1_hat = y on the first measurement after construction or reset (control.md).
    pub fn initialize(&mut self, y: &Vector6) -> Result<(), StepError> {
        if !all_finite(y) {
            return Err(StepError::NonFiniteInput { what: "y" });
        }
        if !self.initialized {
            self.state.x1_hat = *y;
            self.initialized = true;
        }
        Ok(())
    }

    /// The law at (t, y) with the current state: u_k, sat(u_k), e1, s. Changes nothing.
    pub fn law(&self, t: f64, y: &Vector6) -> Result<ControlOutput, StepError> {
        if !t.is_finite() {
            return Err(StepError::NonFiniteInput { what: "t" });
        }
        if !all_finite(y) {
            return Err(StepError::NonFiniteInput { what: "y" });
        }
        let kin = Kinematics::of_x1(y)?;
        let reference = self.reference.at(t);
        let mut e1 = y - reference.pos;
        e1[5] = crate::wrap_angle(e1[5]);
        let e2_hat = self.state.x2_hat - reference.vel;
        let drift = self.model.drift(&kin, &self.state.x2_hat);
        let input = LawInput {
            e1,
            e2_hat,
            drift,
            d_hat: self.state.d_hat,
            acc_d: reference.acc,
            lambda1: self.state.lambda1,
            lambda2: self.state.lambda2,
        };
        let out = match self.config.law {
            Law::Bnftsmc => self.bnftsmc.law(&input),
            Law::Bsmc => self.bsmc.law(&input),
        };
        let u_raw = self.model.input_gain_inv(&kin, &out.accel);
        if !all_finite(&u_raw) {
            return Err(StepError::NonFiniteState);
        }
        Ok(ControlOutput {
            t,
            y: *y,
            u: self.saturation.apply(&u_raw),
            u_raw,
            e1,
            e2_hat,
            s: out.s,
            reference,
            drift,
            kin: Some(kin),
        })
    }

    /// d/dt of the controller state when the observer sees `y` (attitude kinematics `kin`) and the
    /// command `out` is held: observer eqs. and auxiliary system (zero for BSMC).
    pub fn state_derivative(
        &self,
        state: &ControllerState,
        y: &Vector6,
        kin: &Kinematics,
        out: &ControlOutput,
    ) -> ControllerState {
        let b_usat = self.model.input_gain(kin, &out.u);
        let b_du = match self.config.law {
            Law::Bnftsmc => self.model.input_gain(kin, &(out.u - out.u_raw)),
            Law::Bsmc => Vector6::zeros(),
        };
        let drift = self.model.drift(kin, &state.x2_hat);
        self.derivative_with(state, y, drift, &b_usat, &b_du)
    }

    #[inline]
    fn derivative_with(
        &self,
        state: &ControllerState,
        y: &Vector6,
        drift: Vector6,
        b_usat: &Vector6,
        b_du: &Vector6,
    ) -> ControllerState {
        let e0 = Observer::output_error(y, &state.x1_hat);
        let (x1_hat, x2_hat, d_hat) = self.observer.derivative(&e0, &state.x2_hat, &state.d_hat, &drift, b_usat);
        let (lambda1, lambda2) = match self.config.law {
            Law::Bnftsmc => self.bnftsmc.aux.derivative(&state.lambda1, &state.lambda2, b_du),
            Law::Bsmc => (Vector6::zeros(), Vector6::zeros()),
        };
        ControllerState { x1_hat, x2_hat, d_hat, lambda1, lambda2 }
    }

    /// Advances the state over [t_k, t_k + h) with y_k and `out` held (sampled mode), in
    /// `substeps(h, max_step)` equal RK4 steps. A refused advance changes nothing.
    pub fn advance(&mut self, out: &ControlOutput, h: f64, max_step: f64) -> Result<(), StepError> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(StepError::InvalidStep { dt: h });
        }
        let y = &out.y;
        self.initialize(y)?;
        let kin = match out.kin {
            Some(k) => k,
            None => Kinematics::of_x1(y)?,
        };
        let b_usat = self.model.input_gain(&kin, &out.u);
        let b_du = match self.config.law {
            Law::Bnftsmc => self.model.input_gain(&kin, &(out.u - out.u_raw)),
            Law::Bsmc => Vector6::zeros(),
        };
        let n = substeps(h, max_step);
        let hs = h / n as f64;
        let mut x = self.state;
        for i in 0..n {
            // The law already evaluated F(y, x2_hat) at the start of the first substep.
            let drift0 = if i == 0 && x.x2_hat == self.state.x2_hat { out.drift } else { self.model.drift(&kin, &x.x2_hat) };
            let k1 = self.derivative_with(&x, y, drift0, &b_usat, &b_du);
            x = rk4_from(0.0, &x, hs, k1, |_, s: &ControllerState| {
                Ok::<_, StepError>(self.derivative_with(s, y, self.model.drift(&kin, &s.x2_hat), &b_usat, &b_du))
            })?;
        }
        if !x.is_finite() {
            return Err(StepError::NonFiniteState);
        }
        self.state = x;
        Ok(())
    }

    /// One sample: the law at (t, y), then the state advanced over dt with one RK4 step
    /// (scenario.md, `sampled`). Returns what went to the actuators and why.
    pub fn step(&mut self, t: f64, y: &Vector6, dt: f64) -> Result<ControlOutput, StepError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(StepError::InvalidStep { dt });
        }
        let saved = (self.state, self.initialized);
        self.initialize(y)?;
        let out = match self.law(t, y) {
            Ok(o) => o,
            Err(e) => {
                (self.state, self.initialized) = saved;
                return Err(e);
            }
        };
        if let Err(e) = self.advance(&out, dt, dt) {
            (self.state, self.initialized) = saved;
            return Err(e);
        }
        Ok(out)
    }
}

/// Number of equal substeps of at most `max_step` covering h (a relative 1e-9 of slack so that a
/// communication step that is max_step up to rounding takes one substep).
pub fn substeps(h: f64, max_step: f64) -> u32 {
    if !(max_step > 0.0) || !(h > 0.0) {
        return 1;
    }
    let n = libm::ceil(h / max_step * (1.0 - 1e-9));
    if n < 1.0 {
        1
    } else if n > 1e9 {
        1_000_000_000
    } else {
        n as u32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn y0() -> Vector6 {
        Vector6::new(-40.0, 460.0, -19960.0, 0.0, 0.0, 0.0)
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
        let mut c = TrackingController::new(&ControllerConfig::default()).unwrap();
        let mut y = y0();
        for k in 0..1000 {
            y[0] += 3.0;
            let out = c.step(k as f64 * 1e-3, &y, 1e-3).unwrap();
            let s = c.saturation();
            for i in 0..6 {
                assert!(out.u[i] <= s.u_max[i] && out.u[i] >= s.u_min[i]);
            }
        }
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
        assert_eq!(bad(|c| {
            c.switching = Switching::Tanh;
            c.boundary_layer = 0.0
        })
        .field, "boundary_layer");
    }

    #[test]
    fn substeps_cover_the_interval() {
        assert_eq!(substeps(1e-3, 1e-3), 1);
        assert_eq!(substeps(0.1 * 0.01, 1e-3), 1);
        assert_eq!(substeps(1e-2, 1e-3), 10);
        assert_eq!(substeps(2.5e-3, 1e-3), 3);
    }
}
