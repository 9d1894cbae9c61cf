//! The wind field of a scenario (the `[wind]` table; docs/model.md, "Wind"): a mean wind, an
//! optional altitude profile, Dryden turbulence and a 1-cosine discrete gust, all in NED (the
//! direction the air moves to). The total wind at the airship is
//! W(p, t) = mean + profile(-z) + turbulence(t) + gust(t); its rate along the flight path
//! dW/dt = d profile/dh * (-z_dot) + turbulence'(t) + gust'(t) enters the dynamics with it.
//! Every key is in [`crate::config::schema::WIND`]; the default is no wind.
use crate::error::ConfigError;
use crate::model::turbulence::{self, DrydenFilter, Turbulence};
use crate::Vector3;
use libm::{cos, sin};
use serde::{Deserialize, Serialize};

/// The most points of an altitude profile (a fixed-size table: scenarios stay `Copy`).
pub const MAX_PROFILE: usize = 16;

/// The quasi-zero-wind preset `profile = "qzw"`: (altitude \[m\], north, east [m/s]). An assumed
/// shape (docs/model.md, "Wind"): summer mid-latitude westerlies weakening above the tropopause
/// to a minimum near 20 km, easterlies above.
pub const QZW_PROFILE: [[f64; 3]; 7] = [
    [14_000.0, 0.0, 18.0],
    [16_000.0, 0.0, 12.0],
    [18_000.0, 0.0, 6.0],
    [20_000.0, 0.0, 1.0],
    [22_000.0, 0.0, -4.0],
    [24_000.0, 0.0, -9.0],
    [26_000.0, 0.0, -13.0],
];

/// An altitude profile: points (altitude \[m\], north, east [m/s]) with increasing altitude; the
/// wind is linear between them and constant beyond the ends. Empty: no profile.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Profile {
    points: [[f64; 3]; MAX_PROFILE],
    len: usize,
}

impl Profile {
    /// From a list of points (None when longer than [`MAX_PROFILE`]).
    pub fn from_slice(points: &[[f64; 3]]) -> Option<Self> {
        (points.len() <= MAX_PROFILE).then(|| {
            let mut p = Self::default();
            p.points[..points.len()].copy_from_slice(points);
            p.len = points.len();
            p
        })
    }
    /// The quasi-zero-wind preset.
    pub fn qzw() -> Self {
        Self::from_slice(&QZW_PROFILE).unwrap_or_default()
    }
    /// The points.
    pub fn as_slice(&self) -> &[[f64; 3]] {
        &self.points[..self.len]
    }
    /// Horizontal wind (north, east, 0) and its derivative with altitude at altitude h \[m\].
    pub fn at(&self, h: f64) -> (Vector3, Vector3) {
        let p = self.as_slice();
        let (Some(first), Some(last)) = (p.first(), p.last()) else {
            return (Vector3::zeros(), Vector3::zeros());
        };
        if !(h > first[0]) {
            return (Vector3::new(first[1], first[2], 0.0), Vector3::zeros());
        }
        for w in p.windows(2) {
            let (a, b) = (w[0], w[1]);
            if h <= b[0] {
                let d = b[0] - a[0];
                let f = (h - a[0]) / d;
                let slope = Vector3::new((b[1] - a[1]) / d, (b[2] - a[2]) / d, 0.0);
                return (Vector3::new(a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2]), 0.0), slope);
            }
        }
        (Vector3::new(last[1], last[2], 0.0), Vector3::zeros())
    }
}

impl Serialize for Profile {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.as_slice().serialize(s)
    }
}

