//! `strato tune`: the gains of one law for a campaign (its cases, setups, distributions and
//! criteria), by CMA-ES with IPOP restarts over an objective of the campaign's metrics
//! (docs/scenario.md, "Tuning"). Every candidate is judged on the same cases (common random
//! numbers: the campaign's case seeds, which also seed the sensor noise); the result depends on
//! the file, `--seed` and the budget only, not on the thread count, an interruption or who ran the
//! evaluations (ask/tell: `--ask`, `--evaluate`, `--tell`, what python/strato_campaign.py's `tune`
//! drives on Dask). After the tune the starting and the tuned gains run on held-out cases, seeds
//! the tune never saw.
mod objective;
mod optimizer;
mod output;
mod space;
mod state;

use crate::campaign::{case_seed, CampaignConfig, Case};
use indicatif::{ProgressBar, ProgressStyle};
pub use objective::Objective;
use objective::{CaseScore, Score};
use optimizer::{Next, Settings, Told};
use rayon::prelude::*;
use space::Space;
use state::{AskLine, Record, State};
use std::collections::{BTreeMap, BTreeSet};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use strato_core::{ControllerConfig, Law, ObserverKind};

/// The law to tune.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum LawArg {
    /// The paper's BNFTSMC.
    Bnftsmc,
    /// The BSMC baseline.
    Bsmc,
}

/// Initial step size of CMA-ES in internal units (a factor e on log coordinates, 0.25 on k1, k2).
const SIGMA0: f64 = 1.0;

/// Salt of the held-out seeds: case_seed(seed ^ SALT, i), disjoint from case_seed(seed, i)
/// (checked on every run).
const HELD_OUT_SALT: u64 = 0x4845_4C44_2D4F_5554;

