//! Core's [`ObserverReport`] (the discrete observer's effective gains at a sample time and the
//! poles of each channel's error system, docs/control.md "Declared measurement noise") as the
//! JSON object JavaScript reads: the shape of the `"observer"` field of `strato simulate --json`,
//! so that one reader serves both. Nothing is computed here but core's own `Pole::rate`.
use serde::Serialize;
use strato_core::ObserverReport;

#[derive(Serialize)]
struct Report {
    sample_time: f64,
    channels: Vec<Channel>,
}

#[derive(Serialize)]
struct Channel {
    axis: &'static str,
    declared_noise: bool,
    l1: f64,
    l2: f64,
    l3: f64,
    /// The three discrete poles [re, im].
    poles: [[f64; 2]; 3],
    /// -ln|z| / T [rad/s]: the continuous-time bandwidth each pole is equivalent to (what
    /// omega_o means for the triple pole); null for a deadbeat pole.
    rates: [f64; 3],
    /// Ramp disturbance model only (declared channels): L4 and the fourth pole [re, im].
    #[serde(skip_serializing_if = "Option::is_none")]
    l4: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    fourth_pole: Option<[f64; 2]>,
}

/// `{sample_time, channels: [{axis, declared_noise, l1, l2, l3, poles: [[re, im] x 3], rates:
/// [3]}] x 6}`, channels in the order x, y, z, phi, theta, psi.
pub fn to_json(r: &ObserverReport) -> String {
    let t = r.sample_time;
    let channels = (0..6)
        .map(|i| Channel {
            axis: strato_core::AXES[i],
            declared_noise: r.declared[i],
            l1: r.gains.l1[i],
            l2: r.gains.l2[i],
            l3: r.gains.l3[i],
            poles: r.poles[i].map(|p| [p.re, p.im]),
            rates: r.poles[i].map(|p| p.rate(t)),
            l4: r.fourth_pole[i].map(|_| r.gains.l4[i]),
            fourth_pole: r.fourth_pole[i].map(|p| [p.re, p.im]),
        })
        .collect();
    // Numbers, strings and booleans only; a deadbeat pole's infinite rate becomes JSON null.
    serde_json::to_string(&Report { sample_time: t, channels }).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use strato_core::{ControllerConfig, TrackingController};

    #[test]
    fn the_json_is_cores_report_field_by_field() {
        let c = ControllerConfig { measurement_noise: [0.4, 0.4, 0.4, 0.0, 0.0, 0.0], ..Default::default() };
        let r = TrackingController::new(&c).unwrap().observer_report(0.01);
        let v: serde_json::Value = serde_json::from_str(&to_json(&r)).unwrap();
        assert_eq!(v["sample_time"], 0.01);
        for (i, ch) in v["channels"].as_array().unwrap().iter().enumerate() {
            assert_eq!(ch["axis"], strato_core::AXES[i]);
            assert_eq!(ch["declared_noise"], i < 3);
            assert_eq!(
                (&ch["l1"], &ch["l2"], &ch["l3"]),
                (&r.gains.l1[i].into(), &r.gains.l2[i].into(), &r.gains.l3[i].into())
            );
            for j in 0..3 {
                let p = r.poles[i][j];
                assert_eq!(ch["poles"][j], serde_json::json!([p.re, p.im]));
                assert_eq!(ch["rates"][j], p.rate(0.01));
            }
        }
        // Undeclared attitude: the triple pole at exp(-omega_o T), rate omega_o = 20 rad/s
        // (a triple root: the cubic formula's error is about eps^(1/3), hence the tolerance).
        let rate = v["channels"][3]["rates"][0].as_f64().unwrap();
        assert!((rate - 20.0).abs() < 0.02, "{rate}");
    }
}