impl<'de> Deserialize<'de> for Profile {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Form {
            Name(alloc::string::String),
            Points(alloc::vec::Vec<[f64; 3]>),
        }
        match Form::deserialize(d) {
            Ok(Form::Name(n)) if n == "qzw" => Ok(Profile::qzw()),
            Ok(Form::Name(n)) if n == "none" => Ok(Profile::default()),
            Ok(Form::Name(n)) => Err(serde::de::Error::custom(alloc::format!(
                "unknown profile `{n}`: allowed \"qzw\", \"none\" or a list of [altitude, north, east]"
            ))),
            Ok(Form::Points(v)) => Profile::from_slice(&v).ok_or_else(|| {
                serde::de::Error::custom(alloc::format!(
                    "{} profile points: at most {MAX_PROFILE} are allowed",
                    v.len()
                ))
            }),
            Err(_) => Err(serde::de::Error::custom("expected \"qzw\", \"none\" or a list of [altitude, north, east]")),
        }
    }
}

/// The `[wind]` table. Every key is optional; the default is still air.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WindConfig {
    /// Mean wind (north, east, down) [m/s]: where the air moves to.
    pub mean: [f64; 3],
    /// Altitude profile added to the mean: `"qzw"` or [[altitude, north, east], ...].
    #[serde(skip_serializing_if = "is_empty")]
    pub profile: Profile,
    /// Turbulence intensity by probability of exceedance (MIL-F-8785C high-altitude figure):
    /// 0 (off) or one of 2e-1, 1e-1, 1e-2 (light), 1e-3 (moderate), 1e-4, 1e-5 (severe), 1e-6.
    pub turbulence_probability: f64,
    /// Altitude the figure is read at \[m\].
    pub turbulence_altitude: f64,
    /// Explicit turbulence std sigma [m/s] of each component (instead of the probability); 0 = off.
    pub turbulence_sigma: f64,
    /// Scale length L of the three components \[m\] (MIL-F-8785C high altitude: 1750 ft).
    pub turbulence_length: f64,
    /// Airspeed V at which the frozen field is crossed [m/s]; 0 = the mean wind's speed.
    pub turbulence_airspeed: f64,
    /// Time step of the turbulence grid \[s\].
    pub turbulence_step: f64,
    /// Seed of the turbulence.
    pub seed: u64,
    /// Start of the 1-cosine gust \[s\].
    pub gust_start: f64,
    /// Its duration \[s\]; 0 = no gust.
    pub gust_duration: f64,
    /// Its peak wind (north, east, down) [m/s].
    pub gust_amplitude: [f64; 3],
}

fn is_empty(p: &Profile) -> bool {
    p.len == 0
}

impl Default for WindConfig {
    fn default() -> Self {
        Self {
            mean: [0.0; 3],
            profile: Profile::default(),
            turbulence_probability: 0.0,
            turbulence_altitude: 20_000.0,
            turbulence_sigma: 0.0,
            turbulence_length: turbulence::HIGH_ALTITUDE_LENGTH,
            turbulence_airspeed: 0.0,
            turbulence_step: 0.05,
            seed: 0,
            gust_start: 0.0,
            gust_duration: 0.0,
            gust_amplitude: [0.0; 3],
        }
    }
}

impl WindConfig {
    /// True for still air (the default): the plant then runs today's equations unchanged.
    pub fn is_calm(&self) -> bool {
        *self == Self::default()
    }

    /// The turbulence std [m/s] the table gives (0 = none).
    pub fn sigma(&self) -> f64 {
        if self.turbulence_sigma > 0.0 {
            self.turbulence_sigma
        } else {
            turbulence::exceedance_row(self.turbulence_probability)
                .map_or(0.0, |row| turbulence::exceedance_sigma(row, self.turbulence_altitude))
        }
    }

    /// The airspeed the turbulence is crossed at [m/s].
    pub fn airspeed(&self) -> f64 {
        if self.turbulence_airspeed > 0.0 {
            self.turbulence_airspeed
        } else {
            Vector3::from(self.mean).norm()
        }
    }
}

