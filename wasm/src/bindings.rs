//! The JavaScript API (`wasm-bindgen`): class `Simulation` over [`LiveSimulation`], class
//! `Controller` over [`LiveController`], plus `columns()` and `parameters()`. Scenarios and patches are JSON strings or plain objects with the TOML file's keys;
//! metrics come back as the object `strato simulate --json` prints. Every refusal is a thrown JS
//! `Error` carrying core's message (field, value, allowed range); nothing here panics.
use crate::live_controller::{self, LiveController};
use crate::live_simulation::LiveSimulation;
use crate::parameters::{self, Value};
use js_sys::{Float64Array, JSON};
use strato_core::Sample;
use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const TYPES: &'static str = r#"
/** The metrics of a run, keys as `strato simulate --json` (docs/scenario.md, "Metrics"). */
export interface Metrics {
  iae_pos: number; iae_att: number; itae_pos: number; itae_att: number;
  ise_force: number; ise_torque: number; final_error: number[];
  settle_1m: number | null; settle_0p1m: number | null; peak_u: number[]; tv_u: number[];
  /** RMS of |zeta_e| [m] and |gamma_e| [rad] over the second half of the run. */
  rms_pos: number; rms_att: number;
  /** |zeta_e| [m] and |gamma_e| [rad] at the end (of final_error). */
  final_position_error: number; final_attitude_error: number;
}
/** The discrete observer's effective gains at a sample time and its error system's poles per
 *  channel: core's `ObserverReport`, in the shape of the `observer` field of
 *  `strato simulate --json`. */
export interface ObserverReport {
  sample_time: number;
  channels: {
    axis: 'x' | 'y' | 'z' | 'phi' | 'theta' | 'psi';
    /** True where the gains are the steady-state Kalman gains of a declared noise. */
    declared_noise: boolean;
    l1: number; l2: number; l3: number;
    /** The three discrete poles [re, im]. */
    poles: [number, number][];
    /** -ln|z| / T per pole [rad/s] (null: deadbeat). */
    rates: (number | null)[];
  }[];
}
/** One entry of core's parameter tables (`strato_core::schema`), as `parameters()` lists it. */
export interface Parameter {
  /** Scenario key (in `section`), C field and FMU name (`key[i]`, i = 1..6, per channel). */
  key: string; section: 'controller' | 'model'; channels: 1 | 6;
  /** The unit of each channel, in the FMU's unit names (`1` for none). */
  units: string[]; description: string;
  /** The allowed range in the words of core's refusal. */
  allowed: string; kind: 'real' | 'code';
  /** For a code: its numbers and names. */
  codes?: { code: number; name: string }[];
  variability: 'fixed' | 'tunable';
}
/** A scenario or a patch of one: the keys of the TOML scenario file (all optional). */
export type ScenarioInput = string | Record<string, unknown> | undefined | null;
"#;

/// Reports Rust panics on the browser console (there should be none: a bug if one shows).
#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

/// Names of the 83 values of each sample in a `run` batch, in order.
#[wasm_bindgen]
pub fn columns() -> Vec<String> {
    Sample::COLUMNS.iter().map(|c| (*c).to_owned()).collect()
}

/// Every controller setting and model parameter of core's tables, in their order.
#[wasm_bindgen(unchecked_return_type = "Parameter[]")]
pub fn parameters() -> JsValue {
    parse(&parameters::listing_json())
}

/// A JS parameter value as values per channel: a number, a name (of a code), or an array of
/// numbers (any other element is NaN, which core refuses at its channel); None for anything else.
fn values_of(value: &JsValue) -> Option<Vec<Value>> {
    if let Some(x) = value.as_f64() {
        Some(vec![Value::Number(x)])
    } else if let Some(name) = value.as_string() {
        Some(vec![Value::Name(name)])
    } else if js_sys::Array::is_array(value) {
        Some(js_sys::Array::from(value).iter().map(|v| Value::Number(v.as_f64().unwrap_or(f64::NAN))).collect())
    } else {
        None
    }
}

