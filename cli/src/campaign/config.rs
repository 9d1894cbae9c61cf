//! A campaign file (docs/scenario.md, "Campaigns"): a base scenario and distributions over plant
//! mismatch, disturbance, measurement noise, initial offsets, actuator limits, law, and either
//! measurement mode and sample time (drawn independently) or whole controller setups
//! (measurement, sample time and observer drawn together), its pass criteria and the optional
//! `[objective]` of `strato tune`. Case i draws its values from its own seed, so a case is
//! reproducible alone (`strato simulate CAMPAIGN.toml --case SEED`) and results do not depend on
//! the thread count.
use super::objective::Objective;
use super::vary::apply;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use strato_core::noise::SplitMix64;
use strato_core::{Law, Measurement, ObserverKind, Scenario};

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
    /// "sampled 100 Hz, discrete observer" / "continuous 1 kHz (paper's ESO)".
    pub fn label(measurement: Measurement, dt: f64, observer: ObserverKind) -> String {
        let rate = 1.0 / dt;
        let rate = if rate >= 1000.0 { format!("{} kHz", rate / 1000.0) } else { format!("{rate} Hz") };
        let observer = match observer {
            ObserverKind::Eso => "paper's ESO",
            ObserverKind::Discrete => "discrete observer",
        };
        match measurement {
            Measurement::Continuous => format!("continuous {rate} ({observer})"),
            Measurement::Sampled => format!("sampled {rate}, {observer}"),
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
    /// Distributions by parameter name (see [`super::vary::PARAMETERS`]).
    pub vary: BTreeMap<String, Distribution>,
    /// Pass criteria.
    pub criteria: Criteria,
    /// The objective of `strato tune` (campaign/objective.rs); a campaign checks and ignores it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub objective: Option<Objective>,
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
