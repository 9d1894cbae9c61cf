//! StratoController: the paper's sampled-data controller as an FMU model (fmu/README.md). Translates
//! the FMI variables to a core `ControllerConfig` and `TrackingController` and calls only its
//! sampled step: `TrackingController::output_fresh(t_k, y_k, fresh_k)` lazily (first get of u or
//! err, or doStep; core caches it until t, y, the freshness inputs or the reference change) and
//! `commit(H)` in doStep. After a
//! step, u and err hold that step's sample until an input is set (`hold_output`, default true;
//! fmu/README.md, "When u is computed"). No control logic here.
use crate::model::{Model, ModelError};
use crate::variable::{Causality as C, Channels, Table, Unit, Value, Variability as V};
use strato_core::controller::REACQUIRE_DISTANCE;
use strato_core::schema::{self, Kind, Parameter, CONTROLLER, CONTROLLER_INITIAL, MODEL, REFERENCE_SOURCE_CODES};
use strato_core::{
    ConfigError, ControlOutput, ControllerConfig, ControllerState, Freshness, InitialState, ModelParams, ObserverKind,
    ReferencePoint, ReferenceSource, SampledReference, TrackingController, Vector6, AXES, INPUTS,
};

/// The start of the y inputs: the scenario's initial position and attitude, the same core
/// constant the airship's x0..psi0 start from, so that a loop wired from the start values agrees.
fn y0() -> Vector6 {
    InitialState::default().state().x1
}

/// What a controller variable stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Measurement y = x1, component i.
    Y(usize),
    /// External reference x1_d.
    RefPos(usize),
    /// External reference x1_d_dot.
    RefVel(usize),
    /// External reference x1_d_ddot.
    RefAcc(usize),
    /// Saturated command sat(u).
    U(usize),
    /// Observer x2_hat.
    EstVel(usize),
    /// Observer D_hat.
    EstDist(usize),
    /// Tracking error e1.
    Err(usize),
    /// Channel `.1` of the real setting `.0` (index into [`setting`]).
    Setting(usize, usize),
    /// The code setting `.0` (law, observer, switching), kept as set.
    Code(usize),
    /// A nominal model parameter (index into core's `schema::MODEL`).
    Nominal(usize),
    /// 1 = helix, 2 = ref.* inputs (core's `schema::REFERENCE_SOURCE_CODES`).
    ReferenceSource,
    /// Whether u and err hold the last sample until an input is set.
    HoldOutput,
    /// Whether measurement group `.0` of y (0 = position, 1 = attitude) is a new measurement.
    Fresh(usize),
}

/// The freshness inputs, by group (core's `Freshness::group` order).
pub const FRESH_INPUTS: [&str; 2] = ["position_fresh", "attitude_fresh"];

/// Number of controller settings in core's table (`schema::controller_parameters`).
pub const SETTINGS: usize = CONTROLLER.len() + CONTROLLER_INITIAL.len();

/// Setting `i` of core's controller table.
pub fn setting(i: usize) -> &'static Parameter<ControllerConfig> {
    if i < CONTROLLER.len() {
        &CONTROLLER[i]
    } else {
        &CONTROLLER_INITIAL[i - CONTROLLER.len()]
    }
}

/// The allowed values of `reference_source`, in words (the codes' names).
pub const REFERENCE_SOURCE_ALLOWED: &str = "1 (helix) or 2 (external)";

/// Enumeration type names of the code settings in modelDescription.xml.
fn enumeration_type(key: &str) -> &'static str {
    match key {
        "law" => "Law",
        "observer" => "Observer",
        "switching" => "Switching",
        "error_source" => "ErrorSource",
        _ => "Code",
    }
}

/// The controller FMU's model.
#[derive(Debug, Clone)]
pub struct ControllerModel {
    config: ControllerConfig,
    // Code settings are kept as set and validated at initialisation, so that an invalid code is
    // reported with its value rather than lost (indexed like [`setting`]; unused for reals).
    codes: [i32; SETTINGS],
    reference_source: i32,
    y: Vector6,
    reference: ReferencePoint,
    // position_fresh and attitude_fresh: which groups of y are new measurements at this sample.
    fresh: Freshness,
    controller: Option<TrackingController>,
    // The sampling advisory is logged once per instance.
    advised: bool,
    // After a step, u and e1 are those of the step's sample until an input is set (a new
    // measurement): what a Jacobi master reads right after the step is then the command the
    // observer's prediction assumed, not one corrected with the previous y at the new time.
    hold_output: bool,
    held: Option<HeldSample>,
}

/// u and e1 of the sample a step held, reported until an input is set (`hold_output`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeldSample {
    /// Saturated command.
    pub u: Vector6,
    /// Tracking error.
    pub e1: Vector6,
}

crate::codec_struct!(HeldSample { u: Vector6, e1: Vector6 });

/// The unit of a parameter-table unit name.
fn unit(name: &str) -> Unit {
    Unit::from_name(name).unwrap_or_else(|| panic!("unit {name:?} of core's parameter table has no FMU unit"))
}

