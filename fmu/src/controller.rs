//! StratoController: the paper's sampled-data controller as an FMU model (fmu.md). Translates
//! the FMI variables to a core `ControllerConfig` and `TrackingController`; at a communication
//! point the law is evaluated once, lazily (first get of an output, or doStep), from the current
//! y (and ref) inputs and the state at the FMU's time; doStep then advances the observer and the
//! auxiliary system with y_k and u_k held (`TrackingController::advance`).
use crate::model::{Model, ModelError};
use crate::variable::{Causality as C, Table, Unit, Value, Variability as V};
use strato_core::{
    ConfigError, ControlOutput, ControllerConfig, Law, ModelParams, ReferencePoint, ReferenceSource,
    SampledReference, Switching, TrackingController, Vector6,
};

const AXES: [&str; 6] = ["x", "y", "z", "phi", "theta", "psi"];
const INPUTS: [&str; 6] = ["Fx", "Fy", "Fz", "Mx", "My", "Mz"];
const POS_UNITS: [Unit; 6] = [Unit::Metre, Unit::Metre, Unit::Metre, Unit::Radian, Unit::Radian, Unit::Radian];
const VEL_UNITS: [Unit; 6] = [
    Unit::MetrePerSecond,
    Unit::MetrePerSecond,
    Unit::MetrePerSecond,
    Unit::RadianPerSecond,
    Unit::RadianPerSecond,
    Unit::RadianPerSecond,
];
const ACC_UNITS: [Unit; 6] = [
    Unit::MetrePerSecond2,
    Unit::MetrePerSecond2,
    Unit::MetrePerSecond2,
    Unit::RadianPerSecond2,
    Unit::RadianPerSecond2,
    Unit::RadianPerSecond2,
];
const U_UNITS: [Unit; 6] = [Unit::Newton, Unit::Newton, Unit::Newton, Unit::NewtonMetre, Unit::NewtonMetre, Unit::NewtonMetre];

/// The paper's initial position and attitude (scenario.md): the start of the y inputs.
pub const Y0: [f64; 6] = [-40.0, 460.0, -19960.0, 0.0, 0.0, 0.0];

/// Scalar gains and settings of the controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scalar {
    /// ESO l.
    L,
    /// ESO h.
    H,
    /// ESO a1.
    A1,
    /// ESO a2.
    A2,
    /// ESO a3.
    A3,
    /// Surface exponent k1.
    K1,
    /// Surface exponent k2.
    K2,
    /// Boundary layer of sat/tanh switching.
    BoundaryLayer,
    /// Longest RK4 substep.
    MaxStep,
}

/// Per-channel (diagonal) gains and limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channel {
    /// r1.
    R1,
    /// r2.
    R2,
    /// c1.
    C1,
    /// c2.
    C2,
    /// rho_s.
    RhoS,
    /// eta.
    Eta,
    /// Upper actuator limit.
    UMax,
    /// Lower actuator limit.
    UMin,
}

/// What a controller variable stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Measurement y = x1, component i.
    Y(usize),
    /// External reference x1_d.
    RefPos(usize),
    /// External reference x1_d_dot.
    RefVel(usize),
    /// External reference x1_d_ddot.
    RefAcc(usize),
    /// Saturated command sat(u).
    U(usize),
    /// Observer x2_hat.
    EstVel(usize),
    /// Observer D_hat.
    EstDist(usize),
    /// Tracking error e1.
    Err(usize),
    /// A scalar gain or setting.
    Scalar(Scalar),
    /// A per-channel gain or limit.
    Channel(Channel, usize),
    /// A nominal model parameter (index into `ModelParams::fields()`).
    Nominal(usize),
    /// 1 = BNFTSMC, 2 = BSMC.
    Law,
    /// 1 = helix, 2 = ref.* inputs.
    ReferenceSource,
    /// 1 = sign, 2 = sat, 3 = tanh.
    Switching,
}

