//! FMU mode of a campaign: the controller FMU closes the loop with a co-simulation plant FMU
//! (the packaged StratoAirship, or the user's own airship exporting the six x1 outputs and the
//! six force/torque inputs). The master is the native `sampled` loop of docs/scenario.md with the
//! FMUs in place of core's controller and plant: at t_k it reads x1 from the plant, adds core's
//! measurement noise (`[sensors]`' or `[noise]`'s, as core's Simulation draws it), samples it as
//! the scenario's sensors do (core's `Sensors::sample`: a stale group holds its last measurement)
//! and gives the controller y_k, `position_fresh`/`attitude_fresh` and the scenario's reference
//! (reference_source = 2), hands sat(u_k) to the plant and steps both over dt, plant first. The
//! tracking error, the metrics, the divergence check and the row are core's and the native
//! campaign's.
use crate::campaign::Case;
use crate::campaign_run::Stepper;
use crate::fmi2::{Fmu, Instance};
use std::collections::BTreeMap;
use std::path::Path;
use strato_core::noise::NoiseSource;
use strato_core::schema;
use strato_core::{
    Atmosphere, ControllerConfig, Disturbance, Measurement, Metrics, MetricsAccumulator, Reference, ReferenceSource,
    Scenario, Sensors, Simulation, Vector6, WindConfig, AXES, INPUTS,
};

/// The plant's initial-state parameters, x1(0) then nu(0) (the packaged airship's names).
/// (core's names, written once.)
const INITIAL: [&str; 12] = strato_core::INITIAL_NAMES;
const REFERENCE: [&str; 3] = ["ref.", "ref.d", "ref.dd"];
/// The controller's freshness inputs, by group (core's `Freshness::group` order).
const FRESH: [&str; 2] = ["position_fresh", "attitude_fresh"];

/// The controller FMU, the plant FMU and the plant's variable names.
pub struct FmuPair {
    controller: Fmu,
    plant: Fmu,
    /// Packaged-airship name -> the plant FMU's name, for the names that differ.
    names: BTreeMap<String, String>,
}

/// Every plant variable the master knows, by the packaged airship's name.
fn plant_standard_names() -> Vec<String> {
    let mut v: Vec<String> = AXES.iter().map(|a| a.to_string()).collect();
    v.extend(INPUTS.iter().map(|i| format!("u.{i}")));
    v.extend(INITIAL.iter().map(|s| s.to_string()));
    v.extend(["paper_disturbance", "max_step"].map(String::from));
    v.extend(schema::MODEL.iter().map(|p| p.key.to_string()));
    v
}

/// Reads a name map: a TOML table of `packaged-airship name = "the plant FMU's name"`.
pub fn read_names(path: &Path) -> Result<BTreeMap<String, String>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let map: BTreeMap<String, String> = toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let known = plant_standard_names();
    for key in map.keys() {
        if !known.contains(key) {
            return Err(format!(
                "{}: unknown name `{key}`; allowed (the packaged airship's names): {}",
                path.display(),
                known.join(", ")
            ));
        }
    }
    Ok(map)
}

impl FmuPair {
    /// Loads both FMUs and checks that they expose what the loop exchanges.
    pub fn load(controller: &Path, plant: &Path, names: Option<&Path>) -> Result<Self, String> {
        let names = names.map(read_names).transpose()?.unwrap_or_default();
        let pair = Self { controller: Fmu::load(controller)?, plant: Fmu::load(plant)?, names };
        for (std, theirs) in &pair.names {
            if pair.plant.variable(theirs).is_none() {
                return Err(format!("{}: no variable `{theirs}` (mapped from `{std}`)", pair.plant.origin));
            }
        }
        let mut needed: Vec<String> = AXES.iter().map(|a| format!("y.{a}")).collect();
        needed.extend(REFERENCE.iter().flat_map(|p| AXES.iter().map(move |a| format!("{p}{a}"))));
        needed.extend(INPUTS.iter().map(|i| format!("u.{i}")));
        needed.push("reference_source".into());
        if let Some(n) = needed.iter().find(|n| pair.controller.variable(n).is_none()) {
            return Err(format!("{}: no variable `{n}` (not the Strato controller FMU?)", pair.controller.origin));
        }
        let io =
            AXES.iter().map(|a| (a.to_string(), "output")).chain(INPUTS.iter().map(|i| (format!("u.{i}"), "input")));
        for (std, causality) in io {
            let name = pair.plant_name(&std);
            match pair.plant.variable(name) {
                Some(v) if v.causality == causality && v.ty == crate::fmi2::Type::Real => {}
                Some(_) => return Err(format!("{}: `{name}` must be a Real {causality}", pair.plant.origin)),
                None => {
                    return Err(format!(
                        "{}: no variable `{name}` (the plant's {causality} {std}); map the plant's own name in a \
                         --plant-names file: {std} = \"<name>\"",
                        pair.plant.origin
                    ))
                }
            }
        }
        Ok(pair)
    }

