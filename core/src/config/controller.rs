//! The controller's configuration (docs/control.md, "Defaults and allowed ranges"; paper
//! Table 1): the control law and every gain, limit and the nominal model, with the serde shape of
//! the scenario file's `[controller]` table. A plain value at the bottom of the crate: the
//! parameter table ([`crate::config::schema::CONTROLLER`]) reads it, and its validation
//! (`ControllerConfig::validate`) sits with that table.
use crate::law::error_source::ErrorSource;
use crate::law::saturation::Saturation;
use crate::law::switching::Switching;
use crate::model::params::ModelParams;
use serde::{Deserialize, Serialize};

/// Which observer a sampled controller runs (`controller.observer`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ObserverKind {
    /// The paper's continuous-time ESO integrated over each held sample (code 1). Biased unless
    /// h l T <= 0.1.
    Eso,
    /// The discrete-time ESO (code 2, the default of every sampled controller).
    #[default]
    Discrete,
}

crate::coded_enum!(
    ObserverKind,
    "an observer",
    [ObserverKind::Eso => (1, "eso"), ObserverKind::Discrete => (2, "discrete")]
);

/// The discrete observer's model of the lumped disturbance on a channel with declared noise
/// (`controller.disturbance_model`; docs/control.md, "Ramp disturbance model").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DisturbanceModel {
    /// D a random walk of intensity `disturbance_rate` (code 1, the default): the gains of the
    /// spec's three-state model.
    #[default]
    Constant,
    /// D a ramp whose rate is a random walk of intensity `disturbance_rate_change` (code 2): a
    /// fourth state per channel estimates D's rate, and predictions carry D along it.
    Ramp,
}

crate::coded_enum!(
    DisturbanceModel,
    "a disturbance model",
    [DisturbanceModel::Constant => (1, "constant"), DisturbanceModel::Ramp => (2, "ramp")]
);

/// Which control law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Law {
    /// The paper's BNFTSMC with anti-windup (FMU law = 1).
    #[default]
    Bnftsmc,
    /// The BSMC baseline (2).
    Bsmc,
}

crate::coded_enum!(Law, "a control law", [Law::Bnftsmc => (1, "bnftsmc"), Law::Bsmc => (2, "bsmc")]);

/// Every gain, limit and the nominal model of the controller. Defaults are the spec's
/// (docs/control.md; paper Table 1). Names match the FMU variables and the scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerConfig {
    /// Control law.
    pub law: Law,
    /// The observer of sampled runs (`continuous` measurement always integrates the paper's ESO).
    pub observer: ObserverKind,
    /// Discrete-observer bandwidth per channel [rad/s]; one number sets all six.
    #[serde(deserialize_with = "one_or_six")]
    pub omega_o: [f64; 6],
    /// Declared measurement noise std per channel of y [m, rad] (docs/control.md, "Declared
    /// measurement noise"): 0 = not declared (omega_o sets the gains); > 0: the discrete
    /// observer's steady-state Kalman gains on that channel.
    #[serde(deserialize_with = "one_or_six")]
    pub measurement_noise: [f64; 6],
    /// How fast the lumped disturbance D may change: the intensity q of its random-walk model
    /// [m/s^2 per sqrt(s), rad/s^2 per sqrt(s)], used with a declared measurement noise.
    #[serde(deserialize_with = "one_or_six")]
    pub disturbance_rate: [f64; 6],
    /// The disturbance model of the declared-noise channels: constant (the spec's) or ramp.
    pub disturbance_model: DisturbanceModel,
    /// How fast D's rate may change under the ramp model: the intensity of its random-walk
    /// model [m/s^3 per sqrt(s), rad/s^3 per sqrt(s)].
    #[serde(deserialize_with = "one_or_six")]
    pub disturbance_rate_change: [f64; 6],
    /// ESO scaling gain l.
    pub l: f64,
    /// ESO gain h (> l).
    pub h: f64,
    /// ESO a1.
    pub a1: f64,
    /// ESO a2.
    pub a2: f64,
    /// ESO a3.
    pub a3: f64,
    /// Surface exponent k1 (>= k2).
    pub k1: f64,
    /// Surface exponent k2 (1 < k2 < 2).
    pub k2: f64,
    /// r1 (diagonal).
    pub r1: [f64; 6],
    /// r2 (diagonal).
    pub r2: [f64; 6],
    /// c1 (diagonal).
    pub c1: [f64; 6],
    /// c2 (diagonal).
    pub c2: [f64; 6],
    /// rho_s (diagonal; the paper's rho).
    pub rho_s: [f64; 6],
    /// eta (diagonal).
    pub eta: [f64; 6],
    /// Switching function.
    pub switching: Switching,
    /// What e1 is formed from: the measurement (the paper's law) or the observer's estimate.
    pub error_source: ErrorSource,
    /// Boundary layer eps of sat/tanh switching.
    pub boundary_layer: f64,
    /// Upper actuator limits [N, N m].
    pub u_max: [f64; 6],
    /// Lower actuator limits [N, N m].
    pub u_min: [f64; 6],
    /// Longest RK4 substep of the controller state when one call advances a long interval \[s\].
    pub max_step: f64,
    /// The controller's own (nominal) model; equals the plant unless a mismatch is wanted.
    /// Not part of the `[controller]` table: a scenario's `[model]` is the nominal model.
    #[serde(skip)]
    pub nominal: ModelParams,
    /// Initial x2_hat.
    pub x2_hat0: [f64; 6],
    /// Initial D_hat.
    pub d_hat0: [f64; 6],
}

