//! The plant setup as one validated value (docs/model.md, "The simulated airship"; docs/scenario.md,
//! "Initial state" and "plant_max_step"): the airship's parameters, its initial state x1(0) and
//! nu(0), the lumped disturbance and the longest RK4 substep. Its rows in [`PLANT`] are the one
//! check of the initial state (finite, theta away from +-90 deg, where R2 is singular) and of
//! max_step, with one message each; the initial-state names are [`INITIAL_NAMES`] (the CLI's FMU
//! master reads them).
use crate::config::schema::{Kind, Parameter, Variability};
use crate::error::ConfigError;
use crate::model::disturbance::Disturbance;
use crate::model::params::ModelParams;
use crate::model::plant::{Plant, PlantState};
use crate::numerics::limits::SINGULAR_MARGIN;
use crate::Vector6;

/// The names of the twelve initial-state values: x1(0) = (x, y, z, phi, theta, psi), then
/// nu(0) = (u, v, w, p, q, r). The airship FMU's parameters and the CLI's FMU master use them.
pub const INITIAL_NAMES: [&str; 12] = ["x0", "y0", "z0", "phi0", "theta0", "psi0", "u0", "v0", "w0", "p0", "q0", "r0"];

/// Everything a simulated airship starts from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantConfig {
    /// The airship's physical parameters (the plant's, which may differ from the controller's
    /// nominal model).
    pub model: ModelParams,
    /// x1(0) and nu(0).
    pub initial: PlantState,
    /// The lumped disturbance D(t).
    pub disturbance: Disturbance,
    /// Longest RK4 substep of the plant \[s\].
    pub max_step: f64,
}

impl Default for PlantConfig {
    /// The paper's scenario: strato80 at its initial state, the paper's disturbance, 1 ms substeps.
    fn default() -> Self {
        Self {
            model: ModelParams::strato80(),
            initial: PlantState {
                x1: Vector6::new(-40.0, 460.0, -19960.0, 0.0, 0.0, 0.0),
                nu: Vector6::new(4.5, 0.0, 0.0, 0.0, 0.0, 0.0),
            },
            disturbance: Disturbance::default(),
            max_step: 1e-3,
        }
    }
}

/// One real, fixed initial-state value of [`PlantConfig`]: channel `$i` of x1(0) or nu(0).
macro_rules! initial {
    ($key:literal, $part:ident, $i:literal, $unit:literal, $desc:literal, $allowed:literal, $check:expr) => {
        Parameter::<PlantConfig> {
            key: $key,
            channels: 1,
            units: [$unit; 6],
            description: $desc,
            allowed: $allowed,
            kind: Kind::Real,
            variability: Variability::Fixed,
            get: |c, _| c.initial.$part[$i],
            set: |c, _, v| c.initial.$part[$i] = v,
            check: $check,
        }
    };
}

fn finite(v: f64) -> bool {
    v.is_finite()
}

/// Pitch away from +-90 deg, where R2 is singular (the kinematics' own test).
fn regular_pitch(v: f64) -> bool {
    v.is_finite() && libm::cos(v).abs() >= SINGULAR_MARGIN
}

