//! The simulated airship: state (x1, nu) with x1_dot = R nu and
//! nu_dot = M^-1 (f + u) + R^-1 (D(t) + d_extra) (docs/model.md: the lumped disturbance D is an
//! acceleration in x2 coordinates), integrated by RK4 with u held over the step. In a wind field
//! or the standard atmosphere the forces act on the air-relative velocity (docs/model.md, "Wind").
use crate::error::{ConfigError, StepError};
use crate::model::atmosphere::Atmosphere;
use crate::model::disturbance::Disturbance;
use crate::model::dynamics::Airship;
use crate::model::kinematics::Kinematics;
use crate::model::kinematics::{join, split};
use crate::model::params::ModelParams;
use crate::model::wind::{Wind, WindConfig};
use crate::numerics::rk4::rk4;
use crate::{all_finite, Vector3, Vector6};
use serde::{Deserialize, Serialize};

/// Plant state: x1 = (zeta, gamma) in the earth frame and body velocities nu = (v, w).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PlantState {
    /// Position and attitude.
    pub x1: Vector6,
    /// Body linear and angular velocity.
    pub nu: Vector6,
}

crate::ode_state!(PlantState { x1, nu });

/// Bounds of a physical airship state: |v| \[m/s\] and |w| \[rad/s\] (docs/control.md, "Divergence
/// guard").
pub const PLANT_VELOCITY_BOUNDS: [f64; 2] = [1e3, 1e2];

impl PlantState {
    /// `StepError::Diverged` when a body velocity is non-finite or beyond
    /// [`PLANT_VELOCITY_BOUNDS`].
    pub fn check_bounds(&self) -> Result<(), StepError> {
        crate::numerics::guard::check_bounded("plant nu", &self.nu, PLANT_VELOCITY_BOUNDS)
    }

    /// Every component finite.
    pub fn is_finite(&self) -> bool {
        all_finite(&self.x1) && all_finite(&self.nu)
    }
    /// x2 = R nu; errors at a singular attitude.
    pub fn x2(&self) -> Result<Vector6, StepError> {
        Ok(Kinematics::of_x1(&self.x1)?.r(&self.nu))
    }
}

/// Air data of the body-frame air-relative velocity v_r = (u_r, v_r, w_r): airspeed |v_r| \[m/s\],
/// angle of attack alpha = atan2(w_r, u_r) \[rad\] and sideslip beta = asin(v_r / |v_r|) \[rad\]
/// (both 0 at zero airspeed, where they are undefined).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct AirData {
    /// |v_r| \[m/s\].
    pub airspeed: f64,
    /// atan2(w_r, u_r) \[rad\].
    pub alpha: f64,
    /// asin(v_r / |v_r|) \[rad\].
    pub beta: f64,
}

impl AirData {
    /// From the body-frame air-relative velocity.
    pub fn of(v_r: &Vector3) -> Self {
        let airspeed = v_r.norm();
        if airspeed == 0.0 {
            return Self::default();
        }
        Self { airspeed, alpha: libm::atan2(v_r[2], v_r[0]), beta: libm::asin((v_r[1] / airspeed).clamp(-1.0, 1.0)) }
    }
}

/// The airship with its disturbance, in its wind field and atmosphere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plant {
    model: Airship,
    /// The time-varying disturbance D(t).
    pub disturbance: Disturbance,
    /// A further acceleration in x2 coordinates (the FMU's `d` input), held constant.
    pub extra: Vector6,
    wind: Wind,
    atmosphere: Atmosphere,
    /// Still air and constant density: the derivative is exactly today's.
    still: bool,
}

impl Plant {
    /// Validates the parameters and the disturbance; still air of constant density.
    pub fn new(params: ModelParams, disturbance: Disturbance) -> Result<Self, ConfigError> {
        disturbance.validate()?;
        Ok(Self {
            model: Airship::new(params)?,
            disturbance,
            extra: Vector6::zeros(),
            wind: Wind::calm(),
            atmosphere: Atmosphere::Constant,
            still: true,
        })
    }

