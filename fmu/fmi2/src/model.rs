//! What the FMI layer needs from a model: its variable table, typed get/set by table role,
//! initialisation (where parameters are validated into core objects), one communication step,
//! and everything an FMU state holds of it as a typed struct for the codec. Implemented by the controller and the
//! airship; the FMI glue ([`crate::instance`]) knows nothing of control or dynamics.
use crate::codec::Codec;
use crate::variable::{Causality, Table, Value};
use strato_core::{ConfigError, StepError};

/// Why a model refused a call.
#[derive(Debug, Clone, PartialEq)]
pub enum ModelError {
    /// A parameter outside its allowed range (reported with ConfigError's Display).
    Config(ConfigError),
    /// A step or an output that cannot be computed (singular attitude, divergence).
    Step(StepError),
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ModelError::Config(e) => write!(f, "{e}"),
            ModelError::Step(e) => write!(f, "{e}"),
        }
    }
}

impl From<ConfigError> for ModelError {
    fn from(e: ConfigError) -> Self {
        ModelError::Config(e)
    }
}

impl From<StepError> for ModelError {
    fn from(e: StepError) -> Self {
        ModelError::Step(e)
    }
}

/// A model the FMI glue can drive. Clone is the in-memory FMU state (no heap inside).
pub trait Model: Clone + Send + Sized + 'static {
    /// The model quantity a table row stands for.
    type Role: Copy + Send + Sync + std::fmt::Debug + 'static;
    /// modelIdentifier (also the shared library's name).
    const IDENTIFIER: &'static str;
    /// One-line description for modelDescription.xml.
    const DESCRIPTION: &'static str;
    /// Preferred communication step (s) (DefaultExperiment).
    const STEP_SIZE: f64;
    /// Default stop time (s) (DefaultExperiment).
    const STOP_TIME: f64;

    /// The variable table; start values equal what [`Model::new`] reports.
    fn table() -> Table<Self::Role>;
    /// A fresh model with every variable at its start value.
    fn new() -> Self;
    /// Value of a variable at FMU time `time`; outputs may be computed here (lazily).
    fn get(&mut self, role: Self::Role, time: f64) -> Result<Value, ModelError>;
    /// Stores a (finite, well-typed) value. Validation happens in [`Model::initialize`] or
    /// [`Model::retune`]. Any cached output depending on it is invalidated.
    fn set(&mut self, role: Self::Role, value: Value);
    /// Parameters changed before the run: forget objects built from the old values.
    fn parameters_changed(&mut self);
    /// ExitInitializationMode: validates every parameter and builds the core objects.
    fn initialize(&mut self, start_time: f64) -> Result<(), ModelError>;
    /// What the model reports once initialised (logged with category logEvents and status
    /// fmi2OK, one message per line; computed only when that category is on).
    fn initialization_report(&self) -> Vec<String> {
        Vec::new()
    }
    /// A tunable parameter changed during the run: rebuild keeping the state, or refuse.
    fn retune(&mut self) -> Result<(), ModelError>;
    /// One communication step [t, t + h). Returns an advisory to log, if any (the step itself
    /// succeeded: logged with category logStatusWarning and status fmi2OK). A refused step
    /// leaves the model unchanged.
    fn do_step(&mut self, t: f64, h: f64) -> Result<Option<String>, ModelError>;
    /// Everything an FMU state holds of the model: the values set and the integrated state.
    type Saved: Codec;
    /// The saved form of this model.
    fn save(&self) -> Self::Saved;
    /// The model [`Model::save`] saved; `Err` names what cannot be restored.
    fn load(saved: Self::Saved) -> Result<Self, String>;
}

/// Which outputs depend directly on the inputs (`<ModelStructure><Outputs>`).
pub trait Feedthrough: Model {
    /// True when the output `role` is computed from the inputs at the same communication point
    /// (it then depends on every input); false when it is state.
    fn feeds_through(role: Self::Role) -> bool;

    /// Names of the inputs the output named `output` depends on at the same communication point.
    fn dependencies(output: &str) -> Vec<String> {
        let table = Self::table();
        match table.by_name(output) {
            Some(v) if Self::feeds_through(v.role) => {
                table.rows().iter().filter(|v| v.causality == Causality::Input).map(|v| v.name.clone()).collect()
            }
            _ => Vec::new(),
        }
    }
}
