//! Robustness campaigns: a campaign file declares a base scenario and distributions over plant
//! mismatch, disturbance, measurement noise, initial offsets, actuator limits, law, and either
//! measurement mode and sample time (drawn independently) or whole controller setups
//! (measurement, sample time and observer drawn together). Case i draws its values from its own
//! seed, so a case is reproducible alone (`strato simulate CAMPAIGN.toml --case SEED`) and
//! results do not depend on the thread count.
pub mod report;
pub mod run;

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use strato_core::noise::SplitMix64;
use strato_core::{Disturbance, Law, Measurement, ObserverKind, Scenario};

/// A declared distribution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "dist", rename_all = "lowercase", deny_unknown_fields)]
pub enum Distribution {
    /// Uniform on [low, high].
    Uniform {
        /// Lower bound.
        low: f64,
        /// Upper bound.
        high: f64,
    },
    /// Normal with mean and standard deviation.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        std: f64,
    },
}

impl Distribution {
    fn draw(&self, rng: &mut SplitMix64) -> f64 {
        match *self {
            Distribution::Uniform { low, high } => low + (high - low) * rng.next_f64(),
            Distribution::Normal { mean, std } => mean + std * rng.next_normal(),
        }
    }
    fn validate(&self, name: &str) -> Result<(), String> {
        match *self {
            Distribution::Uniform { low, high } if !(low.is_finite() && high.is_finite() && low <= high) => {
                Err(format!("invalid vary.{name}: uniform needs finite low <= high, got [{low}, {high}]"))
            }
            Distribution::Normal { mean, std } if !(mean.is_finite() && std >= 0.0 && std.is_finite()) => {
                Err(format!("invalid vary.{name}: normal needs a finite mean and std >= 0, got ({mean}, {std})"))
            }
            _ => Ok(()),
        }
    }
}

/// Pass criteria of a case.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Criteria {
    /// |zeta_e| must stay below this \[m\] ...
    pub max_position_error: f64,
    /// ... after this time \[s\].
    pub after: f64,
    /// A case whose |zeta_e| exceeds this \[m\] is stopped as diverged.
    pub divergence: f64,
}

impl Default for Criteria {
    fn default() -> Self {
        Self { max_position_error: 1.0, after: 60.0, divergence: 1e4 }
    }
}

/// How a case measures and samples: drawn as one, so a continuous analysis at 1 ms can sit beside
/// a digital controller at 100 Hz.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Setup {
    /// Measurement mode.
    pub measurement: Measurement,
    /// Sample time \[s\].
    pub dt: f64,
    /// Observer of a sampled setup (absent: the base scenario's `controller.observer`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub observer: Option<ObserverKind>,
}

impl Setup {
    /// "sampled 100 Hz, discrete observer" / "continuous 1 kHz (paper's ESO)", from CSV fields.
    pub fn label(measurement: &str, dt: f64, observer: &str) -> String {
        let rate = 1.0 / dt;
        let rate = if rate >= 1000.0 { format!("{} kHz", rate / 1000.0) } else { format!("{rate} Hz") };
        let observer = match observer {
            "eso" => "paper's ESO",
            "discrete" => "discrete observer",
            other => other,
        };
        match measurement {
            "continuous" => format!("continuous {rate} ({observer})"),
            _ => format!("sampled {rate}, {observer}"),
        }
    }
}

/// A campaign file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CampaignConfig {
    /// Number of cases.
    pub runs: u64,
    /// Campaign seed.
    pub seed: u64,
    /// Laws to draw from (uniformly).
    pub laws: Vec<Law>,
    /// Measurement modes to draw from (absent: continuous); not with `setups`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub measurements: Option<Vec<Measurement>>,
    /// Sample times to draw from \[s\] (absent: 1 ms); not with `setups`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dts: Option<Vec<f64>>,
    /// Controller setups to draw from (uniformly), instead of `measurements` and `dts`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub setups: Vec<Setup>,
    /// The base scenario every case perturbs.
    pub scenario: Scenario,
    /// Distributions by parameter name (see [`PARAMETERS`]).
    pub vary: BTreeMap<String, Distribution>,
    /// Pass criteria.
    pub criteria: Criteria,
    /// The objective of `strato tune` (cli/src/tune/objective.rs); a campaign checks and ignores it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub objective: Option<crate::tune::Objective>,
}