/// The controller FMU's model.
#[derive(Debug, Clone)]
pub struct ControllerModel {
    config: ControllerConfig,
    // Integer parameters are kept as set and validated at initialisation, so that an invalid
    // code is reported with its value rather than lost.
    law: i32,
    switching: i32,
    reference_source: i32,
    y: Vector6,
    reference: ReferencePoint,
    controller: Option<TrackingController>,
    output: Option<ControlOutput>,
    warned: bool,
}

fn nominal_unit(name: &str) -> Unit {
    match name {
        "m" | "a11" | "a22" | "a33" => Unit::Kilogram,
        "Jx" | "Jy" | "Jz" | "Jxz" => Unit::KilogramMetre2,
        "x_g" | "y_g" | "z_g" => Unit::Metre,
        "rho" => Unit::KilogramPerMetre3,
        "g" => Unit::MetrePerSecond2,
        "vol" => Unit::Metre3,
        "buoyancy" => Unit::Newton,
        "CYbeta" | "CLalpha" | "Clp" | "Cmq" | "Cnr" => Unit::PerRadian,
        _ => Unit::One,
    }
}

/// Description and allowed range of a model parameter (model.md); shared with the airship.
pub fn nominal_doc(name: &str) -> (&'static str, &'static str) {
    match name {
        "m" => ("mass", "m > 0"),
        "a11" => ("added mass along x", ">= 0"),
        "a22" => ("added mass along y", ">= 0"),
        "a33" => ("added mass along z", ">= 0"),
        "Jx" => ("roll inertia incl. added inertia", "Jx > 0"),
        "Jy" => ("pitch inertia incl. added inertia", "> 0"),
        "Jz" => ("yaw inertia incl. added inertia", "> 0"),
        "Jxz" => ("product of inertia", "Jxz^2 < Jx Jz"),
        "x_g" => ("centre of gravity x", "mass matrix positive definite"),
        "y_g" => ("centre of gravity y", "mass matrix positive definite"),
        "z_g" => ("centre of gravity z (below the centre of volume)", "mass matrix positive definite"),
        "rho" => ("air density", "rho > 0"),
        "g" => ("gravity", "g > 0"),
        "vol" => ("envelope volume", "vol > 0"),
        "buoyancy" => ("buoyancy B", ">= 0"),
        "CD0" => ("zero-lift drag coefficient", ">= 0"),
        "CYbeta" => ("side-force slope", ""),
        "CLalpha" => ("lift slope", ""),
        "Clp" => ("roll damping", "<= 0"),
        "Cmq" => ("pitch damping", "<= 0"),
        "Cnr" => ("yaw damping", "<= 0"),
        _ => ("", ""),
    }
}

/// Appends the 21 model parameters (strato80 defaults) with `role(i)`.
pub fn push_model_parameters<R: Copy>(t: &mut Table<R>, defaults: &ModelParams, what: &str, role: impl Fn(usize) -> R) {
    for (i, (name, value)) in defaults.fields().into_iter().enumerate() {
        let (desc, allowed) = nominal_doc(name);
        t.push(name, C::Parameter, V::Fixed, nominal_unit(name), Value::Real(value), format!("{what}: {desc}"), allowed, role(i));
    }
}

fn channel_array(c: &mut ControllerConfig, ch: Channel) -> &mut [f64; 6] {
    match ch {
        Channel::R1 => &mut c.r1,
        Channel::R2 => &mut c.r2,
        Channel::C1 => &mut c.c1,
        Channel::C2 => &mut c.c2,
        Channel::RhoS => &mut c.rho_s,
        Channel::Eta => &mut c.eta,
        Channel::UMax => &mut c.u_max,
        Channel::UMin => &mut c.u_min,
    }
}

fn scalar(c: &mut ControllerConfig, s: Scalar) -> &mut f64 {
    match s {
        Scalar::L => &mut c.l,
        Scalar::H => &mut c.h,
        Scalar::A1 => &mut c.a1,
        Scalar::A2 => &mut c.a2,
        Scalar::A3 => &mut c.a3,
        Scalar::K1 => &mut c.k1,
        Scalar::K2 => &mut c.k2,
        Scalar::BoundaryLayer => &mut c.boundary_layer,
        Scalar::MaxStep => &mut c.max_step,
    }
}

