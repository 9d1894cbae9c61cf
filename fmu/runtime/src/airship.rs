//! StratoAirship: the 6-DOF airship plant as an FMU model (fmu/README.md), for closed-loop
//! co-simulation with StratoController. Inputs u (applied as given: the controller saturates) and
//! d (added to the paper disturbance); outputs x1, nu and x2 = R nu. doStep(t, H) is
//! `Plant::advance(t, state, u, H, max_step)` with the native simulation's divergence bound on
//! nu; a refused step (singular attitude, non-finite or diverged state) changes nothing.
use crate::controller::push_model_parameters;
use crate::model::{Model, ModelError};
use crate::variable::{Causality as C, Channels, Table, Unit, Value, Variability as V};
use strato_core::schema::MODEL;
use strato_core::{ConfigError, Disturbance, InitialState, ModelParams, Plant, PlantState, Vector6, AXES, INPUTS};

const BODY: [&str; 6] = ["vx", "vy", "vz", "p", "q", "r"];
/// Names of the initial-state parameters: x1(0), then nu(0).
pub const INITIAL: [&str; 12] = ["x0", "y0", "z0", "phi0", "theta0", "psi0", "u0", "v0", "w0", "p0", "q0", "r0"];

/// What an airship variable stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Applied input u (body frame).
    U(usize),
    /// Extra x2-acceleration disturbance.
    D(usize),
    /// x1 = (position, attitude).
    X1(usize),
    /// nu = body velocities.
    Nu(usize),
    /// x2 = R nu.
    X2(usize),
    /// Initial state: x1(0) for i < 6, nu(0) for i >= 6.
    Initial(usize),
    /// Add the paper's D(t).
    PaperDisturbance,
    /// Model parameter (index into core's `schema::MODEL`).
    Param(usize),
    /// Longest RK4 substep.
    MaxStep,
}

/// The airship FMU's model: its values and, once initialised, the plant built from them.
#[derive(Debug, Clone)]
pub struct AirshipModel {
    v: AirshipValues,
    plant: Option<Plant>,
}

/// Every value of the airship FMU: what is set and the plant state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirshipValues {
    /// The model parameters.
    pub params: ModelParams,
    /// x0 .. psi0, u0 .. r0.
    pub initial: [f64; 12],
    /// Add the paper's D(t).
    pub paper_disturbance: bool,
    /// Longest RK4 substep.
    pub max_step: f64,
    /// Applied input.
    pub u: Vector6,
    /// Extra disturbance input.
    pub d: Vector6,
    /// The plant state.
    pub state: PlantState,
}

impl AirshipModel {
    fn initial_state(&self) -> PlantState {
        PlantState {
            x1: Vector6::from_row_slice(&self.v.initial[..6]),
            nu: Vector6::from_row_slice(&self.v.initial[6..]),
        }
    }

    fn build(&self) -> Result<Plant, ConfigError> {
        if !(self.v.max_step > 0.0 && self.v.max_step.is_finite()) {
            return Err(ConfigError::new("max_step", self.v.max_step, "max_step > 0"));
        }
        if self.initial_state().x2().is_err() {
            return Err(ConfigError::new("theta0", self.v.initial[4], "|theta0| away from +-90 deg (R2 singular)"));
        }
        let dist = if self.v.paper_disturbance { Disturbance::default() } else { Disturbance::None };
        Plant::new(self.v.params, dist)
    }
}

impl Model for AirshipModel {
    type Role = Role;
    const IDENTIFIER: &'static str = "StratoAirship";
    const DESCRIPTION: &'static str =
        "6-DOF stratospheric airship (docs/model.md) with the paper's lumped disturbance, for closed-loop co-simulation";
    // The controller's step, so that a loop of the two runs with both defaults.
    const STEP_SIZE: f64 = 0.01;
    const STOP_TIME: f64 = 200.0;

