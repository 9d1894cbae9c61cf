//! One FMU instance: the FMI 2.0 co-simulation semantics in safe Rust (state machine, time,
//! value references, validation, status and logging) around a [`Model`]. The C entry points in
//! [`crate::api`] only check pointers and call these methods inside the panic guard.
//!
//! A call that is refused changes nothing and returns fmi2Error (illegal state, unknown value
//! reference, bad step) or fmi2Discard (non-finite value, singular attitude, a step whose result
//! would be non-finite or diverged: fmi2DoStep itself says so). Advice about a call that worked
//! is logged (logStatusWarning) and the call returns fmi2OK; no call returns fmi2Warning. A failure that
//! leaves no consistent model (invalid parameters at initialisation or re-tuning) moves the
//! instance to the Error state, from which fmi2Reset or fmi2SetFMUstate recover.
use crate::logger::{Category, Logger};
use crate::machine::{describe, Function, Phase};
use crate::model::{Model, ModelError};
use crate::snapshot::Snapshot;
use crate::sys::{
    fmi2Status, fmi2Status_fmi2Discard as DISCARD, fmi2Status_fmi2Error as ERROR, fmi2Status_fmi2Fatal as FATAL,
    fmi2Status_fmi2OK as OK,
};
use crate::variable::{Causality, Kind, Table, Value, Variability, Variable};

/// An FMU instance of model M.
pub struct Instance<M: Model> {
    /// The importer's logger.
    pub logger: Logger,
    table: Table<M::Role>,
    guid: String,
    phase: Phase,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    model: M,
}

/// Relative tolerance of the communication-point check in fmi2DoStep.
pub const TIME_TOLERANCE: f64 = 1e-9;

impl<M: Model> Instance<M> {
    /// A fresh instance (fmi2Instantiate has already checked the arguments).
    pub fn new(logger: Logger) -> Self {
        let table = M::table();
        let guid = table.guid(M::IDENTIFIER);
        Self {
            logger,
            table,
            guid,
            phase: Phase::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            model: M::new(),
        }
    }

    /// The GUID of this model's modelDescription.xml.
    pub fn guid(&self) -> &str {
        &self.guid
    }

    /// Current phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// FMU time.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The variable table.
    pub fn table(&self) -> &Table<M::Role> {
        &self.table
    }

    /// Checks `f` may be called now; logs and refuses otherwise.
    pub fn enter(&self, f: Function) -> Result<(), fmi2Status> {
        if f.allowed_in(self.phase) {
            self.logger.trace(|| format!("{} in state {}", f.name(), self.phase.name()));
            Ok(())
        } else {
            Err(self.refuse(
                f,
                &format!("illegal call in state {} (allowed in: {})", self.phase.name(), describe(f.allowed())),
            ))
        }
    }

    /// Logs an error for a call that changed nothing.
    pub fn refuse(&self, f: Function, why: &str) -> fmi2Status {
        self.logger.error(&format!("{}: {why}", f.name()));
        ERROR
    }

    /// Logs an error and enters the Error state.
    pub fn fail(&mut self, f: Function, why: &str) -> fmi2Status {
        self.phase = Phase::Error;
        self.logger.error(&format!("{}: {why}", f.name()));
        ERROR
    }

    /// A panic inside a call: Fatal from now on.
    pub fn panicked(&mut self, f: Function, what: &str) -> fmi2Status {
        self.phase = Phase::Fatal;
        self.logger.fatal(&format!("{}: internal error ({what}); the instance can only be freed", f.name()));
        FATAL
    }

    fn discard(&self, f: Function, why: &str) -> fmi2Status {
        self.logger.warning(DISCARD, &format!("{}: {why}", f.name()));
        DISCARD
    }

    /// fmi2Reset: identical to a fresh instance.
    pub fn reset(&mut self) -> fmi2Status {
        self.model = M::new();
        self.phase = Phase::Instantiated;
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.logger.reset();
        self.logger.event("fmi2Reset: back to the state of a fresh instance");
        OK
    }