/// `strato tune` arguments.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(clap::Args)]
pub struct TuneArgs {
    /// Campaign file (TOML, as for `strato campaign`, with an optional [objective] table).
    config: PathBuf,
    /// The law to tune (every case runs it).
    #[arg(long, value_enum)]
    law: LawArg,
    /// Parameters to tune, comma-separated core names (e.g. `r1,k2,omega_o.attitude`); a
    /// six-channel one moves per group (NAME.position, NAME.attitude). Default: every gain of the
    /// law and the discrete observer's omega_o (or disturbance_rate where measurement_noise is
    /// declared) per group.
    #[arg(long, value_name = "LIST")]
    params: Option<String>,
    /// Candidate evaluations (each over every case of the campaign).
    #[arg(long, default_value_t = 600)]
    budget: u64,
    /// Seed of the optimizer.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output folder (state.jsonl, history.csv, tuned.toml, report.html); a tune resumes from it.
    #[arg(long, default_value = "out/tune")]
    out: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Held-out cases (default: the campaign's runs).
    #[arg(long, value_name = "N")]
    held_out_runs: Option<u64>,
    /// Duration of the held-out cases [s] (default: the campaign's).
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    held_out_duration: Option<f64>,
    /// Print the candidates to evaluate next as JSON lines (nothing when the budget is spent) and exit.
    #[arg(long, conflicts_with_all = ["evaluate", "tell"])]
    ask: bool,
    /// Evaluate the candidates of JSON lines from --ask read on standard input; print one result
    /// line each, in order (what a Dask task runs; reads and writes no folder).
    #[arg(long, conflicts_with = "tell")]
    evaluate: bool,
    /// Record result lines of --evaluate (a file, or `-` for standard input) in OUT and exit.
    #[arg(long, value_name = "FILE")]
    tell: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// A loaded tune.
pub struct Tune {
    cfg: CampaignConfig,
    objective: Objective,
    law: Law,
    space: Space,
    cases: Vec<Case>,
    settings: Settings,
    /// The campaign file's name (not its path: the stamp and tuned.toml do not depend on where it is).
    name: String,
    budget: u64,
    seed: u64,
}

fn law_of(l: LawArg) -> Law {
    match l {
        LawArg::Bnftsmc => Law::Bnftsmc,
        LawArg::Bsmc => Law::Bsmc,
    }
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
    fn stamp(&self) -> String {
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
    fn base(&self) -> ControllerConfig {
        self.cfg.scenario.controller
    }

    /// The controller of case `c` for internal point z (clamped), and the squared clamp distance.
    fn controller(&self, c: &Case, z: &[f64]) -> (ControllerConfig, f64) {
        let (zc, excess) = self.space.clamp(z);
        (self.space.apply(&zc, &c.scenario.controller), excess)
    }

    /// Every case of `cases` with point z; a point core refuses is not run.
    fn evaluate_on(&self, cases: &[Case], z: &[f64]) -> (Result<Vec<CaseScore>, String>, f64) {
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
    fn evaluate(&self, a: &AskLine) -> Record {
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

    fn told(state: &State) -> BTreeMap<u64, Told> {
        state.records.iter().map(|(i, r)| (*i, Told { z: r.z.clone(), value: r.value })).collect()
    }

    fn asks(&self, state: &State) -> Result<Vec<AskLine>, String> {
        match optimizer::next(&self.settings, &Self::told(state))?.0 {
            Next::Done => Ok(Vec::new()),
            Next::Evaluate(asks) => Ok(asks
                .into_iter()
                .map(|a| AskLine { index: a.index, generation: a.generation, run: a.run, z: a.z })
                .collect()),
        }
    }

    /// Held-out cases: seeds the tune never saw (asserted disjoint from the tuning seeds).
    fn held_out(&self, runs: u64, duration: Option<f64>) -> Result<Vec<Case>, String> {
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

fn pool(jobs: Option<usize>) -> Result<rayon::ThreadPool, String> {
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(j) = jobs {
        b = b.num_threads(j.max(1));
    }
    b.build().map_err(|e| e.to_string())
}

fn read_input(path: &Path) -> Result<String, String> {
    if path.as_os_str() == "-" {
        let mut t = String::new();
        std::io::stdin().read_to_string(&mut t).map_err(|e| e.to_string())?;
        Ok(t)
    } else {
        std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))
    }
}

fn lines_of<T: serde::de::DeserializeOwned>(text: &str, what: &str) -> Result<Vec<T>, String> {
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .enumerate()
        .map(|(k, l)| serde_json::from_str(l).map_err(|e| format!("{what} line {}: {e}", k + 1)))
        .collect()
}

/// Records told results: each must be a pending ask of this tune, with its point bit for bit.
fn tell(t: &Tune, state: &mut State, results: Vec<Record>) -> Result<usize, String> {
    let mut added = 0;
    for r in results {
        if state.records.contains_key(&r.index) {
            continue; // a retried task's duplicate
        }
        let asks = t.asks(state)?;
        let Some(a) = asks.iter().find(|a| a.index == r.index) else {
            return Err(format!("result {} is not a pending candidate of this tune (run --ask)", r.index));
        };
        if a.z.len() != r.z.len() || a.z.iter().zip(&r.z).any(|(x, y)| x.to_bits() != y.to_bits()) {
            return Err(format!("result {} has another point than this tune asked for", r.index));
        }
        state.append(&r)?;
        state.records.insert(r.index, r);
        added += 1;
    }
    Ok(added)
}

/// Runs the tune locally to the end of the budget; returns the evaluations this call made.
fn run_local(t: &Tune, state: &mut State, jobs: Option<usize>, quiet: bool) -> Result<usize, String> {
    let pool = pool(jobs)?;
    let bar = if quiet { ProgressBar::hidden() } else { ProgressBar::new(t.budget) };
    bar.set_style(
        ProgressStyle::with_template(
            "tune [{bar:40}] {pos}/{len} evaluations {per_sec} {elapsed_precise} eta {eta} best {msg}",
        )
        .expect("template")
        .progress_chars("=> "),
    );
    let best = |s: &State| s.records.values().map(|r| r.value).fold(f64::INFINITY, f64::min);
    bar.set_position(state.records.len().min(t.budget as usize) as u64);
    bar.set_message(format!("{:.4e}", best(state)));
    let mut ran = 0;
    loop {
        let asks = t.asks(state)?;
        if asks.is_empty() {
            break;
        }
        let st = &*state;
        let records: Vec<Record> = pool.install(|| {
            asks.par_iter()
                .map(|a| {
                    let r = t.evaluate(a);
                    st.append(&r)?;
                    bar.inc(1);
                    Ok(r)
                })
                .collect::<Result<Vec<_>, String>>()
        })?;
        ran += records.len();
        for r in records {
            state.records.insert(r.index, r);
        }
        bar.set_message(format!("{:.4e}", best(state)));
    }
    bar.finish_and_clear();
    Ok(ran)
}

/// `strato tune`.
pub fn main(args: TuneArgs) -> ExitCode {
    let fail = |e: String, code: u8| {
        eprintln!("strato tune: {e}");
        ExitCode::from(code)
    };
    let law = law_of(args.law);
    let t = match Tune::load(&args.config, law, args.params.as_deref(), args.budget, args.seed) {
        Ok(t) => t,
        Err(e) => return fail(e, 2),
    };
    if args.evaluate {
        let asks = match read_input(Path::new("-")).and_then(|s| lines_of::<AskLine>(&s, "--evaluate input")) {
            Ok(a) => a,
            Err(e) => return fail(e, 2),
        };
        if let Some(a) = asks.iter().find(|a| a.z.len() != t.space.dims.len()) {
            return fail(
                format!("candidate {} has {} coordinates, this tune {}", a.index, a.z.len(), t.space.dims.len()),
                2,
            );
        }
        let records: Vec<Record> = match pool(args.jobs) {
            Ok(p) => p.install(|| asks.par_iter().map(|a| t.evaluate(a)).collect()),
            Err(e) => return fail(e, 1),
        };
        let text: String = records.iter().map(|r| serde_json::to_string(r).expect("serialises") + "\n").collect();
        crate::emit(&text);
        return ExitCode::SUCCESS;
    }
    let mut state = match State::open(&args.out, &t.stamp()) {
        Ok(s) => s,
        Err(e) => return fail(e, 2),
    };
    if args.ask {
        return match t.asks(&state) {
            Ok(asks) => {
                let text: String = asks.iter().map(|a| serde_json::to_string(a).expect("serialises") + "\n").collect();
                crate::emit(&text);
                ExitCode::SUCCESS
            }
            Err(e) => fail(e, 2),
        };
    }
    if let Some(file) = &args.tell {
        let results = match read_input(file).and_then(|s| lines_of::<Record>(&s, "--tell input")) {
            Ok(r) => r,
            Err(e) => return fail(e, 2),
        };
        return match tell(&t, &mut state, results) {
            Ok(_) => ExitCode::SUCCESS,
            Err(e) => fail(e, 2),
        };
    }
    let started = std::time::Instant::now();
    let ran = match run_local(&t, &mut state, args.jobs, args.quiet) {
        Ok(n) => n,
        Err(e) => return fail(e, 1),
    };
    let seconds = started.elapsed().as_secs_f64();
    let threads = args.jobs.map_or_else(rayon::current_num_threads, |j| j.max(1));
    let speed = (ran > 0).then(|| {
        format!(
            "this call: {ran} evaluations ({} case runs) in {seconds:.1} s on {threads} threads: {:.2} evaluations/s, \
             {:.1} case runs/s\n",
            ran * t.cases.len(),
            ran as f64 / seconds,
            (ran * t.cases.len()) as f64 / seconds
        )
    });
    let held = match t.held_out(args.held_out_runs.unwrap_or(t.cfg.runs), args.held_out_duration) {
        Ok(h) => h,
        Err(e) => return fail(e, 2),
    };
    match pool(args.jobs).and_then(|p| p.install(|| output::finish(&t, &state, &held, &args.out))) {
        Ok(text) => {
            crate::emit(&format!("{text}{}", speed.unwrap_or_default()));
            crate::emit(&format!(
                "wrote {}: tuned.toml, history.csv, report.html (state: state.jsonl)\n",
                args.out.display()
            ));
            ExitCode::SUCCESS
        }
        Err(e) => fail(e, 1),
    }
}

/// The scenario a tuned.toml holds: the campaign's base scenario with the law, the tuned gains
/// and, when the campaign has one controller setup, that setup.
fn tuned_scenario(t: &Tune, z: &[f64]) -> strato_core::Scenario {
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
