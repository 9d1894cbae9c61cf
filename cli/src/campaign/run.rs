//! Running a campaign: cases in parallel (rayon) with a progress bar, each caught on its own
//! (divergence, non-finite state, singular attitude become a failed row with the reason), rows
//! appended to the CSV as they finish so an interrupted campaign resumes without redoing them,
//! and the CSV rewritten in case order at the end (identical whatever the thread count). Each
//! case runs natively or through the FMUs (cosim.rs), with the same divergence check, criteria
//! and row. An external runner (the Dask client) uses the same pieces: `prepare`, `rows` for its
//! chunks, `finish`.
use super::stepper::Stepper;
use crate::campaign::{CampaignConfig, Case};
use crate::fmi::cosim::FmuPair;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;
use std::sync::Mutex;
use strato_core::{Metrics, Simulation};

/// Metric columns of the case CSV, after the drawn values.
pub const METRIC_COLUMNS: [&str; 17] = [
    "iae_pos",
    "iae_att",
    "itae_pos",
    "itae_att",
    "ise_force",
    "ise_torque",
    "final_pos_error",
    "final_att_error",
    "rms_pos",
    "rms_att",
    "settle_1m",
    "settle_0p1m",
    "peak_force",
    "peak_torque",
    "tv_force",
    "tv_torque",
    "pass",
];

/// The outcome of one case.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The metrics, when the run finished.
    pub metrics: Option<Metrics>,
    /// Why it stopped early (divergence, non-finite state, singular attitude, invalid case).
    pub failure: Option<String>,
    /// Why a finished case missed the criteria.
    pub missed: Option<String>,
    /// Whether it met the criteria.
    pub pass: bool,
}

fn norm3(v: &[f64]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn failed(why: String) -> Outcome {
    Outcome { metrics: None, failure: Some(why), missed: None, pass: false }
}

/// Runs one case to the end or to its first failure, natively or through the FMUs. Either way
/// the case is first built natively, so an invalid case is refused in core's words.
pub fn run_case(cfg: &CampaignConfig, case: &Case, fmus: Option<&FmuPair>) -> Outcome {
    let mut sim = match Simulation::new(&case.scenario) {
        Ok(s) => s,
        Err(e) => return failed(format!("invalid case: {e}")),
    };
    match fmus {
        None => drive(cfg, &mut sim),
        Some(pair) => match pair.start(case) {
            Ok(mut fmu_loop) => drive(cfg, &mut fmu_loop),
            Err(e) => failed(e),
        },
    }
}

fn drive(cfg: &CampaignConfig, sim: &mut dyn Stepper) -> Outcome {
    let limit = cfg.criteria.divergence;
    let mut diverged = None;
    while !sim.is_finished() && diverged.is_none() {
        if let Err(e) = sim.run_steps(1000, &mut |t, e1| {
            let e = norm3(&e1.as_slice()[..3]);
            // A NaN error counts as beyond the limit.
            let within = e <= limit;
            if !within && diverged.is_none() {
                diverged = Some((t, e));
            }
        }) {
            return failed(format!("{e} at t = {:.3} s", sim.time()));
        }
    }
    if let Some((t, e)) = diverged {
        return failed(format!("diverged: |zeta_e| = {e:.3e} m > {limit} m at t = {t:.3} s"));
    }
    let m = match sim.metrics() {
        Ok(m) => m,
        Err(e) => return failed(format!("{e} at t = {:.3} s", sim.time())),
    };
    // The metrics track when |zeta_e| stays below 1 m and 0.1 m (validate() allows only these).
    let settle = if cfg.criteria.max_position_error >= 1.0 { m.settle_1m } else { m.settle_0p1m };
    let pass = settle.is_some_and(|t| t <= cfg.criteria.after);
    let c = &cfg.criteria;
    let missed = (!pass).then(|| match settle {
        Some(t) => format!(
            "|zeta_e| stayed below {} m only from t = {t:.3} s (criterion: {} s)",
            c.max_position_error, c.after
        ),
        None => {
            format!("|zeta_e| never stayed below {} m (final {:.4e} m)", c.max_position_error, m.final_position_error())
        }
    });
    Outcome { metrics: Some(m), failure: None, missed, pass }
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| format!("{v}"))
}

