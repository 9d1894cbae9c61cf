//! `strato paper`: the paper's scenario (scenario.md) for BNFTSMC and BSMC, in `continuous` mode
//! (the paper's analysis) and `sampled` mode (a digital controller at the same dt); Table 2
//! beside the paper's, CSVs, figures 4-17 and `report.html`.
use crate::csv::CsvSink;
use crate::figures::{self, Trace};
use crate::{report, table};
use indicatif::{ProgressBar, ProgressStyle};
use plotters::style::RGBColor;
use std::path::PathBuf;
use strato_core::{Law, Measurement, Metrics, Scenario, Simulation};

/// Options of `strato paper`.
pub struct PaperOptions {
    /// Simulated time [s].
    pub duration: f64,
    /// Step [s].
    pub dt: f64,
    /// Output folder.
    pub out: PathBuf,
    /// CSV row interval [s] (0 = every step).
    pub csv_interval: f64,
}

/// What one run produced.
pub struct RunResult {
    /// Law.
    pub law: Law,
    /// Mode.
    pub measurement: Measurement,
    /// Metrics.
    pub metrics: Metrics,
    /// Largest |x2 - x2_hat| over the linear channels in the second half of the run [m/s].
    pub velocity_bias: f64,
    /// Decimated samples for the figures.
    pub trace: Trace,
}

fn color(law: Law) -> RGBColor {
    match law {
        Law::Bnftsmc => RGBColor(31, 90, 200),
        Law::Bsmc => RGBColor(210, 50, 40),
    }
}

fn run_one(base: &Scenario, law: Law, measurement: Measurement, opts: &PaperOptions, bar: &ProgressBar) -> Result<RunResult, String> {
    let mut sc = *base;
    sc.controller.law = law;
    sc.measurement = measurement;
    let mut sim = Simulation::new(&sc).map_err(|e| e.to_string())?;
    let csv_path = opts.out.join(format!("{}_{}.csv", law.name(), measurement.name()));
    let every = if opts.csv_interval <= 0.0 { 1 } else { (opts.csv_interval / sc.dt).round().max(1.0) as u64 };
    let mut csv = CsvSink::create(&csv_path, every).map_err(|e| format!("{}: {e}", csv_path.display()))?;
    // At most ~5000 plotted points per run whatever the duration (bounded memory).
    let plot_every = ((sc.steps() / 5000).max(1)).max((0.02 / sc.dt).round() as u64);
    let mut rows = Vec::with_capacity((sc.steps() / plot_every + 2) as usize);
    let half = sc.duration / 2.0;
    let mut bias = 0.0f64;
    let mut io_err = None;
    let mut k = 0u64;
    let chunk = 2000;
    while !sim.is_finished() {
        sim.run_steps(chunk, |s| {
            if k % plot_every == 0 {
                rows.push(s.values());
            }
            if s.t >= half {
                bias = bias.max(s.x2_err[0].abs()).max(s.x2_err[1].abs()).max(s.x2_err[2].abs());
            }
            if let Err(e) = csv.push(s) {
                io_err.get_or_insert(e);
            }
            k += 1;
        })
        .map_err(|e| format!("{} {}: step failed at t = {:.3} s: {e}", law.name(), measurement.name(), sim.time()))?;
        bar.inc(chunk);
    }
    if let Some(e) = io_err {
        return Err(format!("{}: {e}", csv_path.display()));
    }
    csv.finish().map_err(|e| e.to_string())?;
    Ok(RunResult {
        law,
        measurement,
        metrics: sim.metrics(),
        velocity_bias: bias,
        trace: Trace { label: law.name().to_uppercase(), color: color(law), rows },

    })
}

