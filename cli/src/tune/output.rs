//! What a finished tune writes: history.csv (every evaluation), tuned.toml (a scenario `strato
//! simulate` runs as is), the held-out comparison and report.html with its figures (plotters
//! SVG). Everything here is a function of the state, so it is the same bytes for any thread
//! count, resume history or runner.
use super::objective::{self, Score};
use super::problem::{tuned_scenario, Tune};
use super::space::Space;
use super::state::{Record, State};
use crate::campaign::Case;
use plotters::prelude::*;
use std::path::Path;

/// The held-out result of one set of gains.
struct HeldOut {
    score: Score,
    refused: Option<String>,
}

fn held_out(t: &Tune, cases: &[Case], z: &[f64]) -> HeldOut {
    match t.evaluate_on(cases, z).0 {
        Ok(s) => HeldOut { score: objective::score(&t.objective, &s), refused: None },
        Err(e) => HeldOut {
            score: Score {
                objective: t.objective.diverged_penalty,
                passed: 0,
                stopped: cases.len(),
                cases: cases.len(),
                rms_pos: f64::NAN,
                rms_att: f64::NAN,
                rms_pos_half: f64::NAN,
                first_stop: None,
            },
            refused: Some(e),
        },
    }
}

fn g(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.4e}")
    } else {
        "-".into()
    }
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| format!("{v}"))
}

fn history_csv(space: &Space, base: &strato_core::ControllerConfig, records: &[&Record]) -> String {
    let mut s = String::from("index,generation,run,");
    for n in space.names() {
        s += &n;
        s.push(',');
    }
    s += "objective,value,pass_rate,passed,stopped,cases,rms_pos,rms_att,status\n";
    for r in records {
        let (zc, _) = space.clamp(&r.z);
        let vals: Vec<String> = space.values(&zc, base).iter().map(|v| format!("{v}")).collect();
        s += &format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            r.index,
            r.generation,
            r.run,
            vals.join(","),
            r.objective,
            r.value,
            r.passed as f64 / r.cases.max(1) as f64,
            r.passed,
            r.stopped,
            r.cases,
            opt(r.rms_pos),
            opt(r.rms_att),
            r.status
        );
    }
    s
}