/// Appends the 21 model parameters of core's `schema::MODEL` (strato80 defaults) with `role(i)`.
pub fn push_model_parameters<R: Copy>(t: &mut Table<R>, defaults: &ModelParams, what: &str, role: impl Fn(usize) -> R) {
    for (i, p) in MODEL.iter().enumerate() {
        t.push(
            p.key,
            C::Parameter,
            variability(p.variability),
            unit(p.units[0]),
            Value::Real((p.get)(defaults, 0)),
            format!("{what}: {}", p.description),
            p.allowed,
            role(i),
        );
    }
}

fn variability(v: schema::Variability) -> V {
    match v {
        schema::Variability::Fixed => V::Fixed,
        schema::Variability::Tunable => V::Tunable,
    }
}

impl ControllerModel {
    /// The configuration with the integer codes resolved; an invalid code is core's
    /// ConfigError for that key (its allowed values from the table).
    fn resolved_config(&self) -> Result<(ControllerConfig, ReferenceSource), ConfigError> {
        let mut cfg = self.config;
        for (i, &code) in self.codes.iter().enumerate() {
            let p = setting(i);
            if let Kind::Code(_) = p.kind {
                if !(p.check)(&cfg, 0, code as f64) {
                    return Err(ConfigError::new(p.key, code as f64, p.allowed));
                }
                (p.set)(&mut cfg, 0, code as f64);
            }
        }
        let source = match REFERENCE_SOURCE_CODES.iter().find(|c| c.0 == self.reference_source).map(|c| c.1) {
            Some("helix") => ReferenceSource::default(),
            Some(_) => ReferenceSource::External(SampledReference { point: self.reference }),
            None => {
                return Err(ConfigError::new(
                    "reference_source",
                    self.reference_source as f64,
                    REFERENCE_SOURCE_ALLOWED,
                ))
            }
        };
        Ok((cfg, source))
    }

    fn build(&self) -> Result<TrackingController, ConfigError> {
        let (cfg, source) = self.resolved_config()?;
        TrackingController::with_reference(&cfg, source)
    }

    fn ensure_controller(&mut self) -> Result<&mut TrackingController, ModelError> {
        if self.controller.is_none() {
            self.controller = Some(self.build()?);
        }
        Ok(self.controller.as_mut().expect("built above"))
    }

    /// The output of the sample at (`time`, y, freshness): core computes it once and caches it
    /// until t, y, the freshness or the reference change. With reference_source = 2 the ref.*
    /// inputs are the reference.
    fn output(&mut self, time: f64) -> Result<&ControlOutput, ModelError> {
        let (y, fresh, point, external) = (self.y, self.fresh, self.reference, self.external_reference());
        let c = self.ensure_controller()?;
        if external {
            c.set_reference(ReferenceSource::External(SampledReference { point }))?;
        }
        Ok(c.output_fresh(time, &y, fresh)?)
    }

    /// u and e1 as a get reports them: the held sample, else the sample at (`time`, y).
    fn sample(&mut self, time: f64) -> Result<HeldSample, ModelError> {
        match self.held {
            Some(h) => Ok(h),
            None => self.output(time).map(|o| HeldSample { u: o.u, e1: o.e1 }),
        }
    }

    fn external_reference(&self) -> bool {
        REFERENCE_SOURCE_CODES.iter().any(|c| c.0 == self.reference_source && c.1 == "external")
    }
}

impl Model for ControllerModel {
    type Role = Role;
    const IDENTIFIER: &'static str = "StratoController";
    const DESCRIPTION: &'static str =
        "Observer-based BNFTSMC (or BSMC) trajectory-tracking controller of a stratospheric airship; sampled-data, sample time = communication step";
    // The discrete observer's default sample time (docs/control.md). 80 s rather than the
    // paper's 200 s: fmpy's simulate_fmu keeps at most 1000 output points by doubling the step,
    // and 80 s keeps that step (0.08 s) inside the 0.1 s the discrete observer serves, while 200 s
    // would step at 0.32 s, where the law diverges with y held (fmu/README.md).
    const STEP_SIZE: f64 = 0.01;
    const STOP_TIME: f64 = 80.0;