    /// fmi2SetupExperiment.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> fmi2Status {
        let f = Function::SetupExperiment;
        if !start.is_finite() {
            return self.refuse(f, &format!("invalid startTime = {start}: allowed a finite number"));
        }
        if let Some(s) = stop {
            if !(s.is_finite() && s >= start) {
                return self.refuse(f, &format!("invalid stopTime = {s}: allowed finite and >= startTime = {start}"));
            }
        }
        self.start_time = start;
        self.time = start;
        self.stop_time = stop;
        OK
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> fmi2Status {
        self.phase = Phase::InitializationMode;
        self.time = self.start_time;
        self.logger.event(&format!("entered initialization mode at t = {} s", self.start_time));
        OK
    }

    /// fmi2ExitInitializationMode: every parameter is validated here.
    pub fn exit_initialization_mode(&mut self) -> fmi2Status {
        match self.model.initialize(self.start_time) {
            Ok(()) => {
                self.phase = Phase::StepComplete;
                if self.logger.enabled(Category::Events) {
                    for line in self.model.initialization_report() {
                        self.logger.event(&format!("{}: {line}", Function::ExitInitializationMode.name()));
                    }
                }
                self.logger.event("initialization done; ready to step");
                OK
            }
            Err(e) => {
                self.fail(Function::ExitInitializationMode, &format!("{e}; fix the parameter and call fmi2Reset"))
            }
        }
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> fmi2Status {
        self.phase = Phase::Terminated;
        self.logger.event(&format!("terminated at t = {} s", self.time));
        OK
    }

    fn lookup(&self, f: Function, kind: Kind, vr: u32) -> Result<&Variable<M::Role>, fmi2Status> {
        self.table.get(kind, vr).ok_or_else(|| {
            self.refuse(f, &format!("unknown value reference {vr} for a {} variable of {}", kind.name(), M::IDENTIFIER))
        })
    }

    /// fmi2GetReal/Integer/Boolean: `write(i, value)` is called only when every value is known.
    pub fn get(&mut self, f: Function, kind: Kind, vrs: &[u32], mut write: impl FnMut(usize, Value)) -> fmi2Status {
        // Values are computed into a stack buffer first (an output may need the law, which can
        // fail) and written only when all succeeded; longer requests compute twice instead.
        const BUFFERED: usize = 32;
        let mut buffer = [Value::Real(0.0); BUFFERED];
        let buffered = vrs.len() <= BUFFERED;
        for pass in 0..if buffered { 1 } else { 2 } {
            for (i, &vr) in vrs.iter().enumerate() {
                let role = match self.lookup(f, kind, vr) {
                    Ok(v) => v.role,
                    Err(s) => return s,
                };
                match self.model.get(role, self.time) {
                    Ok(v) if buffered => buffer[i] = v,
                    Ok(v) if pass == 1 => write(i, v),
                    Ok(_) => {}
                    Err(e) => {
                        let name = &self.table.get(kind, vr).expect("looked up").name;
                        let why = format!("cannot compute {name} at t = {} s: {e}", self.time);
                        return match e {
                            ModelError::Step(_) => self.discard(f, &why),
                            ModelError::Config(_) => self.refuse(f, &why),
                        };
                    }
                }
            }
        }
        if buffered {
            for (i, v) in buffer.iter().take(vrs.len()).enumerate() {
                write(i, *v);
            }
        }
        OK
    }

    fn settable(&self, v: &Variable<M::Role>) -> bool {
        use Phase::*;
        match (v.causality, v.variability) {
            (Causality::Output, _) => false,
            (Causality::Input, _) | (Causality::Parameter, Variability::Tunable) => {
                matches!(self.phase, Instantiated | InitializationMode | StepComplete)
            }
            (Causality::Parameter, _) => matches!(self.phase, Instantiated | InitializationMode),
        }
    }

    /// fmi2SetReal/Integer/Boolean with `value(i)` the i-th value. Nothing is stored unless every
    /// value is accepted.
    pub fn set(&mut self, f: Function, kind: Kind, vrs: &[u32], value: impl Fn(usize) -> Value) -> fmi2Status {
        let mut any_parameter = false;
        for (i, &vr) in vrs.iter().enumerate() {
            let v = match self.lookup(f, kind, vr) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if !self.settable(v) {
                return self.refuse(
                    f,
                    &format!(
                        "{} ({}, {}) cannot be set in state {}",
                        v.name,
                        v.causality.name(),
                        v.variability.name(),
                        self.phase.name()
                    ),
                );
            }
            if let Value::Real(x) = value(i) {
                if !x.is_finite() {
                    let name = v.name.clone();
                    let old = self.model.get(v.role, self.time).map(|v| v.text()).unwrap_or_default();
                    return self.discard(
                        f,
                        &format!("invalid {name} = {x}: allowed a finite number; the stored value {old} is unchanged"),
                    );
                }
            }
            any_parameter |= v.causality == Causality::Parameter;
        }
        let running = self.phase == Phase::StepComplete;
        // Re-tuning during the run is validated as a whole; a refusal restores the old values.
        let backup = if running && any_parameter { Some(self.model.clone()) } else { None };
        for (i, &vr) in vrs.iter().enumerate() {
            let role = self.table.get(kind, vr).expect("checked").role;
            self.model.set(role, value(i));
        }
        if any_parameter {
            if let Some(old) = backup {
                if let Err(e) = self.model.retune() {
                    self.model = old;
                    return self.fail(f, &format!("{e}; the previous values are kept"));
                }
            } else {
                self.model.parameters_changed();
            }
        }
        OK
    }

    /// fmi2DoStep.
    pub fn do_step(&mut self, t: f64, h: f64) -> fmi2Status {
        let f = Function::DoStep;
        if !(h > 0.0 && h.is_finite()) {
            return self.refuse(f, &format!("invalid communicationStepSize = {h} s: allowed > 0 and finite"));
        }
        let tol = TIME_TOLERANCE * self.time.abs().max(1.0);
        let drift = (t - self.time).abs();
        if drift.is_nan() || drift > tol {
            return self.refuse(
                f,
                &format!(
                    "currentCommunicationPoint = {t} s does not match the FMU time {} s (allowed difference {tol} s)",
                    self.time
                ),
            );
        }
        if let Some(stop) = self.stop_time {
            if t + h > stop + TIME_TOLERANCE * stop.abs().max(1.0) {
                return self.refuse(f, &format!("a step to {} s passes stopTime = {stop} s", t + h));
            }
        }
        match self.model.do_step(self.time, h) {
            Ok(advisory) => {
                self.time = t + h;
                self.logger.trace(|| format!("stepped to t = {} s", self.time));
                if let Some(a) = advisory {
                    self.logger.advise(&format!("{}: advisory, the step succeeded (fmi2OK): {a}", f.name()));
                }
                OK
            }
            Err(ModelError::Step(e)) => {
                self.phase = Phase::StepFailed;
                self.discard(
                    f,
                    &format!(
                        "step from t = {} s refused: {e}; the state is unchanged (last successful time {} s)",
                        self.time, self.time
                    ),
                )
            }
            Err(e @ ModelError::Config(_)) => self.fail(f, &e.to_string()),
        }
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn last_successful_time(&self) -> f64 {
        self.time
    }

    /// fmi2GetFMUstate.
    pub fn snapshot(&self) -> Snapshot<M> {
        Snapshot::new(self.phase, self.time, self.start_time, self.stop_time, self.model.clone())
    }

    /// fmi2SetFMUstate.
    pub fn restore(&mut self, s: &Snapshot<M>) {
        self.phase = s.phase;
        self.time = s.time;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.model = s.model.clone();
        self.logger.event(&format!("FMU state restored: t = {} s, state {}", s.time, s.phase.name()));
    }
}
