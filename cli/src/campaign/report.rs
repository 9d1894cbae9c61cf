//! The summary of a campaign (pass rate overall and per law and controller setup, throughput,
//! percentiles of each metric, the worst cases with their seeds) and its HTML report with
//! histograms and scatter plots (plotters SVG).
use super::run::{CaseStatus, METRIC_COLUMNS};
use super::{CampaignConfig, Setup};
use plotters::prelude::*;
use serde::de::{value, Deserialize, IntoDeserializer};
use std::path::Path;
use strato_core::{Measurement, ObserverKind};

fn column(rows: &[Vec<String>], header: &[String], name: &str) -> Vec<Option<f64>> {
    let i = header.iter().position(|h| h == name).expect("known column");
    rows.iter().map(|r| r[i].parse::<f64>().ok().filter(|v| v.is_finite())).collect()
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let k = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[k]
}

/// How fast the cases of this invocation ran.
#[derive(Debug, Clone, PartialEq)]
pub struct Throughput {
    /// Cases run (not those reused from an earlier, interrupted run).
    pub cases: usize,
    /// Wall time \[s\].
    pub seconds: f64,
    /// What ran them ("2 threads", "2 Dask workers").
    pub on: String,
}

/// (law, measurement, dt, observer) of a row.
type SetupKey = (String, String, f64, String);

/// Pass rate per (law, measurement, dt, observer), in law, measurement, dt, observer order.
fn pass_rates(header: &[String], rows: &[Vec<String>]) -> String {
    let at = |n: &str| header.iter().position(|h| h == n).expect("known column");
    let (law, meas, dt, obs, pass) = (at("law"), at("measurement"), at("dt"), at("observer"), at("pass"));
    let mut groups: Vec<(SetupKey, usize, usize)> = Vec::new();
    for r in rows {
        let key = (r[law].clone(), r[meas].clone(), r[dt].parse::<f64>().unwrap_or(f64::NAN), r[obs].clone());
        let passed = usize::from(r[pass] == "1");
        match groups
            .iter_mut()
            .find(|g| g.0 .0 == key.0 && g.0 .1 == key.1 && g.0 .2.to_bits() == key.2.to_bits() && g.0 .3 == key.3)
        {
            Some(g) => {
                g.1 += 1;
                g.2 += passed;
            }
            None => groups.push((key, 1, passed)),
        }
    }
    groups.sort_by(|a, b| {
        let (x, y) = (&a.0, &b.0);
        (&x.0, &x.1, &x.3).cmp(&(&y.0, &y.1, &y.3)).then(x.2.total_cmp(&y.2))
    });
    let mut s = format!(
        "pass rate by law and controller:\n  {:<10}{:<36}{:>7}{:>8}{:>9}\n",
        "law", "setup", "cases", "passed", "rate"
    );
    for ((l, m, d, o), n, p) in groups {
        s += &format!(
            "  {:<10}{:<36}{:>7}{:>8}{:>8.1} %\n",
            l,
            setup_label(&m, d, &o),
            n,
            p,
            100.0 * p as f64 / n as f64
        );
    }
    s
}

/// A CSV field as a core enum by its scenario-file name.
fn parse<'a, T: Deserialize<'a>>(text: &'a str) -> Option<T> {
    let d: value::StrDeserializer<'a, value::Error> = text.into_deserializer();
    T::deserialize(d).ok()
}

/// The label of a row's setup; fields no run of ours writes are shown as they are.
fn setup_label(measurement: &str, dt: f64, observer: &str) -> String {
    match (parse::<Measurement>(measurement), parse::<ObserverKind>(observer)) {
        (Some(m), Some(o)) => Setup::label(m, dt, o),
        _ => format!("{measurement} {dt} s, {observer}"),
    }
}