/// A JS scenario value as JSON text: `undefined`/`null` = `{}`, a string as is, an object via
/// `JSON.stringify` (so numbers keep every bit). `at` is the key path the object sits at in a
/// scenario (`controller` for gains, empty for a whole scenario or patch).
fn json_text(value: &JsValue, what: &str, at: &str) -> Result<String, JsError> {
    if value.is_undefined() || value.is_null() {
        return Ok("{}".to_owned());
    }
    if let Some(text) = value.as_string() {
        return Ok(text);
    }
    if value.is_object() {
        // JSON has no NaN or infinity (JSON.stringify would write null): refused here, at the
        // key, with the words core uses for a non-finite value.
        if let Some((key, x)) = non_finite(value, &mut at.to_owned()) {
            return Err(JsError::new(&format!("invalid {key} = {x}: allowed a finite number")));
        }
        if let Ok(text) = JSON::stringify(value) {
            return Ok(String::from(text));
        }
    }
    Err(JsError::new(&format!("{what}: expected a JSON string or a plain object")))
}

/// The first NaN or infinite number in a plain JS object or array, with its key path
/// (`controller.omega_o[2]`, 1-based like core's channel indices).
fn non_finite(value: &JsValue, path: &mut String) -> Option<(String, f64)> {
    if let Some(x) = value.as_f64() {
        return (!x.is_finite()).then(|| (path.clone(), x));
    }
    let len = path.len();
    let found = if js_sys::Array::is_array(value) {
        js_sys::Array::from(value).iter().enumerate().find_map(|(i, v)| {
            path.truncate(len);
            path.push_str(&format!("[{}]", i + 1));
            non_finite(&v, path)
        })
    } else if value.is_object() {
        js_sys::Object::entries(value.unchecked_ref()).iter().find_map(|entry| {
            let entry: js_sys::Array = entry.unchecked_into();
            path.truncate(len);
            if len > 0 {
                path.push('.');
            }
            path.push_str(&entry.get(0).as_string().unwrap_or_default());
            non_finite(&entry.get(1), path)
        })
    } else {
        None
    };
    path.truncate(len);
    found
}

fn parse(text: &str) -> JsValue {
    // Our own serde_json output: always valid JSON.
    JSON::parse(text).unwrap_or(JsValue::NULL)
}

fn js(result: Result<(), String>) -> Result<(), JsError> {
    result.map_err(|e| JsError::new(&e))
}

/// The closed loop of a scenario, run step by step from JavaScript.
#[wasm_bindgen(js_name = Simulation)]
pub struct WasmSimulation {
    live: LiveSimulation,
}

#[wasm_bindgen(js_class = Simulation)]
impl WasmSimulation {
    /// Builds the scenario (JSON string or object; omitted keys = the paper's scenario).
    #[wasm_bindgen(constructor)]
    pub fn new(
        #[wasm_bindgen(unchecked_param_type = "ScenarioInput | undefined")] scenario: Option<JsValue>,
    ) -> Result<WasmSimulation, JsError> {
        let text = json_text(&scenario.unwrap_or(JsValue::UNDEFINED), "scenario", "")?;
        let live = LiveSimulation::from_json(&text).map_err(|e| JsError::new(&e))?;
        Ok(WasmSimulation { live })
    }

    /// Advances up to `n` steps and returns their samples (every `every`-th from t = 0, default
    /// all) as one Float64Array of 83 values per sample (`columns()`). Empty once finished. A
    /// step core refuses (e.g. `diverged: ...`) ends the batch early; the next call throws it.
    pub fn run(&mut self, n: u32, every: Option<u32>) -> Result<Float64Array, JsError> {
        let batch = self.live.run(u64::from(n), u64::from(every.unwrap_or(1))).map_err(|e| JsError::new(&e))?;
        Ok(Float64Array::from(batch))
    }

    /// Advances up to `n` steps keeping no samples; returns the steps taken (fewer than `n`
    /// before a refused step, which the next call throws).
    pub fn advance(&mut self, n: u32) -> Result<u32, JsError> {
        // At most n <= u32::MAX steps are taken, so the count fits.
        self.live.advance(u64::from(n)).map(|k| k as u32).map_err(|e| JsError::new(&e))
    }