impl Default for CampaignConfig {
    fn default() -> Self {
        Self {
            runs: 100,
            seed: 1,
            laws: vec![Law::Bnftsmc],
            measurements: None,
            dts: None,
            setups: Vec::new(),
            scenario: Scenario { duration: 120.0, ..Scenario::default() },
            vary: BTreeMap::new(),
            criteria: Criteria::default(),
            objective: None,
        }
    }
}

/// Parameters a campaign can vary, with what they mean.
pub const PARAMETERS: &[(&str, &str)] = &[
    ("mismatch.<model key>", "relative plant mismatch of that parameter (plant = model (1 + value))"),
    ("disturbance.scale", "amplitude factor of the paper's D(t)"),
    ("disturbance.frequency_scale", "frequency factor of the paper's D(t)"),
    ("noise.x | noise.y | noise.z | noise.phi | noise.theta | noise.psi", "std of white noise on y [m, rad]"),
    ("offset.x ... offset.psi", "initial position [m] / attitude [rad] offset"),
    ("offset.u ... offset.r", "initial body velocity offset [m/s, rad/s]"),
    ("limits.scale", "actuator limit factor (1 = nominal)"),
    (
        "sensors.position_std | sensors.attitude_std",
        "white-noise std of the position [m] / attitude [rad] sensor, all three axes",
    ),
    (
        "sensors.position_scale | sensors.attitude_scale",
        "factor on the sensor's std (its class or explicit std): the true noise around a datasheet value",
    ),
    (
        "sensors.position_rate | sensors.attitude_rate",
        "measurement rate [Hz], rounded to the nearest rate whose period is a whole number of samples",
    ),
    ("sensors.outage_start | sensors.outage_duration", "one position outage: its start and length [s]"),
    (
        "controller.<real key> | controller.<key>.position | controller.<key>.attitude",
        "a controller setting of core's table (docs/control.md): every channel, or channels x-z / phi-psi",
    ),
    (
        "wind.<key> | wind.<key>.north | wind.<key>.east | wind.<key>.down",
        "a [wind] key of core's table (docs/model.md, e.g. turbulence_sigma, gust_start): every channel or one of \
         mean / gust_amplitude; wind.speed, wind.direction: the mean wind's horizontal speed [m/s] and the \
         direction it blows to [rad from north]",
    ),
];

const CHANNELS: [&str; 6] = ["x", "y", "z", "phi", "theta", "psi"];
const VEL: [&str; 6] = ["u", "v", "w", "p", "q", "r"];

/// One drawn case.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Index in the campaign.
    pub index: u64,
    /// Its seed (replay with `--case SEED`).
    pub seed: u64,
    /// Drawn values in the order of the config's `vary` keys.
    pub drawn: Vec<(String, f64)>,
    /// The scenario to run.
    pub scenario: Scenario,
}

/// Seed of case i: a SplitMix64 hash of (campaign seed, i), independent of scheduling.
pub fn case_seed(seed: u64, index: u64) -> u64 {
    let mut r = SplitMix64(seed ^ index.wrapping_mul(0xD1B5_4A32_D192_ED03));
    r.next_u64()
}

impl CampaignConfig {
    /// Measurement modes drawn when there are no `setups`.
    pub fn measurements(&self) -> Vec<Measurement> {
        self.measurements.clone().unwrap_or_else(|| vec![Measurement::Continuous])
    }

    /// Sample times drawn when there are no `setups`.
    pub fn dts(&self) -> Vec<f64> {
        self.dts.clone().unwrap_or_else(|| vec![1e-3])
    }