impl ControllerModel {
    /// The configuration with the integer codes resolved; an invalid code is a ConfigError.
    fn resolved_config(&self) -> Result<(ControllerConfig, ReferenceSource), ConfigError> {
        let mut cfg = self.config;
        cfg.law = Law::from_code(self.law).ok_or(ConfigError {
            section: None,
            field: "law",
            index: None,
            value: self.law as f64,
            allowed: "1 (BNFTSMC) or 2 (BSMC)",
        })?;
        cfg.switching = Switching::from_code(self.switching).ok_or(ConfigError {
            section: None,
            field: "switching",
            index: None,
            value: self.switching as f64,
            allowed: "1 (sign), 2 (sat) or 3 (tanh)",
        })?;
        let source = match self.reference_source {
            1 => ReferenceSource::default(),
            2 => ReferenceSource::External(SampledReference { point: self.reference }),
            other => {
                return Err(ConfigError {
            section: None,
                    field: "reference_source",
                    index: None,
                    value: other as f64,
                    allowed: "1 (paper helix) or 2 (ref.* inputs)",
                })
            }
        };
        Ok((cfg, source))
    }

    fn build(&self) -> Result<TrackingController, ConfigError> {
        let (cfg, source) = self.resolved_config()?;
        TrackingController::with_reference(&cfg, source)
    }

    fn ensure_controller(&mut self) -> Result<&mut TrackingController, ModelError> {
        if self.controller.is_none() {
            self.controller = Some(self.build()?);
        }
        Ok(self.controller.as_mut().expect("built above"))
    }

    /// u_k, e1_k at `time`: computed once per communication point.
    fn ensure_output(&mut self, time: f64) -> Result<&ControlOutput, ModelError> {
        if self.output.is_none() {
            let (y, point, external) = (self.y, self.reference, self.reference_source == 2);
            let c = self.ensure_controller()?;
            if external {
                c.set_reference(ReferenceSource::External(SampledReference { point }))?;
            }
            let out = c.law(time, &y)?;
            self.output = Some(out);
        }
        Ok(self.output.as_ref().expect("computed above"))
    }
}

impl Model for ControllerModel {
    type Role = Role;
    const IDENTIFIER: &'static str = "StratoController";
    const DESCRIPTION: &'static str =
        "Observer-based BNFTSMC (or BSMC) trajectory-tracking controller of a stratospheric airship; sampled-data, sample time = communication step";
    const STEP_SIZE: f64 = 1e-3;
    const STOP_TIME: f64 = 20.0;

