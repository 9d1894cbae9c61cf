//! The closed loop a page drives: a validated [`Scenario`], the core [`Simulation`] built from it,
//! and a reusable buffer that receives sample batches (83 columns each, [`Sample::COLUMNS`]).
//!
//! Every setter builds the modified scenario, lets core validate it and build a fresh
//! simulation, and only then replaces the current one: a refused value leaves the run exactly as
//! it was, and an accepted one restarts it at t = 0 (a controller changed mid-run would not be the
//! scenario any more, and its metrics could not be compared with the CLI's).
use crate::parameters::{self, Value};
use crate::scenario_json::{patched, scenario_from_json};
use serde::de::DeserializeOwned;
use strato_core::{Disturbance, Measurement, Metrics, Preset, Reference, Sample, Saturation, Scenario, Simulation};

/// Values per sample in a batch.
pub const COLUMNS: usize = Sample::COLUMNS.len();

/// A running scenario with its sample buffer.
#[derive(Debug, Clone)]
pub struct LiveSimulation {
    /// The scenario as given at construction: limit scales are relative to its limits.
    base: Scenario,
    simulation: Simulation,
    batch: Vec<f64>,
}

impl LiveSimulation {
    /// Validates the scenario and starts it at t = 0.
    pub fn new(scenario: &Scenario) -> Result<Self, String> {
        let simulation = Simulation::new(scenario).map_err(|e| e.to_string())?;
        Ok(Self { base: *scenario, simulation, batch: Vec::new() })
    }

    /// From a JSON scenario with the TOML file's keys (`{}` = the paper's scenario).
    pub fn from_json(text: &str) -> Result<Self, String> {
        Self::new(&scenario_from_json(text)?)
    }

    /// The current scenario.
    pub fn scenario(&self) -> &Scenario {
        self.simulation.scenario()
    }

    /// The core simulation.
    pub fn simulation(&self) -> &Simulation {
        &self.simulation
    }

    /// Advances up to `n` steps (never past the end of the scenario) and returns the samples of
    /// those steps, every `every`-th one counted from t = 0 (1 = all), 83 values each. The
    /// metrics always cover every step, whatever is returned.
    ///
    /// A step core refuses (a diverged run, a singular attitude) changes nothing and ends the
    /// batch early: the samples before it are returned, and the next call, whose first step is
    /// that same refused one, fails with core's message. So no sample is lost to an error.
    pub fn run(&mut self, n: u64, every: u64) -> Result<&[f64], String> {
        let every = every.max(1);
        let start = self.simulation.step_index();
        let mut k = start;
        let remaining = self.simulation.total_steps() - k.min(self.simulation.total_steps());
        let kept = n.min(remaining).div_ceil(every) as usize + 1;
        self.batch.clear();
        // Grow once per batch, never inside the step loop.
        self.batch.reserve(kept.saturating_mul(COLUMNS).min(1 << 24));
        let batch = &mut self.batch;
        let result = self.simulation.run_steps(n, |s| {
            #[allow(clippy::manual_is_multiple_of)] // is_multiple_of is newer than the MSRV
            if k % every == 0 {
                batch.extend_from_slice(&s.values());
            }
            k += 1;
        });
        match result {
            Err(e) if self.simulation.step_index() == start => Err(e.to_string()),
            _ => Ok(&self.batch),
        }
    }

    /// Advances up to `n` steps without keeping samples; returns the steps taken. A refused
    /// step ends the call early as in [`Self::run`]: it fails only if its first step is refused.
    pub fn advance(&mut self, n: u64) -> Result<u64, String> {
        let start = self.simulation.step_index();
        match self.simulation.run_steps(n, |_| {}) {
            Ok(taken) => Ok(taken),
            Err(e) if self.simulation.step_index() == start => Err(e.to_string()),
            Err(_) => Ok(self.simulation.step_index() - start),
        }
    }

    /// The metrics so far (the current state as the final one), as `strato simulate --json`.
    pub fn metrics(&self) -> Metrics {
        self.simulation.metrics()
    }