    /// What identifies this runner in the campaign's stamp: both FMUs (model and GUID) and the
    /// name map, so that a resumed campaign never mixes rows of other FMUs.
    pub fn identity(&self) -> String {
        let d = |f: &Fmu| format!("{} {}", f.description.model_identifier, f.description.guid);
        let names: Vec<String> = self.names.iter().map(|(a, b)| format!("{a}={b}")).collect();
        format!("fmu; controller {}; plant {}; names {}", d(&self.controller), d(&self.plant), names.join(" "))
    }

    fn plant_name<'a>(&'a self, std: &'a str) -> &'a str {
        self.names.get(std).map_or(std, String::as_str)
    }

    fn plant_has(&self, std: &str) -> bool {
        self.plant.variable(self.plant_name(std)).is_some()
    }

    /// Why this case cannot run in FMU mode (empty if it can), each reason naming its field.
    pub fn refusal(&self, case: &Case) -> Vec<String> {
        let s = &case.scenario;
        let mut why = Vec::new();
        if s.measurement == Measurement::Continuous {
            why.push("measurement = continuous: allowed sampled (an FMU co-simulation exchanges samples)".to_string());
        }
        match s.disturbance {
            Disturbance::Paper { scale, frequency_scale } if scale != 1.0 || frequency_scale != 1.0 => {
                why.push(format!(
                    "disturbance.scale = {scale}, disturbance.frequency_scale = {frequency_scale}: allowed 1 and 1 \
                 (the plant FMU has only paper_disturbance on/off)"
                ))
            }
            Disturbance::None if !self.plant_has("paper_disturbance") => {
                why.push("disturbance.kind = none: the plant FMU has no paper_disturbance parameter".into())
            }
            Disturbance::Custom { .. } => {
                why.push("disturbance.kind = custom: allowed paper or none in FMU mode".into())
            }
            _ => {}
        }
        let (c, default) = (s.controller_config(), ControllerConfig::default());
        for p in schema::controller_parameters() {
            for i in 0..p.channels {
                let (name, v) = (p.channel_name(i), (p.get)(&c, i));
                if self.controller.variable(&name).is_none() && v != (p.get)(&default, i) {
                    why.push(format!("controller.{name} = {v}: the controller FMU has no such parameter"));
                }
            }
        }
        if !s.sensors.always_fresh() {
            if let Some(name) = FRESH.iter().find(|n| self.controller.variable(n).is_none()) {
                let [rate_p, rate_a] = [s.sensors.position_rate, s.sensors.attitude_rate];
                why.push(format!(
                    "sensors.position_rate = {rate_p}, sensors.attitude_rate = {rate_a}, {} outages: the controller FMU \
                     has no Boolean input {name} (allowed without it: rates 0 and no outages)",
                    s.sensors.outages.as_slice().len()
                ));
            }
        }
        let plant = s.plant_params();
        for p in schema::MODEL.iter() {
            if self.controller.variable(p.key).is_none() {
                why.push(format!("model.{}: the controller FMU has no such parameter", p.key));
            }
            if !self.plant_has(p.key) && (p.get)(&plant, 0) != (p.get)(&s.model, 0) {
                why.push(format!(
                    "mismatch.{}: the plant FMU has no parameter {} (map the plant's own name in a --plant-names file)",
                    p.key, p.key
                ));
            }
        }
        // The wind field goes to the plant FMU's wind.<key> parameters (core's table); what it
        // has no parameter for is refused rather than silently flown in still air.
        if !s.wind.profile.as_slice().is_empty() {
            why.push("wind.profile: the plant FMU has no profile parameters (allowed in FMU mode: none)".into());
        }
        if s.atmosphere != Atmosphere::Constant {
            why.push(
                "atmosphere = \"isa\": the plant FMU has a constant density (allowed in FMU mode: constant)".into(),
            );
        }
        let calm = WindConfig::default();
        for p in schema::WIND.iter() {
            for i in 0..p.channels {
                let (name, v) = (format!("wind.{}", p.channel_name(i)), (p.get)(&s.wind, i));
                if !self.plant_has(&name) && v != (p.get)(&calm, i) {
                    why.push(format!("{name} = {v}: the plant FMU has no parameter {name}"));
                }
            }
        }
        let x0 = initial(s);
        for (name, v) in INITIAL.iter().zip(x0) {
            if !self.plant_has(name) {
                why.push(format!(
                    "initial state {name} = {v}: the plant FMU has no parameter {name} (map the plant's own name in a \
                     --plant-names file)"
                ));
            }
        }
        why
    }

