//! The closed loop (docs/scenario.md): the scenario file's contents ([`scenario`]; "The paper's
//! scenario", "Scenario file keys and their ranges"), the native simulation in `continuous` and
//! `sampled` measurement ([`native`]; "Simulation semantics") and the tracking metrics
//! ([`metrics`]; "Metrics").
pub mod metrics;
pub mod native;
pub mod scenario;

pub use native::{Sample, Simulation, PLANT_VELOCITY_BOUNDS};