/// The rows of the plant setup: the twelve initial-state values (named as [`INITIAL_NAMES`]) and
/// max_step. The model parameters are [`crate::config::schema::MODEL`]'s rows, the disturbance
/// is checked by `Disturbance::validate`.
#[rustfmt::skip] // one entry per line: the line that defines the parameter
pub static PLANT: [Parameter<PlantConfig>; 13] = [
    initial!("x0", x1, 0, "m", "initial north position", "a finite number", |_, _, v| finite(v)),
    initial!("y0", x1, 1, "m", "initial east position", "a finite number", |_, _, v| finite(v)),
    initial!("z0", x1, 2, "m", "initial down position", "a finite number", |_, _, v| finite(v)),
    initial!("phi0", x1, 3, "rad", "initial roll", "a finite number", |_, _, v| finite(v)),
    initial!("theta0", x1, 4, "rad", "initial pitch", "finite, |theta0| away from +-90 deg (R2 singular)",
        |_, _, v| regular_pitch(v)),
    initial!("psi0", x1, 5, "rad", "initial yaw", "a finite number", |_, _, v| finite(v)),
    initial!("u0", nu, 0, "m/s", "initial surge velocity", "a finite number", |_, _, v| finite(v)),
    initial!("v0", nu, 1, "m/s", "initial sway velocity", "a finite number", |_, _, v| finite(v)),
    initial!("w0", nu, 2, "m/s", "initial heave velocity", "a finite number", |_, _, v| finite(v)),
    initial!("p0", nu, 3, "rad/s", "initial roll rate", "a finite number", |_, _, v| finite(v)),
    initial!("q0", nu, 4, "rad/s", "initial pitch rate", "a finite number", |_, _, v| finite(v)),
    initial!("r0", nu, 5, "rad/s", "initial yaw rate", "a finite number", |_, _, v| finite(v)),
    Parameter::<PlantConfig> {
        key: "max_step", channels: 1, units: ["s"; 6], description: "longest RK4 substep of the plant",
        allowed: "max_step > 0 and finite", kind: Kind::Real, variability: Variability::Fixed,
        get: |c, _| c.max_step, set: |c, _, v| c.max_step = v, check: |_, _, v| v > 0.0 && v.is_finite(),
    },
];

impl PlantConfig {
    /// The simulated airship of this setup (validated first), in still air at constant density.
    pub fn plant(&self) -> Result<Plant, ConfigError> {
        self.validate()?;
        Plant::new(self.model, self.disturbance)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rows_are_the_initial_names_then_max_step() {
        // The names are written once: the table's keys are INITIAL_NAMES in order.
        let keys: std::vec::Vec<&str> = PLANT.iter().map(|p| p.key).collect();
        assert_eq!(&keys[..12], &INITIAL_NAMES[..]);
        assert_eq!(keys[12], "max_step");
    }

    #[test]
    fn the_paper_setup_is_valid_and_builds_the_plant() {
        // The defaults are the paper's scenario, which the native simulation runs.
        let c = PlantConfig::default();
        c.validate().unwrap();
        assert!(c.plant().is_ok());
        assert_eq!(c.initial, crate::InitialState::default().state());
    }

    #[test]
    fn one_message_per_refusal() {
        // Each bad value is refused by its row: the error names the key, the value and the range,
        // the same sentence whichever boundary reports it.
        let bad = |f: fn(&mut PlantConfig)| {
            let mut c = PlantConfig::default();
            f(&mut c);
            c.validate().unwrap_err()
        };
        let e = bad(|c| c.initial.x1[4] = core::f64::consts::FRAC_PI_2);
        assert_eq!((e.field, e.index), ("theta0", None));
        assert_eq!(
            std::format!("{e}"),
            std::format!(
                "invalid theta0 = {}: allowed finite, |theta0| away from +-90 deg (R2 singular)",
                core::f64::consts::FRAC_PI_2
            )
        );
        assert_eq!(bad(|c| c.initial.nu[0] = f64::NAN).field, "u0");
        assert_eq!(bad(|c| c.initial.x1[4] = f64::INFINITY).field, "theta0");
        assert_eq!(bad(|c| c.max_step = 0.0).field, "max_step");
        assert_eq!(bad(|c| c.max_step = f64::INFINITY).field, "max_step");
        assert_eq!(bad(|c| c.model.m = -1.0).field, "m");
        // 0.1 mrad short of 90 deg is inside the kinematics' margin: the plant could not move.
        let near = bad(|c| c.initial.x1[4] = core::f64::consts::FRAC_PI_2 - 1e-4);
        assert_eq!(near.field, "theta0");
        assert!(PlantState { x1: Vector6::new(0.0, 0.0, 0.0, 0.0, near.value, 0.0), nu: Vector6::zeros() }
            .x2()
            .is_err());
    }
}
