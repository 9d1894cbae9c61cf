//! The closed loop of docs/scenario.md ("Simulation semantics") in both measurement modes, one sample
//! per step, streaming each [`Sample`] to a caller's sink in constant memory.
//!
//! At t_k = k dt the controller reads y_k = x1(t_k) (+ noise), computes u_k, and sat(u_k) is held
//! over [t_k, t_k + dt). `continuous`: one RK4 step of the joint state (plant, observer, auxiliary
//! system) with the observer seeing the plant's x1 at each stage. `sampled`: the controller takes
//! its own RK4 step with y_k held, the plant takes its own.
use crate::control::controller::TrackingController;
use crate::control::output::ControlOutput;
use crate::control::state::ControllerState;
use crate::error::{ConfigError, StepError};
use crate::model::kinematics::Kinematics;
use crate::model::plant::{Plant, PlantState};
use crate::reference::Reference;
use crate::rk4::{rk4, OdeState};
use crate::sensing::noise::NoiseSource;
use crate::simulation::metrics::{Metrics, MetricsAccumulator};
use crate::simulation::scenario::{Measurement, Scenario};
use crate::{Vector3, Vector6};

/// Everything recorded at one sample t_k (before the step from t_k).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    /// t_k \[s\].
    pub t: f64,
    /// Plant x1 = (zeta, gamma).
    pub x1: Vector6,
    /// Plant body velocities nu.
    pub nu: Vector6,
    /// Plant x2 = R nu.
    pub x2: Vector6,
    /// x1_d.
    pub x1_d: Vector6,
    /// x1_d_dot.
    pub x1_d_dot: Vector6,
    /// True tracking error x1 - x1_d (yaw wrapped).
    pub e1: Vector6,
    /// Unsaturated command u_k.
    pub u_raw: Vector6,
    /// Applied command sat(u_k).
    pub u: Vector6,
    /// Observer x2_hat.
    pub x2_hat: Vector6,
    /// Observer error x2 - x2_hat.
    pub x2_err: Vector6,
    /// True lumped disturbance D(t_k).
    pub d: Vector6,
    /// Observer D_hat.
    pub d_hat: Vector6,
    /// Sliding variable s.
    pub s: Vector6,
    /// The total wind at the airship W (NED) [m/s] (zero in still air).
    pub wind: Vector3,
    /// Airspeed |v_r| [m/s] (the ground speed |v| in still air).
    pub airspeed: f64,
}