/// Writes the outputs; returns the summary printed on stdout.
pub fn finish(t: &Tune, state: &State, held: &[Case], out: &Path) -> Result<String, String> {
    let records: Vec<&Record> = state.records.values().filter(|r| r.index < t.budget).collect();
    let Some(best) = records.iter().copied().min_by(|a, b| a.value.total_cmp(&b.value).then(a.index.cmp(&b.index)))
    else {
        return Err("no evaluation yet".into());
    };
    let dim = t.space.dims.len();
    let zero = vec![0.0; dim];
    // The starting gains on the tuning cases (not an evaluation of the budget).
    let start = t.evaluate(&super::state::AskLine { index: 0, generation: 0, run: 0, z: zero.clone() });
    let start = Some(&start);
    let (best_z, _) = t.space.clamp(&best.z);
    let refused: Vec<&&Record> = records.iter().filter(|r| r.status.starts_with("refused")).collect();
    let restarts = records.iter().map(|r| r.run).max().unwrap_or(0);
    let generations = records.iter().map(|r| r.generation).max().map_or(0, |g| g + 1);

    let mut text = format!(
        "strato tune {} --law {} --budget {} --seed {}: {} parameters ({})\n",
        t.name,
        t.law.name(),
        t.budget,
        t.seed,
        dim,
        t.space.names().join(", ")
    );
    text += &format!("objective: {}, over {} cases\n", t.objective.describe(t.cfg.criteria.after), t.cases.len());
    text += &format!(
        "evaluations: {} in {generations} generations, {restarts} restarts (IPOP-CMA-ES); {} refused by core{}\n",
        records.len(),
        refused.len(),
        refused.first().map_or(String::new(), |r| format!(" (first: evaluation {}, {})", r.index, r.status))
    );
    text += &format!(
        "best: evaluation {} (generation {}): objective {} (start: {}), pass rate {}/{}\n\n",
        best.index,
        best.generation,
        g(best.objective),
        start.map_or("-".into(), |s| g(s.objective)),
        best.passed,
        best.cases
    );
    text += &format!("{:<26}{:>14}{:>14}  allowed (core)\n", "parameter", "start", "tuned");
    let tuned_vals = t.space.values(&best_z, &t.base());
    let start_vals = t.space.values(&zero, &t.base());
    for ((d, v), s0) in t.space.dims.iter().zip(&tuned_vals).zip(&start_vals) {
        let allowed = strato_core::schema::find(&strato_core::schema::CONTROLLER, d.key).map_or("", |p| p.allowed);
        text += &format!("{:<26}{:>14}{:>14}  {allowed}\n", d.name, g(*s0), g(*v));
    }
    let h_start = held_out(t, held, &zero);
    let h_tuned = held_out(t, held, &best.z);
    let duration = held.first().map_or(t.cfg.scenario.duration, |c| c.scenario.duration);
    text += &format!(
        "\nheld-out: {} cases of {duration} s on seeds disjoint from the {} tuning seeds\n",
        held.len(),
        t.cases.len()
    );
    let after = t.cfg.criteria.after;
    text += &format!(
        "{:<8}{:>12}{:>11}{:>24}{:>26}{:>24}\n",
        "gains",
        "objective",
        "pass rate",
        format!("RMS |zeta_e| t>={after} s"),
        format!("RMS |zeta_e| t>={} s", duration / 2.0),
        format!("RMS |gamma_e| t>={after} s")
    );
    for (name, h) in [("start", &h_start), ("tuned", &h_tuned)] {
        let s = &h.score;
        text += &format!(
            "{:<8}{:>12}{:>11}{:>24}{:>26}{:>24}\n",
            name,
            g(s.objective),
            format!("{}/{}", s.passed, s.cases),
            g(s.rms_pos),
            g(s.rms_pos_half),
            g(s.rms_att)
        );
        if let Some(e) = &h.refused {
            text += &format!("  ({name} refused: {e})\n");
        }
    }
    text += "(RMS columns: mean over the cases that ran to the end.)\n";

    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let write = |name: &str, body: &str| std::fs::write(out.join(name), body).map_err(|e| format!("{name}: {e}"));
    write("history.csv", &history_csv(&t.space, &t.base(), &records))?;
    let scenario = tuned_scenario(t, &best.z);
    let mut toml = format!(
        "# Tuned by `strato tune {} --law {} --budget {} --seed {}` (IPOP-CMA-ES, {} evaluations over {} cases).\n\
         # Objective: {}.\n\
         # Best: evaluation {}, objective {} (start {}); held-out ({} cases of {duration} s): objective {} (start {}),\n\
         # RMS |zeta_e| over t >= {after} s {} m (start {} m). Run it with `strato simulate FILE`.\n",
        t.name,
        t.law.name(),
        t.budget,
        t.seed,
        records.len(),
        t.cases.len(),
        t.objective.describe(after),
        best.index,
        g(best.objective),
        start.map_or("-".into(), |s| g(s.objective)),
        held.len(),
        g(h_tuned.score.objective),
        g(h_start.score.objective),
        g(h_tuned.score.rms_pos),
        g(h_start.score.rms_pos),
    );
    let body = crate::scenario_file::render(&scenario);
    // render's own header describes the default scenario: keep its commented body only.
    for l in body.lines().skip_while(|l| l.starts_with('#')) {
        toml += l;
        toml.push('\n');
    }
    write("tuned.toml", &toml)?;
    report(t, &records, out, &text).map_err(|e| format!("report: {e}"))?;
    Ok(text)
}

type Res = Result<(), Box<dyn std::error::Error>>;

/// Best of each generation and best so far.
fn per_generation(records: &[&Record]) -> Vec<(u64, f64, f64, usize)> {
    let mut out: Vec<(u64, f64, f64, usize)> = Vec::new();
    let mut so_far = f64::INFINITY;
    let mut best_index = 0;
    for r in records {
        if r.value < so_far {
            so_far = r.value;
            best_index = r.index as usize;
        }
        match out.last_mut() {
            Some(last) if last.0 == r.generation => {
                last.1 = last.1.min(r.value);
                last.2 = so_far;
                last.3 = best_index;
            }
            _ => out.push((r.generation, r.value, so_far, best_index)),
        }
    }
    out
}