impl Default for ControllerConfig {
    fn default() -> Self {
        let sat = Saturation::default();
        Self {
            law: Law::Bnftsmc,
            observer: ObserverKind::Discrete,
            omega_o: [20.0; 6],
            measurement_noise: [0.0; 6],
            disturbance_rate: DEFAULT_DISTURBANCE_RATE,
            disturbance_model: DisturbanceModel::Constant,
            disturbance_rate_change: DEFAULT_DISTURBANCE_RATE_CHANGE,
            l: 10.0,
            h: 50.0,
            a1: 3.0,
            a2: 3.0,
            a3: 0.005,
            k1: 1.2,
            k2: 1.0885,
            r1: [8.7, 8.7, 8.7, 0.03, 0.03, 0.03],
            r2: [0.5, 0.5, 0.5, 0.8, 0.8, 0.8],
            c1: [0.2; 6],
            c2: [0.2; 6],
            rho_s: [0.2; 6],
            eta: [0.2; 6],
            switching: Switching::Sign,
            error_source: ErrorSource::Measurement,
            boundary_layer: 0.05,
            u_max: sat.u_max,
            u_min: sat.u_min,
            max_step: 1e-3,
            nominal: ModelParams::strato80(),
            x2_hat0: [0.0; 6],
            d_hat0: [0.0; 6],
        }
    }
}

/// The default disturbance rate q (docs/control.md, "Declared measurement noise"): 0.04 on
/// position, measured best across RTK, SBAS and GPS noise; on attitude the same ratio to the
/// paper's disturbance amplitude (1e-3 rad/s^2 against 0.05 m/s^2): 8e-4.
pub const DEFAULT_DISTURBANCE_RATE: [f64; 6] = [0.04, 0.04, 0.04, 8e-4, 8e-4, 8e-4];

/// The default rate change q_r of the ramp model (docs/control.md, "Ramp disturbance model"):
/// measured on the paper scenario at 100 Hz with RTK and SBAS noise declared, 2e-3 on position
/// (best of 1e-3..4e-3 for both laws, and the 10 s outage's drift halved) and 1e-4 on attitude
/// (best of 1e-5..4e-4 over BNFTSMC with RTK and BSMC with GPS).
pub const DEFAULT_DISTURBANCE_RATE_CHANGE: [f64; 6] = [2e-3, 2e-3, 2e-3, 1e-4, 1e-4, 1e-4];

/// `omega_o = 20` or `omega_o = [20, 20, 20, 20, 20, 20]`.
fn one_or_six<'de, D: serde::Deserializer<'de>>(d: D) -> Result<[f64; 6], D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum OneOrSix {
        One(f64),
        Six([f64; 6]),
    }
    match OneOrSix::deserialize(d) {
        Ok(OneOrSix::One(x)) => Ok([x; 6]),
        Ok(OneOrSix::Six(v)) => Ok(v),
        Err(_) => Err(serde::de::Error::custom("expected a number or an array of six numbers")),
    }
}

impl ControllerConfig {
    /// The actuator limits.
    pub fn saturation(&self) -> Saturation {
        Saturation { u_max: self.u_max, u_min: self.u_min }
    }
}
