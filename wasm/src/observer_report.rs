//! Core's [`ObserverReport`] (the discrete observer's effective gains at a sample time and the
//! poles of each channel's error system, docs/control.md "Declared measurement noise") as the
//! JSON object JavaScript reads. Nothing is computed here but core's own `Pole::rate`.
use serde::Serialize;
use strato_core::ObserverReport;

#[derive(Serialize)]
struct Report {
    sample_time: f64,
    declared: [bool; 6],
    gains: Gains,
    poles: [[Pole; 3]; 6],
}

#[derive(Serialize)]
struct Gains {
    l1: [f64; 6],
    l2: [f64; 6],
    l3: [f64; 6],
}

#[derive(Serialize)]
struct Pole {
    re: f64,
    im: f64,
    /// -ln|z| / T [rad/s]: the continuous-time bandwidth the pole is equivalent to (what
    /// omega_o means for the triple pole), infinite for a deadbeat pole.
    rate: f64,
}

/// `{sample_time, declared: [6 bool], gains: {l1, l2, l3: [6]}, poles: [6][3] {re, im, rate}}`.
pub fn to_json(r: &ObserverReport) -> String {
    let t = r.sample_time;
    let six = |v: &strato_core::Vector6| [v[0], v[1], v[2], v[3], v[4], v[5]];
    let report = Report {
        sample_time: t,
        declared: r.declared,
        gains: Gains { l1: six(&r.gains.l1), l2: six(&r.gains.l2), l3: six(&r.gains.l3) },
        poles: r.poles.map(|ch| ch.map(|p| Pole { re: p.re, im: p.im, rate: p.rate(t) })),
    };
    // Numbers and booleans only; a deadbeat pole's infinite rate becomes JSON null.
    serde_json::to_string(&report).unwrap_or_default()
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
        assert_eq!(v["declared"], serde_json::json!([true, true, true, false, false, false]));
        for i in 0..6 {
            assert_eq!(v["gains"]["l1"][i], r.gains.l1[i]);
            assert_eq!(v["gains"]["l2"][i], r.gains.l2[i]);
            assert_eq!(v["gains"]["l3"][i], r.gains.l3[i]);
            for j in 0..3 {
                let p = r.poles[i][j];
                assert_eq!(v["poles"][i][j]["re"], p.re);
                assert_eq!(v["poles"][i][j]["im"], p.im);
                assert_eq!(v["poles"][i][j]["rate"], p.rate(0.01));
            }
        }
        // Undeclared attitude: the triple pole at exp(-omega_o T), rate omega_o = 20 rad/s.
        let rate = v["poles"][3][0]["rate"].as_f64().unwrap();
        // (a triple root: the cubic formula's error is about eps^(1/3), hence the tolerance)
        assert!((rate - 20.0).abs() < 0.02, "{rate}");
    }
}