impl Sample {
    /// Column names of [`Sample::values`], for CSV headers and the wasm batch layout.
    pub const COLUMNS: [&'static str; 83] = COLUMN_NAMES;

    /// All values in the order of [`Sample::COLUMNS`].
    pub fn values(&self) -> [f64; 83] {
        let mut out = [0.0; 83];
        out[0] = self.t;
        let groups = [
            &self.x1,
            &self.nu,
            &self.x2,
            &self.x1_d,
            &self.x1_d_dot,
            &self.e1,
            &self.u_raw,
            &self.u,
            &self.x2_hat,
            &self.x2_err,
            &self.d,
            &self.d_hat,
            &self.s,
        ];
        for (g, v) in groups.iter().enumerate() {
            for i in 0..6 {
                out[1 + 6 * g + i] = v[i];
            }
        }
        out[79..82].copy_from_slice(self.wind.as_slice());
        out[82] = self.airspeed;
        out
    }
}

#[rustfmt::skip] // one line per signal group
const COLUMN_NAMES: [&str; 83] = [
    "t",
    "x", "y", "z", "phi", "theta", "psi",
    "u", "v", "w", "p", "q", "r",
    "dx", "dy", "dz", "dphi", "dtheta", "dpsi",
    "x_d", "y_d", "z_d", "phi_d", "theta_d", "psi_d",
    "dx_d", "dy_d", "dz_d", "dphi_d", "dtheta_d", "dpsi_d",
    "e_x", "e_y", "e_z", "e_phi", "e_theta", "e_psi",
    "uraw_Fx", "uraw_Fy", "uraw_Fz", "uraw_Mx", "uraw_My", "uraw_Mz",
    "u_Fx", "u_Fy", "u_Fz", "u_Mx", "u_My", "u_Mz",
    "est_dx", "est_dy", "est_dz", "est_dphi", "est_dtheta", "est_dpsi",
    "esterr_dx", "esterr_dy", "esterr_dz", "esterr_dphi", "esterr_dtheta", "esterr_dpsi",
    "D_x", "D_y", "D_z", "D_phi", "D_theta", "D_psi",
    "Dhat_x", "Dhat_y", "Dhat_z", "Dhat_phi", "Dhat_theta", "Dhat_psi",
    "s_x", "s_y", "s_z", "s_phi", "s_theta", "s_psi",
    "wind_north", "wind_east", "wind_down", "airspeed",
];

pub use crate::model::plant::PLANT_VELOCITY_BOUNDS;

/// Plant and controller state integrated together in `continuous` mode.
#[derive(Debug, Clone, Copy, PartialEq)]
struct JointState {
    plant: PlantState,
    ctrl: ControllerState,
}

impl OdeState for JointState {
    #[inline]
    fn add_scaled(&self, k: &Self, h: f64) -> Self {
        Self { plant: self.plant.add_scaled(&k.plant, h), ctrl: self.ctrl.add_scaled(&k.ctrl, h) }
    }
}

/// A running closed loop.
#[derive(Debug, Clone)]
pub struct Simulation {
    scenario: Scenario,
    plant: Plant,
    controller: TrackingController,
    initial_controller: TrackingController,
    state: PlantState,
    noise: NoiseSource,
    /// The last measurement of each group (a group without a new one at a sample keeps it).
    held_y: Vector6,
    t: f64,
    k: u64,
    steps: u64,
    metrics: MetricsAccumulator,
}

impl Simulation {
    /// Validates the scenario and builds the loop at t = 0.
    pub fn new(scenario: &Scenario) -> Result<Self, ConfigError> {
        scenario.validate()?;
        let plant = scenario.plant()?;
        let controller = TrackingController::with_reference(
            &scenario.controller_config(),
            scenario.reference.source(&scenario.wind)?,
        )?;
        Ok(Self {
            scenario: *scenario,
            plant,
            initial_controller: controller.clone(),
            controller,
            state: scenario.initial.state(),
            noise: NoiseSource::new(scenario.measurement_noise()),
            held_y: Vector6::zeros(),
            t: 0.0,
            k: 0,
            steps: scenario.steps(),
            metrics: Self::accumulator(scenario),
        })
    }

    /// Back to t = 0.
    pub fn reset(&mut self) {
        self.controller = self.initial_controller.clone();
        self.state = self.scenario.initial.state();
        self.noise = NoiseSource::new(self.scenario.measurement_noise());
        self.held_y = Vector6::zeros();
        self.t = 0.0;
        self.k = 0;
        self.metrics = Self::accumulator(&self.scenario);
    }

    /// The metrics of a run: RMS errors over its second half (docs/scenario.md, "Metrics"); the
    /// CLI's FMU master accumulates with the same.
    pub fn accumulator(scenario: &Scenario) -> MetricsAccumulator {
        MetricsAccumulator::new(scenario.dt).with_rms_from(0.5 * scenario.duration)
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }
    /// Current time t_k \[s\]. Time advances by adding dt (t_{k+1} = t_k + dt), exactly as a
    /// co-simulation master or a fixed-rate C loop does, so that those runs match bit for bit.
    pub fn time(&self) -> f64 {
        self.t
    }
    /// Steps taken.
    pub fn step_index(&self) -> u64 {
        self.k
    }
    /// Steps the scenario asks for.
    pub fn total_steps(&self) -> u64 {
        self.steps
    }
    /// True once `duration` is covered.
    pub fn is_finished(&self) -> bool {
        self.k >= self.steps
    }
    /// The plant state.
    pub fn plant_state(&self) -> &PlantState {
        &self.state
    }
    /// The controller.
    pub fn controller(&self) -> &TrackingController {
        &self.controller
    }
    /// The plant.
    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    /// The true tracking error at the current state.
    pub fn tracking_error(&self) -> Vector6 {
        self.controller.reference().at(self.time()).error_of(&self.state.x1)
    }

    /// The metrics so far, with the current state as the final one.
    pub fn metrics(&self) -> Metrics {
        self.metrics.finish(self.time(), &self.tracking_error())
    }

