//! A closed-loop scenario (docs/scenario.md): duration, step, measurement mode, initial state, the
//! airship model (the controller's nominal model), an optional relative plant mismatch, the
//! reference, the disturbance, measurement noise and every controller setting. Defaults are the
//! paper's scenario; the serde form is the scenario file (TOML for the CLI, JSON for wasm).
use crate::config::controller::ControllerConfig;
use crate::error::ConfigError;
use crate::estimation::sampled_observer::ObserverKind;
use crate::model::atmosphere::Atmosphere;
use crate::model::disturbance::Disturbance;
use crate::model::params::ModelParams;
use crate::model::plant::{Plant, PlantState};
use crate::model::wind::WindConfig;
use crate::reference::ReferenceConfig;
use crate::sensing::noise::MeasurementNoise;
use crate::sensing::sensors::Sensors;
use crate::Vector6;
use serde::{Deserialize, Serialize};

/// What the observer sees during a step (docs/scenario.md, "Simulation semantics").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Measurement {
    /// One RK4 step of plant, observer and auxiliary system together (the paper's analysis).
    #[default]
    Continuous,
    /// The controller integrates with y_k held (a digital controller, the FMU, the C ABI).
    Sampled,
}

impl Measurement {
    /// `continuous` / `sampled`.
    pub fn name(self) -> &'static str {
        match self {
            Measurement::Continuous => "continuous",
            Measurement::Sampled => "sampled",
        }
    }
}

/// Initial plant state (docs/scenario.md): earth-frame position and attitude, body velocities.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialState {
    /// zeta0 \[m\].
    pub position: [f64; 3],
    /// gamma0 = (phi, theta, psi) \[rad\].
    pub attitude: [f64; 3],
    /// v0 [m/s].
    pub velocity: [f64; 3],
    /// w0 [rad/s].
    pub angular_velocity: [f64; 3],
}

impl Default for InitialState {
    fn default() -> Self {
        Self {
            position: [-40.0, 460.0, -19960.0],
            attitude: [0.0; 3],
            velocity: [4.5, 0.0, 0.0],
            angular_velocity: [0.0; 3],
        }
    }
}

impl InitialState {
    /// As a plant state.
    pub fn state(&self) -> PlantState {
        let (p, a, v, w) = (self.position, self.attitude, self.velocity, self.angular_velocity);
        PlantState {
            x1: Vector6::new(p[0], p[1], p[2], a[0], a[1], a[2]),
            nu: Vector6::new(v[0], v[1], v[2], w[0], w[1], w[2]),
        }
    }
}

/// Relative deviation of each plant parameter from the nominal model:
/// plant = model (1 + mismatch), with the model table's keys; every key missing from a scenario
/// file is 0 (plant = nominal).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mismatch(pub ModelParams);

impl Default for Mismatch {
    fn default() -> Self {
        let mut m = ModelParams::strato80();
        for (name, _) in ModelParams::strato80().fields() {
            if let Some(v) = m.field_mut(name) {
                *v = 0.0;
            }
        }
        Mismatch(m)
    }
}

impl Serialize for Mismatch {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let fields = self.0.fields();
        let mut map = s.serialize_map(Some(fields.len()))?;
        for (k, v) in fields {
            map.serialize_entry(k, &v)?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for Mismatch {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = Mismatch;
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str("a table of relative mismatches keyed by model parameter")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Mismatch, A::Error> {
                let mut m = Mismatch::default();
                while let Some(key) = map.next_key::<alloc::string::String>()? {
                    let slot = m.0.field_mut(&key).ok_or_else(|| {
                        serde::de::Error::unknown_field(&key, &["m", "a11", "Jx", "... (the [model] keys)"])
                    })?;
                    *slot = map.next_value()?;
                }
                Ok(m)
            }
        }
        d.deserialize_map(Visitor)
    }
}

/// A complete closed-loop scenario.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    /// Simulated time \[s\].
    pub duration: f64,
    /// Sample time \[s\] (and the RK4 step of `continuous` measurement).
    pub dt: f64,
    /// Longest RK4 substep of the plant in `sampled` measurement \[s\]; 0 = `controller.max_step`.
    pub plant_max_step: f64,
    /// Measurement mode.
    pub measurement: Measurement,
    /// Initial plant state.
    pub initial: InitialState,
    /// The airship model: the controller's nominal model, and the plant's before mismatch.
    pub model: ModelParams,
    /// Relative plant mismatch per parameter.
    pub mismatch: Mismatch,
    /// The desired trajectory (`[reference]`: `kind` and its keys; default the paper's helix).
    pub reference: ReferenceConfig,
    /// The lumped disturbance.
    pub disturbance: Disturbance,
    /// Measurement noise on y (its seed also drives `[sensors]`' noise).
    pub noise: MeasurementNoise,
    /// The navigation sensors: noise per group, rates, outages.
    pub sensors: Sensors,
    /// Controller gains, limits and law (its nominal model is `model`).
    pub controller: ControllerConfig,
    /// The wind field the plant flies in (default: still air; not written when still).
    #[serde(skip_serializing_if = "WindConfig::is_calm")]
    pub wind: WindConfig,
    /// The plant's air density: the model's constant `rho` (default; not written then) or ISA
    /// 1976. The controller's nominal model keeps the constant `rho`.
    #[serde(skip_serializing_if = "is_constant")]
    pub atmosphere: Atmosphere,
}

fn is_constant(a: &Atmosphere) -> bool {
    *a == Atmosphere::Constant
}