/// Runs the four simulations (in parallel) and writes everything.
pub fn run(opts: &PaperOptions) -> Result<String, String> {
    let mut base = Scenario::default();
    base.duration = opts.duration;
    base.dt = opts.dt;
    base.validate().map_err(|e| e.to_string())?;
    std::fs::create_dir_all(&opts.out).map_err(|e| format!("{}: {e}", opts.out.display()))?;
    let steps = base.steps();
    let bar = ProgressBar::new(4 * steps);
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:40}] {percent:>3}% {elapsed_precise} eta {eta}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_prefix("strato paper");
    let runs = [
        (Law::Bnftsmc, Measurement::Continuous),
        (Law::Bsmc, Measurement::Continuous),
        (Law::Bnftsmc, Measurement::Sampled),
        (Law::Bsmc, Measurement::Sampled),
    ];
    let results: Vec<Result<RunResult, String>> = std::thread::scope(|s| {
        let handles: Vec<_> = runs
            .iter()
            .map(|&(law, m)| {
                let (bar, base) = (&bar, &base);
                s.spawn(move || run_one(base, law, m, opts, bar))
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap_or_else(|_| Err("a run panicked".into()))).collect()
    });
    bar.finish_and_clear();
    let mut results: Vec<RunResult> = results.into_iter().collect::<Result<_, _>>()?;
    let find = |v: &[RunResult], l: Law, m: Measurement| v.iter().position(|r| r.law == l && r.measurement == m).expect("ran");
    let (bc, sc_) = (find(&results, Law::Bnftsmc, Measurement::Continuous), find(&results, Law::Bsmc, Measurement::Continuous));
    let (bs, ss) = (find(&results, Law::Bnftsmc, Measurement::Sampled), find(&results, Law::Bsmc, Measurement::Sampled));

    let title = format!(
        "Table 2, paper scenario, continuous measurement (the paper's analysis), {} s, dt = {} ms",
        opts.duration,
        opts.dt * 1e3
    );
    let mut text = table::render(&title, &results[sc_].metrics, &results[bc].metrics, true);
    text += "Our airship parameters are assumed (shared/spec/model.md), so the paper's digits are not expected;\n\
             the comparison is printed as it comes out, nothing tuned.\n\n";
    let title = format!("The same laws in sampled mode (a digital controller at dt = {} ms)", opts.dt * 1e3);
    text += &table::render(&title, &results[ss].metrics, &results[bs].metrics, false);
    let statement = sampling_statement(&base, &results[bc], &results[bs]);
    text += &format!("\n{statement}\n");

    let mut traces: Vec<Trace> = Vec::new();
    for law in [Law::Bnftsmc, Law::Bsmc] {
        let i = find(&results, law, Measurement::Continuous);
        traces.push(results.swap_remove(i).trace);
    }
    let cfg = base.controller;
    let figs = figures::write_all(&opts.out, &traces, &cfg.u_max, &cfg.u_min).map_err(|e| format!("figures: {e}"))?;
    let report_path = opts.out.join("report.html");
    std::fs::write(&report_path, report::html(&text, &figs)).map_err(|e| format!("{}: {e}", report_path.display()))?;
    text += &format!(
        "\nWrote {} CSVs, {} figures and {} into {}\n",
        4,
        figs.len(),
        report_path.file_name().and_then(|f| f.to_str()).unwrap_or("report.html"),
        opts.out.display()
    );
    Ok(text)
}

fn sampling_statement(base: &Scenario, cont: &RunResult, samp: &RunResult) -> String {
    let hl = base.controller.h * base.controller.l;
    let need = 0.1 / hl;
    format!(
        "What sampling does to the observer: in sampled mode the ESO sees y held over each {dt} ms step. With its \
         bandwidth h l = {hl} rad/s, h l dt = {hld} (> 0.1), so the sampled observer is biased: over the second half \
         of the run its velocity error reaches {bs:.3e} m/s (continuous mode: {bc:.3e} m/s), and BNFTSMC ends at \
         |zeta_e| = {ps:.3e} m instead of {pc:.3e} m. These gains need a sample time of at most {need:.1e} s \
         (h l dt <= 0.1); the bias falls roughly with dt^2.",
        dt = base.dt * 1e3,
        hld = hl * base.dt,
        bs = samp.velocity_bias,
        bc = cont.velocity_bias,
        ps = samp.metrics.final_position_error(),
        pc = cont.metrics.final_position_error(),
    )
}