    /// Instantiates and initialises both FMUs for this case (which must be expressible).
    pub fn start(&self, case: &Case) -> Result<FmuLoop<'_>, String> {
        let s = &case.scenario;
        let mut ctrl = Instance::new(&self.controller, &format!("controller-{}", case.index))?;
        let mut plant = Instance::new(&self.plant, &format!("plant-{}", case.index))?;
        ctrl.enter_initialization(0.0)?;
        let c = s.controller_config();
        for p in schema::controller_parameters() {
            for i in 0..p.channels {
                let name = p.channel_name(i);
                if self.controller.variable(&name).is_some() {
                    ctrl.set(&name, (p.get)(&c, i))?;
                }
            }
        }
        for p in schema::MODEL.iter() {
            ctrl.set(p.key, (p.get)(&s.model, 0))?;
        }
        let external = schema::REFERENCE_SOURCE_CODES.iter().find(|(_, n)| *n == "external").map_or(2, |(c, _)| *c);
        ctrl.set("reference_source", f64::from(external))?;
        ctrl.exit_initialization()?;

        plant.enter_initialization(0.0)?;
        let params = s.plant_params();
        for p in schema::MODEL.iter() {
            if self.plant_has(p.key) {
                plant.set(self.plant_name(p.key), (p.get)(&params, 0))?;
            }
        }
        for (name, v) in INITIAL.iter().zip(initial(s)) {
            plant.set(self.plant_name(name), v)?;
        }
        if self.plant_has("paper_disturbance") {
            let on = matches!(s.disturbance, Disturbance::Paper { .. });
            plant.set(self.plant_name("paper_disturbance"), f64::from(u8::from(on)))?;
        }
        if self.plant_has("max_step") {
            plant.set(self.plant_name("max_step"), s.plant_step())?;
        }
        for p in schema::WIND.iter() {
            for i in 0..p.channels {
                let name = format!("wind.{}", p.channel_name(i));
                if self.plant_has(&name) {
                    plant.set(self.plant_name(&name), (p.get)(&s.wind, i))?;
                }
            }
        }
        plant.exit_initialization()?;

        let vr = |fmu: &Fmu, name: &str| fmu.variable(name).map(|v| v.vr).expect("checked by load()");
        let x1 = AXES.map(|a| vr(&self.plant, self.plant_name(a)));
        let u_in = INPUTS.map(|i| vr(&self.plant, self.plant_name(&format!("u.{i}"))));
        let u_out = INPUTS.map(|i| vr(&self.controller, &format!("u.{i}")));
        let mut inputs = [0; 24];
        for (i, a) in AXES.iter().enumerate() {
            inputs[i] = vr(&self.controller, &format!("y.{a}"));
            for (j, prefix) in REFERENCE.iter().enumerate() {
                inputs[6 * (j + 1) + i] = vr(&self.controller, &format!("{prefix}{a}"));
            }
        }
        // Without rates or outages both groups are fresh at every sample: the inputs keep their
        // start (true) and are never set, as for a controller FMU that lacks them.
        let fresh = match s.sensors.always_fresh() {
            true => None,
            false => {
                let vr = |name| self.controller.variable(name).map(|v| v.vr);
                match (vr(FRESH[0]), vr(FRESH[1])) {
                    (Some(p), Some(a)) => Some([p, a]),
                    _ => return Err(format!("{}: no input {} or {}", self.controller.origin, FRESH[0], FRESH[1])),
                }
            }
        };
        Ok(FmuLoop {
            ctrl,
            plant,
            x1,
            inputs,
            fresh,
            u_out,
            u_in,
            reference: s.reference.source(&s.wind).map_err(|e| e.in_section("reference").to_string())?,
            noise: NoiseSource::new(s.measurement_noise()),
            sensors: s.sensors,
            held_y: Vector6::zeros(),
            dt: s.dt,
            t: 0.0,
            k: 0,
            steps: s.steps(),
            metrics: Simulation::accumulator(s),
        })
    }
}