/// The text summary.
pub fn summary(
    cfg: &CampaignConfig,
    config_path: &str,
    header: &[String],
    rows: &[Vec<String>],
    speed: Option<&Throughput>,
) -> String {
    let status = header.iter().position(|h| h == "status").expect("status");
    let reason = status + 1;
    let status_of = |r: &Vec<String>| CaseStatus::parse(&r[status]);
    let failed = rows.iter().filter(|r| status_of(r) == Some(CaseStatus::Error)).count();
    let pass = column(rows, header, "pass").iter().filter(|v| **v == Some(1.0)).count();
    let mut s = format!(
        "{} cases, {} ran to the end, {} stopped with an error (divergence, non-finite state, singular attitude)\n\
         pass rate {:.1} % ({} of {}): |zeta_e| < {} m for good after {} s and no divergence\n\n",
        rows.len(),
        rows.len() - failed,
        failed,
        100.0 * pass as f64 / rows.len().max(1) as f64,
        pass,
        rows.len(),
        cfg.criteria.max_position_error,
        cfg.criteria.after
    );
    s += &pass_rates(header, rows);
    if let Some(t) = speed {
        s += &if t.cases == 0 {
            "throughput: no case run by this call (every row reused from an earlier run)\n".to_string()
        } else {
            format!(
                "throughput: {} cases in {:.1} s on {} = {:.1} cases per second\n",
                t.cases,
                t.seconds,
                t.on,
                t.cases as f64 / t.seconds.max(1e-9)
            )
        };
    }
    s.push('\n');
    s += &format!("{:<18}{:>13}{:>13}{:>13}{:>13}\n", "metric", "p5", "p50", "p95", "max");
    for name in METRIC_COLUMNS.iter().filter(|n| **n != "pass") {
        let mut v: Vec<f64> = column(rows, header, name).into_iter().flatten().collect();
        if v.is_empty() {
            s += &format!("{name:<18}{:>13}\n", "-");
            continue;
        }
        v.sort_by(|a, b| a.total_cmp(b));
        s += &format!(
            "{name:<18}{:>13.4e}{:>13.4e}{:>13.4e}{:>13.4e}\n",
            percentile(&v, 0.05),
            percentile(&v, 0.5),
            percentile(&v, 0.95),
            v[v.len() - 1]
        );
    }
    // Worst: failed first, then by final position error.
    let fe = column(rows, header, "final_pos_error");
    let mut order: Vec<usize> = (0..rows.len()).collect();
    order.sort_by(|&a, &b| {
        let key = |i: usize| {
            (
                status_of(&rows[i]) != Some(CaseStatus::Error),
                status_of(&rows[i]) == Some(CaseStatus::Passed),
                -(fe[i].unwrap_or(f64::INFINITY)),
            )
        };
        key(a).partial_cmp(&key(b)).unwrap_or(std::cmp::Ordering::Equal)
    });
    s += "\nworst cases (replay one alone with the command shown):\n";
    for &i in order.iter().take(10) {
        let r = &rows[i];
        let what = match status_of(r) {
            Some(CaseStatus::Passed) => format!("passed, final |zeta_e| = {:.4e} m", fe[i].unwrap_or(f64::NAN)),
            _ => format!("{}: {}", r[status], r[reason]),
        };
        s += &format!(
            "  case {:>5} seed {:>20}  {}\n      strato simulate {} --case {}\n",
            r[0], r[1], what, config_path, r[1]
        );
    }
    s
}

type Res = Result<(), Box<dyn std::error::Error>>;

