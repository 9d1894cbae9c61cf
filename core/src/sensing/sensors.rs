//! The simulated navigation sensors of a scenario (docs/scenario.md, "Sensors"): white noise per
//! group (position from a GNSS, attitude from an AHRS), each group's measurement rate (a new
//! measurement every n-th sample, held in between) and position outages. Presets carry the
//! accuracy classes of real receivers: what the truth is, not what the controller is told (its
//! `controller.measurement_noise` declares that).
use crate::error::ConfigError;
use crate::estimation::sampled_observer::Freshness;
use crate::Vector6;
use serde::{Deserialize, Serialize};

/// Position sensor classes (std per axis): `"rtk"` 0.02 m, `"sbas"` 0.4 m, `"gps"` 2.5 m.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PositionSensor {
    /// Carrier-phase RTK: 1 cm + 1 ppm of the baseline, which to an airship at 20 km is at least
    /// 20 km: 0.02 m per axis.
    Rtk,
    /// SBAS-corrected (WAAS/EGNOS) GNSS: 0.6-1.1 m horizontal 95 % in the FAA's WAAS reports,
    /// 0.4 m std per axis.
    Sbas,
    /// Standard positioning service GPS: <= 9 m horizontal 95 % by the SPS performance standard,
    /// about 4.9 m observed; 2.5 m std per axis.
    Gps,
}

impl PositionSensor {
    /// The std per axis \[m\].
    pub fn std(self) -> [f64; 3] {
        match self {
            PositionSensor::Rtk => [0.02; 3],
            PositionSensor::Sbas => [0.4; 3],
            PositionSensor::Gps => [2.5; 3],
        }
    }
}

/// Attitude sensor classes: `"ahrs"`, an MTi-300-class AHRS datasheet's 0.2 deg roll and pitch
/// and 1 deg heading RMS.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AttitudeSensor {
    /// 0.0035, 0.0035, 0.017 rad.
    Ahrs,
}

impl AttitudeSensor {
    /// The std per axis (roll, pitch, heading) \[rad\].
    pub fn std(self) -> [f64; 3] {
        match self {
            AttitudeSensor::Ahrs => [0.0035, 0.0035, 0.017],
        }
    }
}

/// The most position outages a scenario lists (a fixed-size table: scenarios stay `Copy` and
/// the loop allocation-free).
pub const MAX_OUTAGES: usize = 8;

/// Position outages: intervals [t0, t1) in which the GNSS gives no new measurement.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Outages {
    spans: [[f64; 2]; MAX_OUTAGES],
    len: usize,
}

impl Outages {
    /// From a list of [t0, t1] (at most [`MAX_OUTAGES`]; None when longer).
    pub fn from_slice(spans: &[[f64; 2]]) -> Option<Self> {
        (spans.len() <= MAX_OUTAGES).then(|| {
            let mut o = Self::default();
            o.spans[..spans.len()].copy_from_slice(spans);
            o.len = spans.len();
            o
        })
    }
    /// The outages.
    pub fn as_slice(&self) -> &[[f64; 2]] {
        &self.spans[..self.len]
    }
    /// True when t lies in an outage.
    pub fn contains(&self, t: f64) -> bool {
        self.as_slice().iter().any(|[t0, t1]| t >= *t0 && t < *t1)
    }
}

impl Serialize for Outages {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.as_slice().serialize(s)
    }
}

impl<'de> Deserialize<'de> for Outages {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = alloc::vec::Vec::<[f64; 2]>::deserialize(d)?;
        Outages::from_slice(&v).ok_or_else(|| {
            serde::de::Error::custom(alloc::format!("{} outages: at most {MAX_OUTAGES} are allowed", v.len()))
        })
    }
}