    fn table() -> Table<Role> {
        let init = InitialState::default().state();
        let mut t = Table::new();
        let group = |c, units, name, description, role| Channels::new(c, V::Continuous, units, name, description, role);
        #[rustfmt::skip] // one line per six-channel group
        let groups = [
            group(C::Input, Unit::INPUT, |i| format!("u.{}", INPUTS[i]), |i| format!("applied input {} (body frame; not saturated here)", INPUTS[i]), Role::U),
            group(C::Input, Unit::ACCELERATION, |i| format!("d.{}", AXES[i]), |i| format!("extra lumped disturbance on d2{}/dt2, added to D(t)", AXES[i]), Role::D),
            group(C::Output, Unit::X1, |i| AXES[i].to_string(), |i| format!("{} (x1: earth-frame position and attitude)", AXES[i]), Role::X1),
            group(C::Output, Unit::X2, |i| BODY[i].to_string(), |i| format!("body velocity {} (nu)", BODY[i]), Role::Nu),
            group(C::Output, Unit::X2, |i| format!("d{}", AXES[i]), |i| format!("d{}/dt (x2 = R nu)", AXES[i]), Role::X2),
        ];
        for g in groups {
            t.push_channels(g);
        }
        for i in 0..12 {
            let (value, unit) = if i < 6 { (init.x1[i], Unit::X1[i]) } else { (init.nu[i - 6], Unit::X2[i - 6]) };
            let what =
                if i < 6 { format!("initial {}", AXES[i]) } else { format!("initial body velocity {}", BODY[i - 6]) };
            let allowed = if i == 4 { "|theta0| away from +-90 deg" } else { "" };
            t.push(INITIAL[i], C::Parameter, V::Fixed, unit, Value::Real(value), what, allowed, Role::Initial(i));
        }
        t.push(
            "paper_disturbance",
            C::Parameter,
            V::Fixed,
            Unit::One,
            Value::Boolean(true),
            "add the paper's lumped disturbance D(t) of eq. 60",
            "",
            Role::PaperDisturbance,
        );
        push_model_parameters(&mut t, &ModelParams::strato80(), "airship", Role::Param);
        t.push(
            "max_step",
            C::Parameter,
            V::Fixed,
            Unit::Second,
            Value::Real(1e-3),
            "longest RK4 substep within one communication step",
            "> 0",
            Role::MaxStep,
        );
        t
    }

    fn new() -> Self {
        let init = InitialState::default().state();
        let mut initial = [0.0; 12];
        initial[..6].copy_from_slice(init.x1.as_slice());
        initial[6..].copy_from_slice(init.nu.as_slice());
        let v = AirshipValues {
            params: ModelParams::strato80(),
            initial,
            paper_disturbance: true,
            max_step: 1e-3,
            u: Vector6::zeros(),
            d: Vector6::zeros(),
            state: init,
        };
        Self { v, plant: None }
    }

    fn get(&mut self, role: Role, _time: f64) -> Result<Value, ModelError> {
        Ok(Value::Real(match role {
            Role::U(i) => self.v.u[i],
            Role::D(i) => self.v.d[i],
            Role::X1(i) => self.v.state.x1[i],
            Role::Nu(i) => self.v.state.nu[i],
            Role::X2(i) => self.v.state.x2()?[i],
            Role::Initial(i) => self.v.initial[i],
            Role::PaperDisturbance => return Ok(Value::Boolean(self.v.paper_disturbance)),
            Role::Param(i) => (MODEL[i].get)(&self.v.params, 0),
            Role::MaxStep => self.v.max_step,
        }))
    }

    fn set(&mut self, role: Role, value: Value) {
        match (role, value) {
            (Role::U(i), Value::Real(v)) => self.v.u[i] = v,
            (Role::D(i), Value::Real(v)) => self.v.d[i] = v,
            (Role::Initial(i), Value::Real(v)) => {
                self.v.initial[i] = v;
                // Before the run the outputs show the initial state.
                self.v.state = self.initial_state();
            }
            (Role::PaperDisturbance, Value::Boolean(b)) => self.v.paper_disturbance = b,
            (Role::Param(i), Value::Real(v)) => (MODEL[i].set)(&mut self.v.params, 0, v),
            (Role::MaxStep, Value::Real(v)) => self.v.max_step = v,
            _ => {}
        }
    }