/// The CSV header for a campaign.
pub fn header(cfg: &CampaignConfig) -> Vec<String> {
    let mut h: Vec<String> =
        ["index", "seed", "law", "measurement", "dt", "observer"].iter().map(|s| s.to_string()).collect();
    h.extend(cfg.vary.keys().cloned());
    h.push("status".into());
    h.push("reason".into());
    h.extend(METRIC_COLUMNS.iter().map(|s| s.to_string()));
    h
}

/// The `status` column of a case row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CaseStatus {
    /// Ran to the end and met the criteria.
    Passed,
    /// Ran to the end and missed them.
    Failed,
    /// Stopped early (divergence, non-finite state, singular attitude, invalid case).
    Error,
}

impl CaseStatus {
    const NAMES: [(CaseStatus, &'static str); 3] =
        [(CaseStatus::Passed, "passed"), (CaseStatus::Failed, "failed"), (CaseStatus::Error, "error")];

    /// The status of an outcome.
    pub fn of(o: &Outcome) -> Self {
        if o.failure.is_some() {
            CaseStatus::Error
        } else if o.pass {
            CaseStatus::Passed
        } else {
            CaseStatus::Failed
        }
    }

    /// Its text in the CSV.
    pub fn name(self) -> &'static str {
        Self::NAMES.iter().find(|n| n.0 == self).map_or("error", |n| n.1)
    }

    /// From the CSV text (None for anything else).
    pub fn parse(text: &str) -> Option<Self> {
        Self::NAMES.iter().find(|n| n.1 == text).map(|n| n.0)
    }
}

/// One CSV row (fields already escaped).
pub fn row(case: &Case, o: &Outcome) -> Vec<String> {
    let s = &case.scenario;
    // The observer the case ran: continuous measurement always integrates the paper's ESO.
    let observer = s.controller_config().observer.name();
    let mut r = vec![
        case.index.to_string(),
        case.seed.to_string(),
        s.controller.law.name().into(),
        s.measurement.name().into(),
        format!("{}", s.dt),
        observer.into(),
    ];
    r.extend(case.drawn.iter().map(|(_, v)| format!("{v}")));
    r.push(CaseStatus::of(o).name().into());
    r.push(o.failure.clone().or_else(|| o.missed.clone()).unwrap_or_default().replace([',', '\n', '"'], ";"));
    match &o.metrics {
        Some(m) => {
            r.extend(
                [m.iae_pos, m.iae_att, m.itae_pos, m.itae_att, m.ise_force, m.ise_torque]
                    .iter()
                    .map(|v| format!("{v}")),
            );
            r.push(format!("{}", m.final_position_error()));
            r.push(format!("{}", m.final_attitude_error()));
            r.push(format!("{}", m.rms_pos));
            r.push(format!("{}", m.rms_att));
            r.push(fmt_opt(m.settle_1m));
            r.push(fmt_opt(m.settle_0p1m));
            r.extend(crate::paper::table::input_groups(m).iter().map(|v| format!("{v}")));
        }
        None => r.extend(std::iter::repeat_n(String::new(), METRIC_COLUMNS.len() - 1)),
    }
    r.push(if o.pass { "1".into() } else { "0".into() });
    r
}

/// One case as a JSON line: what an external runner of its own needs to run it
/// exactly as the native campaign does, including the CSV columns it must write.
pub fn plan_line(cfg: &CampaignConfig, case: &Case) -> String {
    let s = &case.scenario;
    let drawn: serde_json::Map<String, serde_json::Value> =
        case.drawn.iter().map(|(k, v)| (k.clone(), serde_json::json!(v))).collect();
    serde_json::json!({
        "index": case.index,
        "seed": case.seed.to_string(),
        "law": s.controller.law.name(),
        "measurement": s.measurement.name(),
        "dt": s.dt,
        "observer": s.controller_config().observer.name(),
        "drawn": drawn,
        "plant": s.plant_params(),
        "nominal": s.model,
        "scenario": s,
        "columns": header(cfg),
        "criteria": cfg.criteria,
    })
    .to_string()
}

/// Reads the finished rows of an earlier run of the same campaign (same header), by index.
pub fn read_existing(path: &Path, header: &[String]) -> Result<BTreeMap<u64, Vec<String>>, String> {
    let mut done = BTreeMap::new();
    let Ok(text) = std::fs::read_to_string(path) else { return Ok(done) };
    let mut lines = text.lines();
    match lines.next() {
        None => return Ok(done),
        Some(h) if h.split(',').map(str::to_string).collect::<Vec<_>>() == header => {}
        Some(_) => {
            return Err(format!("{}: exists with other columns; use another --out or remove it", path.display()))
        }
    }
    for line in lines {
        let fields: Vec<String> = line.split(',').map(str::to_string).collect();
        // A line cut by an interruption has fewer fields: it is simply redone.
        if fields.len() == header.len() {
            if let Ok(i) = fields[0].parse::<u64>() {
                done.insert(i, fields);
            }
        }
    }
    Ok(done)
}

/// Finished rows may only be reused by the same campaign (any `runs`) run the same way: the
/// configuration and the runner (native, or which FMUs) are kept beside the CSV and compared
/// on resume.
fn check_same_campaign(cfg: &CampaignConfig, csv: &Path, fmus: Option<&FmuPair>) -> Result<(), String> {
    let stamp = csv.with_file_name("campaign-config.toml");
    let mut this = toml::to_string(&CampaignConfig { runs: 0, ..cfg.clone() }).map_err(|e| e.to_string())?;
    if let Some(pair) = fmus {
        this += &format!("# runner: {}\n", pair.identity());
    }
    match std::fs::read_to_string(&stamp) {
        Ok(prev) if csv.exists() && prev != this => Err(format!(
            "{} holds cases of another campaign configuration (seed, distributions, criteria, scenario or the \
             FMUs differ; see {}); use another --out or remove it",
            csv.display(),
            stamp.display()
        )),
        _ => std::fs::write(&stamp, this).map_err(|e| format!("{}: {e}", stamp.display())),
    }
}

/// Finished rows by case index.
pub type Rows = BTreeMap<u64, Vec<String>>;

/// Opens the CSV of a run: checks that it holds this campaign, keeps its complete rows (the file
/// is rewritten with them, so a torn last line is dropped) and returns them with the indices of
/// the cases still to run.
pub fn prepare(cfg: &CampaignConfig, csv: &Path, fmus: Option<&FmuPair>) -> Result<(Rows, Vec<u64>), String> {
    let header = header(cfg);
    check_same_campaign(cfg, csv, fmus)?;
    let mut done = read_existing(csv, &header)?;
    done.retain(|i, _| *i < cfg.runs);
    let todo: Vec<u64> = (0..cfg.runs).filter(|i| !done.contains_key(i)).collect();
    let mut text = header.join(",") + "\n";
    for r in done.values() {
        text += &r.join(",");
        text.push('\n');
    }
    std::fs::write(csv, text).map_err(|e| format!("{}: {e}", csv.display()))?;
    Ok((done, todo))
}

/// Rows of the given cases, in the order given, on `jobs` threads (all cores by default).
pub fn rows(
    cfg: &CampaignConfig,
    indices: &[u64],
    jobs: Option<usize>,
    fmus: Option<&FmuPair>,
) -> Result<Vec<Vec<String>>, String> {
    let work = || {
        indices
            .par_iter()
            .map(|&i| {
                let case = cfg.case(i);
                row(&case, &run_case(cfg, &case, fmus))
            })
            .collect()
    };
    match jobs {
        Some(j) => {
            Ok(rayon::ThreadPoolBuilder::new().num_threads(j.max(1)).build().map_err(|e| e.to_string())?.install(work))
        }
        None => Ok(work()),
    }
}

/// Writes the final CSV in case order (the same bytes for any thread count, worker count and
/// resume history).
fn write_sorted(csv: &Path, header: &[String], rows: &[Vec<String>]) -> Result<(), String> {
    let tmp = csv.with_extension("csv.tmp");
    let mut text = header.join(",") + "\n";
    for r in rows {
        text += &r.join(",");
        text.push('\n');
    }
    std::fs::write(&tmp, text).and_then(|_| std::fs::rename(&tmp, csv)).map_err(|e| format!("{}: {e}", csv.display()))
}

/// Closes a campaign whose rows were appended by another runner (the Dask client): every case
/// must be there; the CSV is rewritten in case order and its rows returned.
pub fn finish(cfg: &CampaignConfig, csv: &Path, fmus: Option<&FmuPair>) -> Result<Vec<Vec<String>>, String> {
    let header = header(cfg);
    if !csv.exists() {
        return Err(format!("{}: no such file (run the campaign first)", csv.display()));
    }
    check_same_campaign(cfg, csv, fmus)?;
    let mut done = read_existing(csv, &header)?;
    done.retain(|i, _| *i < cfg.runs);
    if let Some(i) = (0..cfg.runs).find(|i| !done.contains_key(i)) {
        let missing = cfg.runs - done.len() as u64;
        return Err(format!(
            "{}: {missing} of {} cases missing (the first is case {i}); run the campaign again to finish them",
            csv.display(),
            cfg.runs
        ));
    }
    let rows: Vec<Vec<String>> = done.into_values().collect();
    write_sorted(csv, &header, &rows)?;
    Ok(rows)
}

/// Runs (or resumes) a campaign; returns every row in case order and how many cases this call ran.
pub fn run(
    cfg: &CampaignConfig,
    csv: &Path,
    jobs: Option<usize>,
    progress: bool,
    fmus: Option<&FmuPair>,
) -> Result<(Vec<Vec<String>>, usize), String> {
    let header = header(cfg);
    let (mut done, todo) = prepare(cfg, csv, fmus)?;
    // Rows are appended as cases finish, so an interrupted run resumes without redoing them.
    let file = std::fs::OpenOptions::new().append(true).open(csv).map_err(|e| format!("{}: {e}", csv.display()))?;
    let file = Mutex::new(file);
    let bar = if progress { ProgressBar::new(todo.len() as u64) } else { ProgressBar::hidden() };
    bar.set_style(
        ProgressStyle::with_template("campaign [{bar:40}] {pos}/{len} cases {per_sec} {elapsed_precise} eta {eta}")
            .expect("template")
            .progress_chars("=> "),
    );
    let work = || -> Result<Vec<(u64, Vec<String>)>, String> {
        todo.par_iter()
            .map(|&i| {
                let case = cfg.case(i);
                let r = row(&case, &run_case(cfg, &case, fmus));
                let mut f = file.lock().map_err(|_| "csv lock poisoned".to_string())?;
                writeln!(f, "{}", r.join(",")).and_then(|_| f.flush()).map_err(|e| e.to_string())?;
                bar.inc(1);
                Ok((i, r))
            })
            .collect()
    };
    let new = match jobs {
        Some(j) => {
            rayon::ThreadPoolBuilder::new().num_threads(j.max(1)).build().map_err(|e| e.to_string())?.install(work)?
        }
        None => work()?,
    };
    bar.finish_and_clear();
    let ran = new.len();
    done.extend(new);
    let rows: Vec<Vec<String>> = done.into_values().collect();
    write_sorted(csv, &header, &rows)?;
    Ok((rows, ran))
}