/// The 1-cosine gust: w = A (1 - cos(2 pi (t - t0) / d)) / 2 for t0 <= t <= t0 + d, else 0.
pub fn gust(amplitude: &Vector3, start: f64, duration: f64, t: f64) -> (Vector3, Vector3) {
    let s = t - start;
    if !(duration > 0.0 && s >= 0.0 && s <= duration) {
        return (Vector3::zeros(), Vector3::zeros());
    }
    let x = 2.0 * core::f64::consts::PI * s / duration;
    (amplitude * (0.5 * (1.0 - cos(x))), amplitude * (core::f64::consts::PI / duration * sin(x)))
}

/// A validated wind field, ready to be evaluated (the plant holds one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wind {
    config: WindConfig,
    mean: Vector3,
    gust: Vector3,
    turbulence: Option<Turbulence>,
    /// A uniform wind held from outside (a co-simulated weather model), added to the field.
    external: Vector3,
}

impl Wind {
    /// Still air.
    pub fn calm() -> Self {
        Self {
            config: WindConfig::default(),
            mean: Vector3::zeros(),
            gust: Vector3::zeros(),
            turbulence: None,
            external: Vector3::zeros(),
        }
    }

    /// Validates the table and builds its turbulence generator.
    pub fn new(config: &WindConfig) -> Result<Self, ConfigError> {
        config.validate()?;
        let sigma = config.sigma();
        let turbulence = (sigma > 0.0).then(|| {
            let filter = DrydenFilter::new(sigma, config.turbulence_length, config.airspeed(), config.turbulence_step);
            let heading = if config.mean[0] != 0.0 || config.mean[1] != 0.0 {
                libm::atan2(config.mean[1], config.mean[0])
            } else {
                0.0
            };
            Turbulence::new(filter, heading, config.seed)
        });
        Ok(Self {
            config: *config,
            mean: Vector3::from(config.mean),
            gust: Vector3::from(config.gust_amplitude),
            turbulence,
            external: Vector3::zeros(),
        })
    }

    /// The table it was built from.
    pub fn config(&self) -> &WindConfig {
        &self.config
    }
    /// True for still air (no field and no external wind).
    pub fn is_calm(&self) -> bool {
        self.config.is_calm() && self.external == Vector3::zeros()
    }

    /// Holds the uniform external wind `w` (NED) [m/s] until the next call. A held value has no
    /// rate: a co-simulation that changes it between steps applies a step in the wind, whose
    /// impulse on the added mass is not modelled (docs/model.md, "Wind").
    pub fn set_external(&mut self, w: Vector3) {
        self.external = w;
    }
    /// The held external wind.
    pub fn external(&self) -> Vector3 {
        self.external
    }
    /// The turbulence generator, if any.
    pub fn turbulence(&self) -> Option<&Turbulence> {
        self.turbulence.as_ref()
    }

    /// Moves the turbulence cache to t (changes no result; keeps a step's cost independent of t).
    pub fn sync(&mut self, t: f64) {
        if let Some(tb) = self.turbulence.as_mut() {
            tb.sync(t);
        }
    }