    /// [`Self::metrics`] as the CLI's JSON object: core's metrics, then |zeta_e| and |gamma_e|
    /// at the end (`final_position_error`, `final_attitude_error`, computed by core), the keys
    /// in the order `strato simulate --json` prints them.
    pub fn metrics_json(&self) -> String {
        metrics_report_json(&self.metrics())
    }

    /// Back to t = 0 with the same scenario.
    pub fn reset(&mut self) {
        self.simulation.reset();
    }

    /// Replaces the scenario (validated by core); on error nothing changes.
    pub fn set_scenario(&mut self, scenario: &Scenario) -> Result<(), String> {
        self.simulation = Simulation::new(scenario).map_err(|e| e.to_string())?;
        Ok(())
    }

    /// Merges a JSON patch of scenario keys into the current scenario.
    pub fn patch(&mut self, patch: &str) -> Result<(), String> {
        let next = patched(self.scenario(), patch)?;
        self.set_scenario(&next)
    }

    /// Merges a JSON object of controller keys (`{"k1": 1.3, "r1": [...]}`) into the controller.
    pub fn set_gains(&mut self, gains: &str) -> Result<(), String> {
        self.patch(&format!("{{\"controller\": {gains}}}"))
    }

    /// Sets one parameter of core's tables (`strato_core::schema`) by its key: one value for
    /// every channel, or one per channel; a code as its number or its name. Validated by core
    /// with the rest of the scenario (a value that breaks a relation with another parameter,
    /// e.g. k1 >= k2, is refused in core's words for the parameter core checks).
    pub fn set_parameter(&mut self, key: &str, values: &[Value]) -> Result<(), String> {
        let next = parameters::find(key)?.assign(self.scenario(), values)?;
        self.set_scenario(&next)
    }

    /// The value of each channel of a parameter (a code as its number).
    pub fn parameter(&self, key: &str) -> Result<Vec<f64>, String> {
        Ok(parameters::find(key)?.get(self.scenario()))
    }

    /// `strato80` or `haa230`: the model (the plant and the controller's nominal model).
    pub fn set_preset(&mut self, preset: &str) -> Result<(), String> {
        let preset: Preset = parse_name("preset", preset)?;
        let mut s = *self.scenario();
        s.model = preset.params();
        self.set_scenario(&s)
    }

    /// `continuous` or `sampled`.
    pub fn set_measurement(&mut self, measurement: &str) -> Result<(), String> {
        let mut s = *self.scenario();
        s.measurement = parse_name("measurement", measurement)?;
        self.set_scenario(&s)
    }

    /// Core's advice when the scenario samples its observer too slowly for it
    /// (`TrackingController::sampling_advice` at dt), as the text the user reads; None when the
    /// sample time suits the observer, and always under `continuous` measurement, which takes
    /// no samples.
    pub fn sampling_advice(&self) -> Option<String> {
        let s = self.scenario();
        if s.measurement != Measurement::Sampled {
            return None;
        }
        self.simulation.controller().sampling_advice(s.dt).map(|a| a.to_string())
    }

    /// Core's report of the discrete observer (its effective gains and poles, docs/control.md
    /// "Declared measurement noise") at sample time h, the scenario's dt if None, as JSON; None
    /// when the run does not correct with the discrete observer (the paper's ESO, or
    /// `continuous` measurement), whose gains these are not.
    pub fn observer_report_json(&self, h: Option<f64>) -> Result<Option<String>, String> {
        let s = self.scenario();
        let h = h.unwrap_or(s.dt);
        if !(h > 0.0 && h.is_finite()) {
            return Err(format!("invalid sample time {h}: allowed > 0 s and finite"));
        }
        if s.controller_config().observer != strato_core::ObserverKind::Discrete {
            return Ok(None);
        }
        Ok(Some(crate::observer_report::to_json(&self.simulation.controller().observer_report(h))))
    }

    /// The white-noise std per channel of y the run draws [m, rad] (core's
    /// `Scenario::measurement_noise`: the `[sensors]` classes or their explicit std, else
    /// `[noise]`): what `controller.measurement_noise` declares when the designer knows it.
    pub fn measurement_std(&self) -> [f64; 6] {
        self.scenario().measurement_noise().std
    }

