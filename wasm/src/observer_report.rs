//! Core's [`ObserverReport`] (the discrete observer's effective gains at a sample time and the
//! poles of each channel's error system, docs/control.md "Declared measurement noise") as the
//! JSON object JavaScript reads: the shape of the `"observer"` field of `strato simulate --json`,
//! so that one reader serves both: core's [`ObserverReport::summary`], serialized.
use strato_core::ObserverReport;

/// `{sample_time, channels: [{axis, declared_noise, l1, l2, l3, poles: [[re, im] x 3], rates:
/// [3] (, l4, fourth_pole on ramp-model channels)}] x 6}`, channels in the order x, y, z, phi,
/// theta, psi: core's [`ObserverReport::summary`].
pub fn to_json(r: &ObserverReport) -> String {
    // Numbers, strings and booleans only; a deadbeat pole's infinite rate becomes JSON null.
    serde_json::to_string(&r.summary()).unwrap_or_default()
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