    fn parameters_changed(&mut self) {
        self.plant = None;
    }

    fn initialize(&mut self, _start_time: f64) -> Result<(), ModelError> {
        self.plant = Some(self.build()?);
        self.v.state = self.initial_state();
        Ok(())
    }

    fn retune(&mut self) -> Result<(), ModelError> {
        // No tunable parameters: nothing to rebuild.
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<Option<String>, ModelError> {
        let plant = self.plant.as_mut().expect("the glue steps only after initialisation");
        plant.extra = self.v.d;
        let next = plant.advance(t, &self.v.state, &self.v.u, h, self.v.max_step)?;
        // The bound the native simulation applies, so both refuse the same step.
        next.check_bounds()?;
        self.v.state = next;
        Ok(None)
    }

    type Saved = SavedAirship;

    fn save(&self) -> SavedAirship {
        SavedAirship { values: self.v, built: self.plant.is_some() }
    }

    fn load(s: SavedAirship) -> Result<Self, String> {
        if !s.values.state.is_finite() {
            return Err("non-finite airship state".into());
        }
        let mut m = Self { v: s.values, plant: None };
        if s.built {
            m.plant = Some(m.build().map_err(|e| e.to_string())?);
        }
        Ok(m)
    }
}

/// What an FMU state holds of the airship: every value and whether the plant was built (after
/// initialisation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SavedAirship {
    /// Every value set and the plant state.
    pub values: AirshipValues,
    /// The plant was built.
    pub built: bool,
}

crate::codec_struct!(AirshipValues {
    params: ModelParams,
    initial: [f64; 12],
    paper_disturbance: bool,
    max_step: f64,
    u: Vector6,
    d: Vector6,
    state: PlantState,
});
crate::codec_struct!(SavedAirship { values: AirshipValues, built: bool });

impl crate::model::Feedthrough for AirshipModel {
    /// Every output is state: u and d act only through the step.
    fn dependencies(_output: &str) -> Vec<String> {
        Vec::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fresh_model_reports_the_table_starts() {
        let t = AirshipModel::table();
        let mut m = AirshipModel::new();
        for v in t.rows() {
            if let Some(start) = v.start {
                assert_eq!(m.get(v.role, 0.0).unwrap(), start, "{}", v.name);
            }
        }
        // Before the run the outputs are the initial state of the scenario.
        assert_eq!(m.get(Role::X1(1), 0.0).unwrap(), Value::Real(460.0));
        assert_eq!(m.get(Role::X2(0), 0.0).unwrap(), Value::Real(4.5));
    }

    #[test]
    fn singular_initial_pitch_is_refused_at_initialisation() {
        let mut m = AirshipModel::new();
        m.set(Role::Initial(4), Value::Real(std::f64::consts::FRAC_PI_2));
        let e = m.initialize(0.0).unwrap_err();
        assert!(e.to_string().contains("theta0"), "{e}");
    }

    #[test]
    fn the_controller_y_starts_are_the_airship_initial_position() {
        // One fact in one place: a loop wired from start values (an SSP runner's first exchange)
        // must see the controller and the plant agree.
        let ship = AirshipModel::table();
        let ctrl = crate::controller::ControllerModel::table();
        for (a, x0) in AXES.iter().zip(["x0", "y0", "z0", "phi0", "theta0", "psi0"]) {
            let y = ctrl.by_name(&format!("y.{a}")).unwrap().start;
            assert_eq!(y, ship.by_name(x0).unwrap().start, "{a}");
        }
        assert_eq!(ship.by_name("z0").unwrap().start, Some(Value::Real(InitialState::default().position[2])));
    }
}