fn initial(s: &Scenario) -> [f64; 12] {
    let x = s.initial.state();
    let mut v = [0.0; 12];
    v[..6].copy_from_slice(x.x1.as_slice());
    v[6..].copy_from_slice(x.nu.as_slice());
    v
}

/// One case running through the FMUs.
pub struct FmuLoop<'a> {
    ctrl: Instance<'a>,
    plant: Instance<'a>,
    x1: [u32; 6],
    /// y.*, ref.*, ref.d*, ref.dd* of the controller.
    inputs: [u32; 24],
    /// position_fresh, attitude_fresh of the controller, when the sensors are not always fresh.
    fresh: Option<[u32; 2]>,
    u_out: [u32; 6],
    u_in: [u32; 6],
    reference: ReferenceSource,
    noise: NoiseSource,
    sensors: Sensors,
    /// The last measurement of each group, held while it is stale (as core's Simulation).
    held_y: Vector6,
    dt: f64,
    t: f64,
    k: u64,
    steps: u64,
    metrics: MetricsAccumulator,
}

impl FmuLoop<'_> {
    /// The true tracking error e1 = x1 - x1_d at the plant's current state (psi wrapped), as
    /// the native loop records it.
    fn tracking_error(&mut self, x1: &[f64; 6]) -> Vector6 {
        self.reference.at(self.t).error_of(&Vector6::from_row_slice(x1))
    }

    fn step(&mut self) -> Result<Vector6, String> {
        let (t, dt) = (self.t, self.dt);
        let mut x1 = [0.0; 6];
        self.plant.get_real(&self.x1, &mut x1)?;
        let mut noise = self.noise;
        let n = noise.draw();
        let (y, fresh) = self.sensors.sample(self.k, t, dt, &(Vector6::from_row_slice(&x1) + n), &self.held_y);
        let r = self.reference.at(t);
        let mut inputs = [0.0; 24];
        for i in 0..6 {
            inputs[i] = y[i];
            inputs[6 + i] = r.pos[i];
            inputs[12 + i] = r.vel[i];
            inputs[18 + i] = r.acc[i];
        }
        self.ctrl.set_real(&self.inputs, &inputs)?;
        if let Some(vr) = &self.fresh {
            self.ctrl.set_boolean(vr, &[fresh.position, fresh.attitude])?;
        }
        let mut u = [0.0; 6];
        self.ctrl.get_real(&self.u_out, &mut u)?;
        self.plant.set_real(&self.u_in, &u)?;
        // The plant first, as natively: the controller's commit is the last thing that can refuse.
        self.plant.do_step(t, dt)?;
        self.ctrl.do_step(t, dt)?;
        let e1 = self.tracking_error(&x1);
        self.metrics.record_over(t, dt, &e1, &Vector6::from_row_slice(&u));
        self.noise = noise;
        self.held_y = y;
        self.t = t + dt;
        self.k += 1;
        Ok(e1)
    }
}

impl Stepper for FmuLoop<'_> {
    fn is_finished(&self) -> bool {
        self.k >= self.steps
    }
    fn time(&self) -> f64 {
        self.t
    }
    fn run_steps(&mut self, n: u64, sink: &mut dyn FnMut(f64, &Vector6)) -> Result<u64, String> {
        let mut taken = 0;
        while taken < n && !self.is_finished() {
            let t = self.t;
            let e1 = self.step()?;
            sink(t, &e1);
            taken += 1;
        }
        Ok(taken)
    }
    fn metrics(&mut self) -> Result<Metrics, String> {
        let mut x1 = [0.0; 6];
        self.plant.get_real(&self.x1, &mut x1)?;
        let e = self.tracking_error(&x1);
        Ok(self.metrics.finish(self.t, &e))
    }
}
