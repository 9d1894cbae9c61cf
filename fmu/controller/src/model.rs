//! StratoController's behaviour: the paper's sampled-data controller as an FMU model
//! (fmu/README.md, "What one communication step does"). Translates the FMI variables to a core
//! `ControllerConfig` and `TrackingController` and calls only its sampled step:
//! `TrackingController::output_fresh(t_k, y_k, fresh_k)` lazily (first get of u or err, or
//! doStep; core caches it until t, y, the freshness inputs or the reference change) and
//! `commit(H)` in doStep. After a step, u and err hold that step's sample until an input is set
//! (`hold_output`, default true; fmu/README.md, "When u is computed"). No control logic here.
use crate::reference::{reference_rows, ReferenceValues};
use crate::report::initialization_lines;
use crate::saved::SavedController;
use crate::variables::{self, setting, y0, Role, SETTINGS};
use strato_core::controller::REACQUIRE_DISTANCE;
use strato_core::schema::{Kind, MODEL};
use strato_core::{
    ConfigError, ControlOutput, ControllerConfig, Freshness, ReferenceKind, ReferencePoint, ReferenceSource,
    SampledReference, TrackingController, Vector6,
};
use strato_fmi2::model::{Feedthrough, Model, ModelError};
use strato_fmi2::variable::{Table, Value};

/// The controller FMU's model.
#[derive(Debug, Clone)]
pub struct ControllerModel {
    pub(crate) config: ControllerConfig,
    // Code settings are kept as set and validated at initialisation, so that an invalid code is
    // reported with its value rather than lost (indexed like [`setting`]; unused for reals).
    pub(crate) codes: [i32; SETTINGS],
    pub(crate) reference_source: i32,
    // The hold and route parameters as set.
    pub(crate) reference_values: ReferenceValues,
    pub(crate) y: Vector6,
    pub(crate) reference: ReferencePoint,
    // position_fresh and attitude_fresh: which groups of y are new measurements at this sample.
    pub(crate) fresh: Freshness,
    pub(crate) controller: Option<TrackingController>,
    // The sampling advisory is logged once per instance.
    pub(crate) advised: bool,
    // After a step, u and e1 are those of the step's sample until an input is set (a new
    // measurement): what a Jacobi master reads right after the step is then the command the
    // observer's prediction assumed, not one corrected with the previous y at the new time.
    pub(crate) hold_output: bool,
    pub(crate) held: Option<HeldOutputs>,
}

/// The outputs u and e1 of the sample a step held, reported until an input is set
/// (`hold_output`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeldOutputs {
    /// Saturated command.
    pub u: Vector6,
    /// Tracking error.
    pub e1: Vector6,
}

strato_fmi2::codec_struct!(HeldOutputs { u: Vector6, e1: Vector6 });

impl ControllerModel {
    /// The configuration with the integer codes resolved; an invalid code is core's
    /// ConfigError for that key (its allowed values from the table).
    fn resolved_config(&self) -> Result<(ControllerConfig, ReferenceSource), ConfigError> {
        let mut cfg = self.config;
        for (i, &code) in self.codes.iter().enumerate() {
            let p = setting(i);
            if let Kind::Code(_) = p.kind {
                if !(p.check)(&cfg, 0, code as f64) {
                    return Err(ConfigError::new(p.key, code as f64, p.allowed));
                }
                (p.set)(&mut cfg, 0, code as f64);
            }
        }
        Ok((cfg, self.reference_values.source(self.reference_source, self.reference)?))
    }

    pub(crate) fn build(&self) -> Result<TrackingController, ConfigError> {
        let (cfg, source) = self.resolved_config()?;
        TrackingController::with_reference(&cfg, source)
    }

    fn ensure_controller(&mut self) -> Result<&mut TrackingController, ModelError> {
        if self.controller.is_none() {
            self.controller = Some(self.build()?);
        }
        Ok(self.controller.as_mut().expect("built above"))
    }

