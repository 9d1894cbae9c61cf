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
mod problem;
mod space;
mod state;

use crate::args::LawArg;
use crate::exit::{emit, failed, refused, Failure};
use indicatif::{ProgressBar, ProgressStyle};
use problem::Tune;
use rayon::prelude::*;
use state::{AskLine, Record, State};
use std::io::Read;
use std::path::{Path, PathBuf};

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
pub fn main(args: TuneArgs) -> Result<(), Failure> {
    let t = refused(Tune::load(&args.config, args.law.law(), args.params.as_deref(), args.budget, args.seed))?;
    if args.evaluate {
        let asks = refused(read_input(Path::new("-")).and_then(|s| lines_of::<AskLine>(&s, "--evaluate input")))?;
        if let Some(a) = asks.iter().find(|a| a.z.len() != t.space.dims.len()) {
            return Err(Failure::Refused(format!(
                "candidate {} has {} coordinates, this tune {}",
                a.index,
                a.z.len(),
                t.space.dims.len()
            )));
        }
        let records: Vec<Record> =
            failed(pool(args.jobs))?.install(|| asks.par_iter().map(|a| t.evaluate(a)).collect());
        emit(&records.iter().map(|r| serde_json::to_string(r).expect("serialises") + "\n").collect::<String>());
        return Ok(());
    }
    let mut state = refused(State::open(&args.out, &t.stamp()))?;
    if args.ask {
        let asks = refused(t.asks(&state))?;
        emit(&asks.iter().map(|a| serde_json::to_string(a).expect("serialises") + "\n").collect::<String>());
        return Ok(());
    }
    if let Some(file) = &args.tell {
        let results = refused(read_input(file).and_then(|s| lines_of::<Record>(&s, "--tell input")))?;
        refused(tell(&t, &mut state, results))?;
        return Ok(());
    }
    let started = std::time::Instant::now();
    let ran = failed(run_local(&t, &mut state, args.jobs, args.quiet))?;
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
    let held = refused(t.held_out(args.held_out_runs.unwrap_or(t.cfg.runs), args.held_out_duration))?;
    let text = failed(pool(args.jobs).and_then(|p| p.install(|| output::finish(&t, &state, &held, &args.out))))?;
    emit(&format!("{text}{}", speed.unwrap_or_default()));
    emit(&format!("wrote {}: tuned.toml, history.csv, report.html (state: state.jsonl)\n", args.out.display()));
    Ok(())
}
