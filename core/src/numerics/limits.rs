//! The numerical limits at which core refuses a step, in one place at the bottom of the crate:
//! the attitude singularity margin of the kinematics (docs/model.md, "Kinematics") and the
//! substep cap of the RK4 step policy (docs/scenario.md, "Simulation semantics"). The checks
//! that apply them and the error messages that cite them both read these.

/// R2 is refused when |cos theta| is below this (theta within about 1 mrad of +-90 deg).
pub const SINGULAR_MARGIN: f64 = 1e-3;

/// The most RK4 substeps one sample may take: a longer interval is refused as an invalid step,
/// so that no call can run for minutes (1e6 substeps cost about a second).
pub const MAX_SUBSTEPS: u32 = 1_000_000;
