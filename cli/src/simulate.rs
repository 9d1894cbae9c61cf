//! `strato simulate`: one closed-loop run, its metrics as text or as one JSON object.
use crate::csv::CsvSink;
use std::path::Path;
use std::process::ExitCode;
use strato_core::{Law, Measurement, Preset, Scenario, Simulation};

/// Command-line overrides of the scenario.
pub struct Overrides {
    /// --law.
    pub law: Option<Law>,
    /// --preset.
    pub preset: Option<Preset>,
    /// --measurement.
    pub measurement: Option<Measurement>,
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
        if let Some(d) = self.duration {
            s.duration = d;
        }
        if let Some(dt) = self.dt {
            s.dt = dt;
        }
    }
}

/// The warning a sampled run at a too long sample time gets (scenario.md).
pub fn sampling_warning(s: &Scenario) -> Option<String> {
    let hl = s.controller.h * s.controller.l;
    (s.measurement == Measurement::Sampled && hl * s.dt > 0.1).then(|| {
        format!(
            "warning: sampled mode with h*l*dt = {:.3} > 0.1: the sampled observer is biased and tracking degrades \
             (scenario.md); these gains need a sample time <= {:.3e} s",
            hl * s.dt,
            0.1 / hl
        )
    })
}

/// Runs one scenario. Exit code 2 for a bad scenario, 1 for a failed run.
pub fn run(mut s: Scenario, o: &Overrides, json: bool, csv: Option<&Path>) -> ExitCode {
    o.apply(&mut s);
    let mut sim = match Simulation::new(&s) {
        Ok(sim) => sim,
        Err(e) => {
            eprintln!("strato: {e}");
            return ExitCode::from(2);
        }
    };
    if let Some(w) = sampling_warning(&s) {
        eprintln!("{w}");
    }
    let mut sink = match csv.map(|p| CsvSink::create(p, 1).map_err(|e| format!("{}: {e}", p.display()))).transpose() {
        Ok(c) => c,
        Err(e) => {
            eprintln!("strato: {e}");
            return ExitCode::from(2);
        }
    };
    let mut io_err = None;
    let result = sim.run(|sample| {
        if let Some(c) = sink.as_mut() {
            if let Err(e) = c.push(sample) {
                io_err.get_or_insert(e);
            }
        }
    });
    if let Some(c) = sink {
        if let Err(e) = c.finish() {
            io_err.get_or_insert(e);
        }
    }
    if let Some(e) = io_err {
        eprintln!("strato: csv: {e}");
        return ExitCode::from(1);
    }
    let metrics = match result {
        Ok(m) => m,
        Err(e) => {
            eprintln!("strato: run failed at t = {:.3} s: {e}", sim.time());
            return ExitCode::from(1);
        }
    };
    if json {
        println!("{}", serde_json::to_string(&metrics).expect("metrics serialise"));
    } else {
        println!("{} {} run, {} s at dt = {} s", s.controller.law.name(), s.measurement.name(), s.duration, s.dt);
        let v = serde_json::to_value(metrics).expect("metrics serialise");
        if let Some(map) = v.as_object() {
            for (k, v) in map {
                println!("  {k:<12} {v}");
            }
        }
    }
    ExitCode::SUCCESS
}
