//! The lumped disturbance D(t) in x2 coordinates (docs/scenario.md; paper eq. 60): the paper's, none,
//! or a user-given set of constants and sinusoids. The plant injects it as nu_dot += R^-1 D(t).
use crate::Vector6;
use libm::{sin, sincos};
use serde::{Deserialize, Serialize};

/// One channel of a user disturbance: offset + amplitude sin(omega t + phase).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Sinusoid {
    /// Constant part [m/s^2 or rad/s^2].
    pub offset: f64,
    /// Amplitude.
    pub amplitude: f64,
    /// Angular frequency [rad/s].
    pub omega: f64,
    /// Phase \[rad\].
    pub phase: f64,
}

/// A lumped acceleration disturbance, scaled by `scale`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Disturbance {
    /// No disturbance.
    None,
    /// Paper eq. 60, times `scale`, with its time argument times `frequency_scale`.
    Paper {
        /// Amplitude factor (1 = the paper).
        #[serde(default = "one")]
        scale: f64,
        /// Frequency factor (1 = the paper's 0.1 rad/s).
        #[serde(default = "one")]
        frequency_scale: f64,
    },
    /// Six user-given channels.
    Custom {
        /// One sinusoid per channel.
        channels: [Sinusoid; 6],
    },
}

fn one() -> f64 {
    1.0
}

impl Default for Disturbance {
    fn default() -> Self {
        Disturbance::Paper { scale: 1.0, frequency_scale: 1.0 }
    }
}

impl Disturbance {
    /// D(t).
    pub fn at(&self, t: f64) -> Vector6 {
        match *self {
            Disturbance::None => Vector6::zeros(),
            Disturbance::Paper { scale, frequency_scale } => {
                let a = 0.1 * frequency_scale * t;
                let (s, c) = sincos(a);
                Vector6::new(
                    0.1 + 0.05 * s,
                    0.1 + 0.05 * s,
                    0.1 + 0.05 * c,
                    1e-3 + 1e-3 * s,
                    -1e-3 + 1e-3 * c,
                    1e-3 + 1e-3 * s,
                ) * scale
            }
            Disturbance::Custom { channels } => Vector6::from_fn(|i, _| {
                let ch = channels[i];
                ch.offset + ch.amplitude * sin(ch.omega * t + ch.phase)
            }),
        }
    }

    /// Checks the parameters are finite.
    pub fn validate(&self) -> Result<(), crate::ConfigError> {
        self.validate_unlocated().map_err(|e| e.in_section("disturbance"))
    }

    fn validate_unlocated(&self) -> Result<(), crate::ConfigError> {
        use crate::ConfigError;
        match *self {
            Disturbance::None => Ok(()),
            Disturbance::Paper { scale, frequency_scale } => {
                if !scale.is_finite() {
                    return Err(ConfigError::new("scale", scale, "a finite number"));
                }
                if !frequency_scale.is_finite() {
                    return Err(ConfigError::new("frequency_scale", frequency_scale, "a finite number"));
                }
                Ok(())
            }
            Disturbance::Custom { channels } => {
                for (i, c) in channels.iter().enumerate() {
                    for v in [c.offset, c.amplitude, c.omega, c.phase] {
                        if !v.is_finite() {
                            return Err(ConfigError::at("channels", i, v, "finite offset, amplitude, omega and phase"));
                        }
                    }
                }
                Ok(())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_disturbance_at_zero() {
        // Eq. 60 at t = 0: sines vanish, cosines are one.
        let d = Disturbance::default().at(0.0);
        assert!((d - Vector6::new(0.1, 0.1, 0.15, 1e-3, 0.0, 1e-3)).abs().max() < 1e-15);
        assert_eq!(Disturbance::None.at(3.0), Vector6::zeros());
    }
}
