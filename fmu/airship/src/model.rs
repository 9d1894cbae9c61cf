//! StratoAirship's behaviour: the 6-DOF airship plant as an FMU model (fmu/README.md), for
//! closed-loop co-simulation with StratoController. Inputs u (applied as given: the controller
//! saturates), d (added to the paper disturbance) and the external wind (added to the airship's
//! own wind field, [`crate::wind`]); outputs x1, nu, x2 = R nu and the air data (core's
//! `Plant::air_data` at the output time). doStep(t, H) is `Plant::advance(t, state, u, H,
//! max_step)` with the wind input held and the native simulation's divergence bound on nu; a
//! refused step (singular attitude, non-finite or diverged state) changes nothing.
use crate::saved::SavedAirship;
use crate::variables::{self, Role};
use crate::wind::{slot, WindValues};
use strato_core::schema::MODEL;
use strato_core::{
    AirData, Atmosphere, ConfigError, Disturbance, InitialState, ModelParams, Plant, PlantState, Vector6,
};
use strato_fmi2::model::{Feedthrough, Model, ModelError};
use strato_fmi2::variable::{Table, Value};

/// The airship FMU's model: its values and, once initialised, the plant built from them.
#[derive(Debug, Clone)]
pub struct AirshipModel {
    pub(crate) v: AirshipValues,
    pub(crate) plant: Option<Plant>,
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
    /// The wind inputs and the wind-field parameters as set.
    pub wind: WindValues,
}

impl AirshipModel {
    fn initial_state(&self) -> PlantState {
        PlantState {
            x1: Vector6::from_row_slice(&self.v.initial[..6]),
            nu: Vector6::from_row_slice(&self.v.initial[6..]),
        }
    }

    pub(crate) fn build(&self) -> Result<Plant, ConfigError> {
        if !(self.v.max_step > 0.0 && self.v.max_step.is_finite()) {
            return Err(ConfigError::new("max_step", self.v.max_step, "max_step > 0"));
        }
        if self.initial_state().x2().is_err() {
            return Err(ConfigError::new("theta0", self.v.initial[4], "|theta0| away from +-90 deg (R2 singular)"));
        }
        let dist = if self.v.paper_disturbance { Disturbance::default() } else { Disturbance::None };
        // Still air (the defaults) takes core's still-air path: every result as without wind.
        let mut plant = Plant::new(self.v.params, dist)?
            .with_environment(&self.v.wind.config()?, Atmosphere::Constant)
            .map_err(|e| e.in_section("wind"))?;
        plant.set_external_wind(self.v.wind.input());
        Ok(plant)
    }

    /// Air data at `time` from the state: the plant's, or before initialisation one built from
    /// the values as they stand (an invalid parameter is its error).
    fn air_data(&self, time: f64) -> Result<AirData, ModelError> {
        let built;
        let plant = match &self.plant {
            Some(p) => p,
            None => {
                built = self.build()?;
                &built
            }
        };
        Ok(plant.air_data(time, &self.v.state)?)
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
        variables::table()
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
            wind: WindValues::default(),
        };
        Self { v, plant: None }
    }

    fn get(&mut self, role: Role, time: f64) -> Result<Value, ModelError> {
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
            Role::Wind(i) => self.v.wind.input[i],
            Role::AirData(k) => {
                let air = self.air_data(time)?;
                [air.airspeed, air.alpha, air.beta][k]
            }
            Role::WindField(k, i) => self.v.wind.field[slot(k, i)],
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
            (Role::Wind(i), Value::Real(v)) => {
                self.v.wind.input[i] = v;
                if let Some(p) = &mut self.plant {
                    p.set_external_wind(self.v.wind.input());
                }
            }
            (Role::WindField(k, i), Value::Real(v)) => self.v.wind.field[slot(k, i)] = v,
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
        plant.set_external_wind(self.v.wind.input());
        // Moves the turbulence cache to t (no result changes; the cost stays flat in t).
        plant.sync_wind(t);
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
        if !s.values.wind.is_finite() {
            return Err("non-finite wind value in serialized state".into());
        }
        let mut m = Self { v: s.values, plant: None };
        if s.built {
            m.plant = Some(m.build().map_err(|e| e.to_string())?);
        }
        Ok(m)
    }
}

impl Feedthrough for AirshipModel {
    /// Every output is state: u and d act only through the step.
    fn feeds_through(_role: Role) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use strato_core::schema::WIND as WIND_TABLE;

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

    fn fly(m: &mut AirshipModel, steps: usize) -> PlantState {
        m.set(Role::U(0), Value::Real(300.0));
        m.set(Role::U(5), Value::Real(800.0));
        m.initialize(0.0).unwrap();
        for k in 0..steps {
            m.do_step(k as f64 * 0.01, 0.01).unwrap();
        }
        m.v.state
    }

    #[test]
    fn still_air_is_the_plant_without_wind_bit_for_bit() {
        // The wind defaults (no input, core's still-air field) must leave every earlier result as
        // it was: the FMU's step is core's plant without an environment.
        let mut m = AirshipModel::new();
        let end = fly(&mut m, 500);
        let plant = Plant::new(ModelParams::strato80(), Disturbance::default()).unwrap();
        let u = Vector6::new(300.0, 0.0, 0.0, 0.0, 0.0, 800.0);
        let mut x = InitialState::default().state();
        for k in 0..500 {
            x = plant.advance(k as f64 * 0.01, &x, &u, 0.01, 1e-3).unwrap();
        }
        assert_eq!(end, x);
    }

    #[test]
    fn the_wind_input_is_the_same_as_the_field_s_mean() {
        // The input is added to the field: a uniform input w and a field of mean w fly the same,
        // bit for bit, and report the same air data; still air reports the body speed.
        let w = [3.0, -4.0, 0.5];
        let (mut input, mut field) = (AirshipModel::new(), AirshipModel::new());
        let mean = WIND_TABLE.iter().position(|p| p.key == "mean").unwrap();
        for (i, &wi) in w.iter().enumerate() {
            input.set(Role::Wind(i), Value::Real(wi));
            field.set(Role::WindField(mean, i), Value::Real(wi));
        }
        assert_eq!(fly(&mut input, 300), fly(&mut field, 300));
        for k in 0..3 {
            assert_eq!(input.get(Role::AirData(k), 3.0).unwrap(), field.get(Role::AirData(k), 3.0).unwrap());
        }
        let mut still = AirshipModel::new();
        let v = still.v.state.nu;
        let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        assert_eq!(still.get(Role::AirData(0), 0.0).unwrap(), Value::Real(speed));
        // An invalid field value is refused at initialisation with its FMU name.
        let mut bad = AirshipModel::new();
        let step = WIND_TABLE.iter().position(|p| p.key == "turbulence_step").unwrap();
        bad.set(Role::WindField(step, 0), Value::Real(0.0));
        let e = bad.initialize(0.0).unwrap_err().to_string();
        assert!(e.starts_with("invalid wind.turbulence_step = 0: allowed"), "{e}");
    }
}