    /// One sample and one step of the scenario's dt. A refused step (singular attitude,
    /// divergence) changes nothing and says why.
    pub fn step(&mut self) -> Result<Sample, StepError> {
        self.step_over(self.scenario.dt)
    }

    /// One sample held for `dt` (a variable sample time: a co-simulation with a varying
    /// communication step, a jittered flight loop); metrics weight the sample by dt.
    pub fn step_over(&mut self, dt: f64) -> Result<Sample, StepError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(StepError::InvalidStep { dt });
        }
        let t = self.time();
        // A cache move only (no result depends on it): keeps turbulence O(1) per step.
        self.plant.sync_wind(t);
        let mut noise = self.noise;
        let n = noise.draw();
        let (y, fresh) = self.scenario.sensors.sample(self.k, t, dt, &(self.state.x1 + n), &self.held_y);
        let kin = Kinematics::of_x1(&self.state.x1)?;
        let x2 = kin.r(&self.state.nu);
        let out = *self.controller.output_fresh(t, &y, fresh)?;
        let sample = self.sample(t, x2, &out)?;
        match self.scenario.measurement {
            Measurement::Sampled => {
                // The plant first: the controller's commit is the last thing that can refuse.
                let next = self.plant.advance(t, &self.state, &out.u, dt, self.scenario.plant_step())?;
                next.check_bounds()?;
                self.controller.commit(dt)?;
                self.state = next;
            }
            Measurement::Continuous => {
                let joint = JointState { plant: self.state, ctrl: self.controller.state_seen_from(&y) };
                let plant = &self.plant;
                let c = &self.controller;
                let noisy = !noise.is_zero();
                let next = rk4(t, &joint, dt, |ts, s: &JointState| {
                    let kin = Kinematics::of_x1(&s.plant.x1)?;
                    let p = plant.derivative_with(ts, &s.plant, &kin, &out.u);
                    let ym = s.plant.x1 + n;
                    let kin_y = if noisy { Kinematics::of_x1(&ym)? } else { kin };
                    let cd = c.state_derivative(&s.ctrl, &ym, &kin_y, &out);
                    Ok::<_, StepError>(JointState { plant: p, ctrl: cd })
                })?;
                if !next.plant.is_finite() {
                    return Err(StepError::NonFiniteState);
                }
                next.plant.check_bounds()?;
                self.controller.set_state(next.ctrl, true).map_err(|_| StepError::NonFiniteState)?;
                self.state = next.plant;
            }
        }
        self.metrics.record_over(t, dt, &sample.e1, &sample.u);
        self.noise = noise;
        self.held_y = y;
        self.t = t + dt;
        self.k += 1;
        Ok(sample)
    }

    fn sample(&self, t: f64, x2: Vector6, out: &ControlOutput) -> Result<Sample, StepError> {
        let e1 = out.reference.error_of(&self.state.x1);
        let (wind, _) = self.plant.wind_at(t, &self.state)?;
        let airspeed = self.plant.air_velocity(t, &self.state)?.norm();
        Ok(Sample {
            t,
            x1: self.state.x1,
            nu: self.state.nu,
            x2,
            x1_d: out.reference.pos,
            x1_d_dot: out.reference.vel,
            e1,
            u_raw: out.u_raw,
            u: out.u,
            x2_hat: out.x2_hat,
            x2_err: x2 - out.x2_hat,
            d: self.plant.lumped_disturbance(t),
            d_hat: out.d_hat,
            s: out.s,
            wind,
            airspeed,
        })
    }

    /// Runs up to `n` more steps (stopping at the end of the scenario), passing each sample to
    /// `sink`. Returns the number of steps taken.
    pub fn run_steps(&mut self, n: u64, mut sink: impl FnMut(&Sample)) -> Result<u64, StepError> {
        let mut taken = 0;
        while taken < n && !self.is_finished() {
            let s = self.step()?;
            sink(&s);
            taken += 1;
        }
        Ok(taken)
    }

    /// Runs to the end of the scenario and returns the metrics.
    pub fn run(&mut self, sink: impl FnMut(&Sample)) -> Result<Metrics, StepError> {
        self.run_steps(u64::MAX, sink)?;
        Ok(self.metrics())
    }
}