    /// `--observer` / `--omega-o`: the observer of every sampled case and the discrete observer's
    /// bandwidth. The setups keep their number, so every case draws the same values as before.
    pub fn override_controller(&mut self, observer: Option<ObserverKind>, omega_o: Option<[f64; 6]>) {
        if let Some(o) = observer {
            self.scenario.controller.observer = o;
            for s in self.setups.iter_mut().filter(|s| s.measurement == Measurement::Sampled) {
                s.observer = Some(o);
            }
        }
        if let Some(w) = omega_o {
            self.scenario.controller.omega_o = w;
        }
    }

    /// Checks the file: every key known, every distribution sensible, the base scenario valid.
    pub fn validate(&self) -> Result<(), String> {
        if self.laws.is_empty() {
            return Err("laws needs at least one entry".into());
        }
        if !self.setups.is_empty() && (self.measurements.is_some() || self.dts.is_some()) {
            return Err(
                "give either setups (measurement, dt and observer drawn together) or measurements and dts, not both"
                    .into(),
            );
        }
        if self.measurements().is_empty() || self.dts().is_empty() {
            return Err("measurements and dts each need at least one entry".into());
        }
        for (i, s) in self.setups.iter().enumerate() {
            if !(s.dt > 0.0 && s.dt <= 1.0) {
                return Err(format!("invalid setups[{}].dt = {}: allowed 0 < dt <= 1 s", i + 1, s.dt));
            }
            if s.measurement == Measurement::Continuous && s.observer == Some(ObserverKind::Discrete) {
                return Err(format!(
                    "invalid setups[{}].observer = \"discrete\" with measurement = \"continuous\": allowed \"eso\" or absent \
                     (continuous measurement integrates the paper's ESO; observer applies to sampled setups)",
                    i + 1
                ));
            }
        }
        let c = &self.criteria;
        if c.max_position_error != 1.0 && c.max_position_error != 0.1 {
            return Err(format!(
                "invalid criteria.max_position_error = {}: allowed 1.0 or 0.1 (m)",
                c.max_position_error
            ));
        }
        // Written so that NaN fails the checks.
        let after_ok = c.after >= 0.0 && c.after.is_finite();
        let divergence_ok = c.divergence > 0.0;
        if !after_ok || !divergence_ok {
            return Err(format!(
                "invalid criteria: after = {} (allowed >= 0 s), divergence = {} (allowed > 0 m)",
                c.after, c.divergence
            ));
        }
        for dt in self.dts() {
            if !(dt > 0.0 && dt <= 1.0) {
                return Err(format!("invalid dts entry {dt}: allowed 0 < dt <= 1 s"));
            }
        }
        for (name, d) in &self.vary {
            d.validate(name)?;
            apply(&mut self.scenario.clone(), name, 0.0)?;
        }
        if let Some(o) = &self.objective {
            o.validate()?;
        }
        self.scenario.validate().map_err(|e| e.to_string())
    }

    /// Draws case `index` (deterministic).
    pub fn case(&self, index: u64) -> Case {
        self.case_from_seed(index, case_seed(self.seed, index))
    }

    /// Draws the case of a seed.
    pub fn case_from_seed(&self, index: u64, seed: u64) -> Case {
        let mut rng = SplitMix64(seed);
        let mut s = self.scenario;
        let pick = |rng: &mut SplitMix64, n: usize| ((rng.next_f64() * n as f64) as usize).min(n - 1);
        s.controller.law = self.laws[pick(&mut rng, self.laws.len())];
        if self.setups.is_empty() {
            let (m, d) = (self.measurements(), self.dts());
            s.measurement = m[pick(&mut rng, m.len())];
            s.dt = d[pick(&mut rng, d.len())];
        } else {
            let setup = self.setups[pick(&mut rng, self.setups.len())];
            s.measurement = setup.measurement;
            s.dt = setup.dt;
            if let Some(o) = setup.observer {
                s.controller.observer = o;
            }
        }
        s.noise.seed = seed;
        let mut drawn = Vec::with_capacity(self.vary.len());
        for (name, d) in &self.vary {
            let v = d.draw(&mut rng);
            // Keys were checked by validate(); an unknown one cannot reach here.
            let _ = apply(&mut s, name, v);
            drawn.push((name.clone(), v));
        }
        Case { index, seed, drawn, scenario: s }
    }
}

