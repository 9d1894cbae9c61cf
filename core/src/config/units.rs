//! The units of the parameter tables ([`crate::config::schema`]), per channel (x, y, z, phi,
//! theta, psi), as the FMU and C comments print them (docs/control.md, "Defaults and allowed
//! ranges"): SI names, exponents as the FMU unit names write them.
/// Dimensionless.
pub const ONE: [&str; 6] = ["1"; 6];
/// A rate [1/s].
pub const PER_SECOND: [&str; 6] = ["1/s"; 6];
/// Velocities of x2.
pub const RATE: [&str; 6] = ["m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s"];
/// Accelerations of x2.
pub const ACCEL: [&str; 6] = ["m/s2", "m/s2", "m/s2", "rad/s2", "rad/s2", "rad/s2"];
/// Forces and torques of u.
pub const INPUT: [&str; 6] = ["N", "N", "N", "N.m", "N.m", "N.m"];
/// An observer bandwidth.
pub const BANDWIDTH: [&str; 6] = ["rad/s"; 6];
/// Times.
pub const SECOND: [&str; 6] = ["s"; 6];
/// Measurement noise std of y.
pub const NOISE: [&str; 6] = ["m", "m", "m", "rad", "rad", "rad"];
/// Units of q: m/s^2 per sqrt(s) and rad/s^2 per sqrt(s) (FMU unit names m/s2.5, rad/s2.5).
pub const DISTURBANCE_RATE: [&str; 6] = ["m/s2.5", "m/s2.5", "m/s2.5", "rad/s2.5", "rad/s2.5", "rad/s2.5"];
/// Units of q_r: m/s^3 per sqrt(s) and rad/s^3 per sqrt(s) (m/s3.5, rad/s3.5).
pub const DISTURBANCE_RATE_CHANGE: [&str; 6] = ["m/s3.5", "m/s3.5", "m/s3.5", "rad/s3.5", "rad/s3.5", "rad/s3.5"];