/// The `[sensors]` table. Every key is optional; the default is no sensor noise (the `[noise]`
/// table's std then applies, as before) and a new measurement of both groups at every sample.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Sensors {
    /// Position sensor class, setting `position_std`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position: Option<PositionSensor>,
    /// Attitude sensor class, setting `attitude_std`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attitude: Option<AttitudeSensor>,
    /// White-noise std of x, y, z \[m\]; overrides the class; one number sets all three.
    #[serde(skip_serializing_if = "Option::is_none", deserialize_with = "one_or_three")]
    pub position_std: Option<[f64; 3]>,
    /// White-noise std of phi, theta, psi \[rad\]; overrides the class; one number sets all three.
    #[serde(skip_serializing_if = "Option::is_none", deserialize_with = "one_or_three")]
    pub attitude_std: Option<[f64; 3]>,
    /// Position measurement rate \[Hz\]; 0 = every sample. Must divide the sample rate.
    pub position_rate: f64,
    /// Attitude measurement rate \[Hz\]; 0 = every sample. Must divide the sample rate.
    pub attitude_rate: f64,
    /// Position outages [[t0, t1], ...] \[s\]: no new position measurement for t0 <= t < t1.
    pub outages: Outages,
}

fn one_or_three<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<[f64; 3]>, D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum OneOrThree {
        One(f64),
        Three([f64; 3]),
    }
    match OneOrThree::deserialize(d) {
        Ok(OneOrThree::One(x)) => Ok(Some([x; 3])),
        Ok(OneOrThree::Three(v)) => Ok(Some(v)),
        Err(_) => Err(serde::de::Error::custom("expected a number or an array of three numbers")),
    }
}

/// The allowed range of a sensor rate, in words.
const RATE_ALLOWED: &str = "0 (every sample) or a rate > 0 Hz at most the sample rate 1/dt whose period is a whole \
                            number of samples";

impl Sensors {
    /// True when the table declares any noise.
    pub fn has_noise(&self) -> bool {
        self.position.is_some() || self.attitude.is_some() || self.position_std.is_some() || self.attitude_std.is_some()
    }

    /// The white-noise std per channel of y [m, rad]: the explicit std, else the class, else 0.
    pub fn std(&self) -> [f64; 6] {
        let p = self.position_std.or(self.position.map(PositionSensor::std)).unwrap_or([0.0; 3]);
        let a = self.attitude_std.or(self.attitude.map(AttitudeSensor::std)).unwrap_or([0.0; 3]);
        [p[0], p[1], p[2], a[0], a[1], a[2]]
    }

    /// Samples per measurement of a group at rate `rate` under sample time dt (1 for rate 0).
    fn period(rate: f64, dt: f64) -> Option<u64> {
        if rate == 0.0 {
            return Some(1);
        }
        if !(rate > 0.0 && rate.is_finite()) {
            return None;
        }
        let n = 1.0 / (rate * dt);
        let whole = libm::round(n);
        (whole >= 1.0 && (n - whole).abs() <= 1e-9 * whole).then_some(whole as u64)
    }

    /// Checks the table against the sample time dt; the error names the key, value and range.
    pub fn validate(&self, dt: f64) -> Result<(), ConfigError> {
        let at = |key, i, v, allowed| Err(ConfigError::at(key, i, v, allowed).in_section("sensors"));
        for (key, std) in [("position_std", self.position_std), ("attitude_std", self.attitude_std)] {
            for (i, &s) in std.iter().flatten().enumerate() {
                if !(s >= 0.0 && s.is_finite()) {
                    return at(key, i, s, ">= 0 and finite");
                }
            }
        }
        for (key, rate) in [("position_rate", self.position_rate), ("attitude_rate", self.attitude_rate)] {
            if Self::period(rate, dt).is_none() {
                return Err(ConfigError::new(key, rate, RATE_ALLOWED).in_section("sensors"));
            }
        }
        for (i, [t0, t1]) in self.outages.as_slice().iter().enumerate() {
            if !(t0.is_finite() && *t0 >= 0.0) {
                return at("outages", i, *t0, "t0 >= 0 s and finite");
            }
            if !(t1.is_finite() && t1 >= t0) {
                return at("outages", i, *t1, "t1 >= t0 and finite");
            }
        }
        Ok(())
    }

