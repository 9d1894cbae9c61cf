//! Desired trajectories x1_d(t) with analytic first and second derivatives (docs/scenario.md,
//! "Reference"): the paper's helix (paper eqs. 61-62), station keeping ([`hold`]), a waypoint
//! route with smooth blends ([`route`]), a table read from a file and smoothed by a cubic spline
//! ([`table`]), and a reference sampled by the caller; [`source`] is the one list of these kinds
//! with their FMU/C codes and names.
//!
//! What each file holds:
//! * [`helix`]: [`Helix`], the paper's climbing helix, and its validation.
//! * [`hold`]: [`Hold`], a fixed point and heading; [`HeadingSetting`] (a number or `"into_wind"`).
//! * [`route`]: [`Route`], up to [`MAX_WAYPOINTS`] waypoints flown at a cruise speed, legs joined
//!   by quintic-smoothstep velocity blends.
//! * [`table`]: [`TableReference`], a piecewise cubic (pp form) over borrowed rows, and the row
//!   checks of a CSV table.
//! * [`config`]: [`ReferenceConfig`], the scenario file's `[reference]` table (`kind` and the
//!   keys of that kind).
//! * [`source`]: [`ReferenceSource`] (what a controller follows), [`ReferenceKind`] (the codes
//!   table), [`SampledReference`] (the caller's points).
//!
//! Every evaluation is allocation-free and finite for finite t.
use crate::Vector6;
use serde::{Deserialize, Serialize};

pub mod config;
pub mod helix;
pub mod hold;
pub mod route;
pub mod source;
pub mod table;

pub use config::ReferenceConfig;
pub use helix::Helix;
pub use hold::{HeadingSetting, Hold};
pub use route::{Route, MAX_WAYPOINTS};
pub use source::{ReferenceKind, ReferenceSource, SampledReference};
pub use table::{TableReference, TableRow};

/// x1_d, x1_d_dot and x1_d_ddot at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ReferencePoint {
    /// Desired (zeta, gamma).
    pub pos: Vector6,
    /// Its first time derivative.
    pub vel: Vector6,
    /// Its second time derivative.
    pub acc: Vector6,
}

impl ReferencePoint {
    /// Every component finite.
    pub fn is_finite(&self) -> bool {
        crate::all_finite(&self.pos) && crate::all_finite(&self.vel) && crate::all_finite(&self.acc)
    }

    /// The tracking error e1 = x1 - x1_d, yaw wrapped to [-pi, pi) (docs/control.md).
    pub fn error_of(&self, x1: &Vector6) -> Vector6 {
        let mut e1 = x1 - self.pos;
        e1[5] = crate::wrap_angle(e1[5]);
        e1
    }
}

/// A desired trajectory.
pub trait Reference {
    /// The reference at time t \[s\].
    fn at(&self, t: f64) -> ReferencePoint;
}
