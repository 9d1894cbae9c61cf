//! Which reference the controller FMU follows (`reference_source`; fmu/README.md): the code as
//! set resolved to a kind of core's `REFERENCE_SOURCE_CODES`, and the core reference it builds.
use strato_core::{ConfigError, ReferencePoint, ReferenceSource, SampledReference};

pub use strato_core::schema::REFERENCE_SOURCE_CODES;

/// The allowed values of `reference_source`, in words (the codes' names).
pub const REFERENCE_SOURCE_ALLOWED: &str = "1 (helix) or 2 (external)";

/// The reference kinds a `reference_source` code selects, in the order of core's codes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReferenceKind {
    /// The paper's helix (docs/scenario.md).
    Helix,
    /// The ref.* inputs, sample by sample.
    External,
}

impl ReferenceKind {
    /// The kind of a code; core's error for `reference_source` otherwise.
    pub fn from_code(code: i32) -> Result<Self, ConfigError> {
        match REFERENCE_SOURCE_CODES.iter().position(|c| c.0 == code) {
            Some(0) => Ok(ReferenceKind::Helix),
            Some(_) => Ok(ReferenceKind::External),
            None => Err(ConfigError::new("reference_source", code as f64, REFERENCE_SOURCE_ALLOWED)),
        }
    }

    /// Core's reference of this kind; `point` is the external reference as set.
    pub fn source(self, point: ReferencePoint) -> ReferenceSource {
        match self {
            ReferenceKind::Helix => ReferenceSource::default(),
            ReferenceKind::External => ReferenceSource::External(SampledReference { point }),
        }
    }
}
