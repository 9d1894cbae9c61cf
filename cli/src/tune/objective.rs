//! The `[objective]` table of a campaign file and the value of a candidate: per case, the
//! weighted sum of its metrics, plus `failed_penalty` when it misses the campaign's criteria;
//! a case that stops early (diverged, non-finite, refused) is worth `diverged_penalty` instead.
//! The candidate's value is the mean over the cases (docs/scenario.md, "Tuning").
use crate::campaign::CampaignConfig;
use serde::{Deserialize, Serialize};
use strato_core::{Metrics, Scenario, Simulation};

/// Weights of the objective (every one >= 0) and the penalties.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Objective {
    /// RMS |zeta_e| over t >= criteria.after \[m\].
    pub rms_position: f64,
    /// RMS |gamma_e| over t >= criteria.after \[rad\].
    pub rms_attitude: f64,
    /// IAE of |zeta_e| over the run \[m s\].
    pub iae_position: f64,
    /// IAE of |gamma_e| \[rad s\].
    pub iae_attitude: f64,
    /// ITAE of |zeta_e| \[m s^2\].
    pub itae_position: f64,
    /// ITAE of |gamma_e| \[rad s^2\].
    pub itae_attitude: f64,
    /// ISE of the applied force \[N^2 s\].
    pub ise_force: f64,
    /// ISE of the applied torque \[N^2 m^2 s\].
    pub ise_torque: f64,
    /// Peak |sat(u)| of the force channels \[N\].
    pub peak_force: f64,
    /// Peak |sat(u)| of the torque channels \[N m\].
    pub peak_torque: f64,
    /// Total variation per second of the forces, summed over channels \[N/s\] (chattering).
    pub tv_force: f64,
    /// Total variation per second of the torques \[N m/s\].
    pub tv_torque: f64,
    /// Added for a case that finishes but misses the criteria.
    pub failed_penalty: f64,
    /// The value of a case that stops early (and of every case of a refused candidate).
    pub diverged_penalty: f64,
}

impl Default for Objective {
    fn default() -> Self {
        Self {
            rms_position: 1.0,
            rms_attitude: 0.0,
            iae_position: 0.0,
            iae_attitude: 0.0,
            itae_position: 0.0,
            itae_attitude: 0.0,
            ise_force: 0.0,
            ise_torque: 0.0,
            peak_force: 0.0,
            peak_torque: 0.0,
            tv_force: 0.0,
            tv_torque: 0.0,
            failed_penalty: 10.0,
            diverged_penalty: 1000.0,
        }
    }
}

