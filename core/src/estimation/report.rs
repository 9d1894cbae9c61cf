//! The discrete observer's report ([`ObserverReport`]; docs/control.md, "Declared measurement
//! noise" and "Ramp disturbance model") in the one shape every boundary prints: per channel the
//! gains L1..L3, whether they are the Kalman gains of a declared noise, the three discrete poles
//! [re, im] and their equivalent rates -ln|z| / T [rad/s], and on ramp-model channels L4 and the
//! fourth pole. `strato simulate --json`'s "observer" and wasm's `observerReport` serialize it,
//! so one reader serves both.
use crate::estimation::discrete_observer::ObserverReport;
use serde::Serialize;

/// One channel of [`ReportSummary`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ChannelReport {
    /// x, y, z, phi, theta or psi.
    pub axis: &'static str,
    /// True where the gains are the Kalman gains of a declared noise.
    pub declared_noise: bool,
    /// L1.
    pub l1: f64,
    /// L2 \[1/s\].
    pub l2: f64,
    /// L3 \[1/s^2\].
    pub l3: f64,
    /// The three discrete poles [re, im].
    pub poles: [[f64; 2]; 3],
    /// -ln|z| / T [rad/s] per pole (infinite, printed null, for a deadbeat pole).
    pub rates: [f64; 3],
    /// L4 \[1/s^3\], ramp-model channels only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub l4: Option<f64>,
    /// The fourth pole [re, im], ramp-model channels only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fourth_pole: Option<[f64; 2]>,
}

/// `{sample_time, channels: [ChannelReport; 6]}`, channels in the order x .. psi.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReportSummary {
    /// The sample time T \[s\].
    pub sample_time: f64,
    /// Per channel.
    pub channels: [ChannelReport; 6],
}

impl ObserverReport {
    /// The report in the boundaries' shape.
    pub fn summary(&self) -> ReportSummary {
        let t = self.sample_time;
        let channels = core::array::from_fn(|i| ChannelReport {
            axis: crate::AXES[i],
            declared_noise: self.declared[i],
            l1: self.gains.l1[i],
            l2: self.gains.l2[i],
            l3: self.gains.l3[i],
            poles: self.poles[i].map(|p| [p.re, p.im]),
            rates: self.poles[i].map(|p| p.rate(t)),
            l4: self.fourth_pole[i].map(|_| self.gains.l4[i]),
            fourth_pole: self.fourth_pole[i].map(|p| [p.re, p.im]),
        });
        ReportSummary { sample_time: t, channels }
    }
}
