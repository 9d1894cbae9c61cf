//! Performance metrics of docs/scenario.md ("Metrics"; paper Table 2): left Riemann sums over the
//! samples t_k of IAE, ITAE (t from the scenario start) and ISE of sat(u), plus the final error,
//! the time after which |zeta_e| stays below 1 m and 0.1 m, peak |sat(u)| per channel and the
//! total variation of sat(u) per second, and the RMS of |zeta_e| and |gamma_e| over the samples
//! from a start time on (the second half of a run: with noise, the final error is one noisy
//! sample).
use crate::Vector6;
use serde::{Deserialize, Serialize};

/// The metrics of one run. JSON keys are those of `strato simulate --json`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// IAE of the position error [m s].
    pub iae_pos: f64,
    /// IAE of the attitude error [rad s].
    pub iae_att: f64,
    /// ITAE of the position error [m s^2].
    pub itae_pos: f64,
    /// ITAE of the attitude error [rad s^2].
    pub itae_att: f64,
    /// ISE of the applied force [N^2 s].
    pub ise_force: f64,
    /// ISE of the applied torque [N^2 m^2 s].
    pub ise_torque: f64,
    /// e1 at the end of the run (position \[m\], attitude \[rad\]).
    pub final_error: [f64; 6],
    /// Time after which |zeta_e| < 1 m for good \[s\]; `None` if it never settles.
    pub settle_1m: Option<f64>,
    /// Time after which |zeta_e| < 0.1 m for good \[s\].
    pub settle_0p1m: Option<f64>,
    /// Peak |sat(u)| per channel [N, N m].
    pub peak_u: [f64; 6],
    /// Total variation of sat(u) per second, per channel [N/s, N m/s].
    pub tv_u: [f64; 6],
    /// RMS of |zeta_e| over the samples with t >= the accumulator's RMS start (the second half
    /// of a scenario) \[m\]; 0 when none.
    #[serde(default)]
    pub rms_pos: f64,
    /// RMS of |gamma_e| (yaw wrapped) over the same samples \[rad\].
    #[serde(default)]
    pub rms_att: f64,
}

impl Metrics {
    /// |zeta_e| at the end of the run \[m\].
    pub fn final_position_error(&self) -> f64 {
        let e = &self.final_error;
        libm::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
    }
    /// |gamma_e| at the end of the run \[rad\].
    pub fn final_attitude_error(&self) -> f64 {
        let e = &self.final_error;
        libm::sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5])
    }
}

/// Accumulates [`Metrics`] sample by sample in constant memory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MetricsAccumulator {
    dt: f64,
    iae: [f64; 2],
    itae: [f64; 2],
    ise: [f64; 2],
    peak: [f64; 6],
    tv: [f64; 6],
    prev_u: Option<[f64; 6]>,
    /// Time of the first sample after the last one with |zeta_e| >= threshold.
    settle: [Option<f64>; 2],
    samples: u64,
    /// Sum of the intervals, kept once an interval other than dt was recorded.
    span: Option<f64>,
    /// Samples at t >= this count in the RMS errors [s].
    #[serde(default)]
    rms_from: f64,
    /// Sums of dt |zeta_e|^2 and dt |gamma_e|^2 from `rms_from` on.
    #[serde(default)]
    square: [f64; 2],
    /// Sum of the intervals from `rms_from` on.
    #[serde(default)]
    rms_span: f64,
}

const THRESHOLDS: [f64; 2] = [1.0, 0.1];

impl MetricsAccumulator {
    /// An empty accumulator for sample interval dt.
    pub fn new(dt: f64) -> Self {
        Self {
            dt,
            iae: [0.0; 2],
            itae: [0.0; 2],
            ise: [0.0; 2],
            peak: [0.0; 6],
            tv: [0.0; 6],
            prev_u: None,
            settle: [Some(0.0); 2],
            samples: 0,
            span: None,
            rms_from: 0.0,
            square: [0.0; 2],
            rms_span: 0.0,
        }
    }

    /// The same accumulator with its RMS errors taken over t >= `t0` (0: the whole run).
    pub fn with_rms_from(mut self, t0: f64) -> Self {
        self.rms_from = t0;
        self
    }

    fn note_position_error(&mut self, t: f64, e: &Vector6) {
        let pos = libm::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
        for (slot, thr) in self.settle.iter_mut().zip(THRESHOLDS) {
            if !(pos < thr) {
                *slot = None;
            } else if slot.is_none() {
                *slot = Some(t);
            }
        }
    }

    /// Adds sample k at t_k with error e1(t_k) and applied input sat(u_k), held for dt.
    pub fn record(&mut self, t: f64, e: &Vector6, u: &Vector6) {
        self.record_over(t, self.dt, e, u)
    }

