//! # strato-core
//!
//! The observer-based robust finite-time tracking controller of *Observer-Based Robust
//! Finite-Time Trajectory Tracking Control for a Stratospheric Satellite Subject to External
//! Disturbance and Actuator Saturation*, as corrected and completed in `docs/model.md`,
//! `docs/control.md` and `docs/scenario.md` (the equations as implemented). The modules are
//! layers (docs/ARCHITECTURE.md); each imports only the ones below it:
//!
//! * [`numerics`] (RK4, the step policy, the divergence guard) and [`error`] at the bottom,
//! * [`config`]: the controller's settings and the parameter tables every boundary reads,
//! * [`model`]: the 6-DOF airship (docs/model.md) in still air or in a wind field and a standard
//!   atmosphere, and the paper's disturbance,
//! * [`estimation`]: the paper's extended state observer and the discrete-time ESO of sampled
//!   controllers behind one interface,
//! * [`law`]: BNFTSMC with its anti-windup auxiliary system (eqs. 37-50), the BSMC baseline,
//!   saturation and switching,
//! * [`mod@reference`]: the paper's helix and the reference sources,
//! * [`control`]: the sampled-data [`TrackingController`] every boundary crate wraps,
//! * [`sensing`] and [`simulation`]: the sensors, the scenario, the closed loop and the
//!   [`Metrics`] (docs/scenario.md).
//!
//! `no_std` (with the default `std` feature off) and allocation-free in every step. All
//! transcendental math goes through `libm` so that native, FMU, C and wasm runs are bit-for-bit
//! equal. The crate knows nothing of FMI, C, JavaScript or files.
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![warn(missing_docs)]
// `!(x > 0.0)` rejects NaN along with the out-of-range values; `x <= 0.0` would let NaN through.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

// Only scenario deserialisation (owned keys) uses the heap; no step does.
extern crate alloc;

/// The integer code (FMU, C) and scenario name of each variant of a mode enum, written once:
/// `CODES` (the table the parameter schema lists), `code()`, `name()`, `from_code()`.
macro_rules! coded_enum {
    ($ty:ident, $what:literal, [$($variant:path => ($code:literal, $name:literal)),+ $(,)?]) => {
        impl $ty {
            #[doc = concat!("The integer code and name of ", $what, ", one per variant.")]
            pub const CODES: &'static [(i32, &'static str)] = &[$(($code, $name)),+];

            /// FMU/C integer code.
            pub fn code(self) -> i32 {
                match self {
                    $($variant => $code),+
                }
            }
            /// From the FMU/C integer code.
            pub fn from_code(c: i32) -> Option<Self> {
                match c {
                    $($code => Some($variant),)+
                    _ => None,
                }
            }
            /// The name in scenario files (and serde).
            pub fn name(self) -> &'static str {
                match self {
                    $($variant => $name),+
                }
            }
        }
    };
}
pub(crate) use coded_enum;

pub mod config;
pub mod control;
pub mod error;
pub mod estimation;
pub mod law;
pub mod model;
pub mod numerics;
pub mod reference;
pub mod sensing;
pub mod simulation;

// The flat module paths of earlier releases (`strato_core::schema`, `crate::plant`, ...), kept so
// that code written against them compiles unchanged.
#[doc(hidden)]
pub use config::{controller as controller_config, schema};
#[doc(hidden)]
pub use control::controller;
#[doc(hidden)]
pub use estimation::{discrete_observer, eso as observer, kalman, sampled_observer};
#[doc(hidden)]
pub use law::{auxiliary, bnftsmc, bsmc, control_law, error_source, saturation, switching};
#[doc(hidden)]
pub use model::{atmosphere, disturbance, dynamics, kinematics, params, plant, turbulence, wind};
#[doc(hidden)]
pub use numerics::{guard, rk4, step_policy};
#[doc(hidden)]
pub use sensing::{noise, sensors};
#[doc(hidden)]
pub use simulation::{metrics, scenario};

/// Six-vector of f64: x1 = (zeta, gamma), x2, nu, u, ...
pub type Vector6 = nalgebra::Vector6<f64>;
/// 6x6 matrix of f64 (M, R, B).
pub type Matrix6 = nalgebra::Matrix6<f64>;
/// Three-vector of f64.
pub type Vector3 = nalgebra::Vector3<f64>;
/// 3x3 matrix of f64.
pub type Matrix3 = nalgebra::Matrix3<f64>;

pub use config::controller::{ControllerConfig, DisturbanceModel, Law};
pub use config::plant::{PlantConfig, INITIAL_NAMES};
pub use control::controller::TrackingController;
pub use control::output::ControlOutput;
pub use control::state::ControllerState;
pub use error::{ConfigError, StepError};
pub use estimation::discrete_observer::{DiscreteObserver, ObserverReport};
pub use estimation::sampled_observer::{Freshness, ObserverKind, SampledObserver, SamplingAdvice};
pub use law::control_law::ControlLaw;
pub use law::error_source::ErrorSource;
pub use law::saturation::Saturation;
pub use law::switching::Switching;
pub use model::atmosphere::Atmosphere;
pub use model::disturbance::Disturbance;
pub use model::dynamics::Airship;
pub use model::kinematics::Kinematics;
pub use model::params::{ModelParams, Preset};
pub use model::plant::{AirData, Plant, PlantState};
pub use model::wind::{Wind, WindConfig};
pub use reference::{Helix, Hold, Reference, ReferenceKind, ReferencePoint, ReferenceSource, Route, SampledReference};
pub use sensing::sensors::{AttitudeSensor, PositionSensor, Sensors};
pub use simulation::metrics::{Metrics, MetricsAccumulator};
pub use simulation::scenario::{InitialState, Measurement, Scenario};
pub use simulation::{Sample, Simulation};

/// The six channels of x1 (and of x2, D, e1), in order.
pub const AXES: [&str; 6] = ["x", "y", "z", "phi", "theta", "psi"];
/// The six channels of u: body-frame forces then torques.
pub const INPUTS: [&str; 6] = ["Fx", "Fy", "Fz", "Mx", "My", "Mz"];

/// Wraps an angle to [-pi, pi). Exactly the identity inside that interval, so wrapping never
/// perturbs a run whose angles never leave it (docs/control.md: yaw error wrapped).
#[inline]
pub fn wrap_angle(x: f64) -> f64 {
    use core::f64::consts::PI;
    if (-PI..PI).contains(&x) {
        x
    } else {
        let two_pi = 2.0 * PI;
        let w = x - two_pi * libm::floor((x + PI) / two_pi);
        // Rounding can land exactly on +pi; keep the half-open interval.
        if w >= PI {
            w - two_pi
        } else if w < -PI {
            w + two_pi
        } else {
            w
        }
    }
}

/// Every component finite.
#[inline]
pub(crate) fn all_finite(v: &Vector6) -> bool {
    v.iter().all(|x| x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;

    #[test]
    fn wrap_is_identity_inside_and_half_open() {
        // Identity inside [-pi, pi) is what makes wrapped and unwrapped runs agree.
        for x in [-PI, -1.0, 0.0, 1.0, PI - 1e-12] {
            assert_eq!(wrap_angle(x), x);
        }
        assert!((wrap_angle(PI) + PI).abs() < 1e-15);
        assert!((wrap_angle(3.0 * PI + 0.5) - (-PI + 0.5)).abs() < 1e-12);
        assert!((wrap_angle(-7.0) - (-7.0 + 2.0 * PI)).abs() < 1e-12);
    }
}
