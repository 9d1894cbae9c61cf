//! The sampled-data tracking controller every boundary wraps (docs/scenario.md, "The sampled
//! step: output and commit"; docs/control.md, "Initial state and the first sample"): the
//! controller itself ([`controller`]), its state between samples ([`state`]) and what it produces
//! at one sample ([`output`]).
pub mod controller;
pub mod output;
pub mod state;