    /// Adds a sample held for `dt` (a variable sample time; the sums weight each sample by its
    /// own interval).
    pub fn record_over(&mut self, t: f64, dt: f64, e: &Vector6, u: &Vector6) {
        if self.span.is_some() || dt != self.dt {
            self.span = Some(self.span.unwrap_or(self.samples as f64 * self.dt) + dt);
        }
        let pos = e[0].abs() + e[1].abs() + e[2].abs();
        let att = e[3].abs() + e[4].abs() + e[5].abs();
        self.iae[0] += dt * pos;
        self.iae[1] += dt * att;
        self.itae[0] += dt * t * pos;
        self.itae[1] += dt * t * att;
        self.ise[0] += dt * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        self.ise[1] += dt * (u[3] * u[3] + u[4] * u[4] + u[5] * u[5]);
        for i in 0..6 {
            self.peak[i] = self.peak[i].max(u[i].abs());
            if let Some(p) = self.prev_u {
                self.tv[i] += (u[i] - p[i]).abs();
            }
        }
        self.prev_u = Some([u[0], u[1], u[2], u[3], u[4], u[5]]);
        if t >= self.rms_from {
            self.square[0] += dt * (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
            self.square[1] += dt * (e[3] * e[3] + e[4] * e[4] + e[5] * e[5]);
            self.rms_span += dt;
        }
        self.note_position_error(t, e);
        self.samples += 1;
    }

    /// Number of samples recorded.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// The metrics with the final error e1 at t_end (the state after the last step), which also
    /// counts for the settling times.
    pub fn finish(&self, t_end: f64, e_final: &Vector6) -> Metrics {
        let mut acc = *self;
        acc.note_position_error(t_end, e_final);
        let span = self.span.unwrap_or(self.samples as f64 * self.dt);
        let tv = if span > 0.0 { self.tv.map(|v| v / span) } else { [0.0; 6] };
        Metrics {
            iae_pos: self.iae[0],
            iae_att: self.iae[1],
            itae_pos: self.itae[0],
            itae_att: self.itae[1],
            ise_force: self.ise[0],
            ise_torque: self.ise[1],
            final_error: [e_final[0], e_final[1], e_final[2], e_final[3], e_final[4], e_final[5]],
            settle_1m: acc.settle[0],
            settle_0p1m: acc.settle[1],
            peak_u: self.peak,
            tv_u: tv,
            rms_pos: self.rms(0),
            rms_att: self.rms(1),
        }
    }

    fn rms(&self, group: usize) -> f64 {
        if self.rms_span > 0.0 {
            libm::sqrt(self.square[group] / self.rms_span)
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn riemann_sums_of_a_constant() {
        // Constant |e| = 1 per position axis over 10 samples of 0.1 s: IAE = 3, ITAE = 3 sum(t_k).
        let mut m = MetricsAccumulator::new(0.1);
        let e = Vector6::new(1.0, -1.0, 1.0, 0.0, 0.0, 0.0);
        let u = Vector6::new(2.0, 0.0, 0.0, 0.0, 0.0, -3.0);
        for k in 0..10 {
            m.record(k as f64 * 0.1, &e, &u);
        }
        let r = m.finish(1.0, &Vector6::zeros());
        assert!((r.iae_pos - 3.0).abs() < 1e-12);
        assert!((r.itae_pos - 3.0 * 0.1 * 4.5).abs() < 1e-12);
        assert!((r.ise_force - 4.0).abs() < 1e-12 && (r.ise_torque - 9.0).abs() < 1e-12);
        assert_eq!(r.peak_u, [2.0, 0.0, 0.0, 0.0, 0.0, 3.0]);
        assert_eq!(r.tv_u, [0.0; 6]);
        // |zeta_e| = sqrt 3 until the end: it settles only at the final state.
        assert_eq!(r.settle_1m, Some(1.0));
        assert!((r.rms_pos - libm::sqrt(3.0)).abs() < 1e-12 && r.rms_att == 0.0);
    }

    #[test]
    fn rms_counts_the_samples_from_its_start() {
        // |zeta_e| = 4 for t < 1 s and 1 after: over t >= 1 the RMS is 1 exactly; over the whole
        // run the mean square is (4^2 + 1^2) / 2.
        let run = |from: f64| {
            let mut m = MetricsAccumulator::new(0.5).with_rms_from(from);
            for k in 0..4 {
                let e = if k < 2 { 4.0 } else { 1.0 };
                m.record(k as f64 * 0.5, &Vector6::new(0.0, e, 0.0, 0.0, 0.0, 2.0 * e), &Vector6::zeros());
            }
            m.finish(2.0, &Vector6::zeros())
        };
        assert_eq!((run(1.0).rms_pos, run(1.0).rms_att), (1.0, 2.0));
        assert!((run(0.0).rms_pos - libm::sqrt(8.5)).abs() < 1e-12);
        assert_eq!(run(5.0).rms_pos, 0.0, "no sample in range");
    }

    #[test]
    fn settling_time_is_the_last_entry() {
        let mut m = MetricsAccumulator::new(1.0);
        for (k, e) in [5.0, 0.5, 2.0, 0.5, 0.05, 0.05].iter().enumerate() {
            m.record(k as f64, &Vector6::new(*e, 0.0, 0.0, 0.0, 0.0, 0.0), &Vector6::zeros());
        }
        let r = m.finish(6.0, &Vector6::new(0.01, 0.0, 0.0, 0.0, 0.0, 0.0));
        assert_eq!(r.settle_1m, Some(3.0));
        assert_eq!(r.settle_0p1m, Some(4.0));
        let r = m.finish(6.0, &Vector6::new(3.0, 0.0, 0.0, 0.0, 0.0, 0.0));
        assert_eq!(r.settle_1m, None);
    }
}