    /// The wind W (NED) [m/s] at position p (NED) and time t, and its rate along the flight path
    /// dW/dt [m/s^2] for the earth-frame velocity p_dot.
    pub fn at(&self, t: f64, p: &Vector3, p_dot: &Vector3) -> (Vector3, Vector3) {
        let (prof, slope) = self.config.profile.at(-p[2]);
        let (g, g_dot) = gust(&self.gust, self.config.gust_start, self.config.gust_duration, t);
        let (tb, tb_dot) = self.turbulence.as_ref().map_or((Vector3::zeros(), Vector3::zeros()), |tb| tb.at(t));
        (self.mean + self.external + prof + g + tb, slope * (-p_dot[2]) + g_dot + tb_dot)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gust_is_one_minus_cosine() {
        // Zero outside [t0, t0 + d], the amplitude at mid-gust, half of it at a quarter, and a
        // derivative that is the shape's slope (central difference).
        let a = Vector3::new(2.0, -1.0, 0.5);
        let (t0, d) = (10.0, 4.0);
        assert_eq!(gust(&a, t0, d, 9.999).0, Vector3::zeros());
        assert_eq!(gust(&a, t0, d, 14.001).0, Vector3::zeros());
        assert!((gust(&a, t0, d, 12.0).0 - a).norm() < 1e-15);
        assert!((gust(&a, t0, d, 11.0).0 - a * 0.5).norm() < 1e-15);
        assert!(gust(&a, t0, d, t0).0.norm() < 1e-15 && gust(&a, t0, d, t0 + d).0.norm() < 1e-15);
        for t in [10.3, 11.7, 13.2] {
            let h = 1e-6;
            let fd = (gust(&a, t0, d, t + h).0 - gust(&a, t0, d, t - h).0) / (2.0 * h);
            assert!((fd - gust(&a, t0, d, t).1).norm() < 1e-8, "t = {t}");
        }
    }

    #[test]
    fn the_profile_is_linear_between_points_and_held_beyond() {
        let p = Profile::qzw();
        let (w, s) = p.at(19_000.0);
        assert!((w[1] - 3.5).abs() < 1e-12 && (s[1] + 2.5e-3).abs() < 1e-15 && w[2] == 0.0);
        assert_eq!(p.at(30_000.0).0, Vector3::new(0.0, -13.0, 0.0));
        assert_eq!(p.at(30_000.0).1, Vector3::zeros());
        assert_eq!(Profile::default().at(20_000.0).0, Vector3::zeros());
    }

    #[test]
    fn bad_keys_are_refused_with_key_value_and_range() {
        let e = WindConfig { mean: [0.0, f64::NAN, 0.0], ..Default::default() }.validate().unwrap_err();
        assert_eq!((e.section, e.field, e.index), (Some("wind"), "mean", Some(1)));
        let e = WindConfig { turbulence_probability: 3e-3, ..Default::default() }.validate().unwrap_err();
        assert_eq!(e.field, "turbulence_probability");
        let e = WindConfig { turbulence_sigma: 1.0, ..Default::default() }.validate().unwrap_err();
        assert_eq!(e.field, "turbulence_airspeed", "turbulence without an airspeed");
        WindConfig { turbulence_sigma: 1.0, turbulence_airspeed: 5.0, ..Default::default() }.validate().unwrap();
        let e = WindConfig { gust_duration: -1.0, ..Default::default() }.validate().unwrap_err();
        assert_eq!(e.field, "gust_duration");
        let bad = Profile::from_slice(&[[20_000.0, 1.0, 0.0], [19_000.0, 0.0, 0.0]]).unwrap();
        let e = WindConfig { profile: bad, ..Default::default() }.validate().unwrap_err();
        assert_eq!((e.field, e.index), ("profile", Some(1)));
        let e = WindConfig {
            turbulence_sigma: 1.0,
            turbulence_probability: 1e-4,
            mean: [5.0, 0.0, 0.0],
            ..Default::default()
        }
        .validate()
        .unwrap_err();
        assert_eq!(e.field, "turbulence_sigma");
    }

    #[test]
    fn the_serde_form_takes_a_preset_or_points() {
        let c: WindConfig = serde_json::from_str(r#"{"mean": [1, 2, 0], "profile": "qzw"}"#).unwrap();
        assert_eq!(c.profile, Profile::qzw());
        let c: WindConfig = serde_json::from_str(r#"{"profile": [[0, 1, 2], [100, 3, 4]]}"#).unwrap();
        assert_eq!(c.profile.as_slice(), &[[0.0, 1.0, 2.0], [100.0, 3.0, 4.0]]);
        assert!(serde_json::from_str::<WindConfig>(r#"{"profile": "jet"}"#).is_err());
        assert!(serde_json::from_str::<WindConfig>(r#"{"speed": 3}"#).is_err());
        assert!(WindConfig::default().is_calm());
    }
}