    fn table() -> Table<Role> {
        let d = ControllerConfig::default();
        let mut t = Table::new();
        let (input, output) = ((C::Input, V::Continuous), (C::Output, V::Discrete));
        let group = |(c, v), units, name, description, role| Channels::new(c, v, units, name, description, role);
        #[rustfmt::skip] // one line per six-channel group
        let groups = [
            group(input, Unit::X1, |i| format!("y.{}", AXES[i]), |i| format!("measured {} (x1)", AXES[i]), Role::Y).starting_at(y0().into()),
            group(input, Unit::X1, |i| format!("ref.{}", AXES[i]), |i| format!("reference {} (x1_d); read only when reference_source = 2", AXES[i]), Role::RefPos),
            group(input, Unit::X2, |i| format!("ref.d{}", AXES[i]), |i| format!("reference rate d{}/dt; read only when reference_source = 2", AXES[i]), Role::RefVel),
            group(input, Unit::ACCELERATION, |i| format!("ref.dd{}", AXES[i]), |i| format!("reference acceleration d2{}/dt2; read only when reference_source = 2", AXES[i]), Role::RefAcc),
            group(output, Unit::INPUT, |i| format!("u.{}", INPUTS[i]), |i| format!("saturated command {} (body frame), held over the step", INPUTS[i]), Role::U),
            group(output, Unit::X2, |i| format!("est.d{}", AXES[i]), |i| format!("observer estimate x2_hat of d{}/dt between samples (a priori: predicted to the FMU time)", AXES[i]), Role::EstVel),
            group(output, Unit::ACCELERATION, |i| format!("est.{}", ["Dx", "Dy", "Dz", "Dphi", "Dtheta", "Dpsi"][i]), |i| format!("observer estimate D_hat of the lumped disturbance, {} channel, between samples (a priori)", AXES[i]), Role::EstDist),
            group(output, Unit::X1, |i| format!("err.{}", AXES[i]), |i| format!("tracking error e1 = y - x1_d, {}{}", AXES[i], if i == 5 { " (wrapped to [-pi, pi))" } else { "" }), Role::Err),
        ];
        for g in groups {
            t.push_channels(g);
        }
        // Every setting of core's parameter table, in its order: name, unit, description,
        // allowed range, variability and default come from there.
        for k in 0..SETTINGS {
            let p = setting(k);
            match p.kind {
                Kind::Code(codes) => {
                    t.push(
                        p.key,
                        C::Parameter,
                        variability(p.variability),
                        Unit::One,
                        Value::Integer((p.get)(&d, 0) as i32),
                        p.description,
                        p.allowed,
                        Role::Code(k),
                    )
                    .enumeration(enumeration_type(p.key), codes);
                }
                Kind::Real => {
                    // Actuator limits are per input (Fx .. Mz), every other setting per axis.
                    let names = if p.units[0] == "N" { INPUTS } else { AXES };
                    for (i, channel) in names.iter().enumerate().take(p.channels) {
                        let desc = if p.channels == 1 {
                            p.description.to_string()
                        } else {
                            format!("{}, {channel}", p.description)
                        };
                        t.push(
                            p.channel_name(i),
                            C::Parameter,
                            variability(p.variability),
                            unit(p.units[i]),
                            Value::Real((p.get)(&d, i)),
                            desc,
                            p.allowed,
                            Role::Setting(k, i),
                        );
                    }
                }
            }
        }
        push_model_parameters(&mut t, &d.nominal, "nominal model", Role::Nominal);
        t.push(
            "reference_source",
            C::Parameter,
            V::Fixed,
            Unit::One,
            Value::Integer(REFERENCE_SOURCE_CODES[0].0),
            "reference: 1 = the paper's helix (docs/scenario.md), 2 = the ref.* inputs",
            REFERENCE_SOURCE_ALLOWED,
            Role::ReferenceSource,
        )
        .enumeration("ReferenceSource", REFERENCE_SOURCE_CODES);
        t.push(
            "hold_output",
            C::Parameter,
            V::Fixed,
            Unit::One,
            Value::Boolean(true),
            "true: after fmi2DoStep, u and err keep the values of the sample the step held until an input is \
             set, so a master that reads outputs before it sets the next inputs (a Jacobi master such as \
             fmpy.ssp) passes on the command the controller's observer assumed; false: a get before the set \
             computes them from the inputs as they stand (the previous y at the new time)",
            "",
            Role::HoldOutput,
        );
        // After every other row, so that the value references of the rows above stay those of
        // earlier versions (hold_output is Boolean 0).
        let what = ["position (y.x, y.y, y.z: a new GNSS fix)", "attitude (y.phi, y.theta, y.psi: a new AHRS output)"];
        for (g, name) in FRESH_INPUTS.iter().enumerate() {
            t.push(
                *name,
                C::Input,
                V::Discrete,
                Unit::One,
                Value::Boolean(true),
                format!(
                    "true: the {} inputs are a new measurement at this communication point (the observer corrects \
                     that group with the gains of the time since its last fresh sample); false: they are stale (a \
                     sensor slower than the communication step, an outage), the group is only predicted and its \
                     estimate stands in for it in the law",
                    what[g]
                ),
                "",
                Role::Fresh(g),
            );
        }
        t
    }

    fn new() -> Self {
        let config = ControllerConfig::default();
        let mut codes = [0; SETTINGS];
        for (k, code) in codes.iter_mut().enumerate() {
            if let Kind::Code(_) = setting(k).kind {
                *code = (setting(k).get)(&config, 0) as i32;
            }
        }
        Self {
            codes,
            reference_source: REFERENCE_SOURCE_CODES[0].0,
            config,
            y: y0(),
            reference: ReferencePoint::default(),
            fresh: Freshness::ALL,
            controller: None,
            advised: false,
            hold_output: true,
            held: None,
        }
    }

