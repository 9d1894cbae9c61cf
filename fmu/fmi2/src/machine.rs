//! The FMI 2.0 co-simulation state machine as a table: each state is a bit, each function has
//! the mask of states it may be called in (FMI 2.0.4, section 4.2.4; the layout follows
//! modelica/Reference-FMUs). An illegal call is refused with fmi2Error and a log naming the
//! function and the state, and changes nothing.

/// A state of the instance (one bit each).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum Phase {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated = 1 << 0,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode = 1 << 1,
    /// Ready for fmi2DoStep.
    StepComplete = 1 << 2,
    /// fmi2DoStep returned fmi2Discard.
    StepFailed = 1 << 3,
    /// After fmi2Terminate.
    Terminated = 1 << 4,
    /// A call returned fmi2Error: only diagnostics, fmi2SetFMUstate, fmi2Reset, fmi2FreeInstance.
    Error = 1 << 5,
    /// A call returned fmi2Fatal: only fmi2FreeInstance.
    Fatal = 1 << 6,
}

impl Phase {
    /// The state's name in logs.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Instantiated => "Instantiated",
            Phase::InitializationMode => "InitializationMode",
            Phase::StepComplete => "StepComplete",
            Phase::StepFailed => "StepFailed",
            Phase::Terminated => "Terminated",
            Phase::Error => "Error",
            Phase::Fatal => "Fatal",
        }
    }

    /// From its stored code (serialised FMU state).
    pub fn from_bits(bits: u32) -> Option<Self> {
        [
            Phase::Instantiated,
            Phase::InitializationMode,
            Phase::StepComplete,
            Phase::StepFailed,
            Phase::Terminated,
            Phase::Error,
            Phase::Fatal,
        ]
        .into_iter()
        .find(|p| *p as u32 == bits)
    }
}

const INST: u32 = Phase::Instantiated as u32;
const INIT: u32 = Phase::InitializationMode as u32;
const DONE: u32 = Phase::StepComplete as u32;
const FAIL: u32 = Phase::StepFailed as u32;
const TERM: u32 = Phase::Terminated as u32;
const ERR: u32 = Phase::Error as u32;
const FATAL: u32 = Phase::Fatal as u32;
/// Any state but Fatal.
const ALIVE: u32 = INST | INIT | DONE | FAIL | TERM | ERR;

/// Every FMI 2.0 co-simulation function that takes an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Function {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl Function {
    /// The C name.
    pub fn name(self) -> &'static str {
        use Function::*;
        match self {
            SetDebugLogging => "fmi2SetDebugLogging",
            FreeInstance => "fmi2FreeInstance",
            SetupExperiment => "fmi2SetupExperiment",
            EnterInitializationMode => "fmi2EnterInitializationMode",
            ExitInitializationMode => "fmi2ExitInitializationMode",
            Terminate => "fmi2Terminate",
            Reset => "fmi2Reset",
            GetReal => "fmi2GetReal",
            GetInteger => "fmi2GetInteger",
            GetBoolean => "fmi2GetBoolean",
            GetString => "fmi2GetString",
            SetReal => "fmi2SetReal",
            SetInteger => "fmi2SetInteger",
            SetBoolean => "fmi2SetBoolean",
            SetString => "fmi2SetString",
            GetFMUstate => "fmi2GetFMUstate",
            SetFMUstate => "fmi2SetFMUstate",
            FreeFMUstate => "fmi2FreeFMUstate",
            SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            SerializeFMUstate => "fmi2SerializeFMUstate",
            DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            DoStep => "fmi2DoStep",
            CancelStep => "fmi2CancelStep",
            GetStatus => "fmi2GetStatus",
            GetRealStatus => "fmi2GetRealStatus",
            GetIntegerStatus => "fmi2GetIntegerStatus",
            GetBooleanStatus => "fmi2GetBooleanStatus",
            GetStringStatus => "fmi2GetStringStatus",
        }
    }

    /// The states this function may be called in.
    pub fn allowed(self) -> u32 {
        use Function::*;
        match self {
            SetDebugLogging => ALIVE,
            FreeInstance => ALIVE | FATAL,
            SetupExperiment | EnterInitializationMode => INST,
            ExitInitializationMode => INIT,
            Terminate => DONE | FAIL,
            Reset => ALIVE,
            // Getters also serve diagnostics after an error (FMI 2.0: "always possible").
            GetReal | GetInteger | GetBoolean | GetString => INIT | DONE | FAIL | TERM | ERR,
            // Which variables may be set in which state is checked per variable (Instance::settable).
            SetReal | SetInteger | SetBoolean | SetString => INST | INIT | DONE,
            GetFMUstate | SerializedFMUstateSize | SerializeFMUstate | DeSerializeFMUstate | FreeFMUstate => ALIVE,
            SetFMUstate => ALIVE,
            GetDirectionalDerivative => INIT | DONE | FAIL | TERM | ERR,
            SetRealInputDerivatives => INST | INIT | DONE,
            GetRealOutputDerivatives => DONE | FAIL | TERM | ERR,
            DoStep => DONE,
            // Steps are synchronous: there is never a step in progress to cancel.
            CancelStep => 0,
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
                DONE | FAIL | TERM | ERR
            }
        }
    }

    /// Whether the function may be called in `phase`.
    pub fn allowed_in(self, phase: Phase) -> bool {
        self.allowed() & phase as u32 != 0
    }
}

/// Names of the states in a mask, for the log of an illegal call.
pub fn describe(mask: u32) -> String {
    let names: Vec<&str> =
        (0..7).filter_map(|b| Phase::from_bits(1 << b)).filter(|p| mask & *p as u32 != 0).map(Phase::name).collect();
    if names.is_empty() {
        "no state".into()
    } else {
        names.join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_call_sequence_of_a_run_is_legal_and_shortcuts_are_not() {
        // A normal run: instantiate, setup, enter, exit, steps, terminate, free.
        assert!(Function::SetupExperiment.allowed_in(Phase::Instantiated));
        assert!(Function::ExitInitializationMode.allowed_in(Phase::InitializationMode));
        assert!(Function::DoStep.allowed_in(Phase::StepComplete));
        assert!(Function::Terminate.allowed_in(Phase::StepComplete));
        // doStep before initialisation, after a failed step or an error is illegal.
        for p in [Phase::Instantiated, Phase::InitializationMode, Phase::StepFailed, Phase::Error, Phase::Terminated] {
            assert!(!Function::DoStep.allowed_in(p), "{}", p.name());
        }
        // After fmi2Error: reset and restore are the way out; after fmi2Fatal only free.
        assert!(Function::Reset.allowed_in(Phase::Error) && Function::SetFMUstate.allowed_in(Phase::Error));
        assert!(!Function::Reset.allowed_in(Phase::Fatal) && Function::FreeInstance.allowed_in(Phase::Fatal));
        assert_eq!(describe(Function::DoStep.allowed()), "StepComplete");
    }
}
