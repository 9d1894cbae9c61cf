//! The runs of `strato paper`: a job (law, measurement, observer, sample time, what to keep), one
//! run to its end or to core's refusal with its CSV and decimated trace, and all of them on the
//! rayon pool, the costliest first.
use super::figures::Trace;
use crate::simulate::csv::CsvSink;
use indicatif::ProgressBar;
use plotters::style::RGBColor;
use rayon::prelude::*;
use strato_core::{ControllerConfig, Law, Measurement, Metrics, ObserverKind, Scenario, Simulation, StepError};

/// A run that reached the end.
#[derive(Debug, Clone, Copy)]
pub struct Finished {
    /// Its metrics.
    pub metrics: Metrics,
    /// RMS over the samples with t >= duration/2 of |x2 - x2_hat| over the three position
    /// channels [m/s] (x2_hat: the estimate the law used at that sample).
    pub velocity_error: f64,
}

/// A run that core refused.
#[derive(Debug, Clone, Copy)]
pub struct Refused {
    /// Time of the refused step \[s\].
    pub t: f64,
    /// Why.
    pub error: StepError,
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
    /// Gains other than the base scenario's (the "Tuned" section's runs).
    pub controller: Option<ControllerConfig>,
}

impl Job {
    /// The run's scenario.
    pub fn scenario(&self, base: &Scenario) -> Scenario {
        let mut sc = *base;
        if let Some(c) = self.controller {
            sc.controller = c;
        }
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