/// A drawn `sensors.<key>`; None for an unknown key.
fn apply_sensors(s: &mut Scenario, key: &str, v: f64) -> Option<()> {
    let sensors = &mut s.sensors;
    let std = sensors.std();
    let (position, attitude) = ([std[0], std[1], std[2]], [std[3], std[4], std[5]]);
    match key {
        "position_std" => sensors.position_std = Some([v.abs(); 3]),
        "attitude_std" => sensors.attitude_std = Some([v.abs(); 3]),
        "position_scale" => sensors.position_std = Some(position.map(|x| x * v.abs())),
        "attitude_scale" => sensors.attitude_std = Some(attitude.map(|x| x * v.abs())),
        "position_rate" | "attitude_rate" => {
            // A drawn rate rarely divides the sample rate: take the nearest one that does.
            let n = (1.0 / (v.abs() * s.dt)).round().max(1.0);
            let rate = if v == 0.0 { 0.0 } else { 1.0 / (n * s.dt) };
            if key == "position_rate" {
                sensors.position_rate = rate;
            } else {
                sensors.attitude_rate = rate;
            }
        }
        "outage_start" | "outage_duration" => {
            let [mut t0, mut t1] = sensors.outages.as_slice().first().copied().unwrap_or([0.0, 0.0]);
            if key == "outage_start" {
                (t0, t1) = (v, v + (t1 - t0));
            } else {
                t1 = t0 + v.abs();
            }
            let mut spans = sensors.outages.as_slice().to_vec();
            match spans.first_mut() {
                Some(first) => *first = [t0, t1],
                None => spans.push([t0, t1]),
            }
            sensors.outages = strato_core::sensors::Outages::from_slice(&spans)?;
        }
        _ => return None,
    }
    Some(())
}

/// A drawn `controller.<key>[.position|.attitude]` of core's table (real settings only); None
/// for an unknown key. Out-of-range draws are refused by the case's validation, with the key.
fn apply_controller(s: &mut Scenario, key: &str, v: f64) -> Option<()> {
    let (name, channels) = match key.rsplit_once('.') {
        Some((n, "position")) => (n, 0..3),
        Some((n, "attitude")) => (n, 3..6),
        _ => (key, 0..6),
    };
    let p = strato_core::schema::controller_parameters()
        .find(|p| p.key == name && p.kind == strato_core::schema::Kind::Real)?;
    if p.channels == 1 && channels != (0..6) {
        return None;
    }
    for i in channels.filter(|i| *i < p.channels) {
        (p.set)(&mut s.controller, i, v);
    }
    Some(())
}

/// A drawn `wind.<key>[.north|.east|.down]` of core's \[wind\] table or `wind.speed` /
/// `wind.direction`; None for an unknown key. Out-of-range draws are refused by the case's
/// validation, with the key.
fn apply_wind(s: &mut Scenario, key: &str, v: f64) -> Option<()> {
    let (name, channel) = match key.rsplit_once('.') {
        Some((n, c)) => (n, Some(["north", "east", "down"].iter().position(|x| *x == c)?)),
        None => (key, None),
    };
    let p = strato_core::schema::find(&strato_core::schema::WIND, name)
        .or_else(|| strato_core::schema::find(&strato_core::schema::WIND_DERIVED, name))?;
    match channel {
        Some(i) if i < p.channels && p.channels > 1 => (p.set)(&mut s.wind, i, v),
        Some(_) => return None,
        None => (0..p.channels).for_each(|i| (p.set)(&mut s.wind, i, v)),
    }
    Some(())
}

