//! Physical parameters of the airship and the presets `strato80` and `haa230` (docs/model.md,
//! "Parameter presets"). Names are those of the FMU variable table and the scenario file.
use serde::{Deserialize, Serialize};

/// Lamb's added-mass factors of a fineness-4 prolate spheroid (docs/model.md, S).
pub const LAMB_K1: f64 = 0.0815572500879464;
/// Lamb's transverse factor k2.
pub const LAMB_K2: f64 = 0.8597605823405812;
/// Lamb's rotational factor k'.
pub const LAMB_K_PRIME: f64 = 0.6079379800606804;
/// Air density at 20 km, US Standard Atmosphere 1976 [kg/m^3].
pub const RHO_20KM: f64 = 0.08891;
/// Gravity [m/s^2].
pub const G: f64 = 9.81;

const PER_DEG: f64 = 180.0 / core::f64::consts::PI;

/// Named parameter sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Preset {
    /// The paper-scale 80 m airship (default).
    #[default]
    Strato80,
    /// A large high-altitude airship: the saturation stress case.
    Haa230,
}

impl Preset {
    /// Parameters of this preset.
    pub fn params(self) -> ModelParams {
        match self {
            Preset::Strato80 => ModelParams::strato80(),
            Preset::Haa230 => ModelParams::haa230(),
        }
    }
    /// Parses `strato80` / `haa230`.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "strato80" => Some(Preset::Strato80),
            "haa230" => Some(Preset::Haa230),
            _ => None,
        }
    }
    /// The preset's name.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Strato80 => "strato80",
            Preset::Haa230 => "haa230",
        }
    }
}

/// Physical parameters (SI units). Every one can be replaced by the user; in a scenario file a
/// missing key keeps its `strato80` value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelParams {
    /// Mass \[kg\].
    pub m: f64,
    /// Added mass along x \[kg\].
    pub a11: f64,
    /// Added mass along y \[kg\].
    pub a22: f64,
    /// Added mass along z \[kg\].
    pub a33: f64,
    /// Roll inertia incl. added inertia [kg m^2].
    #[serde(rename = "Jx")]
    pub jx: f64,
    /// Pitch inertia [kg m^2].
    #[serde(rename = "Jy")]
    pub jy: f64,
    /// Yaw inertia [kg m^2].
    #[serde(rename = "Jz")]
    pub jz: f64,
    /// Product of inertia [kg m^2].
    #[serde(rename = "Jxz")]
    pub jxz: f64,
    /// Centre of gravity, x \[m\].
    pub x_g: f64,
    /// Centre of gravity, y \[m\].
    pub y_g: f64,
    /// Centre of gravity, z (positive below the centre of volume) \[m\].
    pub z_g: f64,
    /// Air density [kg/m^3].
    pub rho: f64,
    /// Gravity [m/s^2].
    pub g: f64,
    /// Envelope volume [m^3].
    pub vol: f64,
    /// Buoyancy B \[N\].
    pub buoyancy: f64,
    /// Zero-lift drag coefficient.
    #[serde(rename = "CD0")]
    pub cd0: f64,
    /// Side-force slope [1/rad].
    #[serde(rename = "CYbeta")]
    pub cy_beta: f64,
    /// Lift slope [1/rad].
    #[serde(rename = "CLalpha")]
    pub cl_alpha: f64,
    /// Roll damping [1/rad].
    #[serde(rename = "Clp")]
    pub clp: f64,
    /// Pitch damping [1/rad].
    #[serde(rename = "Cmq")]
    pub cmq: f64,
    /// Yaw damping [1/rad].
    #[serde(rename = "Cnr")]
    pub cnr: f64,
}

impl Default for ModelParams {
    fn default() -> Self {
        Self::strato80()
    }
}

impl ModelParams {
    /// The paper-scale airship: an 80 m x 20 m prolate spheroid at neutral buoyancy (docs/model.md).
    pub fn strato80() -> Self {
        let (a, b) = (40.0, 10.0);
        let vol = 4.0 / 3.0 * core::f64::consts::PI * a * b * b;
        let m = RHO_20KM * vol;
        Self {
            m,
            a11: LAMB_K1 * m,
            a22: LAMB_K2 * m,
            a33: LAMB_K2 * m,
            jx: 2.0 * m * b * b / 5.0,
            jy: m * (a * a + b * b) / 5.0 * (1.0 + LAMB_K_PRIME),
            jz: m * (a * a + b * b) / 5.0 * (1.0 + LAMB_K_PRIME),
            jxz: 0.0,
            x_g: 0.0,
            y_g: 0.0,
            z_g: 0.1 * 2.0 * b,
            rho: RHO_20KM,
            g: G,
            vol,
            buoyancy: m * G,
            ..Self::aero()
        }
    }

