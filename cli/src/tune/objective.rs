//! The value of a candidate under a campaign's `[objective]` (cli/src/campaign/objective.rs): per case, the
//! weighted sum of its metrics, plus `failed_penalty` when it misses the campaign's criteria;
//! a case that stops early (diverged, non-finite, refused) is worth `diverged_penalty` instead.
//! The candidate's value is the mean over the cases (docs/scenario.md, "Tuning").
use crate::campaign::objective::{Objective, Term};
use crate::campaign::CampaignConfig;
use crate::paper::table::input_groups;
use strato_core::{Metrics, Scenario, Simulation};

/// The value of one case: the weighted sum of its terms (in the table's order), plus the
/// failure penalty when it missed the criteria; a stopped case is worth the divergence penalty.
pub fn case_value(o: &Objective, c: &CaseScore) -> f64 {
    if c.stopped.is_some() {
        return o.diverged_penalty;
    }
    let terms: f64 = Term::ALL.iter().map(|&t| if o.weight(t) == 0.0 { 0.0 } else { o.weight(t) * term(t, c) }).sum();
    terms + if c.pass { 0.0 } else { o.failed_penalty }
}

/// A term's value for one case.
fn term(t: Term, c: &CaseScore) -> f64 {
    let m = |f: fn(&Metrics) -> f64| c.metrics.as_ref().map_or(0.0, f);
    match t {
        Term::RmsPosition => c.rms_pos,
        Term::RmsAttitude => c.rms_att,
        Term::IaePosition => m(|m| m.iae_pos),
        Term::IaeAttitude => m(|m| m.iae_att),
        Term::ItaePosition => m(|m| m.itae_pos),
        Term::ItaeAttitude => m(|m| m.itae_att),
        Term::IseForce => m(|m| m.ise_force),
        Term::IseTorque => m(|m| m.ise_torque),
        Term::PeakForce => m(|m| input_groups(m)[0]),
        Term::PeakTorque => m(|m| input_groups(m)[1]),
        Term::TvForce => m(|m| input_groups(m)[2]),
        Term::TvTorque => m(|m| input_groups(m)[3]),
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
    let objective_v = cases.iter().map(|c| case_value(objective, c)).sum::<f64>() / cases.len().max(1) as f64;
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
        assert_eq!(case_value(&o, &ok), 0.5);
        assert_eq!(case_value(&o, &missed), 10.5);
        assert_eq!(case_value(&o, &gone), 1000.0);
        let s = score(&o, &[ok, missed, gone]);
        assert_eq!((s.passed, s.stopped, s.cases), (1, 1, 3));
        assert!((s.objective - 1011.0 / 3.0).abs() < 1e-12);
    }
}
