//! Robustness campaigns (issue 6): a campaign file declares a base scenario and distributions
//! over plant mismatch, disturbance, measurement noise, initial offsets, actuator limits, law,
//! measurement mode and sample time. Case i draws its values from its own seed, so a case is
//! reproducible alone (`strato simulate CAMPAIGN.toml --case SEED`) and results do not depend on
//! the thread count.
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use strato_core::noise::SplitMix64;
use strato_core::{Disturbance, Law, Measurement, Scenario};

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
    /// |zeta_e| must stay below this [m] ...
    pub max_position_error: f64,
    /// ... after this time [s].
    pub after: f64,
    /// A case whose |zeta_e| exceeds this [m] is stopped as diverged.
    pub divergence: f64,
}

impl Default for Criteria {
    fn default() -> Self {
        Self { max_position_error: 1.0, after: 60.0, divergence: 1e4 }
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
    /// Measurement modes to draw from.
    pub measurements: Vec<Measurement>,
    /// Sample times to draw from [s].
    pub dts: Vec<f64>,
    /// The base scenario every case perturbs.
    pub scenario: Scenario,
    /// Distributions by parameter name (see [`PARAMETERS`]).
    pub vary: BTreeMap<String, Distribution>,
    /// Pass criteria.
    pub criteria: Criteria,
}

impl Default for CampaignConfig {
    fn default() -> Self {
        Self {
            runs: 100,
            seed: 1,
            laws: vec![Law::Bnftsmc],
            measurements: vec![Measurement::Continuous],
            dts: vec![1e-3],
            scenario: Scenario { duration: 120.0, ..Scenario::default() },
            vary: BTreeMap::new(),
            criteria: Criteria::default(),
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
    /// Checks the file: every key known, every distribution sensible, the base scenario valid.
    pub fn validate(&self) -> Result<(), String> {
        if self.laws.is_empty() || self.measurements.is_empty() || self.dts.is_empty() {
            return Err("laws, measurements and dts each need at least one entry".into());
        }
        let c = &self.criteria;
        if c.max_position_error != 1.0 && c.max_position_error != 0.1 {
            return Err(format!("invalid criteria.max_position_error = {}: allowed 1.0 or 0.1 (m)", c.max_position_error));
        }
        if !(c.after >= 0.0 && c.after.is_finite()) || !(c.divergence > 0.0) {
            return Err(format!("invalid criteria: after = {} (allowed >= 0 s), divergence = {} (allowed > 0 m)", c.after, c.divergence));
        }
        for &dt in &self.dts {
            if !(dt > 0.0 && dt <= 1.0) {
                return Err(format!("invalid dts entry {dt}: allowed 0 < dt <= 1 s"));
            }
        }
        for (name, d) in &self.vary {
            d.validate(name)?;
            apply(&mut self.scenario.clone(), name, 0.0)?;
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
        s.measurement = self.measurements[pick(&mut rng, self.measurements.len())];
        s.dt = self.dts[pick(&mut rng, self.dts.len())];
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

/// Applies one drawn value to a scenario.
pub fn apply(s: &mut Scenario, name: &str, v: f64) -> Result<(), String> {
    let unknown = || format!("unknown vary key `{name}`; allowed: {}", PARAMETERS.iter().map(|p| p.0).collect::<Vec<_>>().join(", "));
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
        "limits" if key == "scale" => {
            let sat = s.controller.saturation().scaled(v.abs());
            s.controller.u_max = sat.u_max;
            s.controller.u_min = sat.u_min;
        }
        _ => return Err(unknown()),
    }
    Ok(())
}

/// One case as a JSON line: what an external runner (the Dask/FMU runner) needs to run it
/// exactly as the native campaign does, including the CSV columns it must write.
pub fn plan_line(cfg: &CampaignConfig, case: &Case) -> String {
    let s = &case.scenario;
    let drawn: serde_json::Map<String, serde_json::Value> = case.drawn.iter().map(|(k, v)| (k.clone(), serde_json::json!(v))).collect();
    serde_json::json!({
        "index": case.index,
        "seed": case.seed.to_string(),
        "law": s.controller.law.name(),
        "measurement": s.measurement.name(),
        "dt": s.dt,
        "drawn": drawn,
        "plant": s.plant_params(),
        "nominal": s.model,
        "scenario": s,
        "columns": crate::campaign_run::header(cfg),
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

    fn config() -> CampaignConfig {
        let mut c = CampaignConfig { runs: 10, ..CampaignConfig::default() };
        c.vary.insert("mismatch.m".into(), Distribution::Uniform { low: -0.1, high: 0.1 });
        c.vary.insert("offset.x".into(), Distribution::Normal { mean: 0.0, std: 50.0 });
        c.vary.insert("noise.z".into(), Distribution::Uniform { low: 0.0, high: 0.01 });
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
    fn unknown_keys_are_refused() {
        let mut c = config();
        c.vary.insert("mismatch.nope".into(), Distribution::Uniform { low: 0.0, high: 1.0 });
        assert!(c.validate().unwrap_err().contains("mismatch.nope"));
    }
}