    /// The same airship in the wind field `wind` (validated) and the atmosphere `atmosphere`.
    pub fn with_environment(mut self, wind: &WindConfig, atmosphere: Atmosphere) -> Result<Self, ConfigError> {
        self.wind = Wind::new(wind)?;
        self.atmosphere = atmosphere;
        self.still = self.wind.is_calm() && atmosphere == Atmosphere::Constant;
        Ok(self)
    }

    /// Holds a uniform external wind `w` (NED) \[m/s\] added to the field (the airship FMU's and
    /// libstrato's `wind` inputs); zero restores the field alone, bit for bit.
    pub fn set_external_wind(&mut self, w: Vector3) {
        self.wind.set_external(w);
        self.still = self.wind.is_calm() && self.atmosphere == Atmosphere::Constant;
    }

    /// Air data at (t, x): airspeed, angle of attack and sideslip.
    pub fn air_data(&self, t: f64, x: &PlantState) -> Result<AirData, StepError> {
        Ok(AirData::of(&self.air_velocity(t, x)?))
    }

    /// The wind field.
    pub fn wind(&self) -> &Wind {
        &self.wind
    }
    /// The atmosphere.
    pub fn atmosphere(&self) -> Atmosphere {
        self.atmosphere
    }

    /// Moves the turbulence cache to t. No result changes; a loop calls it once per step so that
    /// a step's cost does not grow with t (without it, turbulence is regenerated from the last
    /// synced time at every evaluation).
    pub fn sync_wind(&mut self, t: f64) {
        self.wind.sync(t);
    }

    /// The wind W (NED) \[m/s\] at the airship at t and its rate along the path \[m/s^2\].
    pub fn wind_at(&self, t: f64, x: &PlantState) -> Result<(Vector3, Vector3), StepError> {
        let kin = Kinematics::of_x1(&x.x1)?;
        let (v, _) = split(&x.nu);
        Ok(self.wind.at(t, &Vector3::new(x.x1[0], x.x1[1], x.x1[2]), &(kin.r1 * v)))
    }

    /// The air-relative velocity v_r = v - R1^T W in the body frame \[m/s\] (airspeed |v_r|,
    /// angle of attack atan2(w_r, u_r), sideslip asin(v_r / |v_r|)).
    pub fn air_velocity(&self, t: f64, x: &PlantState) -> Result<Vector3, StepError> {
        let kin = Kinematics::of_x1(&x.x1)?;
        let (w, _) = self.wind_at(t, x)?;
        Ok(split(&x.nu).0 - kin.r1.transpose() * w)
    }

    /// The model.
    pub fn model(&self) -> &Airship {
        &self.model
    }

    /// The total lumped disturbance at t, D(t) + d_extra.
    pub fn lumped_disturbance(&self, t: f64) -> Vector6 {
        self.disturbance.at(t) + self.extra
    }

    /// State derivative at (t, x) with the applied input u (body frame, already saturated).
    #[inline]
    pub fn derivative_with(&self, t: f64, x: &PlantState, kin: &Kinematics, u: &Vector6) -> PlantState {
        if !self.still {
            return self.derivative_in_air(t, x, kin, u);
        }
        PlantState { x1: kin.r(&x.nu), nu: self.model.nu_dot(kin, &x.nu, u) + kin.r_inv(&self.lumped_disturbance(t)) }
    }

    /// The derivative in a wind field W(p, t) of the ISA or constant density (docs/model.md,
    /// "Wind"): with v_c = R1^T W and a_w = R1^T dW/dt, nu_r = nu - (v_c, 0) obeys
    /// M nu_r_dot = f(x1, nu_r) + u + f_a(a_w), and nu_dot = nu_r_dot + (a_w - w x v_c, 0) + R^-1 D.
    fn derivative_in_air(&self, t: f64, x: &PlantState, kin: &Kinematics, u: &Vector6) -> PlantState {
        let (v, w) = split(&x.nu);
        let (wind, wind_dot) = self.wind.at(t, &Vector3::new(x.x1[0], x.x1[1], x.x1[2]), &(kin.r1 * v));
        let r1t = kin.r1.transpose();
        let v_c = r1t * wind;
        let a_w = r1t * wind_dot;
        let nu_r = join(&(v - v_c), &w);
        let ratio = self.atmosphere.density_ratio(self.model.params().rho, -x.x1[2]);
        let f = self.model.forces_in_air(kin, &nu_r, ratio) + self.model.air_acceleration_force(&a_w, ratio);
        let nu_r_dot = self.model.mass_inv() * (f + u);
        let carried = join(&(a_w - w.cross(&v_c)), &Vector3::zeros());
        PlantState { x1: kin.r(&x.nu), nu: nu_r_dot + carried + kin.r_inv(&self.lumped_disturbance(t)) }
    }

