//! `strato paper`: the paper's scenario (docs/scenario.md) for BNFTSMC and BSMC. Table 2 comes
//! from `continuous` measurement (the paper's analysis: plant, ESO and auxiliary system in one
//! RK4 step); "As deployed" runs the same laws as a digital controller (`sampled`), with the
//! paper's ESO and the discrete observer, from 5 Hz to 5 kHz ([`deployed`]). CSVs,
//! figures 4-18 and `report.html`. All runs go through one rayon pool.
pub mod deployed;
pub mod figures;
pub mod real_sensors;
pub mod report;
pub mod table;

use crate::simulate::csv::CsvSink;
use deployed::{Finished, Refused};
use figures::Trace;
use indicatif::{ProgressBar, ProgressStyle};
use plotters::style::RGBColor;
use rayon::prelude::*;
use std::path::PathBuf;
use strato_core::{Law, Measurement, ObserverKind, Scenario, Simulation};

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

/// One run to do.
#[derive(Debug, Clone, Copy)]
pub struct Job {
    /// Law.
    pub law: Law,
    /// Measurement mode.
    pub measurement: Measurement,
    /// Observer (sampled runs; continuous ones integrate the paper's ESO).
    pub observer: ObserverKind,
    /// Sample time \[s\].
    pub dt: f64,
    /// Write a CSV of this run.
    pub csv: bool,
    /// Keep decimated samples for figures 4-17.
    pub trace: bool,
}

impl Job {
    /// The run's scenario.
    pub fn scenario(&self, base: &Scenario) -> Scenario {
        let mut sc = *base;
        sc.controller.law = self.law;
        sc.measurement = self.measurement;
        sc.controller.observer = self.observer;
        sc.dt = self.dt;
        sc
    }

    fn csv_name(&self) -> String {
        match self.measurement {
            Measurement::Continuous => format!("{}_continuous.csv", self.law.name()),
            Measurement::Sampled => {
                format!("{}_sampled_{}_{}hz.csv", self.law.name(), self.observer.name(), (1.0 / self.dt).round())
            }
        }
    }

    /// Relative cost: samples plus plant RK4 steps (the plant substeps at most max_step).
    fn cost(&self, base: &Scenario) -> f64 {
        let sc = self.scenario(base);
        let substeps = match self.measurement {
            Measurement::Continuous => 1.0,
            Measurement::Sampled => (sc.dt / sc.plant_step()).ceil().max(1.0),
        };
        sc.steps() as f64 * (1.0 + substeps)
    }
}

/// What one run produced.
pub struct RunResult {
    /// What was run.
    pub job: Job,
    /// The metrics, or where and why core refused the run.
    pub outcome: Result<Finished, Refused>,
    /// Decimated samples for the figures (when asked for).
    pub trace: Option<Trace>,
    /// Core's advice on this sample time (sampled runs), as `strato simulate` prints it.
    pub advice: Option<strato_core::SamplingAdvice>,
}

/// The colour of a law in every figure.
pub fn law_color(law: Law) -> RGBColor {
    match law {
        Law::Bnftsmc => RGBColor(31, 90, 200),
        Law::Bsmc => RGBColor(210, 50, 40),
    }
}

