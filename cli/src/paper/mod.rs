//! `strato paper`: the paper's scenario (docs/scenario.md) for BNFTSMC and BSMC. Table 2 comes
//! from `continuous` measurement (the paper's analysis: plant, ESO and auxiliary system in one
//! RK4 step); "Tuned" runs it again with the gains `strato tune` found for each law
//! ([`tuned`], the shipped scenarios/tuned/ files); "As deployed" runs the same laws as a digital
//! controller (`sampled`), with the
//! paper's ESO and the discrete observer, from 5 Hz to 5 kHz ([`deployed`]). CSVs,
//! figures 4-18 and `report.html`. All runs go through one rayon pool.
pub mod deployed;
pub mod figures;
pub mod real_sensors;
pub mod report;
pub mod runs;
pub mod station_keeping;
pub mod table;
pub mod tuned;

use figures::Trace;
use indicatif::{ProgressBar, ProgressStyle};
use runs::{run_all, Job, RunResult};
use std::path::PathBuf;
use strato_core::{Law, Measurement, ObserverKind, Scenario};
use tuned::TunedGains;

/// Options of `strato paper`.
pub struct PaperOptions {
    /// Simulated time \[s\].
    pub duration: f64,
    /// Step of the continuous analysis \[s\].
    pub dt: f64,
    /// Output folder.
    pub out: PathBuf,
    /// CSV row interval \[s\] (0 = every step).
    pub csv_interval: f64,
    /// Observers of the sampled runs.
    pub observers: Vec<ObserverKind>,
    /// Discrete-observer bandwidth of the sampled runs (None = the default).
    pub omega_o: Option<[f64; 6]>,
}

/// The jobs of `strato paper`: the two continuous runs, the two with tuned gains, then the
/// sampled sweep.
pub fn jobs(opts: &PaperOptions, tuned: &[TunedGains]) -> Vec<Job> {
    let mut v = Vec::new();
    for law in [Law::Bnftsmc, Law::Bsmc] {
        v.push(Job {
            law,
            measurement: Measurement::Continuous,
            observer: ObserverKind::Eso,
            dt: opts.dt,
            csv: true,
            trace: true,
            controller: None,
        });
    }
    for g in tuned {
        v.push(Job {
            law: g.law,
            measurement: Measurement::Continuous,
            observer: ObserverKind::Eso,
            dt: opts.dt,
            csv: false,
            trace: false,
            controller: Some(g.controller),
        });
    }
    for law in [Law::Bnftsmc, Law::Bsmc] {
        for &observer in &opts.observers {
            for rate in deployed::RATES_HZ {
                v.push(Job {
                    law,
                    measurement: Measurement::Sampled,
                    observer,
                    dt: 1.0 / rate,
                    csv: rate == deployed::CSV_RATE_HZ,
                    trace: false,
                    controller: None,
                });
            }
        }
    }
    v
}