    /// The Dryden std of each turbulence component the run's `[wind]` table gives \[m/s\] (core's
    /// `WindConfig::sigma`: the explicit `turbulence_sigma`, or MIL-F-8785C's figure at the
    /// exceedance probability and altitude; 0 = none).
    pub fn turbulence_sigma(&self) -> f64 {
        self.scenario().wind.sigma()
    }

    /// Sample time and RK4 step \[s\].
    pub fn set_dt(&mut self, dt: f64) -> Result<(), String> {
        let mut s = *self.scenario();
        s.dt = dt;
        self.set_scenario(&s)
    }

    /// Simulated time \[s\].
    pub fn set_duration(&mut self, duration: f64) -> Result<(), String> {
        let mut s = *self.scenario();
        s.duration = duration;
        self.set_scenario(&s)
    }

    /// Amplitude factor of the paper's disturbance (eq. 60); any other disturbance becomes the
    /// paper's at that scale.
    pub fn set_disturbance_scale(&mut self, scale: f64) -> Result<(), String> {
        let mut s = *self.scenario();
        let frequency_scale = match s.disturbance {
            Disturbance::Paper { frequency_scale, .. } => frequency_scale,
            _ => 1.0,
        };
        s.disturbance = Disturbance::Paper { scale, frequency_scale };
        self.set_scenario(&s)
    }

    /// Actuator limits as a factor of the limits of the scenario given at construction.
    pub fn set_limit_scale(&mut self, k: f64) -> Result<(), String> {
        let base = Saturation { u_max: self.base.controller.u_max, u_min: self.base.controller.u_min };
        let scaled = base.scaled(k);
        let mut s = *self.scenario();
        s.controller.u_max = scaled.u_max;
        s.controller.u_min = scaled.u_min;
        self.set_scenario(&s)
    }

    /// The reference position (x, y, z) at `points` evenly spaced times over [0, duration],
    /// evaluated by core's reference (the 3-D view draws it ahead of the airship).
    pub fn reference_path(&self, points: u32) -> Vec<f64> {
        let n = points.max(2) as usize;
        let reference = self.simulation.controller().reference();
        let span = self.scenario().duration;
        let mut out = Vec::with_capacity(3 * n);
        for i in 0..n {
            let p = reference.at(span * i as f64 / (n - 1) as f64).pos;
            out.extend_from_slice(&[p[0], p[1], p[2]]);
        }
        out
    }
}

/// The JSON object of `strato simulate --json` for a run's metrics.
pub fn metrics_report_json(metrics: &Metrics) -> String {
    #[derive(serde::Serialize)]
    struct Report<'a> {
        #[serde(flatten)]
        metrics: &'a Metrics,
        final_position_error: f64,
        final_attitude_error: f64,
    }
    let report = Report {
        metrics,
        final_position_error: metrics.final_position_error(),
        final_attitude_error: metrics.final_attitude_error(),
    };
    // Numbers, arrays and nulls: serialization cannot fail.
    serde_json::to_string(&report).unwrap_or_default()
}

