//! The numerical building blocks every layer above shares (docs/scenario.md, "Substeps";
//! docs/model.md and docs/control.md, "Numerics"): the classical RK4 step over any state
//! ([`rk4`]), the step policy that cuts an interval into substeps of at most `max_step`
//! ([`step_policy`]), the divergence guard (docs/control.md, "Divergence guard"; [`guard`]) and
//! the limits at which a step is refused ([`limits`]).
pub mod guard;
pub mod limits;
pub mod rk4;
pub mod step_policy;