/// Applies one drawn value to a scenario.
pub fn apply(s: &mut Scenario, name: &str, v: f64) -> Result<(), String> {
    let unknown = || {
        format!("unknown vary key `{name}`; allowed: {}", PARAMETERS.iter().map(|p| p.0).collect::<Vec<_>>().join(", "))
    };
    let (group, key) = name.split_once('.').ok_or_else(unknown)?;
    match group {
        "mismatch" => *s.mismatch.0.field_mut(key).ok_or_else(unknown)? = v,
        "disturbance" => {
            let (mut scale, mut freq) = match s.disturbance {
                Disturbance::Paper { scale, frequency_scale } => (scale, frequency_scale),
                _ => (1.0, 1.0),
            };
            match key {
                "scale" => scale = v,
                "frequency_scale" => freq = v,
                _ => return Err(unknown()),
            }
            s.disturbance = Disturbance::Paper { scale, frequency_scale: freq };
        }
        "noise" => {
            let i = CHANNELS.iter().position(|c| *c == key).ok_or_else(unknown)?;
            s.noise.std[i] = v.abs();
        }
        "offset" => {
            if let Some(i) = CHANNELS.iter().position(|c| *c == key) {
                if i < 3 {
                    s.initial.position[i] += v;
                } else {
                    s.initial.attitude[i - 3] += v;
                }
            } else if let Some(i) = VEL.iter().position(|c| *c == key) {
                if i < 3 {
                    s.initial.velocity[i] += v;
                } else {
                    s.initial.angular_velocity[i - 3] += v;
                }
            } else {
                return Err(unknown());
            }
        }
        "sensors" => apply_sensors(s, key, v).ok_or_else(unknown)?,
        "controller" => apply_controller(s, key, v).ok_or_else(unknown)?,
        "wind" => apply_wind(s, key, v).ok_or_else(unknown)?,
        "limits" if key == "scale" => {
            let sat = s.controller.saturation().scaled(v.abs());
            s.controller.u_max = sat.u_max;
            s.controller.u_min = sat.u_min;
        }
        _ => return Err(unknown()),
    }
    Ok(())
}

/// One case as a JSON line: what an external runner of its own needs to run it
/// exactly as the native campaign does, including the CSV columns it must write.
pub fn plan_line(cfg: &CampaignConfig, case: &Case) -> String {
    let s = &case.scenario;
    let drawn: serde_json::Map<String, serde_json::Value> =
        case.drawn.iter().map(|(k, v)| (k.clone(), serde_json::json!(v))).collect();
    serde_json::json!({
        "index": case.index,
        "seed": case.seed.to_string(),
        "law": s.controller.law.name(),
        "measurement": s.measurement.name(),
        "dt": s.dt,
        "observer": s.controller_config().observer.name(),
        "drawn": drawn,
        "plant": s.plant_params(),
        "nominal": s.model,
        "scenario": s,
        "columns": run::header(cfg),
        "criteria": cfg.criteria,
    })
    .to_string()
}