    /// The freshness at sample k (time t) under sample time dt, of a validated table.
    pub fn fresh_at(&self, k: u64, t: f64, dt: f64) -> Freshness {
        let due = |rate| match Self::period(rate, dt) {
            Some(n) => k % n == 0,
            None => true,
        };
        Freshness { position: due(self.position_rate) && !self.outages.contains(t), attitude: due(self.attitude_rate) }
    }

    /// True when every group is fresh at every sample (no rate, no outage).
    pub fn always_fresh(&self) -> bool {
        self.position_rate == 0.0 && self.attitude_rate == 0.0 && self.outages.as_slice().is_empty()
    }

    /// What sample k (time t, sample time dt) hands the controller, of a validated table: y, the
    /// new measurement `measured` where its group is fresh and the group's last measurement
    /// `held` where not (the first sample is a full measurement), and the freshness. The native
    /// simulation and the CLI's FMU master both sample through this.
    pub fn sample(&self, k: u64, t: f64, dt: f64, measured: &Vector6, held: &Vector6) -> (Vector6, Freshness) {
        let fresh = if self.always_fresh() { Freshness::ALL } else { self.fresh_at(k, t, dt) };
        let y = if fresh == Freshness::ALL || k == 0 {
            *measured
        } else {
            Vector6::from_fn(|i, _| if fresh.channel(i) { measured[i] } else { held[i] })
        };
        (y, fresh)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_and_explicit_std() {
        let s = Sensors {
            position: Some(PositionSensor::Sbas),
            attitude: Some(AttitudeSensor::Ahrs),
            ..Default::default()
        };
        assert_eq!(s.std(), [0.4, 0.4, 0.4, 0.0035, 0.0035, 0.017]);
        let s = Sensors { position_std: Some([1.0; 3]), ..s };
        assert_eq!(s.std()[0], 1.0, "an explicit std overrides the class");
        assert_eq!(Sensors::default().std(), [0.0; 6]);
    }

    #[test]
    fn rates_must_divide_the_sample_rate() {
        // A 10 Hz GNSS under a 100 Hz loop: every tenth sample. 30 Hz does not divide 100 Hz, and
        // 200 Hz is faster than the loop samples.
        let s = Sensors { position_rate: 10.0, ..Default::default() };
        s.validate(0.01).unwrap();
        let fresh: std::vec::Vec<bool> = (0..21).map(|k| s.fresh_at(k, k as f64 * 0.01, 0.01).position).collect();
        assert_eq!(fresh.iter().filter(|f| **f).count(), 3);
        assert!(fresh[0] && fresh[10] && fresh[20] && !fresh[5]);
        for bad in [30.0, 200.0, -1.0, f64::NAN] {
            let e = Sensors { position_rate: bad, ..Default::default() }.validate(0.01).unwrap_err();
            assert_eq!((e.section, e.field), (Some("sensors"), "position_rate"));
        }
    }

    #[test]
    fn outages_stop_position_only() {
        let s = Sensors { outages: Outages::from_slice(&[[1.0, 2.0]]).unwrap(), ..Default::default() };
        s.validate(0.01).unwrap();
        assert!(!s.fresh_at(150, 1.5, 0.01).position && s.fresh_at(150, 1.5, 0.01).attitude);
        assert!(s.fresh_at(200, 2.0, 0.01).position, "t1 is the first fresh sample again");
        let e = Sensors { outages: Outages::from_slice(&[[2.0, 1.0]]).unwrap(), ..Default::default() }
            .validate(0.01)
            .unwrap_err();
        assert_eq!((e.field, e.index, e.value), ("outages", Some(0), 1.0));
        assert!(Outages::from_slice(&[[0.0, 1.0]; MAX_OUTAGES + 1]).is_none());
    }

    #[test]
    fn a_negative_std_is_refused() {
        let e = Sensors { attitude_std: Some([0.0, -1.0, 0.0]), ..Default::default() }.validate(0.01).unwrap_err();
        assert_eq!((e.field, e.index), ("attitude_std", Some(1)));
    }
}