fn histogram(path: &Path, name: &str, values: &[f64]) -> Res {
    let root = SVGBackend::new(path, (520, 340)).into_drawing_area();
    root.fill(&WHITE)?;
    let (lo, hi) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let (lo, hi) = if values.is_empty() {
        (0.0, 1.0)
    } else if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, lo + 0.5)
    };
    let bins = 20usize;
    let w = (hi - lo) / bins as f64;
    let mut counts = vec![0u32; bins];
    for &v in values {
        counts[(((v - lo) / w) as usize).min(bins - 1)] += 1;
    }
    let top = *counts.iter().max().unwrap_or(&1) as f64 * 1.1 + 1.0;
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("{name} ({} cases)", values.len()), ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d(lo..hi, 0.0..top)?;
    chart.configure_mesh().x_desc(name).y_desc("cases").draw()?;
    chart.draw_series(counts.iter().enumerate().map(|(i, &c)| {
        let x0 = lo + i as f64 * w;
        Rectangle::new([(x0, 0.0), (x0 + w, c as f64)], RGBColor(31, 90, 200).mix(0.7).filled())
    }))?;
    root.present()?;
    Ok(())
}

fn scatter(path: &Path, x_name: &str, y_name: &str, pts: &[(f64, f64, bool)]) -> Res {
    let root = SVGBackend::new(path, (520, 340)).into_drawing_area();
    root.fill(&WHITE)?;
    let range = |it: &mut dyn Iterator<Item = f64>| {
        let (a, b) = it.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
        if !a.is_finite() {
            (0.0, 1.0)
        } else if b > a {
            (a - 0.05 * (b - a), b + 0.05 * (b - a))
        } else {
            (a - 0.5, a + 0.5)
        }
    };
    let (x0, x1) = range(&mut pts.iter().map(|p| p.0));
    let (y0, y1) = range(&mut pts.iter().map(|p| p.1));
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("{y_name} vs {x_name}"), ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart.configure_mesh().x_desc(x_name).y_desc(y_name).draw()?;
    chart.draw_series(pts.iter().map(|&(x, y, pass)| {
        let c = if pass { RGBColor(31, 90, 200) } else { RGBColor(210, 50, 40) };
        Circle::new((x, y), 3, c.filled())
    }))?;
    root.present()?;
    Ok(())
}

/// Writes `report.html` and its SVGs into `dir`.
pub fn write(
    dir: &Path,
    cfg: &CampaignConfig,
    header: &[String],
    rows: &[Vec<String>],
    summary: &str,
) -> Result<(), String> {
    let e = |e: Box<dyn std::error::Error>| e.to_string();
    let mut imgs = Vec::new();
    for name in ["final_pos_error", "iae_pos", "iae_att", "ise_force", "ise_torque", "tv_torque", "settle_1m"] {
        let v: Vec<f64> = column(rows, header, name).into_iter().flatten().collect();
        let file = format!("hist_{name}.svg");
        histogram(&dir.join(&file), name, &v).map_err(e)?;
        imgs.push(file);
    }
    let pass = column(rows, header, "pass");
    for key in cfg.vary.keys() {
        let x = column(rows, header, key);
        for metric in ["final_pos_error", "iae_pos"] {
            let y = column(rows, header, metric);
            let pts: Vec<(f64, f64, bool)> =
                x.iter().zip(&y).zip(&pass).filter_map(|((a, b), p)| Some((((*a)?), (*b)?, *p == Some(1.0)))).collect();
            let file = format!("scatter_{}_{metric}.svg", key.replace('.', "_"));
            scatter(&dir.join(&file), key, metric, &pts).map_err(e)?;
            imgs.push(file);
        }
    }
    let mut html = String::from(
        "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>Strato campaign</title>\
         <link rel=\"icon\" href=\"data:,\"><style>body{font-family:sans-serif;max-width:1100px;margin:2em auto}\
         pre{background:#f4f4f4;padding:1em;white-space:pre-wrap}img{width:49%}</style></head><body>\
         <h1>Strato robustness campaign</h1><p>Blue: passed, red: failed. Rows in <code>cases.csv</code>.</p><pre>",
    );
    html += &summary.replace('&', "&amp;").replace('<', "&lt;");
    html += "</pre>\n";
    for f in imgs {
        html += &format!("<img src=\"{f}\" alt=\"{f}\">\n");
    }
    html += "</body></html>\n";
    std::fs::write(dir.join("report.html"), html).map_err(|e| e.to_string())
}