    /// State derivative at (t, x) with the applied input u.
    pub fn derivative(&self, t: f64, x: &PlantState, u: &Vector6) -> Result<PlantState, StepError> {
        let kin = Kinematics::of_x1(&x.x1)?;
        Ok(self.derivative_with(t, x, &kin, u))
    }

    /// One RK4 step over [t, t + h) with u held; D at the stage times.
    pub fn step(&self, t: f64, x: &PlantState, u: &Vector6, h: f64) -> Result<PlantState, StepError> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(StepError::InvalidStep { dt: h });
        }
        if !t.is_finite() {
            return Err(StepError::NonFiniteInput { what: "t" });
        }
        if !all_finite(u) {
            return Err(StepError::NonFiniteInput { what: "u" });
        }
        let next = rk4(t, x, h, |t, s| self.derivative(t, s, u))?;
        if !next.is_finite() {
            return Err(StepError::NonFiniteState);
        }
        Ok(next)
    }

    /// `substeps(h, max_step)` equal RK4 steps over [t, t + h) (the plant FMU's doStep).
    pub fn advance(&self, t: f64, x: &PlantState, u: &Vector6, h: f64, max_step: f64) -> Result<PlantState, StepError> {
        if !crate::numerics::step_policy::valid_step(h, max_step) {
            return Err(StepError::InvalidStep { dt: h });
        }
        let n = crate::numerics::step_policy::substeps(h, max_step);
        let hs = h / n as f64;
        let mut s = *x;
        if self.wind.turbulence().is_some() {
            // A synced copy, so that a long interval does not regenerate turbulence per stage.
            let mut local = *self;
            for i in 0..n {
                let ti = t + i as f64 * hs;
                local.sync_wind(ti);
                s = local.step(ti, &s, u, hs)?;
            }
            return Ok(s);
        }
        for i in 0..n {
            s = self.step(t + i as f64 * hs, &s, u, hs)?;
        }
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vector3;

    fn plant_without(dist: Disturbance, buoyancy_offset: bool) -> Plant {
        let mut p = ModelParams::strato80();
        if !buoyancy_offset {
            p.z_g = 0.0;
        }
        Plant::new(p, dist).unwrap()
    }

    #[test]
    fn neutral_buoyancy_at_rest_stays_at_rest() {
        // W = B, CG below CV, level and at rest: every force and moment vanishes (equilibrium).
        let p = plant_without(Disturbance::None, true);
        let mut x = PlantState { x1: Vector6::new(1.0, 2.0, -20000.0, 0.0, 0.0, 0.7), nu: Vector6::zeros() };
        let x0 = x;
        for k in 0..10_000 {
            x = p.step(k as f64 * 1e-2, &x, &Vector6::zeros(), 1e-2).unwrap();
        }
        assert_eq!(x, x0);
    }

    #[test]
    fn kinetic_energy_is_conserved_without_aero_and_offset() {
        // With aerodynamics off (rho only enters f_A here), no CG offset and W = B, the Kirchhoff
        // equations are conservative: nu^T M nu / 2 stays constant up to RK4 error.
        let mut params = ModelParams::strato80();
        params.z_g = 0.0;
        params.cd0 = 0.0;
        params.cy_beta = 0.0;
        params.cl_alpha = 0.0;
        params.clp = 0.0;
        params.cmq = 0.0;
        params.cnr = 0.0;
        let p = Plant::new(params, Disturbance::None).unwrap();
        let mut x = PlantState {
            x1: Vector6::new(0.0, 0.0, -20000.0, 0.1, 0.2, 0.3),
            nu: Vector6::new(4.5, 1.0, -0.5, 0.01, 0.02, -0.03),
        };
        let e0 = p.model().kinetic_energy(&x.nu);
        for k in 0..20_000 {
            x = p.step(k as f64 * 1e-2, &x, &Vector6::zeros(), 1e-2).unwrap();
        }
        let e1 = p.model().kinetic_energy(&x.nu);
        assert!(((e1 - e0) / e0).abs() < 1e-9, "{e0} -> {e1}");
    }

    #[test]
    fn drag_slows_a_coasting_ship() {
        // Aerodynamics only dissipate: without input the kinetic energy falls.
        let p = plant_without(Disturbance::None, true);
        let mut x = PlantState {
            x1: Vector6::new(0.0, 0.0, -20000.0, 0.0, 0.0, 0.0),
            nu: Vector6::new(5.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        };
        let e0 = p.model().kinetic_energy(&x.nu);
        for k in 0..1000 {
            x = p.step(k as f64 * 0.1, &x, &Vector6::zeros(), 0.1).unwrap();
        }
        assert!(p.model().kinetic_energy(&x.nu) < e0);
    }

    #[test]
    fn an_external_wind_is_the_same_as_a_mean_wind() {
        // The held external input is added to the field: a plant with external w and one with
        // mean w fly the same (the FMU's wind inputs and a scenario's [wind] mean agree).
        let w = Vector3::new(3.0, -4.0, 0.5);
        let mut ext = plant_without(Disturbance::default(), true);
        ext.set_external_wind(w);
        let cfg = WindConfig { mean: [3.0, -4.0, 0.5], ..WindConfig::default() };
        let field = plant_without(Disturbance::default(), true).with_environment(&cfg, Atmosphere::Constant).unwrap();
        let mut a = PlantState {
            x1: Vector6::new(0.0, 0.0, -20000.0, 0.0, 0.0, 0.3),
            nu: Vector6::new(5.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        };
        let mut b = a;
        let u = Vector6::new(100.0, 0.0, 0.0, 0.0, 0.0, 10.0);
        for k in 0..500 {
            a = ext.step(k as f64 * 0.1, &a, &u, 0.1).unwrap();
            b = field.step(k as f64 * 0.1, &b, &u, 0.1).unwrap();
        }
        assert_eq!(a, b);
        let air = ext.air_data(50.0, &a).unwrap();
        assert!((air.airspeed - ext.air_velocity(50.0, &a).unwrap().norm()).abs() < 1e-12);
        // Zero restores still air exactly.
        ext.set_external_wind(Vector3::zeros());
        let still = plant_without(Disturbance::default(), true);
        assert_eq!(ext.step(0.0, &a, &u, 0.1).unwrap(), still.step(0.0, &a, &u, 0.1).unwrap());
    }

    #[test]
    fn air_data_angles() {
        // Pure surge: no angles; equal surge and heave: alpha = 45 deg; pure sway: beta = 90 deg.
        assert_eq!(AirData::of(&Vector3::new(5.0, 0.0, 0.0)), AirData { airspeed: 5.0, alpha: 0.0, beta: 0.0 });
        assert!((AirData::of(&Vector3::new(1.0, 0.0, 1.0)).alpha - core::f64::consts::FRAC_PI_4).abs() < 1e-15);
        assert!((AirData::of(&Vector3::new(0.0, 2.0, 0.0)).beta - core::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!(AirData::of(&Vector3::zeros()), AirData::default());
    }

    #[test]
    fn disturbance_enters_as_x2_acceleration() {
        // At rest the only acceleration is D: x2_dot = R nu_dot = D.
        let p = plant_without(Disturbance::default(), true);
        let x = PlantState { x1: Vector6::new(0.0, 0.0, 0.0, 0.2, -0.3, 1.0), nu: Vector6::zeros() };
        let kin = Kinematics::new(&Vector3::new(0.2, -0.3, 1.0)).unwrap();
        let d = p.derivative(2.0, &x, &Vector6::zeros()).unwrap();
        // Remove the pendulum moment (the only static force at this attitude).
        let static_acc = kin.r(&(p.model().mass_inv() * p.model().forces(&kin, &Vector6::zeros())));
        assert!((kin.r(&d.nu) - static_acc - p.disturbance.at(2.0)).abs().max() < 1e-12);
    }
}