    /// The output of the sample at (`time`, y, freshness): core computes it once and caches it
    /// until t, y, the freshness or the reference change. With reference_source = 2 the ref.*
    /// inputs are the reference.
    fn output(&mut self, time: f64) -> Result<&ControlOutput, ModelError> {
        let (y, fresh, point, external) = (self.y, self.fresh, self.reference, self.external_reference());
        let c = self.ensure_controller()?;
        if external {
            c.set_reference(ReferenceSource::External(SampledReference { point }))?;
        }
        Ok(c.output_fresh(time, &y, fresh)?)
    }

    /// u and e1 as a get reports them: the held sample, else the sample at (`time`, y).
    fn sample(&mut self, time: f64) -> Result<HeldOutputs, ModelError> {
        match self.held {
            Some(h) => Ok(h),
            None => self.output(time).map(|o| HeldOutputs { u: o.u, e1: o.e1 }),
        }
    }

    fn external_reference(&self) -> bool {
        ReferenceKind::from_code(self.reference_source) == Ok(ReferenceKind::External)
    }
}

impl Model for ControllerModel {
    type Role = Role;
    const IDENTIFIER: &'static str = "StratoController";
    const DESCRIPTION: &'static str =
        "Observer-based BNFTSMC (or BSMC) trajectory-tracking controller of a stratospheric airship; sampled-data, sample time = communication step";
    // The discrete observer's default sample time (docs/control.md). 80 s rather than the
    // paper's 200 s: fmpy's simulate_fmu keeps at most 1000 output points by doubling the step,
    // and 80 s keeps that step (0.08 s) inside the 0.1 s the discrete observer serves, while 200 s
    // would step at 0.32 s, where the law diverges with y held (fmu/README.md).
    const STEP_SIZE: f64 = 0.01;
    const STOP_TIME: f64 = 80.0;

    fn table() -> Table<Role> {
        variables::table()
    }

    fn new() -> Self {
        let config = ControllerConfig::default();
        let mut codes = [0; SETTINGS];
        for (k, code) in codes.iter_mut().enumerate() {
            if let Kind::Code(_) = setting(k).kind {
                *code = (setting(k).get)(&config, 0) as i32;
            }
        }
        Self {
            codes,
            reference_source: ReferenceKind::Helix.code(),
            reference_values: ReferenceValues::default(),
            config,
            y: y0(),
            reference: ReferencePoint::default(),
            fresh: Freshness::ALL,
            controller: None,
            advised: false,
            hold_output: true,
            held: None,
        }
    }

    fn get(&mut self, role: Role, time: f64) -> Result<Value, ModelError> {
        Ok(Value::Real(match role {
            Role::Y(i) => self.y[i],
            Role::RefPos(i) => self.reference.pos[i],
            Role::RefVel(i) => self.reference.vel[i],
            Role::RefAcc(i) => self.reference.acc[i],
            Role::U(i) => self.sample(time)?.u[i],
            Role::Err(i) => self.sample(time)?.e1[i],
            Role::EstVel(i) => self.ensure_controller()?.x2_hat()[i],
            Role::EstDist(i) => self.ensure_controller()?.d_hat()[i],
            Role::Setting(k, i) => (setting(k).get)(&self.config, i),
            Role::Nominal(k) => (MODEL[k].get)(&self.config.nominal, 0),
            Role::Code(k) => return Ok(Value::Integer(self.codes[k])),
            Role::ReferenceSource => return Ok(Value::Integer(self.reference_source)),
            Role::HoldOutput => return Ok(Value::Boolean(self.hold_output)),
            Role::Fresh(g) => return Ok(Value::Boolean(self.fresh.group(g))),
            Role::Reference(k, i) => (reference_rows()[k].get)(&self.reference_values.config, i),
            Role::WaypointCount => return Ok(Value::Integer(self.reference_values.waypoint_count)),
            Role::Waypoint(k, i) => self.reference_values.waypoints[k][i],
        }))
    }