    /// The metrics so far (`strato simulate --json` keys), the current state as the final one.
    #[wasm_bindgen(unchecked_return_type = "Metrics")]
    pub fn metrics(&self) -> JsValue {
        parse(&self.live.metrics_json())
    }

    /// The current scenario as an object with the TOML file's keys.
    pub fn scenario(&self) -> JsValue {
        parse(&crate::scenario_json::scenario_to_value(self.live.scenario()).to_string())
    }

    /// Back to t = 0 with the same scenario.
    pub fn reset(&mut self) {
        self.live.reset();
    }

    /// Merges a patch of scenario keys (e.g. `{duration: 60, controller: {k2: 1.1}}`); restarts.
    pub fn patch(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "ScenarioInput")] patch: JsValue,
    ) -> Result<(), JsError> {
        let text = json_text(&patch, "patch", "")?;
        js(self.live.patch(&text))
    }

    /// Merges controller keys (`{k1, k2, l, h, r1: [..6], ...}`); restarts.
    #[wasm_bindgen(js_name = setGains)]
    pub fn set_gains(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "ScenarioInput")] gains: JsValue,
    ) -> Result<(), JsError> {
        let text = json_text(&gains, "gains", "controller")?;
        js(self.live.set_gains(&text))
    }

    /// Sets one controller setting or model parameter by its key in core's tables (listed by
    /// `parameters()`): one value for every channel or an array of one per channel; a code as
    /// its number or its name. Validated by core; restarts.
    #[wasm_bindgen(js_name = setParameter)]
    pub fn set_parameter(
        &mut self,
        key: &str,
        #[wasm_bindgen(unchecked_param_type = "number | string | number[]")] values: JsValue,
    ) -> Result<(), JsError> {
        let entry = parameters::find(key).map_err(|e| JsError::new(&e))?;
        let values = values_of(&values).ok_or_else(|| JsError::new(&entry.shape_error()))?;
        js(self.live.set_parameter(key, &values))
    }

    /// The value of a parameter: a number, or an array for a six-channel one (a code as its
    /// number, named in `parameters()`).
    #[wasm_bindgen(unchecked_return_type = "number | number[]")]
    pub fn parameter(&self, key: &str) -> Result<JsValue, JsError> {
        let v = self.live.parameter(key).map_err(|e| JsError::new(&e))?;
        Ok(match v[..] {
            [x] => JsValue::from_f64(x),
            _ => v.into_iter().map(JsValue::from_f64).collect::<js_sys::Array>().into(),
        })
    }

    /// `setParameter("law", law)`: `"bnftsmc"` or `"bsmc"`.
    #[wasm_bindgen(js_name = setLaw)]
    pub fn set_law(&mut self, law: &str) -> Result<(), JsError> {
        self.set_parameter("law", JsValue::from_str(law))
    }

    /// `setParameter("observer", observer)`: `"discrete"` or `"eso"`.
    #[wasm_bindgen(js_name = setObserver)]
    pub fn set_observer(&mut self, observer: &str) -> Result<(), JsError> {
        self.set_parameter("observer", JsValue::from_str(observer))
    }

    /// `setParameter("omega_o", omega_o)`.
    #[wasm_bindgen(js_name = setOmegaO)]
    pub fn set_omega_o(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "number | number[]")] omega_o: JsValue,
    ) -> Result<(), JsError> {
        self.set_parameter("omega_o", omega_o)
    }

    /// `"strato80"` or `"haa230"`; restarts.
    #[wasm_bindgen(js_name = setPreset)]
    pub fn set_preset(&mut self, preset: &str) -> Result<(), JsError> {
        js(self.live.set_preset(preset))
    }

    /// `"continuous"` or `"sampled"`; restarts.
    #[wasm_bindgen(js_name = setMeasurement)]
    pub fn set_measurement(&mut self, measurement: &str) -> Result<(), JsError> {
        js(self.live.set_measurement(measurement))
    }

    /// Sample time and RK4 step \[s\]; restarts.
    #[wasm_bindgen(js_name = setDt)]
    pub fn set_dt(&mut self, dt: f64) -> Result<(), JsError> {
        js(self.live.set_dt(dt))
    }

    /// Simulated time \[s\]; restarts.
    #[wasm_bindgen(js_name = setDuration)]
    pub fn set_duration(&mut self, duration: f64) -> Result<(), JsError> {
        js(self.live.set_duration(duration))
    }

    /// Amplitude factor of the paper's disturbance; restarts.
    #[wasm_bindgen(js_name = setDisturbanceScale)]
    pub fn set_disturbance_scale(&mut self, scale: f64) -> Result<(), JsError> {
        js(self.live.set_disturbance_scale(scale))
    }

    /// Actuator limits as a factor of the constructor scenario's limits; restarts.
    #[wasm_bindgen(js_name = setLimitScale)]
    pub fn set_limit_scale(&mut self, k: f64) -> Result<(), JsError> {
        js(self.live.set_limit_scale(k))
    }

    /// Reference positions x, y, z at `points` times spread over the duration.
    #[wasm_bindgen(js_name = referencePath)]
    pub fn reference_path(&self, points: u32) -> Float64Array {
        Float64Array::from(&self.live.reference_path(points)[..])
    }

    /// Core's advice when the sample time degrades the scenario's observer
    /// (`TrackingController::sampling_advice(dt)`: the paper's ESO when h l dt > 0.1, the
    /// discrete observer when dt > 0.1 s), as the text to show the user; `undefined` when the
    /// sample time suits the observer and under `continuous` measurement (no samples there).
    #[wasm_bindgen(getter, js_name = samplingAdvice)]
    pub fn sampling_advice(&self) -> Option<String> {
        self.live.sampling_advice()
    }

    /// Core's report of the discrete observer at `sampleTime` (default: the scenario's dt): the
    /// effective gains per channel (the Kalman gains where `controller.measurement_noise` is
    /// declared, the triple pole of omega_o elsewhere) and the poles they place. With a sensor
    /// rate, a group is corrected after its own period (1 / rate): ask at that sample time.
    /// `undefined` when the run does not correct with the discrete observer (the paper's ESO, or
    /// `continuous` measurement).
    #[wasm_bindgen(js_name = observerReport, unchecked_return_type = "ObserverReport | undefined")]
    pub fn observer_report(
        &self,
        #[wasm_bindgen(js_name = sampleTime)] sample_time: Option<f64>,
    ) -> Result<JsValue, JsError> {
        let report = self.live.observer_report_json(sample_time).map_err(|e| JsError::new(&e))?;
        Ok(report.map_or(JsValue::UNDEFINED, |r| parse(&r)))
    }

    /// The white-noise std per channel of y (x, y, z \[m\], phi, theta, psi \[rad\]) the run draws:
    /// core's figures for the `sensors` classes (or their explicit std), else `noise.std`. Set
    /// `controller.measurement_noise` to it to declare the noise the sensors have (a plain array,
    /// so that it goes into a scenario object as it is).
    #[wasm_bindgen(getter, js_name = measurementStd, unchecked_return_type = "number[]")]
    pub fn measurement_std(&self) -> js_sys::Array {
        self.live.measurement_std().into_iter().map(JsValue::from_f64).collect()
    }

    /// The Dryden std of each turbulence component of the run's `wind` table \[m/s\] (core's:
    /// `turbulence_sigma`, or MIL-F-8785C's figure at `turbulence_probability` and
    /// `turbulence_altitude`; 0 = no turbulence).
    #[wasm_bindgen(getter, js_name = turbulenceSigma)]
    pub fn turbulence_sigma(&self) -> f64 {
        self.live.turbulence_sigma()
    }

    /// Current time t_k \[s\].
    #[wasm_bindgen(getter)]
    pub fn time(&self) -> f64 {
        self.live.simulation().time()
    }

    /// Steps taken.
    #[wasm_bindgen(getter, js_name = stepIndex)]
    pub fn step_index(&self) -> f64 {
        self.live.simulation().step_index() as f64
    }

    /// Steps of the whole scenario.
    #[wasm_bindgen(getter, js_name = totalSteps)]
    pub fn total_steps(&self) -> f64 {
        self.live.simulation().total_steps() as f64
    }

    /// True once the duration is covered.
    #[wasm_bindgen(getter)]
    pub fn finished(&self) -> bool {
        self.live.simulation().is_finished()
    }
}

