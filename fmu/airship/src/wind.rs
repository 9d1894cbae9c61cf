//! The airship FMU's wind (fmu/README.md, "Wind"; docs/model.md, "Wind"): the inputs `wind.north`,
//! `wind.east`, `wind.down` (a uniform wind in NED [m/s], where the air moves to, held over the
//! step and added to the airship's own field: core's `Plant::set_external_wind`), and that field's
//! parameters `wind.<key>` from core's wind table (`strato_core::schema::WIND`: mean, Dryden
//! turbulence, 1-cosine gust; the altitude profile, a list, is scenario-only), kept as set and
//! resolved into core's `WindConfig` at initialisation, each value checked by core's table and
//! refused with its FMU name, value and range.
use strato_core::schema::WIND;
use strato_core::{ConfigError, Vector3, WindConfig};

/// Number of wind-field values: the channels of every entry of core's table (a test checks it).
pub const WIND_CHANNELS: usize = 15;

/// The wind values of the airship FMU as set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindValues {
    /// The `wind.north`, `wind.east`, `wind.down` inputs [m/s].
    pub input: [f64; 3],
    /// The `wind.*` parameters, channel by channel in the order of core's table.
    pub field: [f64; WIND_CHANNELS],
}

strato_fmi2::codec_struct!(WindValues { input: [f64; 3], field: [f64; WIND_CHANNELS] });

impl Default for WindValues {
    /// No input, and the field at core's defaults (still air).
    fn default() -> Self {
        let defaults = WindConfig::default();
        let mut field = [0.0; WIND_CHANNELS];
        for (k, p) in WIND.iter().enumerate() {
            for i in 0..p.channels {
                field[slot(k, i)] = (p.get)(&defaults, i);
            }
        }
        Self { input: [0.0; 3], field }
    }
}

/// Where channel i of entry k of core's wind table sits in [`WindValues::field`].
pub fn slot(k: usize, i: usize) -> usize {
    WIND[..k].iter().map(|p| p.channels).sum::<usize>() + i
}

impl WindValues {
    /// The input as a vector.
    pub fn input(&self) -> Vector3 {
        Vector3::from(self.input)
    }

    /// The field as core's configuration: each value checked by core's table in its order (a
    /// check may depend on the values before it), the error naming the FMU variable
    /// (`wind.<key>`).
    pub fn config(&self) -> Result<WindConfig, ConfigError> {
        let mut c = WindConfig::default();
        for (k, p) in WIND.iter().enumerate() {
            for i in 0..p.channels {
                p.assign(&mut c, i, self.field[slot(k, i)]).map_err(|e| e.in_section("wind"))?;
            }
        }
        Ok(c)
    }

    /// Every value finite (what fmi2SetReal lets through; anything else is a corrupt state).
    pub fn is_finite(&self) -> bool {
        self.input.iter().chain(self.field.iter()).all(|v| v.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_values_follow_core_s_table() {
        // One slot per channel of core's table, the defaults core's, and a value out of range
        // refused with its FMU name.
        assert_eq!(WIND.iter().map(|p| p.channels).sum::<usize>(), WIND_CHANNELS);
        let w = WindValues::default();
        assert_eq!(w.config().unwrap(), WindConfig::default());
        let mut bad = w;
        let k = WIND.iter().position(|p| p.key == "turbulence_probability").unwrap();
        bad.field[slot(k, 0)] = 0.5;
        let e = bad.config().unwrap_err().to_string();
        assert!(e.starts_with("invalid wind.turbulence_probability = 0.5: allowed 0 or one of"), "{e}");
        let mean = WIND.iter().position(|p| p.key == "mean").unwrap();
        let mut m = w;
        m.field[slot(mean, 2)] = 0.5;
        assert_eq!(m.config().unwrap().mean, [0.0, 0.0, 0.5]);
    }
}
