//! `strato_wind`: the wind field the airship flies in, the C mirror of the scenario's `[wind]`
//! table (core's `WindConfig`, docs/model.md "Wind": a mean wind, an altitude profile, Dryden
//! turbulence and a 1-cosine gust). Its fields are named as the keys of core's table
//! (`strato_core::schema::WIND`) and converted through it (`mirror`), each value refused with
//! its key, value and allowed range; the profile, a list in the scenario file, is a fixed array
//! with its count here.
use crate::mirror::{self, mirror};
use strato_core::wind::{Profile, MAX_PROFILE};
use strato_core::{schema, ConfigError, WindConfig};

/// Most altitude-profile points of a `strato_wind` (core's bound).
pub const STRATO_WIND_MAX_PROFILE: usize = 16;
const _: () = assert!(STRATO_WIND_MAX_PROFILE == MAX_PROFILE);

/// The wind field (docs/model.md, "Wind"), NED: north, east, down, where the air moves to. The
/// field comments are core's parameter table's words (`tests/schema_docs.rs` compares them). The
/// default (every field 0 but the turbulence's altitude, length and step) is still air, and a
/// plant in still air flies exactly the equations without wind.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct strato_wind {
    /// Mean wind, where the air moves to (north, east, down) [m/s]. Allowed: a finite number.
    /// Default: 0.
    pub mean: [f64; 3],
    /// Dryden intensity by probability of exceedance (MIL-F-8785C high-altitude figure); 0 = off
    /// [1]. Allowed: 0 or one of 2e-1, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6. Default: 0.
    pub turbulence_probability: f64,
    /// Altitude the exceedance figure is read at [m]. Allowed: a finite number. Default: 20000.
    pub turbulence_altitude: f64,
    /// Explicit Dryden std of each component (instead of the probability); 0 = off [m/s].
    /// Allowed: >= 0 and finite. Default: 0.
    pub turbulence_sigma: f64,
    /// Dryden scale length L of each component [m]. Allowed: > 0 and finite. Default: 533.4.
    pub turbulence_length: f64,
    /// Airspeed V the frozen field is crossed at; 0 = the mean wind's speed [m/s]. Allowed: >= 0
    /// and finite. Default: 0.
    pub turbulence_airspeed: f64,
    /// Time step of the turbulence grid [s]. Allowed: 0 < turbulence_step <= 10 s. Default: 0.05.
    pub turbulence_step: f64,
    /// Seed of the turbulence [1]. Allowed: a whole number 0 <= seed < 2^53. Default: 0.
    pub seed: u64,
    /// Start of the 1-cosine gust [s]. Allowed: a finite number. Default: 0.
    pub gust_start: f64,
    /// Duration of the 1-cosine gust; 0 = no gust [s]. Allowed: >= 0 and finite. Default: 0.
    pub gust_duration: f64,
    /// Peak wind of the gust (north, east, down) [m/s]. Allowed: a finite number. Default: 0.
    pub gust_amplitude: [f64; 3],
    /// The altitude profile added to the mean: `profile_points` points (altitude [m], north,
    /// east [m/s]), altitudes increasing, linear in between and held beyond the ends.
    pub profile: [[f64; 3]; STRATO_WIND_MAX_PROFILE],
    /// How many points of `profile` are used: 0 (no profile, the default) to
    /// STRATO_WIND_MAX_PROFILE.
    pub profile_points: u32,
}

mirror!(
    strato_wind,
    WindConfig,
    schema::WIND.iter(),
    [
        mean,
        turbulence_probability,
        turbulence_altitude,
        turbulence_sigma,
        turbulence_length,
        turbulence_airspeed,
        turbulence_step,
        seed,
        gust_start,
        gust_duration,
        gust_amplitude,
    ]
);

impl Default for strato_wind {
    fn default() -> Self {
        WindConfig::default().into()
    }
}

impl From<WindConfig> for strato_wind {
    fn from(w: WindConfig) -> Self {
        let mut out = Self {
            mean: [0.0; 3],
            turbulence_probability: 0.0,
            turbulence_altitude: 0.0,
            turbulence_sigma: 0.0,
            turbulence_length: 0.0,
            turbulence_airspeed: 0.0,
            turbulence_step: 0.0,
            seed: 0,
            gust_start: 0.0,
            gust_duration: 0.0,
            gust_amplitude: [0.0; 3],
            profile: [[0.0; 3]; STRATO_WIND_MAX_PROFILE],
            profile_points: 0,
        };
        mirror::export(&w, &mut out);
        let points = w.profile.as_slice();
        out.profile[..points.len()].copy_from_slice(points);
        out.profile_points = points.len() as u32;
        out
    }
}

impl strato_wind {
    /// Core's wind table, every value checked against core's table (the error is in section
    /// `wind` and names the key, its channel, the value and the range), then as a whole.
    pub(crate) fn to_core(self) -> Result<WindConfig, ConfigError> {
        let mut w = WindConfig::default();
        mirror::import_checked(&self, &mut w).map_err(|e| e.in_section("wind"))?;
        let n = self.profile_points as usize;
        let points = self.profile.get(..n).and_then(Profile::from_slice);
        w.profile = points.ok_or_else(|| {
            ConfigError::new("profile_points", n as f64, "0 <= profile_points <= 16 (STRATO_WIND_MAX_PROFILE)")
                .in_section("wind")
        })?;
        w.validate()?;
        Ok(w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversion_round_trips_every_field() {
        // Every key of core's [wind] table must survive C and back, or a C user would fly in
        // another wind than the one they set.
        crate::mirror::tests::round_trips::<strato_wind>(WindConfig::default());
        let w = WindConfig { profile: Profile::qzw(), ..Default::default() };
        assert_eq!(strato_wind::from(w).to_core().unwrap(), w);
        assert_eq!(strato_wind::default().to_core().unwrap(), WindConfig::default());
    }

    #[test]
    fn bad_values_name_their_key_in_section_wind() {
        // The seed is a whole number below 2^53 (exchanged as a real elsewhere): a larger one
        // must be refused, not silently replaced.
        type Spoil = fn(&mut strato_wind);
        let cases: [(Spoil, &str); 5] = [
            (|w| w.seed = 1 << 53, "invalid wind.seed = 9007199254740992: allowed a whole number 0 <= seed < 2^53"),
            (|w| w.mean[1] = f64::NAN, "invalid wind.mean[2] = NaN: allowed a finite number"),
            (|w| w.turbulence_probability = 0.5, "invalid wind.turbulence_probability = 0.5: allowed 0 or one of 2e-1, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6"),
            (|w| w.profile_points = 17, "invalid wind.profile_points = 17: allowed 0 <= profile_points <= 16 (STRATO_WIND_MAX_PROFILE)"),
            (|w| {
                w.profile_points = 2;
                w.profile[1][0] = w.profile[0][0];
            }, "invalid wind.profile[2] = 0: allowed altitudes increasing from point to point"),
        ];
        for (spoil, message) in cases {
            let mut w = strato_wind::default();
            spoil(&mut w);
            assert_eq!(w.to_core().unwrap_err().to_string(), message);
        }
    }
}
