//! White Gaussian measurement noise on y, per channel, from a seeded SplitMix64 generator with
//! the Box-Muller transform through libm: the same seed gives the same noise on every target.
use crate::Vector6;
use serde::{Deserialize, Serialize};

/// Noise settings: standard deviation per channel of y [m, rad] and the seed.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MeasurementNoise {
    /// Standard deviation per channel (0 = noiseless).
    pub std: [f64; 6],
    /// Generator seed.
    pub seed: u64,
}

impl MeasurementNoise {
    /// True when every standard deviation is zero.
    pub fn is_zero(&self) -> bool {
        self.std.iter().all(|&s| s == 0.0)
    }
    /// Standard deviations must be finite and >= 0.
    pub fn validate(&self) -> Result<(), crate::ConfigError> {
        for (i, &s) in self.std.iter().enumerate() {
            if !(s >= 0.0 && s.is_finite()) {
                return Err(crate::ConfigError::at("std", i, s, ">= 0 and finite").in_section("noise"));
            }
        }
        Ok(())
    }
}

/// SplitMix64: tiny, fast, and statistically fine for simulation noise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in (0, 1].
    pub fn next_open01(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 1.0) * (1.0 / (1u64 << 53) as f64)
    }
    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    /// Standard normal (Box-Muller, one of the pair).
    pub fn next_normal(&mut self) -> f64 {
        let u1 = self.next_open01();
        let u2 = self.next_f64();
        libm::sqrt(-2.0 * libm::log(u1)) * libm::cos(2.0 * core::f64::consts::PI * u2)
    }
}

/// A running noise source.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseSource {
    settings: MeasurementNoise,
    rng: SplitMix64,
}

impl NoiseSource {
    /// A source at the start of its sequence.
    pub fn new(settings: MeasurementNoise) -> Self {
        Self { settings, rng: SplitMix64(settings.seed) }
    }
    /// True when it adds nothing.
    pub fn is_zero(&self) -> bool {
        self.settings.is_zero()
    }
    /// The next noise vector (zeros, drawing nothing, when noiseless).
    pub fn draw(&mut self) -> Vector6 {
        if self.is_zero() {
            return Vector6::zeros();
        }
        let mut n = Vector6::zeros();
        for i in 0..6 {
            n[i] = self.settings.std[i] * self.rng.next_normal();
        }
        n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_has_unit_variance() {
        // Law of large numbers: 200k draws give mean ~ 0 and variance ~ 1 within a few 1e-3.
        let mut r = SplitMix64(7);
        let n = 200_000;
        let (mut s, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let x = r.next_normal();
            s += x;
            s2 += x * x;
        }
        let mean = s / n as f64;
        assert!(mean.abs() < 0.01 && (s2 / n as f64 - 1.0).abs() < 0.02);
    }
}
