//! What the navigation sensors deliver (docs/scenario.md, "Measurement noise" and "Sensors";
//! docs/control.md, "Multi-rate sensors and outages"): seeded white measurement noise
//! ([`noise`]) and the sensor classes, rates and outages that decide which groups of y are fresh
//! at a sample ([`sensors`]).
pub mod noise;
pub mod sensors;
