//! The air density the plant flies in (docs/model.md, "Atmosphere"): the model's constant `rho`
//! (the default, as the paper's model has it) or the US Standard Atmosphere 1976 density at the
//! airship's altitude. The controller's nominal model always keeps its constant `rho`; with
//! `isa` the difference is model mismatch.
use libm::{exp, pow};
use serde::{Deserialize, Serialize};

/// Which density the plant uses (scenario key `atmosphere`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Atmosphere {
    /// The model's `rho` everywhere (today's model).
    #[default]
    Constant,
    /// ISA 1976 density at the altitude -z; buoyancy scales with it (constant-volume envelope).
    Isa,
}

crate::coded_enum!(Atmosphere, "the atmosphere", [Atmosphere::Constant => (1, "constant"), Atmosphere::Isa => (2, "isa")]);

/// Earth radius of the 1976 standard's geopotential altitude [m].
const R0: f64 = 6_356_766.0;
/// g0 M0 / R* of the 1976 standard [K/m] (g0 = 9.80665, M0 = 0.0289644 kg/mol, R* = 8.31432).
const GMR: f64 = 9.80665 * 0.0289644 / 8.31432;
/// R* / M0 [J/(kg K)].
const R_AIR: f64 = 8.31432 / 0.0289644;
/// Layer bases (geopotential altitude [m], lapse rate [K/m]) up to 84.852 km geopotential.
const LAYERS: [(f64, f64); 7] = [
    (0.0, -0.0065),
    (11_000.0, 0.0),
    (20_000.0, 0.001),
    (32_000.0, 0.0028),
    (47_000.0, 0.0),
    (51_000.0, -0.0028),
    (71_000.0, -0.002),
];
/// Geometric altitudes the density is clamped to \[m\] (the 1976 tables run from -5 km to 86 km).
pub const ISA_RANGE: [f64; 2] = [-5_000.0, 86_000.0];

/// ISA 1976 density [kg/m^3] at geometric altitude `z_up` \[m\] (clamped to [`ISA_RANGE`]; NaN in,
/// the sea-level density out, so no step sees a NaN from here).
pub fn isa_density(z_up: f64) -> f64 {
    let z = if z_up.is_nan() { 0.0 } else { z_up.clamp(ISA_RANGE[0], ISA_RANGE[1]) };
    let h = R0 * z / (R0 + z);
    let (mut t_b, mut p_b) = (288.15, 101_325.0);
    let mut i = 0;
    // Walk up the layers to the one holding h, carrying base temperature and pressure.
    while i + 1 < LAYERS.len() && h >= LAYERS[i + 1].0 {
        let (hb, l) = LAYERS[i];
        let top = LAYERS[i + 1].0;
        let (t_top, p_top) = layer(t_b, p_b, l, top - hb);
        t_b = t_top;
        p_b = p_top;
        i += 1;
    }
    let (t, p) = layer(t_b, p_b, LAYERS[i].1, h - LAYERS[i].0);
    p / (R_AIR * t)
}

/// Temperature and pressure dh above a layer base (T_b, p_b) with lapse rate l.
fn layer(t_b: f64, p_b: f64, l: f64, dh: f64) -> (f64, f64) {
    if l == 0.0 {
        (t_b, p_b * exp(-GMR * dh / t_b))
    } else {
        let t = t_b + l * dh;
        (t, p_b * pow(t_b / t, GMR / l))
    }
}

impl Atmosphere {
    /// The plant's density over the model's `rho` at altitude `z_up` \[m\]: 1 for `constant`.
    /// Aerodynamic forces and buoyancy scale with it.
    pub fn density_ratio(self, rho: f64, z_up: f64) -> f64 {
        match self {
            Atmosphere::Constant => 1.0,
            Atmosphere::Isa => isa_density(z_up) / rho,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn densities_of_the_standard_table() {
        // US Standard Atmosphere 1976, Table I (geometric altitude): 0 m 1.2250, 11 km 3.6480e-1,
        // 20 km 8.8910e-2, 32 km 1.3555e-2 kg/m^3 (five printed digits).
        for (z, rho) in [(0.0, 1.2250), (11_000.0, 0.36480), (20_000.0, 0.088910), (32_000.0, 0.013555)] {
            let got = isa_density(z);
            assert!((got / rho - 1.0).abs() < 1e-4, "z = {z}: {got} against {rho}");
        }
        // The tropopause at 11 km geopotential: 216.65 K, 22632 Pa.
        let z11 = R0 * 11_000.0 / (R0 - 11_000.0);
        assert!((isa_density(z11) - 22_632.06 / (R_AIR * 216.65)).abs() < 1e-5);
    }

    #[test]
    fn density_is_continuous_monotone_and_clamped() {
        // Continuous across layer bases and falling with altitude; clamped outside the tables.
        let mut prev = isa_density(-5_000.0);
        for k in 1..=910 {
            let z = -5_000.0 + 100.0 * k as f64;
            let r = isa_density(z);
            assert!(r < prev && r > 0.0, "z = {z}");
            prev = r;
        }
        assert_eq!(isa_density(1e9), isa_density(ISA_RANGE[1]));
        assert_eq!(isa_density(f64::NAN), isa_density(0.0));
        assert_eq!(Atmosphere::Constant.density_ratio(0.1, 3000.0), 1.0);
    }
}