    fn set(&mut self, role: Role, value: Value) {
        // A new input value is a new measurement: the next get samples it.
        if role.is_input() {
            self.held = None;
        }
        match (role, value) {
            (Role::Y(i), Value::Real(v)) => self.y[i] = v,
            (Role::RefPos(i), Value::Real(v)) => self.reference.pos[i] = v,
            (Role::RefVel(i), Value::Real(v)) => self.reference.vel[i] = v,
            (Role::RefAcc(i), Value::Real(v)) => self.reference.acc[i] = v,
            (Role::Setting(k, i), Value::Real(v)) => (setting(k).set)(&mut self.config, i, v),
            (Role::Nominal(k), Value::Real(v)) => (MODEL[k].set)(&mut self.config.nominal, 0, v),
            (Role::Code(k), Value::Integer(v)) => self.codes[k] = v,
            (Role::ReferenceSource, Value::Integer(v)) => self.reference_source = v,
            (Role::HoldOutput, Value::Boolean(v)) => self.hold_output = v,
            (Role::Fresh(0), Value::Boolean(v)) => self.fresh.position = v,
            (Role::Fresh(_), Value::Boolean(v)) => self.fresh.attitude = v,
            (Role::Reference(k, i), Value::Real(v)) => {
                (reference_rows()[k].set)(&mut self.reference_values.config, i, v)
            }
            (Role::WaypointCount, Value::Integer(v)) => self.reference_values.waypoint_count = v,
            (Role::Waypoint(k, i), Value::Real(v)) => self.reference_values.waypoints[k][i] = v,
            // Outputs and kind mismatches are refused by the glue before reaching here.
            _ => {}
        }
    }

    fn parameters_changed(&mut self) {
        self.controller = None;
    }

    fn initialize(&mut self, _start_time: f64) -> Result<(), ModelError> {
        self.ensure_controller()?;
        Ok(())
    }

    /// The discrete observer's effective gains and closed-loop poles per channel (core's
    /// `observer_report`) at the DefaultExperiment's step: the communication step is not known
    /// before the first fmi2DoStep (each correction then uses the gains of its own interval).
    fn initialization_report(&self) -> Vec<String> {
        let Some(c) = &self.controller else { return Vec::new() };
        initialization_lines(c, &self.config, Self::STEP_SIZE, "the DefaultExperiment's stepSize")
    }