    fn table() -> Table<Role> {
        let d = ControllerConfig::default();
        let mut t = Table::new();
        for i in 0..6 {
            t.push(format!("y.{}", AXES[i]), C::Input, V::Continuous, POS_UNITS[i], Value::Real(Y0[i]),
                format!("measured {} (x1)", AXES[i]), "", Role::Y(i));
        }
        for i in 0..6 {
            t.push(format!("ref.{}", AXES[i]), C::Input, V::Continuous, POS_UNITS[i], Value::Real(0.0),
                format!("reference {} (x1_d); read only when reference_source = 2", AXES[i]), "", Role::RefPos(i));
        }
        for i in 0..6 {
            t.push(format!("ref.d{}", AXES[i]), C::Input, V::Continuous, VEL_UNITS[i], Value::Real(0.0),
                format!("reference rate d{}/dt; read only when reference_source = 2", AXES[i]), "", Role::RefVel(i));
        }
        for i in 0..6 {
            t.push(format!("ref.dd{}", AXES[i]), C::Input, V::Continuous, ACC_UNITS[i], Value::Real(0.0),
                format!("reference acceleration d2{}/dt2; read only when reference_source = 2", AXES[i]), "", Role::RefAcc(i));
        }
        for i in 0..6 {
            t.push(format!("u.{}", INPUTS[i]), C::Output, V::Discrete, U_UNITS[i], Value::Real(0.0),
                format!("saturated command {} (body frame), held over the step", INPUTS[i]), "", Role::U(i));
        }
        for i in 0..6 {
            t.push(format!("est.d{}", AXES[i]), C::Output, V::Discrete, VEL_UNITS[i], Value::Real(0.0),
                format!("observer estimate x2_hat of d{}/dt", AXES[i]), "", Role::EstVel(i));
        }
        let dist_names = ["Dx", "Dy", "Dz", "Dphi", "Dtheta", "Dpsi"];
        for i in 0..6 {
            t.push(format!("est.{}", dist_names[i]), C::Output, V::Discrete, ACC_UNITS[i], Value::Real(0.0),
                format!("observer estimate D_hat of the lumped disturbance, {} channel", AXES[i]), "", Role::EstDist(i));
        }
        for i in 0..6 {
            t.push(format!("err.{}", AXES[i]), C::Output, V::Discrete, POS_UNITS[i], Value::Real(0.0),
                format!("tracking error e1 = y - x1_d, {}{}", AXES[i], if i == 5 { " (wrapped to [-pi, pi))" } else { "" }), "", Role::Err(i));
        }
        let scalars: [(&str, Scalar, f64, &str, &'static str); 7] = [
            ("l", Scalar::L, d.l, "ESO scaling gain l", "l > 0"),
            ("h", Scalar::H, d.h, "ESO gain h", "h > l"),
            ("a1", Scalar::A1, d.a1, "ESO a1", "a1 > 0"),
            ("a2", Scalar::A2, d.a2, "ESO a2", "a2 > 0"),
            ("a3", Scalar::A3, d.a3, "ESO a3", "0 < a3 < a1 a2"),
            ("k1", Scalar::K1, d.k1, "surface exponent k1", "k1 >= k2"),
            ("k2", Scalar::K2, d.k2, "surface exponent k2", "1 < k2 < 2"),
        ];
        for (name, s, v, desc, allowed) in scalars {
            t.push(name, C::Parameter, V::Tunable, Unit::One, Value::Real(v), desc, allowed, Role::Scalar(s));
        }
        let channels: [(&str, Channel, [f64; 6], &str, &'static str); 6] = [
            ("r1", Channel::R1, d.r1, "BNFTSMC gain r1", "> 0"),
            ("r2", Channel::R2, d.r2, "BNFTSMC gain r2", "> 0"),
            ("c1", Channel::C1, d.c1, "auxiliary-system / BSMC gain c1", "> 0"),
            ("c2", Channel::C2, d.c2, "auxiliary-system gain c2", "> 0"),
            ("rho_s", Channel::RhoS, d.rho_s, "reaching-law gain rho_s", "> 0"),
            ("eta", Channel::Eta, d.eta, "switching gain eta", ">= 0"),
        ];
        for (name, ch, v, desc, allowed) in channels {
            for i in 0..6 {
                t.push(format!("{name}[{}]", i + 1), C::Parameter, V::Tunable, Unit::One, Value::Real(v[i]),
                    format!("{desc}, {} channel", AXES[i]), allowed, Role::Channel(ch, i));
            }
        }
        t.push("switching", C::Parameter, V::Tunable, Unit::One, Value::Integer(d.switching.code()),
            "switching function: 1 = sign, 2 = sat(s/eps), 3 = tanh(s/eps)", "1, 2 or 3", Role::Switching)
            .int_range = Some((1, 3));
        t.push("boundary_layer", C::Parameter, V::Tunable, Unit::One, Value::Real(d.boundary_layer),
            "boundary layer eps of sat/tanh switching", "> 0 unless switching = 1", Role::Scalar(Scalar::BoundaryLayer));
        for (name, ch, v, desc) in [("u_max", Channel::UMax, d.u_max, "upper actuator limit"), ("u_min", Channel::UMin, d.u_min, "lower actuator limit")] {
            for i in 0..6 {
                t.push(format!("{name}[{}]", i + 1), C::Parameter, V::Tunable, U_UNITS[i], Value::Real(v[i]),
                    format!("{desc}, {}", INPUTS[i]), "finite, u_min < u_max", Role::Channel(ch, i));
            }
        }
        push_model_parameters(&mut t, &d.nominal, "nominal model", Role::Nominal);
        t.push("law", C::Parameter, V::Fixed, Unit::One, Value::Integer(d.law.code()),
            "control law: 1 = BNFTSMC (paper), 2 = BSMC (baseline)", "1 or 2", Role::Law)
            .int_range = Some((1, 2));
        t.push("reference_source", C::Parameter, V::Fixed, Unit::One, Value::Integer(1),
            "reference: 1 = the paper's helix (eqs. 61-62), 2 = the ref.* inputs", "1 or 2", Role::ReferenceSource)
            .int_range = Some((1, 2));
        t.push("max_step", C::Parameter, V::Fixed, Unit::Second, Value::Real(d.max_step),
            "longest RK4 substep of the controller state within one communication step", "> 0", Role::Scalar(Scalar::MaxStep));
        t
    }

    fn new() -> Self {
        let config = ControllerConfig::default();
        Self {
            law: config.law.code(),
            switching: config.switching.code(),
            reference_source: 1,
            config,
            y: Vector6::from_row_slice(&Y0),
            reference: ReferencePoint::default(),
            controller: None,
            output: None,
            warned: false,
        }
    }

    fn get(&mut self, role: Role, time: f64) -> Result<Value, ModelError> {
        Ok(Value::Real(match role {
            Role::Y(i) => self.y[i],
            Role::RefPos(i) => self.reference.pos[i],
            Role::RefVel(i) => self.reference.vel[i],
            Role::RefAcc(i) => self.reference.acc[i],
            Role::U(i) => self.ensure_output(time)?.u[i],
            Role::Err(i) => self.ensure_output(time)?.e1[i],
            Role::EstVel(i) => self.ensure_controller()?.x2_hat()[i],
            Role::EstDist(i) => self.ensure_controller()?.d_hat()[i],
            // Copy only for parameters: outputs are read every step and the config is ~1 KiB.
            Role::Scalar(s) => *scalar(&mut self.config.clone(), s),
            Role::Channel(ch, i) => channel_array(&mut self.config.clone(), ch)[i],
            Role::Nominal(i) => self.config.nominal.fields()[i].1,
            Role::Law => return Ok(Value::Integer(self.law)),
            Role::Switching => return Ok(Value::Integer(self.switching)),
            Role::ReferenceSource => return Ok(Value::Integer(self.reference_source)),
        }))
    }

    fn set(&mut self, role: Role, value: Value) {
        self.output = None;
        match (role, value) {
            (Role::Y(i), Value::Real(v)) => self.y[i] = v,
            (Role::RefPos(i), Value::Real(v)) => self.reference.pos[i] = v,
            (Role::RefVel(i), Value::Real(v)) => self.reference.vel[i] = v,
            (Role::RefAcc(i), Value::Real(v)) => self.reference.acc[i] = v,
            (Role::Scalar(s), Value::Real(v)) => *scalar(&mut self.config, s) = v,
            (Role::Channel(ch, i), Value::Real(v)) => channel_array(&mut self.config, ch)[i] = v,
            (Role::Nominal(i), Value::Real(v)) => {
                let name = self.config.nominal.fields()[i].0;
                if let Some(f) = self.config.nominal.field_mut(name) {
                    *f = v;
                }
            }
            (Role::Law, Value::Integer(v)) => self.law = v,
            (Role::Switching, Value::Integer(v)) => self.switching = v,
            (Role::ReferenceSource, Value::Integer(v)) => self.reference_source = v,
            // Outputs and kind mismatches are refused by the glue before reaching here.
            _ => {}
        }
    }

    fn parameters_changed(&mut self) {
        self.controller = None;
        self.output = None;
    }

    fn initialize(&mut self, _start_time: f64) -> Result<(), ModelError> {
        self.ensure_controller()?;
        Ok(())
    }

    fn retune(&mut self) -> Result<(), ModelError> {
        let mut next = self.build()?;
        if let Some(old) = &self.controller {
            next.set_state(*old.state(), old.is_initialized())?;
        }
        self.controller = Some(next);
        self.output = None;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<Option<String>, ModelError> {
        self.ensure_output(t)?;
        let (Some(out), Some(c)) = (self.output.as_ref(), self.controller.as_mut()) else {
            unreachable!("ensure_output built both")
        };
        let max_step = c.config().max_step;
        c.advance(out, h, max_step)?;
        self.output = None;
        let c = self.controller.as_ref().expect("still there");
        let obs = c.observer();
        if !self.warned && obs.sample_time_too_long(h) {
            self.warned = true;
            return Ok(Some(format!(
                "communication step {h} s is too long for the observer gains: h*l*H = {} > 0.1, so the sampled \
                 observer is biased and the loop may lose control (scenario.md). These gains need a sample time \
                 <= {} s (h*l = {} rad/s); use a shorter communication step or lower h or l.",
                obs.bandwidth() * h,
                obs.max_sample_time(),
                obs.bandwidth()
            )));
        }
        Ok(None)
    }

    fn internal_state(&self) -> Vec<f64> {
        let mut v = vec![self.warned as u8 as f64];
        match &self.controller {
            None => v.push(0.0),
            Some(c) => {
                v.push(1.0);
                v.push(c.is_initialized() as u8 as f64);
                let s = c.state();
                for part in [&s.x1_hat, &s.x2_hat, &s.d_hat, &s.lambda1, &s.lambda2] {
                    v.extend(part.iter());
                }
            }
        }
        v
    }

    fn restore_internal_state(&mut self, s: &[f64]) -> Result<(), String> {
        let flag = |x: f64| -> Result<bool, String> {
            if x == 0.0 || x == 1.0 { Ok(x == 1.0) } else { Err(format!("flag {x} is not 0 or 1")) }
        };
        let (&warned, rest) = s.split_first().ok_or("empty controller state")?;
        self.warned = flag(warned)?;
        let (&has, rest) = rest.split_first().ok_or("truncated controller state")?;
        self.output = None;
        if !flag(has)? {
            if !rest.is_empty() {
                return Err("trailing data after controller state".into());
            }
            self.controller = None;
            return Ok(());
        }
        if rest.len() != 31 {
            return Err(format!("controller state has {} numbers, expected 31", rest.len()));
        }
        let initialized = flag(rest[0])?;
        let v = |k: usize| Vector6::from_row_slice(&rest[1 + 6 * k..7 + 6 * k]);
        let state = strato_core::ControllerState { x1_hat: v(0), x2_hat: v(1), d_hat: v(2), lambda1: v(3), lambda2: v(4) };
        let mut c = self.build().map_err(|e| e.to_string())?;
        c.set_state(state, initialized).map_err(|e| e.to_string())?;
        self.controller = Some(c);
        Ok(())
    }
}

impl crate::description::Feedthrough for ControllerModel {
    /// u and err are computed from y (and ref) at the same communication point; est is state.
    fn dependencies(output: &str) -> Vec<String> {
        if output.starts_with("u.") || output.starts_with("err.") {
            Self::table()
                .rows()
                .iter()
                .filter(|v| v.causality == C::Input)
                .map(|v| v.name.clone())
                .collect()
        } else {
            Vec::new()
        }
    }
}


#[cfg(test)]
mod tests {
    use super::*;
    use crate::variable::Kind;

    #[test]
    fn fresh_model_reports_the_table_starts() {
        // get/set derive from the table: every non-output start must be what a fresh model holds.
        let t = ControllerModel::table();
        let mut m = ControllerModel::new();
        for v in t.rows() {
            if let Some(start) = v.start {
                assert_eq!(m.get(v.role, 0.0).unwrap(), start, "{}", v.name);
            }
        }
        assert_eq!(t.rows().iter().filter(|v| v.kind == Kind::Real && v.causality == C::Output).count(), 24);
    }

    #[test]
    fn set_then_get_round_trips_every_parameter_and_input() {
        let t = ControllerModel::table();
        let mut m = ControllerModel::new();
        for (k, v) in t.rows().iter().enumerate() {
            if v.causality == C::Output {
                continue;
            }
            let value = match v.kind {
                Kind::Real => Value::Real(1000.0 + k as f64),
                Kind::Integer => Value::Integer(7 + k as i32),
                Kind::Boolean => Value::Boolean(true),
            };
            m.set(v.role, value);
            assert_eq!(m.get(v.role, 0.0).unwrap(), value, "{}", v.name);
        }
    }
}