/// A lower-case name of a serde enum, with the allowed names in the error.
fn parse_name<T: DeserializeOwned>(field: &str, name: &str) -> Result<T, String> {
    serde_json::from_value(serde_json::Value::String(name.to_owned()))
        .map_err(|e| format!("invalid {field} = {name:?}: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use strato_core::{Law, ObserverKind};

    fn name(n: &str) -> [Value; 1] {
        [Value::Name(n.to_owned())]
    }

    fn numbers(v: &[f64]) -> Vec<Value> {
        v.iter().map(|x| Value::Number(*x)).collect()
    }

    fn short() -> Scenario {
        Scenario { duration: 2.0, ..Scenario::default() }
    }

    #[test]
    fn metrics_equal_core_bit_for_bit() {
        // The wrapper adds nothing to the loop: its metrics are core's, exactly.
        for (measurement, observer, dt) in [
            (Measurement::Continuous, ObserverKind::Eso, 1e-3),
            (Measurement::Sampled, ObserverKind::Eso, 1e-3),
            (Measurement::Sampled, ObserverKind::Discrete, 1e-2),
        ] {
            let mut s = Scenario { measurement, dt, ..short() };
            s.controller.observer = observer;
            let mut live = LiveSimulation::new(&s).unwrap();
            while !live.run(333, 7).unwrap().is_empty() {}
            let mut sim = Simulation::new(&s).unwrap();
            let m = sim.run(|_| {}).unwrap();
            assert_eq!(live.metrics(), m);
            let json = live.metrics_json();
            let core = serde_json::to_string(&m).unwrap();
            // Core's object with the two final errors appended, as the CLI prints it.
            let tail = format!(
                r#","final_position_error":{},"final_attitude_error":{}}}"#,
                serde_json::to_string(&m.final_position_error()).unwrap(),
                serde_json::to_string(&m.final_attitude_error()).unwrap()
            );
            assert_eq!(json, format!("{}{tail}", &core[..core.len() - 1]));
        }
    }

    #[test]
    fn batches_hold_every_kth_sample_in_column_order() {
        let mut live = LiveSimulation::new(&short()).unwrap();
        let b = live.run(10, 1).unwrap().to_vec();
        assert_eq!(b.len(), 10 * COLUMNS);
        let mut sim = Simulation::new(&short()).unwrap();
        let mut direct = Vec::new();
        sim.run_steps(25, |s| direct.push(s.values())).unwrap();
        assert_eq!(&b[..COLUMNS], &direct[0][..]);
        assert_eq!(&b[9 * COLUMNS..], &direct[9][..]);
        // Decimation counts from t = 0 across batches: steps 10..25 keep 10, 15, 20.
        let b = live.run(15, 5).unwrap().to_vec();
        assert_eq!(b.len(), 3 * COLUMNS);
        assert_eq!(&b[..COLUMNS], &direct[10][..]);
        assert_eq!(&b[2 * COLUMNS..], &direct[20][..]);
    }

    #[test]
    fn run_stops_at_the_end_of_the_scenario() {
        let mut live = LiveSimulation::new(&short()).unwrap();
        assert_eq!(live.advance(u64::MAX).unwrap(), 2000);
        assert!(live.simulation().is_finished());
        assert!(live.run(10, 1).unwrap().is_empty());
    }

    #[test]
    fn a_refused_step_ends_the_batch_and_the_next_call_says_why() {
        // BNFTSMC sampled at 5 Hz diverges on the paper scenario (docs/control.md): core
        // refuses the step, and the wrapper must neither lose the samples before it nor hide it.
        let mut s = Scenario { measurement: Measurement::Sampled, dt: 0.2, duration: 60.0, ..Scenario::default() };
        let mut native = Simulation::new(&s).unwrap();
        let mut samples = Vec::new();
        let err = native.run(|x| samples.push(x.values())).unwrap_err();
        let refused_at = native.step_index();
        assert!(refused_at < native.total_steps());
        let mut live = LiveSimulation::new(&s).unwrap();
        let b = live.run(u64::MAX, 1).unwrap().to_vec();
        assert_eq!(b.len(), samples.len() * COLUMNS, "every sample before the refusal");
        assert_eq!(&b[b.len() - COLUMNS..], &samples[samples.len() - 1][..]);
        assert_eq!(live.simulation().step_index(), refused_at);
        assert_eq!(live.run(10, 1).unwrap_err(), err.to_string());
        assert_eq!(live.advance(10).unwrap_err(), err.to_string());
        assert!(err.to_string().starts_with("diverged: "), "{err}");
        assert_eq!(live.metrics(), native.metrics(), "the refusal changed nothing");
        s.duration = 2.0;
        let mut live = LiveSimulation::new(&s).unwrap();
        assert_eq!(live.advance(u64::MAX).unwrap(), 10, "no refusal before 2 s");
    }

    #[test]
    fn reset_reproduces_the_run() {
        let mut live = LiveSimulation::new(&short()).unwrap();
        live.advance(u64::MAX).unwrap();
        let first = live.metrics();
        live.reset();
        assert_eq!(live.simulation().step_index(), 0);
        live.advance(u64::MAX).unwrap();
        assert_eq!(live.metrics(), first);
    }

    #[test]
    fn setters_change_the_scenario_and_restart() {
        let mut live = LiveSimulation::new(&short()).unwrap();
        live.advance(100).unwrap();
        live.set_parameter("law", &name("bsmc")).unwrap();
        assert_eq!(live.scenario().controller.law, Law::Bsmc);
        assert_eq!(live.simulation().step_index(), 0, "a setter restarts the run");
        live.set_measurement("sampled").unwrap();
        live.set_dt(0.01).unwrap();
        live.set_preset("haa230").unwrap();
        live.set_disturbance_scale(3.0).unwrap();
        live.set_limit_scale(0.5).unwrap();
        live.set_gains(r#"{"k1": 1.3, "eta": [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]}"#).unwrap();
        let s = *live.scenario();
        assert_eq!(s.measurement, Measurement::Sampled);
        assert_eq!(s.dt, 0.01);
        assert_eq!(s.model, Preset::Haa230.params());
        assert_eq!(s.disturbance, Disturbance::Paper { scale: 3.0, frequency_scale: 1.0 });
        assert_eq!(s.controller.u_max[0], 0.5 * Scenario::default().controller.u_max[0]);
        assert_eq!(s.controller.u_min[5], 0.5 * Scenario::default().controller.u_min[5]);
        assert_eq!((s.controller.k1, s.controller.eta[3]), (1.3, 0.1));
        live.set_parameter("observer", &name("eso")).unwrap();
        assert_eq!(live.scenario().controller.observer, ObserverKind::Eso);
        live.set_parameter("observer", &name("discrete")).unwrap();
        assert_eq!(live.scenario().controller.observer, ObserverKind::Discrete);
        live.set_parameter("omega_o", &numbers(&[5.0])).unwrap();
        assert_eq!(live.scenario().controller.omega_o, [5.0; 6], "one value sets all six");
        live.set_parameter("omega_o", &numbers(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0])).unwrap();
        assert_eq!(live.scenario().controller.omega_o, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        // The limit scale is relative to the original limits, not compounding.
        live.set_limit_scale(0.5).unwrap();
        assert_eq!(live.scenario().controller.u_max[0], 0.5 * Scenario::default().controller.u_max[0]);
    }

    #[test]
    fn refused_values_name_field_value_range_and_change_nothing() {
        let mut live = LiveSimulation::new(&short()).unwrap();
        live.advance(50).unwrap();
        let before = (*live.scenario(), live.simulation().step_index(), live.metrics());
        for (result, want) in [
            (live.set_gains(r#"{"k2": 2.5}"#), "k2 = 2.5: allowed 1 < k2 < 2"),
            (live.set_dt(0.0), "dt = 0: allowed 0 < dt <= 1 s"),
            (live.set_limit_scale(0.0), "u_max[1] = 0: allowed finite, u_min < u_max"),
            (live.set_duration(f64::NAN), "duration = NaN"),
            (live.set_parameter("omega_o", &numbers(&[0.0])), "controller.omega_o[1] = 0: allowed omega_o > 0 rad/s"),
            (
                live.set_parameter("omega_o", &numbers(&[20.0, 20.0, 20.0, -1.0, 20.0, 20.0])),
                "controller.omega_o[4] = -1: allowed omega_o > 0 rad/s",
            ),
            (
                live.set_parameter("omega_o", &numbers(&[f64::NAN])),
                "controller.omega_o[1] = NaN: allowed omega_o > 0 rad/s",
            ),
            (
                live.set_parameter("omega_o", &numbers(&[1.0, 2.0])),
                "controller.omega_o: expected one number or 6, got 2",
            ),
            (
                live.set_parameter("observer", &name("x")),
                "controller.observer = \"x\": allowed 1 (eso) or 2 (discrete)",
            ),
            (live.set_parameter("law", &name("pid")), "controller.law = \"pid\": allowed 1 (bnftsmc) or 2 (bsmc)"),
            (live.set_parameter("law", &numbers(&[3.0])), "controller.law = 3: allowed 1 (bnftsmc) or 2 (bsmc)"),
        ] {
            let e = result.unwrap_err();
            assert!(e.starts_with("invalid ") && e.contains(want), "{e} should name {want}");
        }
        assert!(live.set_parameter("kk", &numbers(&[1.0])).unwrap_err().starts_with("unknown parameter `kk`"));
        assert!(live.parameter("kk").unwrap_err().starts_with("unknown parameter `kk`"));
        assert!(live.set_preset("zeppelin").unwrap_err().contains("`haa230`"));
        assert!(live.set_measurement("often").unwrap_err().contains("`sampled`"));
        assert!(live.set_gains(r#"{"kk": 1}"#).unwrap_err().contains("unknown field `kk`"));
        assert_eq!((*live.scenario(), live.simulation().step_index(), live.metrics()), before);
    }

    /// The scenario with channel i of a parameter set directly through core's table.
    fn set_directly(s: &Scenario, e: parameters::Entry, i: usize, v: f64) -> Scenario {
        let mut s = *s;
        match e {
            parameters::Entry::Controller(p) => (p.set)(&mut s.controller, i, v),
            parameters::Entry::Model(p) => (p.set)(&mut s.model, i, v),
            parameters::Entry::Wind { p, .. } => (p.set)(&mut s.wind, i, v),
        }
        s
    }

    /// The controller and model entries (the wind's have values and refusals of their own:
    /// `a_wind_set_by_key_is_the_scenario_wind`).
    fn scalar_tables() -> impl Iterator<Item = parameters::Entry> {
        parameters::all().filter(|e| !matches!(e, parameters::Entry::Wind { .. }))
    }

    #[test]
    fn every_parameter_of_cores_tables_is_set_and_read_by_key() {
        let mut live = LiveSimulation::new(&short()).unwrap();
        let original = *live.scenario();
        for e in scalar_tables() {
            let now = live.parameter(e.key()).unwrap();
            assert_eq!(now, e.get(&original));
            for i in 0..e.channels() {
                let v = match e.codes() {
                    Some(codes) => codes.iter().map(|(c, _)| f64::from(*c)).find(|c| *c != now[i]).unwrap(),
                    None if now[i] == 0.0 => 0.5,
                    None => now[i] * 1.01,
                };
                let mut values = numbers(&now);
                values[i] = Value::Number(v);
                live.advance(3).unwrap();
                live.set_parameter(e.key(), &values).unwrap();
                assert_eq!(live.simulation().step_index(), 0, "{}: restarted", e.key());
                assert_eq!(*live.scenario(), set_directly(&original, e, i, v), "{}[{i}]", e.key());
                let mut want = now.clone();
                want[i] = v;
                assert_eq!(live.parameter(e.key()).unwrap(), want);
                live.set_parameter(e.key(), &numbers(&now)).unwrap();
                assert_eq!(*live.scenario(), original, "{} set back", e.key());
            }
        }
        // One value sets every channel.
        live.set_parameter("eta", &numbers(&[0.3])).unwrap();
        assert_eq!(live.scenario().controller.eta, [0.3; 6]);
        live.set_parameter("m", &numbers(&[1500.0])).unwrap();
        assert_eq!(live.scenario().model.m, 1500.0);
    }

    #[test]
    fn a_wind_set_by_key_is_the_scenario_wind() {
        // The page's wind control: speed, then direction, then moderate turbulence, each by key
        // through core's tables, is the scenario with that [wind] table; its samples carry the
        // wind at the airship and the airspeed, and every wind key of the table is set and read.
        let mut live = LiveSimulation::new(&short()).unwrap();
        live.set_parameter("speed", &numbers(&[10.0])).unwrap();
        live.set_parameter("direction", &numbers(&[core::f64::consts::FRAC_PI_2])).unwrap();
        live.set_parameter("turbulence_probability", &numbers(&[1e-4])).unwrap();
        let mut want = short();
        want.wind.mean = [10.0 * libm_cos(core::f64::consts::FRAC_PI_2), 10.0, 0.0];
        want.wind.turbulence_probability = 1e-4;
        assert_eq!(live.scenario().wind.mean[1], 10.0);
        assert_eq!(live.scenario().wind, want.wind, "{:?}", live.scenario().wind);
        let mut native = Simulation::new(&want).unwrap();
        let width = Sample::COLUMNS.len();
        let col = |name: &str| Sample::COLUMNS.iter().position(|c| *c == name).unwrap();
        let batch = live.run(200, 1).unwrap().to_vec();
        for (k, row) in batch.chunks(width).enumerate() {
            let s = native.step().unwrap();
            assert_eq!(row[col("wind_east")].to_bits(), s.wind[1].to_bits(), "sample {k}");
            assert_eq!(row[col("airspeed")].to_bits(), s.airspeed.to_bits(), "sample {k}");
        }
        // The turbulence moves the wind about its mean, with core's intensity at 20 km.
        assert_eq!(live.turbulence_sigma(), want.wind.sigma());
        assert!((live.turbulence_sigma() - 4.9 * 0.3048).abs() < 0.05, "{}", live.turbulence_sigma());
        let east: Vec<f64> = batch.chunks(width).map(|r| r[col("wind_east")]).collect();
        assert!(east.iter().any(|w| (w - 10.0).abs() > 1e-3), "turbulence on");
        for (key, v) in [("seed", 7.0), ("gust_duration", 2.0), ("turbulence_step", 0.1)] {
            live.set_parameter(key, &numbers(&[v])).unwrap();
            assert_eq!(live.parameter(key).unwrap(), vec![v], "{key}");
        }
        // Refused in core's words at the key, nothing changed.
        let before = *live.scenario();
        let e = live.set_parameter("speed", &numbers(&[f64::NAN])).unwrap_err();
        assert_eq!(e, "invalid wind.speed = NaN: allowed >= 0 and finite");
        assert_eq!(*live.scenario(), before);
        // Turbulence in still air has no airspeed to be crossed at: core refuses it.
        live.set_parameter("turbulence_probability", &numbers(&[0.0])).unwrap();
        live.set_parameter("speed", &numbers(&[0.0])).unwrap();
        let calm = *live.scenario();
        let e = live.set_parameter("turbulence_probability", &numbers(&[1e-4])).unwrap_err();
        assert!(e.starts_with("invalid wind.turbulence_airspeed = 0: allowed > 0 m/s, or a mean wind"), "{e}");
        assert_eq!(*live.scenario(), calm);
    }

    /// cos as core's table computes it (libm), for the expected mean.
    fn libm_cos(x: f64) -> f64 {
        let mut w = strato_core::WindConfig { mean: [1.0, 0.0, 0.0], ..Default::default() };
        (strato_core::schema::find(&strato_core::schema::WIND_DERIVED, "direction").unwrap().set)(&mut w, 0, x);
        w.mean[0]
    }

    #[test]
    fn a_refused_parameter_is_cores_message_and_changes_nothing() {
        let mut live = LiveSimulation::new(&short()).unwrap();
        live.advance(7).unwrap();
        let before = (*live.scenario(), live.simulation().step_index());
        let mut refused = 0;
        for e in scalar_tables().filter(|e| e.codes().is_none()) {
            for i in 0..e.channels() {
                let mut values = numbers(&live.parameter(e.key()).unwrap());
                values[i] = Value::Number(f64::NAN);
                // Whatever core's validation says of the scenario set directly, the binding says.
                let core = Simulation::new(&set_directly(&before.0, e, i, f64::NAN)).map(|_| ());
                let ours = live.set_parameter(e.key(), &values);
                assert_eq!(ours, core.map_err(|err| err.to_string()), "{}[{i}]", e.key());
                if ours.is_err() {
                    refused += 1;
                    assert_eq!((*live.scenario(), live.simulation().step_index()), before);
                } else {
                    live.set_scenario(&before.0).unwrap();
                    live.advance(7).unwrap();
                }
            }
        }
        // Every real channel refuses NaN.
        let channels: usize = scalar_tables().filter(|e| e.codes().is_none()).map(|e| e.channels()).sum();
        assert_eq!(refused, channels);
        let e = live.set_parameter("k2", &numbers(&[2.5])).unwrap_err();
        assert_eq!(e, "invalid controller.k2 = 2.5: allowed 1 < k2 < 2");
        let e = live.set_parameter("Jx", &numbers(&[-1.0])).unwrap_err();
        assert_eq!(e, "invalid model.Jx = -1: allowed Jx > 0");
        live.set_parameter("switching", &name("sat")).unwrap();
        let e = live.set_parameter("boundary_layer", &numbers(&[f64::NAN])).unwrap_err();
        assert_eq!(
            e,
            "invalid controller.boundary_layer = NaN: allowed finite, and boundary_layer > 0 unless switching = sign"
        );
    }

    #[test]
    fn sampling_advice_is_cores_for_sampled_runs_only() {
        let mut live = LiveSimulation::new(&short()).unwrap();
        assert_eq!(live.sampling_advice(), None, "continuous measurement takes no samples");
        live.set_measurement("sampled").unwrap();
        live.set_dt(0.01).unwrap();
        assert_eq!(live.sampling_advice(), None, "the discrete observer suits 100 Hz");
        live.set_parameter("observer", &name("eso")).unwrap();
        let advice = live.sampling_advice().expect("h l T = 5 > 0.1 at 100 Hz");
        let core = live.simulation().controller().sampling_advice(0.01).unwrap();
        assert_eq!(advice, core.to_string());
        assert!(advice.contains("observer = discrete"), "{advice}");
        live.set_parameter("observer", &name("discrete")).unwrap();
        live.set_dt(0.2).unwrap();
        assert_eq!(
            live.sampling_advice().unwrap(),
            live.simulation().controller().sampling_advice(0.2).unwrap().to_string(),
            "the discrete observer too is advised against T > 0.1 s"
        );
    }

    #[test]
    fn sensor_scenarios_run_as_core_runs_them() {
        // SBAS + AHRS at 100 Hz with a 10 Hz GNSS, defaults and declared noise: the wrapper's
        // metrics (RMS errors included) are core's, exactly.
        for declared in [false, true] {
            let mut s = Scenario { measurement: Measurement::Sampled, dt: 0.01, duration: 20.0, ..Scenario::default() };
            s.sensors.position = Some(strato_core::PositionSensor::Sbas);
            s.sensors.attitude = Some(strato_core::AttitudeSensor::Ahrs);
            s.sensors.position_rate = 10.0;
            if declared {
                s.controller.measurement_noise = s.sensors.std();
            }
            let mut live = LiveSimulation::new(&s).unwrap();
            while !live.run(777, 10).unwrap().is_empty() {}
            let m = Simulation::new(&s).unwrap().run(|_| {}).unwrap();
            assert_eq!(live.metrics(), m);
            assert!(m.rms_pos > 0.0 && m.rms_att > 0.0);
            let json: serde_json::Value = serde_json::from_str(&live.metrics_json()).unwrap();
            assert_eq!((json["rms_pos"].as_f64(), json["rms_att"].as_f64()), (Some(m.rms_pos), Some(m.rms_att)));
            assert_eq!(live.measurement_std(), [0.4, 0.4, 0.4, 0.0035, 0.0035, 0.017], "core's classes");
            let report: serde_json::Value =
                serde_json::from_str(&live.observer_report_json(Some(0.1)).unwrap().unwrap()).unwrap();
            assert_eq!(report["channels"][0]["declared_noise"], declared);
            assert_eq!(report["sample_time"], 0.1);
        }
    }

    #[test]
    fn the_observer_report_is_the_discrete_observers_only() {
        let mut live = LiveSimulation::new(&short()).unwrap();
        assert_eq!(live.observer_report_json(None).unwrap(), None, "continuous: the paper's ESO");
        live.set_measurement("sampled").unwrap();
        live.set_dt(0.01).unwrap();
        let r = live.observer_report_json(None).unwrap().unwrap();
        assert_eq!(r, crate::observer_report::to_json(&live.simulation().controller().observer_report(0.01)));
        live.set_parameter("observer", &name("eso")).unwrap();
        assert_eq!(live.observer_report_json(None).unwrap(), None);
        assert!(live.observer_report_json(Some(0.0)).unwrap_err().contains("sample time 0"));
    }

    #[test]
    fn reference_path_follows_cores_helix() {
        let live = LiveSimulation::new(&short()).unwrap();
        let p = live.reference_path(3);
        let r = live.simulation().controller().reference().at(1.0).pos;
        assert_eq!(p.len(), 9);
        assert_eq!(&p[3..6], &[r[0], r[1], r[2]]);
    }
}