    /// The published large high-altitude airship (docs/model.md, S values).
    pub fn haa230() -> Self {
        let m = 23145.0;
        Self {
            m,
            a11: 1887.64,
            a22: 19899.16,
            a33: 19899.16,
            jx: 1.74e7,
            jy: 2.45264282e8,
            jz: 2.45264282e8,
            jxz: 1.92e6,
            x_g: 0.0,
            y_g: 0.0,
            z_g: 16.43,
            rho: RHO_20KM,
            g: G,
            vol: m / RHO_20KM,
            buoyancy: m * G,
            ..Self::aero()
        }
    }

    /// The DATCOM coefficients shared by both presets, converted from per degree.
    fn aero() -> Self {
        Self {
            m: 0.0,
            a11: 0.0,
            a22: 0.0,
            a33: 0.0,
            jx: 0.0,
            jy: 0.0,
            jz: 0.0,
            jxz: 0.0,
            x_g: 0.0,
            y_g: 0.0,
            z_g: 0.0,
            rho: 0.0,
            g: 0.0,
            vol: 0.0,
            buoyancy: 0.0,
            cd0: 0.030,
            cy_beta: -0.0109 * PER_DEG,
            cl_alpha: 0.034 / 3.0 * PER_DEG,
            clp: -0.002 * PER_DEG,
            cmq: -0.065 * PER_DEG,
            cnr: -0.065 * PER_DEG,
        }
    }

    /// Weight W = m g \[N\].
    pub fn weight(&self) -> f64 {
        self.m * self.g
    }

    /// `(name, value)` of every parameter, in the order of the FMU table.
    pub fn fields(&self) -> [(&'static str, f64); 21] {
        [
            ("m", self.m),
            ("a11", self.a11),
            ("a22", self.a22),
            ("a33", self.a33),
            ("Jx", self.jx),
            ("Jy", self.jy),
            ("Jz", self.jz),
            ("Jxz", self.jxz),
            ("x_g", self.x_g),
            ("y_g", self.y_g),
            ("z_g", self.z_g),
            ("rho", self.rho),
            ("g", self.g),
            ("vol", self.vol),
            ("buoyancy", self.buoyancy),
            ("CD0", self.cd0),
            ("CYbeta", self.cy_beta),
            ("CLalpha", self.cl_alpha),
            ("Clp", self.clp),
            ("Cmq", self.cmq),
            ("Cnr", self.cnr),
        ]
    }

    /// Mutable access by name (the FMU and C ABI set parameters one by one).
    pub fn field_mut(&mut self, name: &str) -> Option<&mut f64> {
        Some(match name {
            "m" => &mut self.m,
            "a11" => &mut self.a11,
            "a22" => &mut self.a22,
            "a33" => &mut self.a33,
            "Jx" => &mut self.jx,
            "Jy" => &mut self.jy,
            "Jz" => &mut self.jz,
            "Jxz" => &mut self.jxz,
            "x_g" => &mut self.x_g,
            "y_g" => &mut self.y_g,
            "z_g" => &mut self.z_g,
            "rho" => &mut self.rho,
            "g" => &mut self.g,
            "vol" => &mut self.vol,
            "buoyancy" => &mut self.buoyancy,
            "CD0" => &mut self.cd0,
            "CYbeta" => &mut self.cy_beta,
            "CLalpha" => &mut self.cl_alpha,
            "Clp" => &mut self.clp,
            "Cmq" => &mut self.cmq,
            "Cnr" => &mut self.cnr,
            _ => return None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strato80_matches_the_table_of_model_md() {
        // The derived values of docs/model.md, to the digits the table prints.
        let p = ModelParams::strato80();
        assert!((p.vol - 16755.16).abs() < 0.01);
        assert!((p.m - 1489.70).abs() < 0.01);
        assert!((p.a11 - 121.50).abs() < 0.01);
        assert!((p.a22 - 1280.79).abs() < 0.01);
        assert!((p.jx - 59588.0).abs() < 1.0);
        assert!((p.jy - 814418.0).abs() < 1.0);
        assert!((p.cy_beta + 0.62452).abs() < 1e-5);
        assert!((p.cl_alpha - 0.64935).abs() < 1e-5);
        assert!((p.clp + 0.11459).abs() < 1e-5);
        assert!((p.cmq + 3.72423).abs() < 1e-5);
        assert_eq!(p.buoyancy, p.weight());
        p.validate().unwrap();
        ModelParams::haa230().validate().unwrap();
    }

    #[test]
    fn validation_names_field_and_range() {
        let mut p = ModelParams::strato80();
        p.m = -1.0;
        let e = p.validate().unwrap_err();
        assert_eq!(e.field, "m");
        assert_eq!(e.value, -1.0);
        let mut p = ModelParams::strato80();
        p.jxz = 1e6;
        assert_eq!(p.validate().unwrap_err().field, "Jxz");
        let mut p = ModelParams::strato80();
        p.rho = f64::NAN;
        assert_eq!(p.validate().unwrap_err().field, "rho");
    }

    #[test]
    fn field_names_round_trip() {
        let mut p = ModelParams::haa230();
        for (name, v) in ModelParams::strato80().fields() {
            *p.field_mut(name).unwrap() = v;
        }
        assert_eq!(p, ModelParams::strato80());
    }
}