fn objective_svg(path: &Path, gens: &[(u64, f64, f64, usize)]) -> Res {
    let root = SVGBackend::new(path, (900, 420)).into_drawing_area();
    root.fill(&WHITE)?;
    let lo = gens.iter().map(|g| g.2).fold(f64::INFINITY, f64::min).max(1e-300);
    let hi = gens.iter().map(|g| g.1).fold(f64::NEG_INFINITY, f64::max).max(lo * 10.0);
    let n = gens.len().max(2) as f64;
    let mut chart = ChartBuilder::on(&root)
        .caption("objective per generation", ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..n - 1.0, (lo * 0.8..hi * 1.25).log_scale())?;
    chart.configure_mesh().x_desc("generation").y_desc("objective (+ box penalty)").draw()?;
    chart
        .draw_series(LineSeries::new(gens.iter().map(|g| (g.0 as f64, g.1)), RGBColor(31, 90, 200)))?
        .label("best of the generation")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RGBColor(31, 90, 200)));
    chart
        .draw_series(LineSeries::new(gens.iter().map(|g| (g.0 as f64, g.2)), RGBColor(210, 50, 40)))?
        .label("best so far")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RGBColor(210, 50, 40)));
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
    root.present()?;
    Ok(())
}

fn params_svg(path: &Path, space: &Space, records: &[&Record], gens: &[(u64, f64, f64, usize)]) -> Res {
    let root = SVGBackend::new(path, (900, 480)).into_drawing_area();
    root.fill(&WHITE)?;
    let by_index = |i: usize| records.iter().find(|r| r.index as usize == i);
    let series: Vec<Vec<(f64, f64)>> = (0..space.dims.len())
        .map(|d| gens.iter().filter_map(|g| by_index(g.3).map(|r| (g.0 as f64, space.clamp(&r.z).0[d]))).collect())
        .collect();
    let (lo, hi) = series.iter().flatten().fold((-0.5f64, 0.5f64), |(a, b), p| (a.min(p.1), b.max(p.1)));
    let n = gens.len().max(2) as f64;
    let mut chart = ChartBuilder::on(&root)
        .caption("best-so-far parameters per generation (internal coordinates)", ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .right_y_label_area_size(10)
        .build_cartesian_2d(0.0..n - 1.0, lo - 0.1..hi + 0.1)?;
    chart.configure_mesh().x_desc("generation").y_desc("ln(value/start); k: (value-start)/0.25").draw()?;
    for (d, pts) in series.iter().enumerate() {
        let c = Palette99::pick(d).to_rgba();
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), c))?
            .label(space.dims[d].name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

fn report(t: &Tune, records: &[&Record], out: &Path, text: &str) -> Res {
    let gens = per_generation(records);
    objective_svg(&out.join("tune_objective.svg"), &gens)?;
    params_svg(&out.join("tune_parameters.svg"), &t.space, records, &gens)?;
    let mut html = String::from(
        "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>Strato tune</title>\
         <link rel=\"icon\" href=\"data:,\"><style>body{font-family:sans-serif;max-width:1100px;margin:2em auto}\
         pre{background:#f4f4f4;padding:1em;white-space:pre;overflow-x:auto}img{width:100%}</style></head><body>\
         <h1>Strato tune</h1><p>Every evaluation is in <code>history.csv</code>; the tuned scenario is \
         <code>tuned.toml</code>. The before/after table and the held-out comparison:</p><pre>",
    );
    html += &text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
    html += "</pre>\n<img src=\"tune_objective.svg\" alt=\"objective per generation\">\n\
             <img src=\"tune_parameters.svg\" alt=\"parameters over generations\">\n</body></html>\n";
    std::fs::write(out.join("report.html"), html)?;
    Ok(())
}