/// Core's sampled controller alone, for a loop whose plant and sensors are in JavaScript (the
/// browser's libstrato `strato_controller`): one `step` per sample.
#[wasm_bindgen(js_name = Controller)]
pub struct WasmController {
    live: LiveController,
}

#[wasm_bindgen(js_class = Controller)]
impl WasmController {
    /// Builds the controller of a scenario (JSON string or object with the TOML file's keys):
    /// `controller` (its `observer` as given: a controller alone always samples), `model` (the
    /// nominal model), `reference` (the helix) and `dt` (the sample time). Validated by core.
    #[wasm_bindgen(constructor)]
    pub fn new(
        #[wasm_bindgen(unchecked_param_type = "ScenarioInput | undefined")] scenario: Option<JsValue>,
    ) -> Result<WasmController, JsError> {
        let text = json_text(&scenario.unwrap_or(JsValue::UNDEFINED), "scenario", "")?;
        let live = LiveController::from_json(&text).map_err(|e| JsError::new(&e))?;
        Ok(WasmController { live })
    }

    /// One sample with both groups of y new: `stepFresh(t, y, 3, h)`.
    pub fn step(
        &mut self,
        t: f64,
        #[wasm_bindgen(unchecked_param_type = "Float64Array | number[]")] y: &[f64],
        h: Option<f64>,
    ) -> Result<Float64Array, JsError> {
        self.step_fresh(t, y, 3.0, h)
    }

