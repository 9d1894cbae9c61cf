//! State estimation of a sampled controller (docs/control.md): what a sampled controller asks
//! of its observer ([`sampled_observer`]; "Observers of a sampled controller"), the paper's
//! third-order extended state observer ([`eso`]; "Extended state observer (the paper's)", paper
//! eqs. 16-19 corrected), the discrete-time ESO ([`discrete_observer`]; "Discrete-time ESO") and
//! the steady-state Kalman gains of a declared measurement noise ([`kalman`]; "Declared
//! measurement noise"), and the report the boundaries print ([`report`]).
pub mod discrete_observer;
pub mod eso;
pub mod kalman;
pub mod report;
pub mod sampled_observer;