/// Parses and validates a campaign file.
pub fn load(path: &std::path::Path) -> Result<CampaignConfig, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let c: CampaignConfig = toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    c.validate().map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wind_keys_reach_the_scenario() {
        // Every [wind] key of core's table, per channel, and the derived speed and direction.
        let mut s = Scenario::default();
        apply(&mut s, "wind.speed", 5.0).unwrap();
        apply(&mut s, "wind.direction", std::f64::consts::FRAC_PI_2).unwrap();
        assert!(s.wind.mean[0].abs() < 1e-12 && (s.wind.mean[1] - 5.0).abs() < 1e-12);
        apply(&mut s, "wind.mean.down", 0.5).unwrap();
        apply(&mut s, "wind.turbulence_sigma", 1.2).unwrap();
        apply(&mut s, "wind.gust_amplitude", 2.0).unwrap();
        apply(&mut s, "wind.gust_duration", 10.0).unwrap();
        assert_eq!((s.wind.mean[2], s.wind.turbulence_sigma, s.wind.gust_amplitude), (0.5, 1.2, [2.0; 3]));
        s.validate().unwrap();
        assert!(apply(&mut s, "wind.gust_start.north", 1.0).is_err(), "a scalar has no channels");
        assert!(apply(&mut s, "wind.gusts", 1.0).is_err());
        apply(&mut s, "wind.turbulence_sigma", -1.0).unwrap();
        assert_eq!(s.validate().unwrap_err().field, "turbulence_sigma");
    }

    fn config() -> CampaignConfig {
        let mut c = CampaignConfig { runs: 10, ..CampaignConfig::default() };
        c.vary.insert("mismatch.m".into(), Distribution::Uniform { low: -0.1, high: 0.1 });
        c.vary.insert("offset.x".into(), Distribution::Normal { mean: 0.0, std: 50.0 });
        c.vary.insert("noise.z".into(), Distribution::Uniform { low: 0.0, high: 0.01 });
        c
    }

    /// `config()` with the continuous analysis at 1 ms and a sampled setup at 100 Hz per observer.
    fn with_setups(observers: &[ObserverKind]) -> CampaignConfig {
        let mut c = config();
        c.setups = vec![Setup { measurement: Measurement::Continuous, dt: 1e-3, observer: None }];
        c.setups.extend(observers.iter().map(|&o| Setup {
            measurement: Measurement::Sampled,
            dt: 0.01,
            observer: Some(o),
        }));
        c
    }

    #[test]
    fn cases_are_deterministic_per_seed() {
        // The same seed gives the same case whatever else is drawn first.
        let c = config();
        assert_eq!(c.case(7), c.case(7));
        assert_ne!(c.case(7).drawn, c.case(8).drawn);
        let replay = c.case_from_seed(0, c.case(7).seed);
        assert_eq!(replay.scenario, c.case(7).scenario);
    }

    #[test]
    fn draws_respect_their_ranges() {
        let c = config();
        for i in 0..200 {
            let k = c.case(i);
            let m = k.drawn.iter().find(|d| d.0 == "mismatch.m").unwrap().1;
            assert!((-0.1..=0.1).contains(&m));
            assert_eq!(k.scenario.mismatch.0.m, m);
        }
    }

    #[test]
    fn setups_draw_measurement_dt_and_observer_together() {
        // A setup is drawn as one: no case mixes one setup's dt with another's measurement.
        let c = with_setups(&[ObserverKind::Discrete, ObserverKind::Eso]);
        c.validate().unwrap();
        let mut seen = std::collections::BTreeSet::new();
        for i in 0..200 {
            let s = c.case(i).scenario;
            let o = s.controller_config().observer;
            match s.measurement {
                Measurement::Continuous => assert!(s.dt == 1e-3 && o == ObserverKind::Eso),
                Measurement::Sampled => assert_eq!(s.dt, 0.01),
            }
            seen.insert((s.measurement.name(), o.name()));
        }
        assert_eq!(seen.len(), 3, "{seen:?}");
    }

    #[test]
    fn the_observer_override_keeps_the_draws() {
        // --observer changes only the observer: the same cases, so the comparison is paired.
        let c = with_setups(&[ObserverKind::Discrete]);
        let mut o = c.clone();
        o.override_controller(Some(ObserverKind::Eso), Some([5.0; 6]));
        for i in 0..50 {
            let (a, b) = (c.case(i), o.case(i));
            assert_eq!(a.drawn, b.drawn);
            assert_eq!(a.scenario.measurement, b.scenario.measurement);
            if b.scenario.measurement == Measurement::Sampled {
                assert_eq!(b.scenario.controller.observer, ObserverKind::Eso);
            }
            assert_eq!(b.scenario.controller.omega_o, [5.0; 6]);
        }
    }

    #[test]
    fn bad_setups_are_refused_with_the_key() {
        let mut c = config();
        c.setups =
            vec![Setup { measurement: Measurement::Continuous, dt: 1e-3, observer: Some(ObserverKind::Discrete) }];
        assert!(c.validate().unwrap_err().contains("setups[1].observer"));
        c.setups = vec![Setup { measurement: Measurement::Sampled, dt: 0.0, observer: None }];
        assert!(c.validate().unwrap_err().contains("setups[1].dt = 0"));
        c.setups = vec![Setup { measurement: Measurement::Sampled, dt: 0.01, observer: None }];
        c.dts = Some(vec![0.01]);
        assert!(c.validate().unwrap_err().contains("either setups"));
    }

    #[test]
    fn unknown_keys_are_refused() {
        let mut c = config();
        c.vary.insert("mismatch.nope".into(), Distribution::Uniform { low: 0.0, high: 1.0 });
        assert!(c.validate().unwrap_err().contains("mismatch.nope"));
    }
}
