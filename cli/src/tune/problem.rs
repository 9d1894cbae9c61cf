//! The problem a tune solves: the campaign's cases (common random numbers: every candidate on
//! the same case seeds), the search space of the law's gains, the objective of a candidate and
//! the held-out cases on seeds the tune never saw (docs/scenario.md, "Tuning").
use super::objective::{self, CaseScore, Score};
use super::optimizer::{self, Next, Settings, Told};
use super::space::Space;
use super::state::{AskLine, Record, State};
use crate::campaign::objective::Objective;
use crate::campaign::{case_seed, CampaignConfig, Case};
use rayon::prelude::*;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use strato_core::{ControllerConfig, Law, ObserverKind};

/// Initial step size of CMA-ES in internal units (a factor e on log coordinates, 0.25 on k1, k2).
const SIGMA0: f64 = 1.0;

/// Salt of the held-out seeds: case_seed(seed ^ SALT, i), disjoint from case_seed(seed, i)
/// (checked on every run).
const HELD_OUT_SALT: u64 = 0x4845_4C44_2D4F_5554;

/// A loaded tune.
pub struct Tune {
    pub(super) cfg: CampaignConfig,
    pub(super) objective: Objective,
    pub(super) law: Law,
    pub(super) space: Space,
    pub(super) cases: Vec<Case>,
    pub(super) settings: Settings,
    /// The campaign file's name (not its path: the stamp and tuned.toml do not depend on where it is).
    pub(super) name: String,
    pub(super) budget: u64,
    pub(super) seed: u64,
}

impl Tune {
    /// Reads the campaign and sets up the space.
    pub fn load(path: &Path, law: Law, params: Option<&str>, budget: u64, seed: u64) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let (mut cfg, objective) = objective::split_campaign(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        // One law; the draws stay those of the file (the law pick still takes its number).
        cfg.laws = vec![law];
        cfg.scenario.controller.law = law;
        let cases: Vec<Case> = (0..cfg.runs).map(|i| cfg.case(i)).collect();
        if cases.is_empty() {
            return Err(format!("{}: runs = 0: a tune needs cases", path.display()));
        }
        let discrete = cases.iter().any(|c| c.scenario.controller_config().observer == ObserverKind::Discrete);
        let space = Space::new(params, law, &cfg.scenario.controller, discrete)?;
        let settings =
            Settings { dim: space.dims.len(), start: vec![0.0; space.dims.len()], sigma0: SIGMA0, budget, seed };
        let name = path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned());
        Ok(Self { cfg, objective, law, space, cases, settings, name, budget, seed })
    }

    /// What identifies this tune in its state (everything that changes the candidates or their
    /// values; not the budget, so a finished tune can be continued with a larger one).
    pub(super) fn stamp(&self) -> String {
        serde_json::json!({
            "tune": 1,
            "campaign": toml::to_string(&self.cfg).expect("a campaign serialises"),
            "objective": self.objective,
            "law": self.law.name(),
            "params": self.space.names(),
            "seed": self.seed.to_string(),
            "sigma0": SIGMA0,
        })
        .to_string()
    }

    /// The base scenario's controller (with the law): the start of every tuned value.
    pub(super) fn base(&self) -> ControllerConfig {
        self.cfg.scenario.controller
    }

    /// The controller of case `c` for internal point z (clamped), and the squared clamp distance.
    pub(super) fn controller(&self, c: &Case, z: &[f64]) -> (ControllerConfig, f64) {
        let (zc, excess) = self.space.clamp(z);
        (self.space.apply(&zc, &c.scenario.controller), excess)
    }

    /// Every case of `cases` with point z; a point core refuses is not run.
    pub(super) fn evaluate_on(&self, cases: &[Case], z: &[f64]) -> (Result<Vec<CaseScore>, String>, f64) {
        let (ctrl, excess) = self.controller(&cases[0], z);
        let mut probe = cases[0].scenario;
        probe.controller = ctrl;
        if let Err(e) = probe.validate() {
            return (Err(e.to_string()), excess);
        }
        let scores = cases
            .par_iter()
            .map(|c| {
                let mut s = c.scenario;
                s.controller = self.controller(c, z).0;
                objective::run_case(&self.cfg, &s)
            })
            .collect();
        (Ok(scores), excess)
    }

    /// One candidate on the tuning cases, as a state record.
    pub(super) fn evaluate(&self, a: &AskLine) -> Record {
        let (scores, excess) = self.evaluate_on(&self.cases, &a.z);
        let n = self.cases.len();
        let (score, status) = match scores {
            Ok(s) => {
                let score = objective::score(&self.objective, &s);
                let status = score.first_stop.as_ref().map_or("ok".to_string(), |w| format!("stopped: {w}"));
                (score, status)
            }
            Err(e) => {
                let score = Score {
                    objective: self.objective.diverged_penalty,
                    passed: 0,
                    stopped: n,
                    cases: n,
                    rms_pos: f64::NAN,
                    rms_att: f64::NAN,
                    rms_pos_half: f64::NAN,
                    first_stop: None,
                };
                (score, format!("refused: {e}"))
            }
        };
        // Outside the box: the clamped point's value plus the squared distance, scaled to it, so the
        // search is drawn back (Hansen's boundary handling); CMA-ES needs a finite value.
        let mut value = score.objective + excess * (1.0 + score.objective.abs());
        if !value.is_finite() {
            value = 1e300;
        }
        let opt = |v: f64| v.is_finite().then_some(v);
        Record {
            index: a.index,
            generation: a.generation,
            run: a.run,
            z: a.z.clone(),
            value,
            objective: score.objective,
            passed: score.passed,
            stopped: score.stopped,
            cases: n,
            rms_pos: opt(score.rms_pos),
            rms_att: opt(score.rms_att),
            status: status.replace(['\n', ','], ";"),
        }
    }

    pub(super) fn told(state: &State) -> BTreeMap<u64, Told> {
        state.records.iter().map(|(i, r)| (*i, Told { z: r.z.clone(), value: r.value })).collect()
    }

    pub(super) fn asks(&self, state: &State) -> Result<Vec<AskLine>, String> {
        match optimizer::next(&self.settings, &Self::told(state))?.0 {
            Next::Done => Ok(Vec::new()),
            Next::Evaluate(asks) => Ok(asks
                .into_iter()
                .map(|a| AskLine { index: a.index, generation: a.generation, run: a.run, z: a.z })
                .collect()),
        }
    }

    /// Held-out cases: seeds the tune never saw (asserted disjoint from the tuning seeds).
    pub(super) fn held_out(&self, runs: u64, duration: Option<f64>) -> Result<Vec<Case>, String> {
        let tuning: BTreeSet<u64> = self.cases.iter().map(|c| c.seed).collect();
        let cases: Vec<Case> = (0..runs)
            .map(|i| {
                let mut c = self.cfg.case_from_seed(i, held_out_seed(self.cfg.seed, i));
                if let Some(d) = duration {
                    c.scenario.duration = d;
                }
                c
            })
            .collect();
        assert_disjoint(&tuning, &cases)?;
        if let Some(c) = cases.first() {
            c.scenario.validate().map_err(|e| format!("held-out cases: {e}"))?;
        }
        Ok(cases)
    }
}