/// Runs one job to its end or to core's refusal; Err only for an output error.
pub fn run_one(
    base: &Scenario,
    job: &Job,
    out: Option<(&std::path::Path, f64)>,
    bar: &ProgressBar,
) -> Result<RunResult, String> {
    let sc = job.scenario(base);
    let mut sim = Simulation::new(&sc).map_err(|e| e.to_string())?;
    let advice = match sc.measurement {
        Measurement::Sampled => sim.controller().sampling_advice(sc.dt),
        Measurement::Continuous => None,
    };
    let mut csv = match (job.csv, out) {
        (true, Some((dir, interval))) => {
            let path = dir.join(job.csv_name());
            let every = if interval <= 0.0 { 1 } else { (interval / sc.dt).round().max(1.0) as u64 };
            Some((CsvSink::create(&path, every, sc.dt).map_err(|e| format!("{}: {e}", path.display()))?, path))
        }
        _ => None,
    };
    // At most ~5000 plotted points per run whatever the duration (bounded memory).
    let plot_every = ((sc.steps() / 5000).max(1)).max((0.02 / sc.dt).round() as u64);
    let mut rows = Vec::new();
    let half = sc.duration / 2.0;
    let (mut sum_sq, mut n_half) = (0.0f64, 0u64);
    let mut io_err = None;
    let mut k = 0u64;
    let chunk = 2000;
    let mut refused = None;
    while !sim.is_finished() {
        let before = sim.step_index();
        let r = sim.run_steps(chunk, |s| {
            if job.trace && k % plot_every == 0 {
                rows.push(s.values());
            }
            if s.t >= half {
                let e = &s.x2_err;
                sum_sq += e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
                n_half += 1;
            }
            if let Some((c, _)) = csv.as_mut() {
                if let Err(e) = c.push(s) {
                    io_err.get_or_insert(e);
                }
            }
            k += 1;
        });
        bar.inc(sim.step_index() - before);
        if let Err(e) = r {
            refused = Some(Refused { t: sim.time(), error: e });
            break;
        }
    }
    if let Some((c, path)) = csv {
        if let Some(e) = io_err {
            return Err(format!("{}: {e}", path.display()));
        }
        c.finish(&sim).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    let outcome = match refused {
        Some(r) => {
            bar.inc(sim.total_steps() - sim.step_index());
            Err(r)
        }
        None => Ok(Finished {
            metrics: sim.metrics(),
            velocity_error: if n_half > 0 { (sum_sq / n_half as f64).sqrt() } else { f64::NAN },
        }),
    };
    let trace = job.trace.then(|| Trace { label: job.law.name().to_uppercase(), color: law_color(job.law), rows });
    Ok(RunResult { job: *job, outcome, trace, advice })
}

/// Runs every job on the rayon pool, the costliest first so the last to finish are short.
pub fn run_all(
    base: &Scenario,
    jobs: &[Job],
    out: Option<(&std::path::Path, f64)>,
    bar: &ProgressBar,
) -> Result<Vec<RunResult>, String> {
    let mut order: Vec<usize> = (0..jobs.len()).collect();
    order.sort_by(|&a, &b| jobs[b].cost(base).total_cmp(&jobs[a].cost(base)));
    let mut done: Vec<(usize, RunResult)> = order
        .par_iter()
        .with_max_len(1)
        .map(|&i| run_one(base, &jobs[i], out, bar).map(|r| (i, r)))
        .collect::<Result<_, _>>()?;
    done.sort_by_key(|(i, _)| *i);
    Ok(done.into_iter().map(|(_, r)| r).collect())
}

/// The jobs of `strato paper`: the two continuous runs, then the sampled sweep.
pub fn jobs(opts: &PaperOptions) -> Vec<Job> {
    let mut v = Vec::new();
    for law in [Law::Bnftsmc, Law::Bsmc] {
        v.push(Job {
            law,
            measurement: Measurement::Continuous,
            observer: ObserverKind::Eso,
            dt: opts.dt,
            csv: true,
            trace: true,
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
    let jobs = jobs(opts);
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
    bar.finish_and_clear();
    let elapsed = started.elapsed().as_secs_f64();

    let (mut continuous, sampled): (Vec<RunResult>, Vec<RunResult>) =
        results.drain(..).partition(|r| r.job.measurement == Measurement::Continuous);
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
    let sweep = deployed::Sweep::new(&base, sampled);
    text += &sweep.table();
    let statement = sweep.statement();
    text += &format!("\n{}\n", statement.join("\n"));
    text += &format!("\n{}", sensors.table());

    let traces: Vec<Trace> = continuous.iter_mut().filter_map(|r| r.trace.take()).collect();
    let cfg = base.controller;
    let mut figs =
        figures::write_all(&opts.out, &traces, &cfg.u_max, &cfg.u_min).map_err(|e| format!("figures: {e}"))?;
    let (file, caption) = deployed::FIGURE;
    sweep.figure(&opts.out.join(file)).map_err(|e| format!("{file}: {e}"))?;
    figs.push((file.to_string(), caption.to_string()));
    let deployed_file = file;
    let (file, caption) = real_sensors::FIGURE;
    sensors.figure(&opts.out.join(file)).map_err(|e| format!("{file}: {e}"))?;
    figs.push((file.to_string(), caption.to_string()));
    let report_path = opts.out.join("report.html");
    std::fs::write(&report_path, report::html(&text, &figs, &[(deployed_file.to_string(), statement)]))
        .map_err(|e| format!("{}: {e}", report_path.display()))?;
    let csvs = jobs.iter().filter(|j| j.csv).count();
    text += &format!(
        "\n{} runs in {elapsed:.1} s on {} threads. Wrote {csvs} CSVs, {} figures and {} into {}\n",
        jobs.len() as u64 + sensors.runs(),
        rayon::current_num_threads(),
        figs.len(),
        report_path.file_name().and_then(|f| f.to_str()).unwrap_or("report.html"),
        opts.out.display()
    );
    Ok(text)
}