    fn retune(&mut self) -> Result<(), ModelError> {
        let mut next = self.build()?;
        if let Some(old) = &self.controller {
            next.set_state(*old.state(), old.is_initialized())?;
        }
        self.controller = Some(next);
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<Option<String>, ModelError> {
        let estimate = self.controller.as_ref().map(|c| c.state().x1_hat);
        let out = self.output(t)?;
        // Core restarts from a measurement more than REACQUIRE_DISTANCE from the estimate (an
        // importer that fed zeros before the first exchange); said once, at the step it happens.
        let restart = match (out.restarted, estimate) {
            (true, Some(e)) => {
                let jump = (0..3).map(|i| (out.y[i] - e[i]).abs()).fold(0.0, f64::max);
                Some(format!(
                    "restarted the controller at t = {t} s from the measurement y = ({}, {}, {}) m, {jump} m from the \
                     position estimate ({}, {}, {}) m (more than {REACQUIRE_DISTANCE} m: a new start, as after reset)",
                    out.y[0], out.y[1], out.y[2], e[0], e[1], e[2]
                ))
            }
            _ => None,
        };
        let sample = HeldOutputs { u: out.u, e1: out.e1 };
        let c = self.controller.as_mut().expect("output built it");
        // Atomic in core: a refused commit (non-finite or diverged state) changes nothing.
        c.commit(h)?;
        self.held = if self.hold_output { Some(sample) } else { None };
        let mut advice = None;
        if !self.advised {
            advice = c.sampling_advice(h).map(|a| format!("{a} (the sample time is the communication step)"));
            self.advised = advice.is_some();
        }
        Ok(match (restart, advice) {
            (Some(r), Some(a)) => Some(format!("{r}; {a}")),
            (r, a) => r.or(a),
        })
    }

    type Saved = SavedController;

    fn save(&self) -> SavedController {
        SavedController::of(self)
    }

    fn load(s: SavedController) -> Result<Self, String> {
        s.restore()
    }
}

impl Feedthrough for ControllerModel {
    /// u and err are computed from y (and ref) at the same communication point; est is state.
    fn feeds_through(role: Role) -> bool {
        role.feeds_through()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::FRESH_INPUTS;
    use strato_fmi2::codec::{Codec, Reader, Writer};
    use strato_fmi2::variable::{Causality as C, Variability as V};

    fn code(key: &str) -> Role {
        Role::Code((0..SETTINGS).find(|&k| setting(k).key == key).expect("a code setting"))
    }

    #[test]
    fn the_sampling_advisory_comes_once_and_only_where_core_advises() {
        // The paper's ESO at 1 ms: h l H = 0.5 > 0.1, core advises; the discrete observer at 10 ms
        // does not (H <= 0.1 s).
        let mut eso = ControllerModel::new();
        eso.set(code("observer"), Value::Integer(1));
        eso.initialize(0.0).unwrap();
        let advice = eso.do_step(0.0, 1e-3).unwrap().expect("advised on the first step");
        assert!(advice.contains("h*l*T = 0.5") && advice.contains("observer = discrete"), "{advice}");
        assert_eq!(eso.do_step(1e-3, 1e-3).unwrap(), None, "once per instance");
        let mut discrete = ControllerModel::new();
        discrete.initialize(0.0).unwrap();
        for k in 0..10 {
            assert_eq!(discrete.do_step(k as f64 * 1e-2, 1e-2).unwrap(), None);
        }
    }

    #[test]
    fn after_a_step_u_holds_its_sample_until_a_new_measurement_is_set() {
        // The command the observer's prediction assumed over [t, t + H) is the step's sample;
        // a get before the next y would otherwise correct the new prediction with the old y.
        let u = |m: &mut ControllerModel, t: f64| (0..6).map(|i| m.get(Role::U(i), t).unwrap()).collect::<Vec<_>>();
        let y1 = y0() + Vector6::new(0.05, -0.02, 0.01, 1e-3, 0.0, 2e-3);
        let mut held = ControllerModel::new();
        held.initialize(0.0).unwrap();
        let sample = u(&mut held, 0.0);
        held.do_step(0.0, 0.01).unwrap();
        assert_eq!(u(&mut held, 0.01), sample, "held");
        let mut lazy = held.clone();
        lazy.set(Role::HoldOutput, Value::Boolean(false));
        lazy.held = None;
        let stale = u(&mut lazy, 0.01);
        assert_ne!(stale, sample, "without the hold: the previous y corrected at the new time");
        // Setting y (even to the value it has) is a new measurement: the sample at t + H.
        held.set(Role::Y(0), Value::Real(y0()[0]));
        assert_eq!(u(&mut held, 0.01), stale);
        for i in 0..6 {
            held.set(Role::Y(i), Value::Real(y1[i]));
            lazy.set(Role::Y(i), Value::Real(y1[i]));
        }
        assert_eq!(u(&mut held, 0.01), u(&mut lazy, 0.01));
        assert_ne!(u(&mut held, 0.01), stale);
    }

    #[test]
    fn an_invalid_code_or_bandwidth_is_refused_with_the_tables_range() {
        let mut m = ControllerModel::new();
        m.set(code("observer"), Value::Integer(3));
        let e = m.initialize(0.0).unwrap_err().to_string();
        assert_eq!(e, "invalid observer = 3: allowed 1 (eso) or 2 (discrete)");
        let mut m = ControllerModel::new();
        m.set(Role::ReferenceSource, Value::Integer(0));
        assert_eq!(
            m.initialize(0.0).unwrap_err().to_string(),
            "invalid reference_source = 0: allowed 1 (helix), 2 (external), 3 (hold), 4 (route), 5 (table, scenario \
             files only)"
        );
        let omega = (0..SETTINGS).find(|&k| setting(k).key == "omega_o").unwrap();
        let mut m = ControllerModel::new();
        m.set(Role::Setting(omega, 4), Value::Real(-1.0));
        let e = m.initialize(0.0).unwrap_err().to_string();
        assert!(e.starts_with("invalid omega_o[5] = -1: allowed"), "{e}");
    }

    fn fresh_role(name: &str) -> Role {
        ControllerModel::table().by_name(name).unwrap().role
    }

    #[test]
    fn the_freshness_inputs_are_core_s_freshness_and_the_state_keeps_them() {
        // 100 Hz with position stale on nine samples of ten: every command equals core's
        // output_fresh with the same mask, bit for bit; the state carries the mask and the two
        // intervals (position: the time since its last fix).
        let (position, attitude) = (fresh_role("position_fresh"), fresh_role("attitude_fresh"));
        assert_eq!((position, attitude), (Role::Fresh(0), Role::Fresh(1)));
        let t = ControllerModel::table();
        for name in FRESH_INPUTS {
            let v = t.by_name(name).unwrap();
            assert_eq!((v.causality, v.variability, v.start), (C::Input, V::Discrete, Some(Value::Boolean(true))));
        }
        assert!(ControllerModel::dependencies("u.Mz").contains(&"position_fresh".to_string()));
        assert!(ControllerModel::dependencies("err.x").contains(&"attitude_fresh".to_string()));
        assert!(ControllerModel::dependencies("est.dx").is_empty());
        let mut m = ControllerModel::new();
        m.initialize(0.0).unwrap();
        let mut core = TrackingController::new(&ControllerConfig::default()).unwrap();
        let h = 0.01;
        for k in 0..60 {
            let time = k as f64 * h;
            let y = y0() + Vector6::new(0.3 * time, -0.1 * time, 0.02, 1e-3, 0.0, 2e-3 * time);
            let fresh = Freshness { position: k % 10 == 0, attitude: k % 3 != 1 };
            for i in 0..6 {
                m.set(Role::Y(i), Value::Real(y[i]));
            }
            m.set(position, Value::Boolean(fresh.position));
            m.set(attitude, Value::Boolean(fresh.attitude));
            let want = *core.output_fresh(time, &y, fresh).unwrap();
            for i in 0..6 {
                assert_eq!(m.get(Role::U(i), time).unwrap(), Value::Real(want.u[i]), "u[{i}] at sample {k}");
                assert_eq!(m.get(Role::Err(i), time).unwrap(), Value::Real(want.e1[i]));
            }
            m.do_step(time, h).unwrap();
            core.commit(h).unwrap();
        }
        // Sample 59: position last fresh at 50, attitude fresh.
        let saved = m.save();
        assert_eq!(saved.fresh, Freshness { position: false, attitude: true });
        let interval = saved.controller.unwrap().state.interval;
        assert!((interval[0] - 0.1).abs() < 1e-12 && interval[1] == h, "{interval:?}");
        let mut w = Writer::default();
        saved.put(&mut w);
        assert_eq!(SavedController::take(&mut Reader::new(&w.bytes)).unwrap(), saved);
        // Setting a freshness input is a new sample: the held one is dropped.
        assert!(m.held.is_some());
        m.set(position, Value::Boolean(true));
        assert!(m.held.is_none());
    }

    #[test]
    fn the_new_observer_parameters_are_refused_outside_their_range() {
        // Core's table and message: the key with its channel, the value, the allowed range.
        let key = |name: &str| (0..SETTINGS).find(|&k| setting(k).key == name).unwrap();
        for (name, channel, value, allowed) in [
            ("measurement_noise", 0, -0.1, ">= 0 and finite"),
            ("measurement_noise", 5, -1e-9, ">= 0 and finite"),
            ("disturbance_rate", 2, 0.0, "disturbance_rate > 0 (and finite)"),
            ("disturbance_rate", 4, -3.0, "disturbance_rate > 0 (and finite)"),
        ] {
            let mut m = ControllerModel::new();
            m.set(Role::Setting(key(name), channel), Value::Real(value));
            let e = m.initialize(0.0).unwrap_err().to_string();
            assert_eq!(e, format!("invalid {name}[{}] = {value}: allowed {allowed}", channel + 1));
        }
    }
}
