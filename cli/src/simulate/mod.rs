//! `strato simulate`: one closed-loop run, its metrics as text or as one JSON object.
pub mod csv;
pub mod score;

use crate::exit::{refused, Failure};
use csv::CsvSink;
use std::path::Path;
use strato_core::estimation::report::ReportSummary;
use strato_core::{Law, Measurement, Metrics, ObserverKind, Preset, Scenario, Simulation, StepError};

/// Command-line overrides of the scenario.
pub struct Overrides {
    /// --law.
    pub law: Option<Law>,
    /// --preset.
    pub preset: Option<Preset>,
    /// --measurement.
    pub measurement: Option<Measurement>,
    /// --observer.
    pub observer: Option<ObserverKind>,
    /// --omega-o.
    pub omega_o: Option<[f64; 6]>,
    /// --duration.
    pub duration: Option<f64>,
    /// --dt.
    pub dt: Option<f64>,
}

impl Overrides {
    /// Applies the overrides to a scenario.
    pub fn apply(&self, s: &mut Scenario) {
        if let Some(l) = self.law {
            s.controller.law = l;
        }
        if let Some(p) = self.preset {
            s.model = p.params();
        }
        if let Some(m) = self.measurement {
            s.measurement = m;
        }
        if let Some(o) = self.observer {
            s.controller.observer = o;
        }
        if let Some(w) = self.omega_o {
            s.controller.omega_o = w;
        }
        if let Some(d) = self.duration {
            s.duration = d;
        }
        if let Some(dt) = self.dt {
            s.dt = dt;
        }
    }
}

/// Notes on stderr: core's advice when the sample time degrades the observer of a sampled run
/// (there are no samples in `continuous` measurement), and flags that cannot act.
pub fn notes(sim: &Simulation, o: &Overrides) -> Vec<String> {
    let s = sim.scenario();
    let mut out = Vec::new();
    match s.measurement {
        Measurement::Sampled => {
            if let Some(a) = sim.controller().sampling_advice(s.dt) {
                out.push(format!("warning: {a}"));
            }
            if o.omega_o.is_some() && s.controller.observer == ObserverKind::Eso {
                out.push(
                    "note: --omega-o sets the discrete observer's bandwidth; observer = eso does not use it".into(),
                );
            }
        }
        Measurement::Continuous if o.observer.is_some() || o.omega_o.is_some() => {
            out.push(
                "note: continuous measurement integrates the paper's ESO (there are no samples); \
                 --observer and --omega-o apply to --measurement sampled"
                    .into(),
            );
        }
        Measurement::Continuous => {}
    }
    out
}

/// The message of a run that core refused at time t.
pub fn refusal(t: f64, e: &StepError) -> String {
    match e {
        StepError::Diverged { .. } => {
            let text = e.to_string();
            format!("diverged at t = {t:.3} s: {}", text.strip_prefix("diverged: ").unwrap_or(&text))
        }
        _ => format!("run refused at t = {t:.3} s: {e}"),
    }
}

/// The JSON of `simulate --json` and `score`: core's metrics, then |zeta_e| and |gamma_e| at
/// the end (the figures the docs quote, computed by core).
#[derive(serde::Serialize)]
pub struct Report<'a> {
    #[serde(flatten)]
    metrics: &'a Metrics,
    final_position_error: f64,
    final_attitude_error: f64,
    /// The discrete observer's effective gains and poles (sampled runs with it only).
    #[serde(skip_serializing_if = "Option::is_none")]
    observer: Option<ReportSummary>,
}

impl<'a> Report<'a> {
    /// The report of a run's metrics.
    pub fn of(metrics: &'a Metrics) -> Self {
        Self {
            metrics,
            final_position_error: metrics.final_position_error(),
            final_attitude_error: metrics.final_attitude_error(),
            observer: None,
        }
    }
}

/// `"observer"` of `simulate --json`: the discrete observer's gains at the scenario's dt, in
/// core's report shape ([`strato_core::estimation::report`]), for a sampled scenario with the
/// discrete observer, else None.
fn observer_gains(s: &Scenario, sim: &Simulation) -> Option<ReportSummary> {
    (s.measurement == Measurement::Sampled && s.controller.observer == ObserverKind::Discrete)
        .then(|| sim.controller().observer_report(s.dt).summary())
}

/// "20 rad/s" when all six channels agree, else the six values.
pub fn omega_text(w: &[f64; 6]) -> String {
    if w.iter().all(|v| *v == w[0]) {
        format!("{} rad/s", w[0])
    } else {
        format!("({}) rad/s", w.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(", "))
    }
}

/// The metrics as one JSON object (the keys in the order of docs/scenario.md).
pub fn json(metrics: &Metrics) -> String {
    serde_json::to_string(&Report::of(metrics)).expect("metrics serialise")
}

/// Runs one scenario: refused for a bad scenario, an output file that cannot be created or a
/// run that core refused (divergence, singular attitude), failed for an output error.
pub fn run(mut s: Scenario, o: &Overrides, json: bool, csv: Option<&Path>) -> Result<(), Failure> {
    o.apply(&mut s);
    let mut sim = refused(Simulation::new(&s))?;
    for n in notes(&sim, o) {
        eprintln!("{n}");
    }
    let mut sink =
        refused(csv.map(|p| CsvSink::create(p, 1, s.dt).map_err(|e| format!("{}: {e}", p.display()))).transpose())?;
    let mut io_err = None;
    let result = sim.run(|sample| {
        if let Some(c) = sink.as_mut() {
            if let Err(e) = c.push(sample) {
                io_err.get_or_insert(e);
            }
        }
    });
    if let Some(c) = sink {
        if let Err(e) = c.finish(&sim) {
            io_err.get_or_insert(e);
        }
    }
    if let Some(e) = io_err {
        return Err(Failure::Failed(format!("csv: {e}")));
    }
    let metrics = result.map_err(|e| Failure::Refused(refusal(sim.time(), &e)))?;
    // A closed pipe (`| head`) ends the listing quietly.
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if json {
        let report = Report { observer: observer_gains(&s, &sim), ..Report::of(&metrics) };
        let _ = writeln!(out, "{}", serde_json::to_string(&report).expect("metrics serialise"));
    } else {
        let observer = match s.measurement {
            Measurement::Continuous => "the paper's ESO, joint RK4".to_string(),
            Measurement::Sampled => match s.controller.observer {
                ObserverKind::Eso => "the paper's ESO".to_string(),
                ObserverKind::Discrete => {
                    format!("discrete observer, omega_o = {}", omega_text(&s.controller.omega_o))
                }
            },
        };
        let _ = writeln!(
            out,
            "{} {} run ({observer}), {} s at dt = {} s",
            s.controller.law.name(),
            s.measurement.name(),
            s.duration,
            s.dt
        );
        let v = serde_json::to_value(Report::of(&metrics)).expect("metrics serialise");
        if let Some(map) = v.as_object() {
            for (k, v) in map {
                if writeln!(out, "  {k:<12} {v}").is_err() {
                    break;
                }
            }
        }
    }
    Ok(())
}