/// Seed of held-out case i.
pub fn held_out_seed(seed: u64, i: u64) -> u64 {
    case_seed(seed ^ HELD_OUT_SALT, i)
}

fn assert_disjoint(tuning: &BTreeSet<u64>, held: &[Case]) -> Result<(), String> {
    match held.iter().find(|c| tuning.contains(&c.seed)) {
        Some(c) => {
            Err(format!("held-out case {} has seed {} of a tuning case; no held-out evaluation", c.index, c.seed))
        }
        None => Ok(()),
    }
}

/// The scenario a tuned.toml holds: the campaign's base scenario with the law, the tuned gains
/// and, when the campaign has one controller setup, that setup.
pub(super) fn tuned_scenario(t: &Tune, z: &[f64]) -> strato_core::Scenario {
    let mut s = t.cfg.scenario;
    s.controller.law = t.law;
    let (zc, _) = t.space.clamp(z);
    s.controller = t.space.apply(&zc, &s.controller);
    if t.cfg.setups.len() == 1 {
        let u = t.cfg.setups[0];
        s.measurement = u.measurement;
        s.dt = u.dt;
        if let Some(o) = u.observer {
            s.controller.observer = o;
        }
    } else if t.cfg.setups.is_empty() {
        if let [m] = t.cfg.measurements()[..] {
            s.measurement = m;
        }
        if let [d] = t.cfg.dts()[..] {
            s.dt = d;
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn held_out_seeds_are_disjoint_from_the_tuning_seeds() {
        for seed in [0u64, 1, 2, 21, 2026, u64::MAX] {
            let tuning: BTreeSet<u64> = (0..500).map(|i| case_seed(seed, i)).collect();
            assert!((0..500).all(|i| !tuning.contains(&held_out_seed(seed, i))), "seed {seed}");
        }
        let cfg = CampaignConfig { runs: 3, ..CampaignConfig::default() };
        let same: Vec<Case> = (0..3).map(|i| cfg.case(i)).collect();
        let tuning: BTreeSet<u64> = same.iter().map(|c| c.seed).collect();
        assert!(assert_disjoint(&tuning, &same).unwrap_err().contains("seed"));
    }
}