impl Default for Scenario {
    fn default() -> Self {
        Self {
            duration: 200.0,
            dt: 1e-3,
            plant_max_step: 0.0,
            measurement: Measurement::Continuous,
            initial: InitialState::default(),
            model: ModelParams::strato80(),
            mismatch: Mismatch::default(),
            reference: ReferenceConfig::default(),
            disturbance: Disturbance::default(),
            noise: MeasurementNoise::default(),
            sensors: Sensors::default(),
            controller: ControllerConfig::default(),
            wind: WindConfig::default(),
            atmosphere: Atmosphere::Constant,
        }
    }
}

impl Scenario {
    /// The plant parameters: model (1 + mismatch).
    pub fn plant_params(&self) -> ModelParams {
        let mut p = self.model;
        for (name, rel) in self.mismatch.0.fields() {
            if let Some(v) = p.field_mut(name) {
                *v *= 1.0 + rel;
            }
        }
        p
    }

    /// The simulated airship: the plant parameters, the disturbance, the wind and the atmosphere.
    pub fn plant(&self) -> Result<Plant, ConfigError> {
        Plant::new(self.plant_params(), self.disturbance)?.with_environment(&self.wind, self.atmosphere)
    }

    /// The controller configuration the run uses: the scenario's model as its nominal model, and
    /// the paper's ESO under `continuous` measurement (there are no samples to correct with).
    pub fn controller_config(&self) -> ControllerConfig {
        let observer = match self.measurement {
            Measurement::Continuous => ObserverKind::Eso,
            Measurement::Sampled => self.controller.observer,
        };
        ControllerConfig { nominal: self.model, observer, ..self.controller }
    }

    /// The white noise on y the run draws: `[sensors]` where it declares noise, else `[noise]`.
    pub fn measurement_noise(&self) -> MeasurementNoise {
        if self.sensors.has_noise() {
            MeasurementNoise { std: self.sensors.std(), seed: self.noise.seed }
        } else {
            self.noise
        }
    }

    /// The plant's longest RK4 substep in `sampled` measurement \[s\].
    pub fn plant_step(&self) -> f64 {
        if self.plant_max_step > 0.0 {
            self.plant_max_step
        } else {
            self.controller.max_step
        }
    }

    /// Number of samples: round(duration / dt).
    pub fn steps(&self) -> u64 {
        libm::round(self.duration / self.dt) as u64
    }

    /// Checks everything; the error names the field, the value and the allowed range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.validate_unlocated().map_err(|e| e.in_section("scenario"))
    }

    fn validate_unlocated(&self) -> Result<(), ConfigError> {
        if !(self.duration >= 0.0 && self.duration.is_finite()) {
            return Err(ConfigError::new("duration", self.duration, "duration >= 0 s and finite"));
        }
        if !(self.dt > 0.0 && self.dt <= 1.0) {
            return Err(ConfigError::new("dt", self.dt, "0 < dt <= 1 s"));
        }
        if !(self.plant_max_step >= 0.0 && self.plant_max_step.is_finite()) {
            return Err(ConfigError::new(
                "plant_max_step",
                self.plant_max_step,
                "plant_max_step >= 0 s (0 = controller.max_step)",
            ));
        }
        if self.duration / self.dt > 1e12 {
            return Err(ConfigError::new("duration", self.duration, "at most 1e12 steps of dt"));
        }
        let init = self.initial.state();
        for i in 0..6 {
            if !init.x1[i].is_finite() || !init.nu[i].is_finite() {
                return Err(ConfigError::at(
                    "position/attitude/velocity",
                    i,
                    init.x1[i] + init.nu[i],
                    "finite numbers",
                )
                .in_section("initial"));
            }
        }
        if libm::cos(init.x1[4]).abs() < crate::model::kinematics::SINGULAR_MARGIN {
            return Err(ConfigError::at("attitude", 1, init.x1[4], "|theta| away from 90 deg").in_section("initial"));
        }
        for (name, v) in self.mismatch.0.fields() {
            if !(v > -1.0 && v.is_finite()) {
                return Err(ConfigError::new(name, v, "a relative mismatch > -1 (and finite)").in_section("mismatch"));
            }
        }
        self.reference.validate(self.duration, &self.wind).map_err(|e| e.in_section("reference"))?;
        self.disturbance.validate()?;
        self.wind.validate()?;
        self.noise.validate()?;
        self.sensors.validate(self.dt)?;
        if self.sensors.has_noise() && !self.noise.is_zero() {
            let i = self.noise.std.iter().position(|s| *s != 0.0).unwrap_or(0);
            return Err(ConfigError::at(
                "std",
                i,
                self.noise.std[i],
                "0 when [sensors] declares the noise (give it in one place)",
            )
            .in_section("noise"));
        }
        if self.measurement == Measurement::Continuous && !self.sensors.always_fresh() {
            let (key, v) = if self.sensors.position_rate != 0.0 {
                ("position_rate", self.sensors.position_rate)
            } else if self.sensors.attitude_rate != 0.0 {
                ("attitude_rate", self.sensors.attitude_rate)
            } else {
                ("outages", self.sensors.outages.as_slice()[0][0])
            };
            return Err(ConfigError::new(key, v, "0 / none with measurement = \"continuous\" (rates and outages are samples: use measurement = \"sampled\")")
                .in_section("sensors"));
        }
        self.model.validate().map_err(|e| e.in_section("model"))?;
        self.controller_config().validate().map_err(|e| e.in_section("controller"))?;
        // The model is valid, so an invalid plant comes from the mismatch.
        self.plant_params().validate().map_err(|e| e.in_section("mismatch"))
    }
}
