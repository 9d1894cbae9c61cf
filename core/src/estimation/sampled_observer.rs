//! What a sampled controller asks of its observer (docs/control.md, "Observers of a sampled
//! controller"): at sample t_k, correct the a-priori estimate with y_k; over the interval
//! [t_k, t_k + T), predict it with y_k and sat(u_k) held. Two observers answer: the paper's
//! continuous ESO ([`crate::estimation::eso`]; no correction, RK4 over the interval) and the
//! discrete-time ESO ([`crate::estimation::discrete_observer`]; exact for the sampled double integrator).
use crate::model::dynamics::Airship;
use crate::model::kinematics::Kinematics;
use crate::numerics::rk4::OdeState;
use crate::Vector6;
use core::fmt;

pub use crate::config::controller::ObserverKind;

/// Largest h l dt for which the sampled paper's ESO stays close to the continuous one
/// (docs/scenario.md).
pub const MAX_SAMPLED_BANDWIDTH_STEP: f64 = 0.1;

/// Observer estimates at one instant: x1_hat, x2_hat, D_hat.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Estimate {
    /// Estimate of x1.
    pub x1: Vector6,
    /// Estimate of x2 = x1_dot.
    pub x2: Vector6,
    /// Estimate of the lumped disturbance D.
    pub d: Vector6,
    /// Estimate of D's rate (the ramp disturbance model; zero under the constant model).
    pub d_rate: Vector6,
}

impl OdeState for Estimate {
    #[inline]
    fn add_scaled(&self, k: &Self, h: f64) -> Self {
        Self { x1: self.x1 + k.x1 * h, x2: self.x2 + k.x2 * h, d: self.d + k.d * h, d_rate: self.d_rate + k.d_rate * h }
    }
}

/// Which groups of y carry a new measurement at a sample (docs/control.md, "Declared measurement
/// noise": multi-rate sensors and outages). The observer corrects a group only when it is fresh
/// and otherwise predicts; a stale group's value of y is not used (the prediction stands in).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Freshness {
    /// Position (x, y, z): a new GNSS fix.
    pub position: bool,
    /// Attitude (phi, theta, psi): a new AHRS output.
    pub attitude: bool,
}

impl Freshness {
    /// Both groups fresh: every sample a full measurement (the default everywhere).
    pub const ALL: Self = Self { position: true, attitude: true };

    /// Group g (0 = position, channels 0-2; 1 = attitude, channels 3-5).
    pub fn group(&self, g: usize) -> bool {
        if g == 0 {
            self.position
        } else {
            self.attitude
        }
    }

    /// Whether channel i (0-5) is fresh.
    pub fn channel(&self, i: usize) -> bool {
        self.group(i / 3)
    }

    /// As a bit mask (bit 0 position, bit 1 attitude): the C ABI's and the FMU state's form.
    pub fn bits(&self) -> u32 {
        u32::from(self.position) | (u32::from(self.attitude) << 1)
    }

    /// From a bit mask (bits above 1 ignored).
    pub fn from_bits(b: u32) -> Self {
        Self { position: b & 1 != 0, attitude: b & 2 != 0 }
    }
}

impl Default for Freshness {
    fn default() -> Self {
        Self::ALL
    }
}

/// What is held over a sample interval: y_k, its kinematics, B(y_k) sat(u_k), and
/// F(y_k, x2_hat) at the corrected estimate (already computed by the law).
#[derive(Debug, Clone, Copy)]
pub struct HeldInputs<'a> {
    /// The controller's nominal model.
    pub model: &'a Airship,
    /// Kinematics of y_k.
    pub kin: &'a Kinematics,
    /// y_k.
    pub y: &'a Vector6,
    /// B(y_k) sat(u_k).
    pub b_usat: Vector6,
    /// F(y_k, x2_hat) at the corrected estimate.
    pub drift: Vector6,
    /// Which groups of y_k are new measurements (an integrating observer corrects only those).
    pub fresh: Freshness,
}

/// The two operations of an observer in a sampled controller.
pub trait SampledObserver {
    /// The a-posteriori estimate at y from the a-priori one, predicted over `interval` \[s\]
    /// (0 before the first prediction).
    fn correct(&self, prior: &Estimate, y: &Vector6, interval: f64) -> Estimate;
    /// The a-priori estimate at the end of an interval h, from the corrected one, with `held`
    /// constant; `substeps` is the number of RK4 substeps an integrating observer takes.
    fn predict(&self, post: &Estimate, held: &HeldInputs<'_>, h: f64, substeps: u32) -> Estimate;
    /// Advice when sampling at h degrades this observer, else None.
    fn sampling_advice(&self, h: f64) -> Option<SamplingAdvice>;
}

/// A sample time that degrades the observer: what the CLI, the FMU and the page tell the user.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SamplingAdvice {
    /// Which observer.
    pub observer: ObserverKind,
    /// The sample time \[s\].
    pub sample_time: f64,
    /// The longest sample time the observer is meant for \[s\].
    pub max_sample_time: f64,
    /// The ESO bandwidth h l [rad/s] (observer = eso), or the largest omega_o (discrete).
    pub bandwidth: f64,
}

impl fmt::Display for SamplingAdvice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.observer {
            ObserverKind::Eso => write!(
                f,
                "sample time {} s is too long for the paper's ESO gains: h*l*T = {} > {}, so the sampled \
                 observer is biased and the loop may lose control. These gains need a sample time <= {} s \
                 (h*l = {} rad/s): sample faster, lower h or l, or use observer = discrete",
                self.sample_time,
                self.bandwidth * self.sample_time,
                MAX_SAMPLED_BANDWIDTH_STEP,
                self.max_sample_time,
                self.bandwidth
            ),
            ObserverKind::Discrete => write!(
                f,
                "sample time {} s is longer than {} s, the slowest the discrete observer and the laws are \
                 meant for: the airship's roll mode is not held between samples and the loop may diverge; \
                 sample faster",
                self.sample_time, self.max_sample_time
            ),
        }
    }
}