    fn get(&mut self, role: Role, time: f64) -> Result<Value, ModelError> {
        Ok(Value::Real(match role {
            Role::Y(i) => self.y[i],
            Role::RefPos(i) => self.reference.pos[i],
            Role::RefVel(i) => self.reference.vel[i],
            Role::RefAcc(i) => self.reference.acc[i],
            Role::U(i) => self.sample(time)?.u[i],
            Role::Err(i) => self.sample(time)?.e1[i],
            Role::EstVel(i) => self.ensure_controller()?.x2_hat()[i],
            Role::EstDist(i) => self.ensure_controller()?.d_hat()[i],
            Role::Setting(k, i) => (setting(k).get)(&self.config, i),
            Role::Nominal(k) => (MODEL[k].get)(&self.config.nominal, 0),
            Role::Code(k) => return Ok(Value::Integer(self.codes[k])),
            Role::ReferenceSource => return Ok(Value::Integer(self.reference_source)),
            Role::HoldOutput => return Ok(Value::Boolean(self.hold_output)),
            Role::Fresh(g) => return Ok(Value::Boolean(self.fresh.group(g))),
        }))
    }

    fn set(&mut self, role: Role, value: Value) {
        // A new input value is a new measurement: the next get samples it.
        if matches!(role, Role::Y(_) | Role::RefPos(_) | Role::RefVel(_) | Role::RefAcc(_) | Role::Fresh(_)) {
            self.held = None;
        }
        match (role, value) {
            (Role::Y(i), Value::Real(v)) => self.y[i] = v,
            (Role::RefPos(i), Value::Real(v)) => self.reference.pos[i] = v,
            (Role::RefVel(i), Value::Real(v)) => self.reference.vel[i] = v,
            (Role::RefAcc(i), Value::Real(v)) => self.reference.acc[i] = v,
            (Role::Setting(k, i), Value::Real(v)) => (setting(k).set)(&mut self.config, i, v),
            (Role::Nominal(k), Value::Real(v)) => (MODEL[k].set)(&mut self.config.nominal, 0, v),
            (Role::Code(k), Value::Integer(v)) => self.codes[k] = v,
            (Role::ReferenceSource, Value::Integer(v)) => self.reference_source = v,
            (Role::HoldOutput, Value::Boolean(v)) => self.hold_output = v,
            (Role::Fresh(0), Value::Boolean(v)) => self.fresh.position = v,
            (Role::Fresh(_), Value::Boolean(v)) => self.fresh.attitude = v,
            // Outputs and kind mismatches are refused by the glue before reaching here.
            _ => {}
        }
    }

    fn parameters_changed(&mut self) {
        self.controller = None;
    }

    fn initialize(&mut self, _start_time: f64) -> Result<(), ModelError> {
        self.ensure_controller()?;
        Ok(())
    }

    /// The discrete observer's effective gains and closed-loop poles per channel (core's
    /// `observer_report`) at the DefaultExperiment's step: the communication step is not known
    /// before the first fmi2DoStep (each correction then uses the gains of its own interval).
    fn initialization_report(&self) -> Vec<String> {
        let Some(c) = &self.controller else { return Vec::new() };
        if c.config().observer != ObserverKind::Discrete {
            return vec![format!(
                "observer = eso: the paper's ESO (l = {}, h = {}, a1 = {}, a2 = {}, a3 = {}); measurement_noise and \
                 disturbance_rate are not used",
                self.config.l, self.config.h, self.config.a1, self.config.a2, self.config.a3
            )];
        }
        observer_report_lines(c, Self::STEP_SIZE, "the DefaultExperiment's stepSize")
    }