/// Names of the weights with their per-case term, in the table's order.
type Term = (&'static str, fn(&Objective) -> f64, fn(&CaseScore) -> f64);
const TERMS: [Term; 12] = [
    ("rms_position", |o| o.rms_position, |c| c.rms_pos),
    ("rms_attitude", |o| o.rms_attitude, |c| c.rms_att),
    ("iae_position", |o| o.iae_position, |c| c.metrics.map_or(0.0, |m| m.iae_pos)),
    ("iae_attitude", |o| o.iae_attitude, |c| c.metrics.map_or(0.0, |m| m.iae_att)),
    ("itae_position", |o| o.itae_position, |c| c.metrics.map_or(0.0, |m| m.itae_pos)),
    ("itae_attitude", |o| o.itae_attitude, |c| c.metrics.map_or(0.0, |m| m.itae_att)),
    ("ise_force", |o| o.ise_force, |c| c.metrics.map_or(0.0, |m| m.ise_force)),
    ("ise_torque", |o| o.ise_torque, |c| c.metrics.map_or(0.0, |m| m.ise_torque)),
    ("peak_force", |o| o.peak_force, |c| c.metrics.map_or(0.0, |m| crate::paper::table::input_groups(&m)[0])),
    ("peak_torque", |o| o.peak_torque, |c| c.metrics.map_or(0.0, |m| crate::paper::table::input_groups(&m)[1])),
    ("tv_force", |o| o.tv_force, |c| c.metrics.map_or(0.0, |m| crate::paper::table::input_groups(&m)[2])),
    ("tv_torque", |o| o.tv_torque, |c| c.metrics.map_or(0.0, |m| crate::paper::table::input_groups(&m)[3])),
];

impl Objective {
    /// Every weight and penalty finite and >= 0, at least one weight > 0; the error names the key.
    pub fn validate(&self) -> Result<(), String> {
        let bad = |k: &str, v: f64| format!("invalid objective.{k} = {v}: allowed a finite number >= 0");
        for (k, w, _) in TERMS {
            let v = w(self);
            if !(v >= 0.0 && v.is_finite()) {
                return Err(bad(k, v));
            }
        }
        for (k, v) in [("failed_penalty", self.failed_penalty), ("diverged_penalty", self.diverged_penalty)] {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(bad(k, v));
            }
        }
        if TERMS.iter().all(|(_, w, _)| w(self) == 0.0) {
            return Err(format!(
                "invalid objective: every weight is 0; give one of {} a weight > 0",
                TERMS.iter().map(|t| t.0).collect::<Vec<_>>().join(", ")
            ));
        }
        Ok(())
    }

    /// "1 x RMS |zeta_e| (t >= 60 s) + 10 per failed case + 1000 per diverged case".
    pub fn describe(&self, after: f64) -> String {
        let mut parts: Vec<String> = TERMS
            .iter()
            .filter(|(_, w, _)| w(self) != 0.0)
            .map(|(k, w, _)| match *k {
                "rms_position" => format!("{} x RMS |zeta_e| (t >= {after} s)", w(self)),
                "rms_attitude" => format!("{} x RMS |gamma_e| (t >= {after} s)", w(self)),
                _ => format!("{} x {k}", w(self)),
            })
            .collect();
        parts.push(format!("{} per failed case", self.failed_penalty));
        parts.push(format!("{} per diverged case", self.diverged_penalty));
        format!("mean over cases of {}", parts.join(" + "))
    }

    /// The value of one case.
    pub fn case_value(&self, c: &CaseScore) -> f64 {
        if c.stopped.is_some() {
            return self.diverged_penalty;
        }
        let terms: f64 = TERMS.iter().map(|(_, w, t)| if w(self) == 0.0 { 0.0 } else { w(self) * t(c) }).sum();
        terms + if c.pass { 0.0 } else { self.failed_penalty }
    }
}

/// What one case of a candidate gave.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseScore {
    /// Core's metrics, when the run finished.
    pub metrics: Option<Metrics>,
    /// Why it stopped early.
    pub stopped: Option<String>,
    /// Met the criteria.
    pub pass: bool,
    /// RMS |zeta_e| over t >= criteria.after \[m\].
    pub rms_pos: f64,
    /// RMS |gamma_e| over t >= criteria.after \[rad\].
    pub rms_att: f64,
}

fn stopped(why: String) -> CaseScore {
    CaseScore { metrics: None, stopped: Some(why), pass: false, rms_pos: f64::NAN, rms_att: f64::NAN }
}

/// Runs one case as `strato campaign` does (the same divergence stop and criteria) and adds the
/// RMS errors over t >= criteria.after.
pub fn run_case(cfg: &CampaignConfig, scenario: &Scenario) -> CaseScore {
    let mut sim = match Simulation::new(scenario) {
        Ok(s) => s,
        Err(e) => return stopped(format!("invalid case: {e}")),
    };
    let (after, limit) = (cfg.criteria.after, cfg.criteria.divergence);
    let mut diverged = None;
    let (mut sq, mut n) = ([0.0f64; 2], 0u64);
    while !sim.is_finished() && diverged.is_none() {
        let r = sim.run_steps(1000, |s| {
            let e = &s.e1;
            let p2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
            let p = p2.sqrt();
            // A NaN error counts as beyond the limit.
            let within = p <= limit;
            if !within && diverged.is_none() {
                diverged = Some((s.t, p));
            }
            if s.t >= after {
                sq[0] += p2;
                sq[1] += e[3] * e[3] + e[4] * e[4] + e[5] * e[5];
                n += 1;
            }
        });
        if let Err(e) = r {
            return stopped(format!("{e} at t = {:.3} s", sim.time()));
        }
    }
    if let Some((t, e)) = diverged {
        return stopped(format!("diverged: |zeta_e| = {e:.3e} m > {limit} m at t = {t:.3} s"));
    }
    let m = sim.metrics();
    let settle = if cfg.criteria.max_position_error >= 1.0 { m.settle_1m } else { m.settle_0p1m };
    let pass = settle.is_some_and(|t| t <= after);
    let rms = |s: f64| if n == 0 { 0.0 } else { (s / n as f64).sqrt() };
    CaseScore { metrics: Some(m), stopped: None, pass, rms_pos: rms(sq[0]), rms_att: rms(sq[1]) }
}