/// Runs everything and writes the CSVs, figures and report; returns the printed text.
pub fn run(opts: &PaperOptions) -> Result<String, String> {
    let mut base = Scenario { duration: opts.duration, dt: opts.dt, ..Scenario::default() };
    if let Some(w) = opts.omega_o {
        base.controller.omega_o = w;
    }
    base.validate().map_err(|e| e.to_string())?;
    if !(opts.csv_interval >= 0.0 && opts.csv_interval.is_finite()) {
        return Err(format!("invalid --csv-interval = {}: allowed >= 0 s (0 = every step)", opts.csv_interval));
    }
    std::fs::create_dir_all(&opts.out).map_err(|e| format!("{}: {e}", opts.out.display()))?;
    let gains = tuned::shipped()?;
    let jobs = jobs(opts, &gains);
    for j in &jobs {
        j.scenario(&base).validate().map_err(|e| e.to_string())?;
    }
    let total: u64 = jobs.iter().map(|j| j.scenario(&base).steps()).sum();
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:40}] {percent:>3}% {elapsed_precise} eta {eta}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_prefix("strato paper");
    let started = std::time::Instant::now();
    let mut results = run_all(&base, &jobs, Some((&opts.out, opts.csv_interval)), &bar)?;
    bar.set_prefix("strato paper: with real sensors");
    let sensors = real_sensors::run(&base);
    bar.set_prefix("strato paper: station keeping");
    let station = station_keeping::StationKeeping::run()?;
    bar.finish_and_clear();
    let elapsed = started.elapsed().as_secs_f64();

    let (tuned_runs, results): (Vec<RunResult>, Vec<RunResult>) =
        results.drain(..).partition(|r| r.job.controller.is_some());
    let (mut continuous, sampled): (Vec<RunResult>, Vec<RunResult>) =
        results.into_iter().partition(|r| r.job.measurement == Measurement::Continuous);
    let metrics = |law: Law| -> Result<strato_core::Metrics, String> {
        let r = continuous.iter().find(|r| r.job.law == law).expect("ran");
        match &r.outcome {
            Ok(f) => Ok(f.metrics),
            Err(e) => Err(format!("{} continuous: {}", law.name(), crate::simulate::refusal(e.t, &e.error))),
        }
    };
    let (bnft, bsmc) = (metrics(Law::Bnftsmc)?, metrics(Law::Bsmc)?);
    let title = format!(
        "Table 2, paper scenario, continuous measurement (the paper's analysis), {} s, dt = {} ms",
        opts.duration,
        opts.dt * 1e3
    );
    let mut text = table::render(&title, &bsmc, &bnft, true);
    text += "Our airship parameters are assumed (docs/model.md), so the paper's digits are not expected;\n\
             the comparison is printed as it comes out, nothing tuned.\n\n";
    let tuned_metrics = |law: Law| -> Result<strato_core::Metrics, String> {
        let r = tuned_runs.iter().find(|r| r.job.law == law).ok_or("no tuned run")?;
        r.outcome.as_ref().map(|f| f.metrics).map_err(|e| crate::simulate::refusal(e.t, &e.error))
    };
    let (tuned_bsmc, tuned_bnft) = (tuned_metrics(Law::Bsmc), tuned_metrics(Law::Bnftsmc));
    let runs = tuned::Runs { paper: (&bsmc, &bnft), tuned: (&tuned_bsmc, &tuned_bnft) };
    text += &tuned::section(&base, &gains, &runs);
    text.push('\n');
    let sweep = deployed::Sweep::new(&base, sampled);
    text += &sweep.table();
    let statement = sweep.statement();
    text += &format!("\n{}\n", statement.join("\n"));
    text += &format!("\n{}", station.table());
    text += &format!("\n{}", sensors.table());

    let traces: Vec<Trace> = continuous.iter_mut().filter_map(|r| r.trace.take()).collect();
    let cfg = base.controller;
    let mut figs =
        figures::write_all(&opts.out, &traces, &cfg.u_max, &cfg.u_min).map_err(|e| format!("figures: {e}"))?;
    let (file, caption) = deployed::FIGURE;
    sweep.figure(&opts.out.join(file)).map_err(|e| format!("{file}: {e}"))?;
    figs.push((file.to_string(), caption.to_string()));
    let deployed_file = file;
    let (file, caption) = station_keeping::FIGURE;
    station.figure(&opts.out.join(file)).map_err(|e| format!("{file}: {e}"))?;
    figs.push((file.to_string(), caption.to_string()));
    let (file, caption) = real_sensors::FIGURE;
    sensors.figure(&opts.out.join(file)).map_err(|e| format!("{file}: {e}"))?;
    figs.push((file.to_string(), caption.to_string()));
    let report_path = opts.out.join("report.html");
    std::fs::write(&report_path, report::html(&text, &figs, &[(deployed_file.to_string(), statement)]))
        .map_err(|e| format!("{}: {e}", report_path.display()))?;
    let csvs = jobs.iter().filter(|j| j.csv).count();
    text += &format!(
        "\n{} runs in {elapsed:.1} s on {} threads. Wrote {csvs} CSVs, {} figures and {} into {}\n",
        jobs.len() as u64 + sensors.runs() + station.runs(),
        rayon::current_num_threads(),
        figs.len(),
        report_path.file_name().and_then(|f| f.to_str()).unwrap_or("report.html"),
        opts.out.display()
    );
    Ok(text)
}
