//! # strato-fmi2
//!
//! The FMI 2.0 co-simulation glue both Strato FMUs share (fmu/README.md, "Crates"), in the shape
//! of modelica/Reference-FMUs: one folder per model (`fmu/controller`, `fmu/airship`: its
//! variables, its behaviour, its saved state) over this one crate, which knows nothing of control
//! or dynamics (that is `strato-core`, reached only through the models).
//!
//! One file each: the [`model`] trait a model implements; its [`variable`] table (with the
//! [`unit`](mod@unit)s, and the [`parameter_rows`] that turn core's parameter tables into rows) from which
//! modelDescription.xml, the documentation and every get/set derive; the [`instance`] that holds
//! the FMI semantics (the [`machine`] state table, time, validation, the [`logger`], the
//! [`snapshot`]s with their [`codec`]); the [`registry`] of live handles; the C entry points
//! ([`api`], panic-guarded); [`export_fmi2!`](crate::export_fmi2), which gives them their
//! standard names; and the FMI 2 C types written out ([`sys`]).
pub mod api;
pub mod codec;
pub mod export;
pub mod instance;
pub mod logger;
pub mod machine;
pub mod model;
pub mod parameter_rows;
pub mod registry;
pub mod snapshot;
pub mod sys;
pub mod unit;
pub mod variable;
