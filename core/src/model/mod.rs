//! The airship and its environment (docs/model.md): the parameters and presets ([`params`];
//! "Parameters", paper Table 1), the kinematics x1_dot = R nu ([`kinematics`]; "Kinematics",
//! paper eqs. 8-9), the dynamics M nu_dot = f + u + d and the control form
//! x2_dot = F + B u + D ([`dynamics`]; "Dynamics", "Control form", paper eqs. 10-15), the
//! simulated airship integrated by RK4 ([`plant`]; "The simulated airship"), the wind field
//! ([`wind`], [`turbulence`]; "Wind"), the standard atmosphere ([`atmosphere`]; "Atmosphere") and
//! the paper's lumped disturbance ([`disturbance`]; docs/scenario.md, "The disturbance").
pub mod atmosphere;
pub mod disturbance;
pub mod dynamics;
pub mod kinematics;
pub mod params;
pub mod plant;
pub mod turbulence;
pub mod wind;
