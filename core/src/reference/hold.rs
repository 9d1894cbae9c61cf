//! Station keeping (docs/scenario.md, "Reference: hold"): x1_d = (x_p, y_p, z_p, 0, 0, psi_h),
//! constant, so x1_d_dot = x1_d_ddot = 0. The heading is a number, or "into_wind": the nose into
//! the steady horizontal wind W at the point, psi_h = atan2(-W_east, -W_north), which minimises
//! the drag an airship holding station must overcome.
use super::{Reference, ReferencePoint};
use crate::error::ConfigError;
use crate::wind::WindConfig;
use crate::Vector6;
use serde::{Deserialize, Serialize};

/// Hold a point at a heading, level.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Hold {
    /// The point (north, east, down) \[m\] (NED: z = -altitude).
    pub point: [f64; 3],
    /// The heading psi_h \[rad\].
    pub heading: f64,
}

impl Default for Hold {
    /// At 20 km above the origin, nose north.
    fn default() -> Self {
        Self { point: [0.0, 0.0, -20_000.0], heading: 0.0 }
    }
}

impl Hold {
    /// A validated hold: every coordinate and the heading finite.
    pub fn new(point: [f64; 3], heading: f64) -> Result<Self, ConfigError> {
        let h = Self { point, heading };
        h.validate()?;
        Ok(h)
    }

    /// Every coordinate and the heading finite; the error names `point` (with its channel) or
    /// `heading`.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if let Some(i) = self.point.iter().position(|v| !v.is_finite()) {
            return Err(ConfigError::at("point", i, self.point[i], "a finite number (north, east, down) [m]"));
        }
        if !self.heading.is_finite() {
            return Err(ConfigError::new("heading", self.heading, "a finite number [rad] or \"into_wind\""));
        }
        Ok(())
    }
}

impl Reference for Hold {
    fn at(&self, _t: f64) -> ReferencePoint {
        let [x, y, z] = self.point;
        ReferencePoint { pos: Vector6::new(x, y, z, 0.0, 0.0, self.heading), ..ReferencePoint::default() }
    }
}

/// The heading of a hold as a scenario gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HeadingSetting {
    /// A fixed heading \[rad\].
    Angle(f64),
    /// Nose into the steady horizontal wind at the point.
    IntoWind,
}

impl Default for HeadingSetting {
    fn default() -> Self {
        HeadingSetting::Angle(0.0)
    }
}

impl HeadingSetting {
    /// The scenario spelling of [`HeadingSetting::IntoWind`].
    pub const INTO_WIND: &'static str = "into_wind";

    /// The heading \[rad\] at `point` in `wind`: the angle, or atan2(-W_east, -W_north) of the
    /// steady wind W = mean + profile(altitude) there (turbulence and gusts are not steady).
    /// "into_wind" without a horizontal steady wind at the point is refused (there is no
    /// direction to face).
    pub fn resolve(self, point: [f64; 3], wind: &WindConfig) -> Result<f64, ConfigError> {
        match self {
            HeadingSetting::Angle(a) => Ok(a),
            HeadingSetting::IntoWind => {
                let (profile, _) = wind.profile.at(-point[2]);
                let (n, e) = (wind.mean[0] + profile[0], wind.mean[1] + profile[1]);
                if !(n.is_finite() && e.is_finite()) || (n == 0.0 && e == 0.0) {
                    return Err(ConfigError::new(
                        "heading",
                        libm::hypot(n, e),
                        "\"into_wind\" only with a horizontal mean wind at the point; else a number [rad]",
                    ));
                }
                Ok(libm::atan2(-e, -n))
            }
        }
    }
}

impl Serialize for HeadingSetting {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            HeadingSetting::Angle(a) => s.serialize_f64(*a),
            HeadingSetting::IntoWind => s.serialize_str(Self::INTO_WIND),
        }
    }
}

impl<'de> Deserialize<'de> for HeadingSetting {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = HeadingSetting;
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str("a heading in rad or the string \"into_wind\"")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<HeadingSetting, E> {
                Ok(HeadingSetting::Angle(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<HeadingSetting, E> {
                Ok(HeadingSetting::Angle(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<HeadingSetting, E> {
                Ok(HeadingSetting::Angle(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<HeadingSetting, E> {
                if v == HeadingSetting::INTO_WIND {
                    Ok(HeadingSetting::IntoWind)
                } else {
                    Err(E::invalid_value(serde::de::Unexpected::Str(v), &self))
                }
            }
        }
        d.deserialize_any(Visitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_hold_is_constant_and_level() {
        // Station keeping asks for no motion: zero derivatives, zero roll and pitch, at all t.
        let h = Hold::new([10.0, -20.0, -20_000.0], 0.3).unwrap();
        for t in [0.0, 1.0, 1e6] {
            let p = h.at(t);
            assert_eq!(p.pos, Vector6::new(10.0, -20.0, -20_000.0, 0.0, 0.0, 0.3));
            assert_eq!((p.vel, p.acc), (Vector6::zeros(), Vector6::zeros()));
        }
        assert_eq!(Hold::new([0.0, f64::NAN, 0.0], 0.0).unwrap_err().index, Some(1));
        assert_eq!(Hold::new([0.0; 3], f64::INFINITY).unwrap_err().field, "heading");
    }

    #[test]
    fn into_wind_faces_where_the_wind_comes_from() {
        // A wind blowing to the east (from the west) puts the nose west: psi = -pi/2.
        let wind = WindConfig { mean: [0.0, 10.0, 0.0], ..WindConfig::default() };
        let psi = HeadingSetting::IntoWind.resolve([0.0, 0.0, -20_000.0], &wind).unwrap();
        assert!((psi + core::f64::consts::FRAC_PI_2).abs() < 1e-15);
        // A wind blowing to the south (from the north): nose north, psi = 0.
        let wind = WindConfig { mean: [-5.0, 0.0, 1.0], ..WindConfig::default() };
        assert_eq!(HeadingSetting::IntoWind.resolve([0.0; 3], &wind).unwrap(), 0.0);
        // The profile counts: the qzw preset at 16 km blows east at 12 m/s.
        let wind = WindConfig { profile: crate::wind::Profile::qzw(), ..WindConfig::default() };
        let psi = HeadingSetting::IntoWind.resolve([0.0, 0.0, -16_000.0], &wind).unwrap();
        assert!((psi + core::f64::consts::FRAC_PI_2).abs() < 1e-15);
        // Still air (or a purely vertical wind) has no direction to face.
        let e =
            HeadingSetting::IntoWind.resolve([0.0; 3], &WindConfig { mean: [0.0, 0.0, 2.0], ..WindConfig::default() });
        assert_eq!(e.unwrap_err().field, "heading");
        assert_eq!(HeadingSetting::Angle(1.5).resolve([0.0; 3], &WindConfig::default()), Ok(1.5));
    }
}