/// The summary of a candidate over its cases.
#[derive(Debug, Clone, PartialEq)]
pub struct Score {
    /// The objective (mean of the case values), without the box penalty.
    pub objective: f64,
    /// Cases that met the criteria.
    pub passed: usize,
    /// Cases that stopped early.
    pub stopped: usize,
    /// Cases.
    pub cases: usize,
    /// Mean over the finished cases of RMS |zeta_e| over t >= criteria.after (NaN if none).
    pub rms_pos: f64,
    /// Mean over the finished cases of RMS |gamma_e| over t >= criteria.after.
    pub rms_att: f64,
    /// Mean over the finished cases of core's RMS |zeta_e| over the second half of the run.
    pub rms_pos_half: f64,
    /// The first reason a case stopped, for the log.
    pub first_stop: Option<String>,
}

/// Mean and counts over the cases, in case order (the same sums whatever the thread count).
pub fn score(objective: &Objective, cases: &[CaseScore]) -> Score {
    let finished: Vec<&CaseScore> = cases.iter().filter(|c| c.stopped.is_none()).collect();
    let mean = |f: &dyn Fn(&CaseScore) -> f64| {
        if finished.is_empty() {
            f64::NAN
        } else {
            finished.iter().map(|c| f(c)).sum::<f64>() / finished.len() as f64
        }
    };
    let objective_v = cases.iter().map(|c| objective.case_value(c)).sum::<f64>() / cases.len().max(1) as f64;
    Score {
        objective: objective_v,
        passed: cases.iter().filter(|c| c.pass).count(),
        stopped: cases.len() - finished.len(),
        cases: cases.len(),
        rms_pos: mean(&|c| c.rms_pos),
        rms_att: mean(&|c| c.rms_att),
        rms_pos_half: mean(&|c| c.metrics.map_or(f64::NAN, |m| m.rms_pos)),
        first_stop: cases.iter().find_map(|c| c.stopped.clone()),
    }
}

/// A campaign file's text as the campaign (without its `[objective]`) and the objective (default
/// when absent). Bad keys and values are refused with the key named.
pub fn split_campaign(text: &str) -> Result<(CampaignConfig, Objective), String> {
    let mut cfg: CampaignConfig = toml::from_str(text).map_err(|e| e.to_string())?;
    cfg.validate()?;
    // The tune's stamp holds the campaign without it (the objective is stamped on its own).
    let objective = cfg.objective.take().unwrap_or_default();
    Ok((cfg, objective))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_objective_keys_and_values_are_refused_with_the_key() {
        let e = split_campaign("[objective]\nrms_pos = 1.0\n").unwrap_err();
        assert!(e.contains("rms_pos"), "{e}");
        let e = split_campaign("[objective]\nise_force = -1.0\n").unwrap_err();
        assert!(e.contains("objective.ise_force"), "{e}");
        let e = split_campaign("[objective]\nrms_position = 0.0\n").unwrap_err();
        assert!(e.contains("every weight is 0"), "{e}");
        let e = split_campaign("[objective]\nfailed_penalty = \"x\"\n").unwrap_err();
        assert!(e.contains("failed_penalty") || e.contains("invalid type"), "{e}");
        let (_, o) = split_campaign("runs = 3\n[objective]\nrms_attitude = 2.0\n").unwrap();
        assert_eq!((o.rms_position, o.rms_attitude), (1.0, 2.0));
    }

    #[test]
    fn a_stopped_case_is_worth_the_divergence_penalty_and_a_miss_adds_the_failure_penalty() {
        let o = Objective::default();
        let ok = CaseScore { metrics: None, stopped: None, pass: true, rms_pos: 0.5, rms_att: 0.1 };
        let missed = CaseScore { pass: false, ..ok.clone() };
        let gone = stopped("diverged".into());
        assert_eq!(o.case_value(&ok), 0.5);
        assert_eq!(o.case_value(&missed), 10.5);
        assert_eq!(o.case_value(&gone), 1000.0);
        let s = score(&o, &[ok, missed, gone]);
        assert_eq!((s.passed, s.stopped, s.cases), (1, 1, 3));
        assert!((s.objective - 1011.0 / 3.0).abs() < 1e-12);
    }
}
