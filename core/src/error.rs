//! Typed errors: a bad configuration names the field, the value and the allowed range; a step
//! that cannot be taken says why (non-finite input, singular attitude) and changes nothing.
use core::fmt;

/// A configuration value outside its allowed range (docs/model.md, docs/control.md constraints).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConfigError {
    /// Section of the scenario file the field sits in (`controller`, `model`, ...), when known.
    pub section: Option<&'static str>,
    /// Field name as it appears in the scenario file and the FMU variable table, e.g. `k2`.
    pub field: &'static str,
    /// Channel index (0-based) for vector-valued fields.
    pub index: Option<usize>,
    /// The offending value.
    pub value: f64,
    /// The allowed range, in words, e.g. `1 < k2 < 2`.
    pub allowed: &'static str,
}

impl ConfigError {
    /// An error for a scalar field.
    pub const fn new(field: &'static str, value: f64, allowed: &'static str) -> Self {
        Self { section: None, field, index: None, value, allowed }
    }
    /// An error for channel `index` (0-based) of a vector field.
    pub const fn at(field: &'static str, index: usize, value: f64, allowed: &'static str) -> Self {
        Self { section: None, field, index: Some(index), value, allowed }
    }
}

impl ConfigError {
    /// The same error, located in a section of the scenario file.
    pub const fn in_section(mut self, section: &'static str) -> Self {
        if self.section.is_none() {
            self.section = Some(section);
        }
        self
    }
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("invalid ")?;
        if let Some(s) = self.section {
            write!(f, "{s}.")?;
        }
        match self.index {
            Some(i) => write!(f, "{}[{}] = {}: allowed {}", self.field, i + 1, self.value, self.allowed),
            None => write!(f, "{} = {}: allowed {}", self.field, self.value, self.allowed),
        }
    }
}

/// Why a step was refused. The object that refused it is left exactly as it was.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepError {
    /// An input (time, measurement, reference, step) was NaN or infinite; `what` names it.
    NonFiniteInput {
        /// Which input.
        what: &'static str,
    },
    /// |theta| so close to 90 deg that R2 is singular (docs/model.md, Kinematics).
    SingularAttitude {
        /// The pitch angle that was refused \[rad\].
        theta: f64,
    },
    /// The step would have produced a non-finite state (e.g. a diverged run).
    NonFiniteState,
    /// The step left the physical bounds of docs/control.md ("Divergence guard"), or became
    /// non-finite, in one channel of one quantity.
    Diverged {
        /// Which quantity (`x2_hat`, `D_hat`, `u`, `plant nu`, ...).
        quantity: &'static str,
        /// The channel, 0-based (x, y, z, phi, theta, psi).
        channel: usize,
        /// Its value.
        value: f64,
        /// The bound it left (infinite where only finiteness is required).
        bound: f64,
    },
    /// `commit` without an output computed at the current sample.
    NoSample,
    /// A step size that is not strictly positive.
    InvalidStep {
        /// The refused step \[s\].
        dt: f64,
    },
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepError::NonFiniteInput { what } => write!(f, "non-finite input: {what}"),
            StepError::SingularAttitude { theta } => write!(
                f,
                "singular attitude: theta = {theta} rad is within {} rad of +-90 deg, where R2 is not invertible",
                crate::numerics::limits::SINGULAR_MARGIN
            ),
            StepError::NonFiniteState => write!(f, "the step produced a non-finite state (diverged)"),
            StepError::Diverged { quantity, channel, value, bound } => {
                let names = if quantity.starts_with('u') { crate::INPUTS } else { crate::AXES };
                let axis = names.get(*channel).copied().unwrap_or("?");
                if bound.is_finite() {
                    write!(f, "diverged: {quantity}[{}] ({axis}) = {value}, beyond the bound +-{bound}", channel + 1)
                } else {
                    write!(f, "diverged: {quantity}[{}] ({axis}) = {value} is not finite", channel + 1)
                }
            }
            StepError::NoSample => write!(f, "commit without an output at the current sample"),
            StepError::InvalidStep { dt } => write!(
                f,
                "invalid step {dt} s: allowed dt > 0, finite, and at most {} substeps of max_step",
                crate::numerics::limits::MAX_SUBSTEPS
            ),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for ConfigError {}
#[cfg(feature = "std")]
impl std::error::Error for StepError {}