    fn retune(&mut self) -> Result<(), ModelError> {
        let mut next = self.build()?;
        if let Some(old) = &self.controller {
            next.set_state(*old.state(), old.is_initialized())?;
        }
        self.controller = Some(next);
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<Option<String>, ModelError> {
        let estimate = self.controller.as_ref().map(|c| c.state().x1_hat);
        let out = self.output(t)?;
        // Core restarts from a measurement more than REACQUIRE_DISTANCE from the estimate (an
        // importer that fed zeros before the first exchange); said once, at the step it happens.
        let restart = match (out.restarted, estimate) {
            (true, Some(e)) => {
                let jump = (0..3).map(|i| (out.y[i] - e[i]).abs()).fold(0.0, f64::max);
                Some(format!(
                    "restarted the controller at t = {t} s from the measurement y = ({}, {}, {}) m, {jump} m from the \
                     position estimate ({}, {}, {}) m (more than {REACQUIRE_DISTANCE} m: a new start, as after reset)",
                    out.y[0], out.y[1], out.y[2], e[0], e[1], e[2]
                ))
            }
            _ => None,
        };
        let sample = HeldSample { u: out.u, e1: out.e1 };
        let c = self.controller.as_mut().expect("output built it");
        // Atomic in core: a refused commit (non-finite or diverged state) changes nothing.
        c.commit(h)?;
        self.held = if self.hold_output { Some(sample) } else { None };
        let mut advice = None;
        if !self.advised {
            advice = c.sampling_advice(h).map(|a| format!("{a} (the sample time is the communication step)"));
            self.advised = advice.is_some();
        }
        Ok(match (restart, advice) {
            (Some(r), Some(a)) => Some(format!("{r}; {a}")),
            (r, a) => r.or(a),
        })
    }

    type Saved = SavedController;

    fn save(&self) -> SavedController {
        SavedController {
            config: self.config,
            codes: self.codes,
            reference_source: self.reference_source,
            y: self.y,
            reference: self.reference,
            fresh: self.fresh,
            advised: self.advised,
            hold_output: self.hold_output,
            held: self.held,
            controller: self
                .controller
                .as_ref()
                .map(|c| SavedTracking { initialized: c.is_initialized(), state: *c.state() }),
        }
    }

    fn load(s: SavedController) -> Result<Self, String> {
        let mut m = Self {
            config: s.config,
            codes: s.codes,
            reference_source: s.reference_source,
            y: s.y,
            reference: s.reference,
            fresh: s.fresh,
            controller: None,
            advised: s.advised,
            hold_output: s.hold_output,
            held: s.held,
        };
        if let Some(t) = s.controller {
            let mut c = m.build().map_err(|e| e.to_string())?;
            c.set_state(t.state, t.initialized).map_err(|e| e.to_string())?;
            m.controller = Some(c);
        }
        Ok(m)
    }
}

/// x to six significant digits, trailing zeros dropped (exponent form far from 1).
fn sig(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let e = x.abs().log10().floor() as i32;
    if !(-4..6).contains(&e) {
        return format!("{x:.5e}");
    }
    let text = format!("{x:.*}", (5 - e).max(0) as usize);
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// The log lines of core's observer report at sample time `t` (`which` says where t comes from):
/// a header, then per channel where its gains come from, L1, L2, L3, the three closed-loop poles
/// of its error system, |z| and the equivalent continuous rates -ln|z| / T. One message per
/// channel keeps each under the 1 kB some importers' loggers buffer.
pub fn observer_report_lines(c: &TrackingController, t: f64, which: &str) -> Vec<String> {
    let r = c.observer_report(t);
    let cfg = c.config();
    let mut lines = vec![format!(
        "discrete observer gains and closed-loop poles at the sample time T = {} s ({which}; each correction uses \
         the gains of the interval since that group's last fresh measurement), per channel:",
        r.sample_time
    )];
    let noise_unit = ["m", "m", "m", "rad", "rad", "rad"];
    let rate_unit = ["m/s2.5", "m/s2.5", "m/s2.5", "rad/s2.5", "rad/s2.5", "rad/s2.5"];
    for (i, axis) in AXES.iter().enumerate() {
        let source = if r.declared[i] {
            format!(
                "measurement_noise[{n}] = {} {}, disturbance_rate[{n}] = {} {} (steady-state Kalman gains)",
                cfg.measurement_noise[i],
                noise_unit[i],
                cfg.disturbance_rate[i],
                rate_unit[i],
                n = i + 1
            )
        } else {
            format!("omega_o[{}] = {} rad/s (no measurement noise declared: triple pole)", i + 1, cfg.omega_o[i])
        };
        let poles = r.poles[i];
        let z: Vec<String> = poles
            .iter()
            .map(|p| {
                if p.im == 0.0 {
                    sig(p.re)
                } else if p.im > 0.0 {
                    format!("{}+{}i", sig(p.re), sig(p.im))
                } else {
                    format!("{}-{}i", sig(p.re), sig(-p.im))
                }
            })
            .collect();
        let mags: Vec<String> = poles.iter().map(|p| sig(p.magnitude())).collect();
        let rates: Vec<String> = poles.iter().map(|p| sig(p.rate(r.sample_time))).collect();
        lines.push(format!(
            "channel {axis}: {source}; L1 = {}, L2 = {} 1/s, L3 = {} 1/s2; poles z = {} (|z| = {}; equivalent rates \
             -ln|z|/T = {} rad/s)",
            sig(r.gains.l1[i]),
            sig(r.gains.l2[i]),
            sig(r.gains.l3[i]),
            z.join(", "),
            mags.join(", "),
            rates.join(", ")
        ));
    }
    lines
}

/// What an FMU state holds of the controller: every value set (the configuration as core's
/// table lists it, the codes as set, y, the external reference and the freshness inputs), whether
/// the advisory was
/// logged, and the controller once built.
#[derive(Debug, Clone, PartialEq)]
pub struct SavedController {
    /// The settings and the nominal model.
    pub config: ControllerConfig,
    /// The code settings as set (indexed like [`setting`]).
    pub codes: [i32; SETTINGS],
    /// reference_source as set.
    pub reference_source: i32,
    /// The measurement inputs.
    pub y: Vector6,
    /// The ref.* inputs.
    pub reference: ReferencePoint,
    /// position_fresh and attitude_fresh.
    pub fresh: Freshness,
    /// The sampling advisory was logged.
    pub advised: bool,
    /// hold_output as set.
    pub hold_output: bool,
    /// u and e1 held from the last sample (hold_output, no input set since).
    pub held: Option<HeldSample>,
    /// The core controller's state, once built (after initialisation).
    pub controller: Option<SavedTracking>,
}

/// A built controller's state: the a-priori estimate, the auxiliary system, per measurement group
/// the time since its last correction, and whether x1_hat was initialised from a measurement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SavedTracking {
    /// x1_hat has been initialised.
    pub initialized: bool,
    /// core's controller state.
    pub state: ControllerState,
}

crate::codec_struct!(SavedTracking { initialized: bool, state: ControllerState });
crate::codec_struct!(SavedController {
    config: ControllerConfig,
    codes: [i32; SETTINGS],
    reference_source: i32,
    y: Vector6,
    reference: ReferencePoint,
    fresh: Freshness,
    advised: bool,
    hold_output: bool,
    held: Option<HeldSample>,
    controller: Option<SavedTracking>,
});

impl crate::model::Feedthrough for ControllerModel {
    /// u and err are computed from y (and ref) at the same communication point; est is state.
    fn dependencies(output: &str) -> Vec<String> {
        if output.starts_with("u.") || output.starts_with("err.") {
            Self::table().rows().iter().filter(|v| v.causality == C::Input).map(|v| v.name.clone()).collect()
        } else {
            Vec::new()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::codec::{Codec, Reader, Writer};
    use crate::model::Feedthrough;
    use crate::variable::Kind;

    #[test]
    fn fresh_model_reports_the_table_starts() {
        // get/set derive from the table: every non-output start must be what a fresh model holds.
        let t = ControllerModel::table();
        let mut m = ControllerModel::new();
        for v in t.rows() {
            if let Some(start) = v.start {
                assert_eq!(m.get(v.role, 0.0).unwrap(), start, "{}", v.name);
            }
        }
        assert_eq!(t.rows().iter().filter(|v| v.kind == Kind::Real && v.causality == C::Output).count(), 24);
    }

    #[test]
    fn set_then_get_round_trips_every_parameter_and_input() {
        let t = ControllerModel::table();
        let mut m = ControllerModel::new();
        for (k, v) in t.rows().iter().enumerate() {
            if v.causality == C::Output {
                continue;
            }
            let value = match v.kind {
                Kind::Real => Value::Real(1000.0 + k as f64),
                Kind::Integer => Value::Integer(7 + k as i32),
                Kind::Boolean => Value::Boolean(true),
            };
            m.set(v.role, value);
            assert_eq!(m.get(v.role, 0.0).unwrap(), value, "{}", v.name);
        }
    }

    fn code(key: &str) -> Role {
        Role::Code((0..SETTINGS).find(|&k| setting(k).key == key).expect("a code setting"))
    }

    #[test]
    fn the_sampling_advisory_comes_once_and_only_where_core_advises() {
        // The paper's ESO at 1 ms: h l H = 0.5 > 0.1, core advises; the discrete observer at 10 ms
        // does not (H <= 0.1 s).
        let mut eso = ControllerModel::new();
        eso.set(code("observer"), Value::Integer(1));
        eso.initialize(0.0).unwrap();
        let advice = eso.do_step(0.0, 1e-3).unwrap().expect("advised on the first step");
        assert!(advice.contains("h*l*T = 0.5") && advice.contains("observer = discrete"), "{advice}");
        assert_eq!(eso.do_step(1e-3, 1e-3).unwrap(), None, "once per instance");
        let mut discrete = ControllerModel::new();
        discrete.initialize(0.0).unwrap();
        for k in 0..10 {
            assert_eq!(discrete.do_step(k as f64 * 1e-2, 1e-2).unwrap(), None);
        }
    }

    #[test]
    fn the_saved_state_carries_the_last_interval_and_restores_it() {
        // The discrete observer's next correction uses the gains of the interval just predicted,
        // so a restored state without it would correct differently.
        let mut m = ControllerModel::new();
        m.initialize(0.0).unwrap();
        m.do_step(0.0, 0.015).unwrap();
        let saved = m.save();
        assert_eq!(saved.controller.unwrap().state.interval, [0.015; 2]);
        let mut w = Writer::default();
        saved.put(&mut w);
        let back = SavedController::take(&mut Reader::new(&w.bytes)).unwrap();
        assert_eq!(back, saved, "the codec round-trips the typed state");
        let mut back = ControllerModel::load(back).unwrap();
        assert_eq!(back.controller.as_ref().unwrap().state(), m.controller.as_ref().unwrap().state());
        // Continuing both from the same y gives the same command, bit for bit.
        let (a, b) = (m.get(Role::U(0), 0.015).unwrap(), back.get(Role::U(0), 0.015).unwrap());
        assert_eq!(a, b);
        // A non-finite controller state is refused by core when loaded.
        let mut bad = saved.clone();
        bad.controller.as_mut().unwrap().state.d_hat[2] = f64::NAN;
        assert!(ControllerModel::load(bad).unwrap_err().contains("non-finite"));
    }

    #[test]
    fn after_a_step_u_holds_its_sample_until_a_new_measurement_is_set() {
        // The command the observer's prediction assumed over [t, t + H) is the step's sample;
        // a get before the next y would otherwise correct the new prediction with the old y.
        let u = |m: &mut ControllerModel, t: f64| (0..6).map(|i| m.get(Role::U(i), t).unwrap()).collect::<Vec<_>>();
        let y1 = y0() + Vector6::new(0.05, -0.02, 0.01, 1e-3, 0.0, 2e-3);
        let mut held = ControllerModel::new();
        held.initialize(0.0).unwrap();
        let sample = u(&mut held, 0.0);
        held.do_step(0.0, 0.01).unwrap();
        assert_eq!(u(&mut held, 0.01), sample, "held");
        let mut lazy = held.clone();
        lazy.set(Role::HoldOutput, Value::Boolean(false));
        lazy.held = None;
        let stale = u(&mut lazy, 0.01);
        assert_ne!(stale, sample, "without the hold: the previous y corrected at the new time");
        // Setting y (even to the value it has) is a new measurement: the sample at t + H.
        held.set(Role::Y(0), Value::Real(y0()[0]));
        assert_eq!(u(&mut held, 0.01), stale);
        for i in 0..6 {
            held.set(Role::Y(i), Value::Real(y1[i]));
            lazy.set(Role::Y(i), Value::Real(y1[i]));
        }
        assert_eq!(u(&mut held, 0.01), u(&mut lazy, 0.01));
        assert_ne!(u(&mut held, 0.01), stale);
    }

    #[test]
    fn an_invalid_code_or_bandwidth_is_refused_with_the_tables_range() {
        let mut m = ControllerModel::new();
        m.set(code("observer"), Value::Integer(3));
        let e = m.initialize(0.0).unwrap_err().to_string();
        assert_eq!(e, "invalid observer = 3: allowed 1 (eso) or 2 (discrete)");
        let mut m = ControllerModel::new();
        m.set(Role::ReferenceSource, Value::Integer(0));
        assert_eq!(
            m.initialize(0.0).unwrap_err().to_string(),
            "invalid reference_source = 0: allowed 1 (helix) or 2 (external)"
        );
        let omega = (0..SETTINGS).find(|&k| setting(k).key == "omega_o").unwrap();
        let mut m = ControllerModel::new();
        m.set(Role::Setting(omega, 4), Value::Real(-1.0));
        let e = m.initialize(0.0).unwrap_err().to_string();
        assert!(e.starts_with("invalid omega_o[5] = -1: allowed"), "{e}");
    }

    fn fresh_role(name: &str) -> Role {
        ControllerModel::table().by_name(name).unwrap().role
    }

    #[test]
    fn the_freshness_inputs_are_core_s_freshness_and_the_state_keeps_them() {
        // 100 Hz with position stale on nine samples of ten: every command equals core's
        // output_fresh with the same mask, bit for bit; the state carries the mask and the two
        // intervals (position: the time since its last fix).
        let (position, attitude) = (fresh_role("position_fresh"), fresh_role("attitude_fresh"));
        assert_eq!((position, attitude), (Role::Fresh(0), Role::Fresh(1)));
        let t = ControllerModel::table();
        for name in FRESH_INPUTS {
            let v = t.by_name(name).unwrap();
            assert_eq!((v.causality, v.variability, v.start), (C::Input, V::Discrete, Some(Value::Boolean(true))));
        }
        assert!(ControllerModel::dependencies("u.Mz").contains(&"position_fresh".to_string()));
        assert!(ControllerModel::dependencies("err.x").contains(&"attitude_fresh".to_string()));
        assert!(ControllerModel::dependencies("est.dx").is_empty());
        let mut m = ControllerModel::new();
        m.initialize(0.0).unwrap();
        let mut core = TrackingController::new(&ControllerConfig::default()).unwrap();
        let h = 0.01;
        for k in 0..60 {
            let time = k as f64 * h;
            let y = y0() + Vector6::new(0.3 * time, -0.1 * time, 0.02, 1e-3, 0.0, 2e-3 * time);
            let fresh = Freshness { position: k % 10 == 0, attitude: k % 3 != 1 };
            for i in 0..6 {
                m.set(Role::Y(i), Value::Real(y[i]));
            }
            m.set(position, Value::Boolean(fresh.position));
            m.set(attitude, Value::Boolean(fresh.attitude));
            let want = *core.output_fresh(time, &y, fresh).unwrap();
            for i in 0..6 {
                assert_eq!(m.get(Role::U(i), time).unwrap(), Value::Real(want.u[i]), "u[{i}] at sample {k}");
                assert_eq!(m.get(Role::Err(i), time).unwrap(), Value::Real(want.e1[i]));
            }
            m.do_step(time, h).unwrap();
            core.commit(h).unwrap();
        }
        // Sample 59: position last fresh at 50, attitude fresh.
        let saved = m.save();
        assert_eq!(saved.fresh, Freshness { position: false, attitude: true });
        let interval = saved.controller.unwrap().state.interval;
        assert!((interval[0] - 0.1).abs() < 1e-12 && interval[1] == h, "{interval:?}");
        let mut w = Writer::default();
        saved.put(&mut w);
        assert_eq!(SavedController::take(&mut Reader::new(&w.bytes)).unwrap(), saved);
        // Setting a freshness input is a new sample: the held one is dropped.
        assert!(m.held.is_some());
        m.set(position, Value::Boolean(true));
        assert!(m.held.is_none());
    }

    #[test]
    fn the_initialization_report_is_core_s_observer_report() {
        let mut m = ControllerModel::new();
        assert!(m.initialization_report().is_empty(), "nothing before the controller is built");
        m.initialize(0.0).unwrap();
        let lines = m.initialization_report();
        assert_eq!(lines.len(), 7, "{lines:#?}");
        assert!(lines[0].contains("T = 0.01 s (the DefaultExperiment's stepSize;"), "{}", lines[0]);
        let r = m.controller.as_ref().unwrap().observer_report(0.01);
        // The default: triple pole at exp(-omega_o T) = exp(-0.2) on every channel.
        assert!(
            lines[1].starts_with("channel x: omega_o[1] = 20 rad/s (no measurement noise declared"),
            "{}",
            lines[1]
        );
        assert!(lines[1].contains(&format!("L1 = {},", sig(r.gains.l1[0]))), "{}", lines[1]);
        // A triple root comes out of the cubic to about eps^(1/3) (1e-5): core's numbers as they are.
        for p in r.poles[0] {
            assert!((p.magnitude() - (-0.2f64).exp()).abs() < 1e-4 && (p.rate(0.01) - 20.0).abs() < 0.01, "{p:?}");
        }
        let z = r.poles[0].iter().map(|p| sig(p.magnitude())).collect::<Vec<_>>().join(", ");
        assert!(lines[1].contains(&format!("(|z| = {z};")), "{}", lines[1]);
        // A declared noise on x: Kalman gains, named with their parameters, other than the default.
        let noise = (0..SETTINGS).find(|&k| setting(k).key == "measurement_noise").unwrap();
        let mut d = ControllerModel::new();
        d.set(Role::Setting(noise, 0), Value::Real(0.02));
        d.initialize(0.0).unwrap();
        let declared = d.initialization_report();
        let rd = d.controller.as_ref().unwrap().observer_report(0.01);
        assert!(rd.declared[0] && !rd.declared[1]);
        assert_ne!(rd.gains.l1[0], r.gains.l1[0]);
        assert!(declared[1].starts_with(
            "channel x: measurement_noise[1] = 0.02 m, disturbance_rate[1] = 0.04 m/s2.5 (steady-state Kalman gains)"
        ));
        assert!(declared[1].contains(&format!("L1 = {},", sig(rd.gains.l1[0]))), "{}", declared[1]);
        assert_eq!(declared[2], lines[2], "the other channels keep omega_o");
        // Each message stays under the 1 kB an importer's logger may buffer.
        assert!(declared.iter().chain(&lines).all(|l| l.len() < 1000));
        let mut eso = ControllerModel::new();
        eso.set(code("observer"), Value::Integer(1));
        eso.initialize(0.0).unwrap();
        assert_eq!(eso.initialization_report().len(), 1);
        assert_eq!(
            (sig(0.818730753), sig(596.2361), sig(1e-7), sig(20.0)),
            ("0.818731".into(), "596.236".into(), "1.00000e-7".into(), "20".into())
        );
    }

    #[test]
    fn the_new_observer_parameters_are_refused_outside_their_range() {
        // Core's table and message: the key with its channel, the value, the allowed range.
        let key = |name: &str| (0..SETTINGS).find(|&k| setting(k).key == name).unwrap();
        for (name, channel, value, allowed) in [
            ("measurement_noise", 0, -0.1, ">= 0 and finite"),
            ("measurement_noise", 5, -1e-9, ">= 0 and finite"),
            ("disturbance_rate", 2, 0.0, "disturbance_rate > 0 (and finite)"),
            ("disturbance_rate", 4, -3.0, "disturbance_rate > 0 (and finite)"),
        ] {
            let mut m = ControllerModel::new();
            m.set(Role::Setting(key(name), channel), Value::Real(value));
            let e = m.initialize(0.0).unwrap_err().to_string();
            assert_eq!(e, format!("invalid {name}[{}] = {value}: allowed {allowed}", channel + 1));
        }
    }

    #[test]
    fn the_rows_are_core_s_parameter_table() {
        // One definition per parameter: every setting of core's table is a variable with its
        // key, unit, range and variability, and the reference-source words are its codes.
        let t = ControllerModel::table();
        for p in schema::controller_parameters() {
            for i in 0..p.channels {
                let v = t.by_name(&p.channel_name(i)).unwrap_or_else(|| panic!("{}", p.key));
                assert_eq!(
                    (v.allowed, v.unit, v.variability),
                    (p.allowed, unit(p.units[i]), variability(p.variability))
                );
                assert!(v.description.starts_with(p.description), "{}", v.name);
            }
        }
        for p in MODEL.iter() {
            let v = t.by_name(p.key).unwrap();
            assert_eq!((v.allowed, v.unit), (p.allowed, unit(p.units[0])));
        }
        let words: Vec<String> = REFERENCE_SOURCE_CODES.iter().map(|(c, n)| format!("{c} ({n})")).collect();
        assert_eq!(REFERENCE_SOURCE_ALLOWED, words.join(" or "));
    }
}
