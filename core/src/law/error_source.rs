//! What the laws' tracking error e1 = x1 - x1_d is formed from (docs/control.md, "Why BNFTSMC
//! amplifies noise"): the measurement y, as the paper writes it (the default), or the observer's
//! corrected estimate x1_hat. With a noisy sensor, e1 from y puts the raw noise into phi1 and
//! phi2, where BNFTSMC's terminal term and r1 sig^k1(phi1) amplify it; the estimate is the same
//! position filtered by the observer's own (noise-aware) gains.
use serde::{Deserialize, Serialize};

/// The source of e1 (`controller.error_source`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ErrorSource {
    /// e1 = y - x1_d: the paper's law (code 1, default).
    #[default]
    Measurement,
    /// e1 = x1_hat - x1_d with the corrected estimate (code 2).
    Estimate,
}

crate::coded_enum!(
    ErrorSource,
    "a tracking-error source",
    [ErrorSource::Measurement => (1, "measurement"), ErrorSource::Estimate => (2, "estimate")]
);