    /// One sample: y (x, y, z \[m\], phi, theta, psi \[rad\]) measured at t \[s\], of which the groups
    /// in the mask `fresh` are new measurements (bit 0 = 1: position, bit 1 = 2: attitude; 3 =
    /// both), held for h \[s\] (default: the sample time). A stale group is predicted, not
    /// corrected, and its values in y are not used. Returns sat(u) (6 values: forces \[N\],
    /// torques \[N m\]). A refused sample throws core's reason and changes nothing.
    #[wasm_bindgen(js_name = stepFresh)]
    pub fn step_fresh(
        &mut self,
        t: f64,
        #[wasm_bindgen(unchecked_param_type = "Float64Array | number[]")] y: &[f64],
        fresh: f64,
        h: Option<f64>,
    ) -> Result<Float64Array, JsError> {
        let fresh = live_controller::freshness(fresh).map_err(|e| JsError::new(&e))?;
        let u = self.live.step(t, y, fresh, h).map_err(|e| JsError::new(&e))?;
        Ok(Float64Array::from(&u[..]))
    }

    /// Back to the controller as built.
    pub fn reset(&mut self) {
        self.live.reset();
    }

    /// Core's report of the discrete observer at `sampleTime` (default: the sample time); see
    /// `Simulation.observerReport`. Reported whichever observer is configured.
    #[wasm_bindgen(js_name = observerReport, unchecked_return_type = "ObserverReport")]
    pub fn observer_report(
        &self,
        #[wasm_bindgen(js_name = sampleTime)] sample_time: Option<f64>,
    ) -> Result<JsValue, JsError> {
        self.live.observer_report_json(sample_time).map(|r| parse(&r)).map_err(|e| JsError::new(&e))
    }

    /// The configured sample time \[s\].
    #[wasm_bindgen(getter, js_name = sampleTime)]
    pub fn sample_time(&self) -> f64 {
        self.live.sample_time()
    }

    /// The velocity estimate x2_hat the last step's law used (`undefined` before the first).
    #[wasm_bindgen(getter, js_name = x2Hat)]
    pub fn x2_hat(&self) -> Option<Float64Array> {
        self.live.last().map(|o| Float64Array::from(o.x2_hat.as_slice()))
    }

    /// The disturbance estimate D_hat the last step's law used (`undefined` before the first).
    #[wasm_bindgen(getter, js_name = dHat)]
    pub fn d_hat(&self) -> Option<Float64Array> {
        self.live.last().map(|o| Float64Array::from(o.d_hat.as_slice()))
    }
}
