//! What the controller produced at one sample (docs/scenario.md, "Simulation semantics"): the
//! command before and after saturation, the errors, the sliding variable and the estimates the
//! law used. Every boundary reports these.
use crate::estimation::sampled_observer::Freshness;
use crate::reference::ReferencePoint;
use crate::Vector6;

/// What the controller produced at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControlOutput {
    /// Sample time t_k.
    pub t: f64,
    /// The measurement y_k it used.
    pub y: Vector6,
    /// sat(u_k): what reaches the actuators.
    pub u: Vector6,
    /// The unsaturated u_k.
    pub u_raw: Vector6,
    /// e1 = y - x1_d (yaw wrapped).
    pub e1: Vector6,
    /// e2_hat = x2_hat - x1_d_dot.
    pub e2_hat: Vector6,
    /// The sliding variable s.
    pub s: Vector6,
    /// The reference at t_k.
    pub reference: ReferencePoint,
    /// The velocity estimate the law used (after the discrete observer's correction).
    pub x2_hat: Vector6,
    /// The disturbance estimate the law used.
    pub d_hat: Vector6,
    /// The measurement was farther than [`crate::control::controller::REACQUIRE_DISTANCE`] from the estimate, and the
    /// controller restarted from it (boundaries log this).
    pub restarted: bool,
    /// Which groups of y were new measurements (a stale group's y was not used: the a-priori
    /// estimate stood in for it).
    pub fresh: Freshness,
}
