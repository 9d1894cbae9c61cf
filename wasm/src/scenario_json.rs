//! Scenarios as JSON: the keys and defaults of the TOML scenario file (the serde form of
//! [`Scenario`]), and deep patches (`{"controller": {"k2": 1.1}}`) applied to a scenario. Every
//! result goes through core's serde and core's validation, so a bad value is reported as core
//! words it; a value core's serde refuses (a wrong type, an unknown name) is reported with the
//! key it sits at, e.g. `invalid controller.observer = "x": unknown variant ...`, since serde's
//! own message does not say where.
use serde_json::Value;
use strato_core::Scenario;

/// Parses a scenario; missing keys take the paper's defaults, unknown keys are refused.
pub fn scenario_from_json(text: &str) -> Result<Scenario, String> {
    // The paper's scenario patched: the same result as deserializing with serde defaults, and
    // one deserializer fewer in the wasm (every path goes text -> Value -> Scenario).
    patched(&Scenario::default(), text).map_err(|e| e.replacen("patch:", "scenario:", 1))
}

/// The scenario as a JSON value (the same keys as the TOML file).
pub fn scenario_to_value(scenario: &Scenario) -> Value {
    // A scenario is plain numbers, strings and arrays: serialization cannot fail.
    serde_json::to_value(scenario).unwrap_or(Value::Null)
}

/// The scenario with `patch` merged in: objects merge key by key, anything else replaces.
/// Validated by core; the input is never modified.
pub fn patched(scenario: &Scenario, patch: &str) -> Result<Scenario, String> {
    let patch: Value = serde_json::from_str(patch).map_err(|e| format!("patch: {e}"))?;
    if !patch.is_object() {
        return Err(format!("patch: expected an object of scenario keys, got {patch}"));
    }
    let base = scenario_to_value(scenario);
    let mut merged = base.clone();
    merge(&mut merged, patch.clone());
    let next: Scenario = match serde_json::from_value(merged) {
        Ok(next) => next,
        Err(e) => return Err(located(&base, &patch).unwrap_or_else(|| format!("scenario: {e}"))),
    };
    next.validate().map_err(|e| e.to_string())?;
    Ok(next)
}

/// The first leaf of `patch` that core's serde refuses on its own, as
/// `invalid <key path> = <value>: <serde's message>`; None if no single leaf is refused.
fn located(base: &Value, patch: &Value) -> Option<String> {
    let mut leaves = Vec::new();
    leaves_of(patch, base, &mut Vec::new(), &mut leaves);
    leaves.into_iter().find_map(|(path, leaf)| {
        let mut one = Value::Object(Default::default());
        let mut slot = &mut one;
        for key in &path {
            slot = slot.as_object_mut()?.entry(key.clone()).or_insert(Value::Object(Default::default()));
        }
        *slot = leaf.clone();
        let mut merged = base.clone();
        merge(&mut merged, one);
        serde_json::from_value::<Scenario>(merged).err().map(|e| format!("invalid {} = {leaf}: {e}", path.join(".")))
    })
}

/// The leaves of a patch with their key paths: objects that merge into an object of the base
/// are descended into; anything else (numbers, arrays, new keys, a tagged object of another
/// kind) is one leaf, as [`merge`] treats it.
fn leaves_of<'a>(patch: &'a Value, base: &Value, path: &mut Vec<String>, out: &mut Vec<(Vec<String>, &'a Value)>) {
    match (patch, base) {
        (Value::Object(p), Value::Object(b)) if !p.get("kind").is_some_and(|k| b.get("kind") != Some(k)) => {
            for (k, v) in p {
                path.push(k.clone());
                leaves_of(v, b.get(k).unwrap_or(&Value::Null), path, out);
                path.pop();
            }
        }
        _ => out.push((path.clone(), patch)),
    }
}

fn merge(into: &mut Value, patch: Value) {
    match (into, patch) {
        // A tagged object of another kind (e.g. disturbance "paper" -> "none") has other keys:
        // it replaces the old one instead of inheriting its fields.
        (Value::Object(a), Value::Object(b)) if b.get("kind").is_some_and(|k| a.get("kind") != Some(k)) => {
            *a = b;
        }
        (Value::Object(a), Value::Object(b)) => {
            for (k, v) in b {
                match a.get_mut(&k) {
                    Some(slot) => merge(slot, v),
                    None => {
                        a.insert(k, v);
                    }
                }
            }
        }
        (slot, v) => *slot = v,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_object_is_the_paper_scenario() {
        // Defaults must be exactly core's, or the page would not reproduce the CLI.
        assert_eq!(scenario_from_json("{}").unwrap(), Scenario::default());
    }

    #[test]
    fn json_round_trips_exactly() {
        let s = Scenario::default();
        let text = scenario_to_value(&s).to_string();
        assert_eq!(scenario_from_json(&text).unwrap(), s);
    }

    #[test]
    fn patch_merges_nested_keys_only() {
        let s = Scenario::default();
        let p = patched(&s, r#"{"duration": 60, "controller": {"k2": 1.1}, "disturbance": {"scale": 2}}"#).unwrap();
        assert_eq!(p.duration, 60.0);
        assert_eq!(p.controller.k2, 1.1);
        assert_eq!(p.controller.k1, s.controller.k1, "untouched keys keep their values");
        assert_eq!(p.disturbance, strato_core::Disturbance::Paper { scale: 2.0, frequency_scale: 1.0 });
        assert_eq!(s, Scenario::default(), "the input is not modified");
    }

    #[test]
    fn bad_values_carry_cores_message() {
        let e = patched(&Scenario::default(), r#"{"controller": {"k2": 2.5}}"#).unwrap_err();
        let mut bad = Scenario::default();
        bad.controller.k2 = 2.5;
        assert_eq!(e, bad.validate().unwrap_err().to_string(), "exactly core's words");
        assert!(e.contains("k2 = 2.5: allowed 1 < k2 < 2"), "{e}");
        let e = scenario_from_json(r#"{"dt": 0}"#).unwrap_err();
        assert!(e.contains("dt") && e.contains("0 < dt <= 1 s"), "{e}");
    }

    #[test]
    fn a_patch_of_another_kind_replaces_the_tagged_object() {
        let p = patched(&Scenario::default(), r#"{"disturbance": {"kind": "none"}}"#).unwrap();
        assert_eq!(p.disturbance, strato_core::Disturbance::None);
        let json = r#"{"disturbance": {"kind": "paper", "scale": 0.5}}"#;
        let p = patched(&p, json).unwrap();
        assert_eq!(p.disturbance, strato_core::Disturbance::Paper { scale: 0.5, frequency_scale: 1.0 });
    }

    #[test]
    fn observer_omega_o_and_plant_max_step_are_cores_keys() {
        let p =
            scenario_from_json(r#"{"plant_max_step": 0.01, "controller": {"observer": "eso", "omega_o": 5}}"#).unwrap();
        assert_eq!(p.plant_max_step, 0.01);
        assert_eq!(p.controller.observer, strato_core::ObserverKind::Eso);
        assert_eq!(p.controller.omega_o, [5.0; 6], "one number sets all six");
        let p = patched(&p, r#"{"controller": {"observer": "discrete", "omega_o": [1, 2, 3, 4, 5, 6]}}"#).unwrap();
        assert_eq!(p.controller.observer, strato_core::ObserverKind::Discrete);
        assert_eq!(p.controller.omega_o, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        // The same text through core's own serde gives the same scenario.
        let direct: Scenario =
            serde_json::from_str(r#"{"controller": {"observer": "discrete", "omega_o": [1, 2, 3, 4, 5, 6]}}"#).unwrap();
        assert_eq!(direct.controller, p.controller);
    }

    #[test]
    fn bad_observer_and_omega_o_are_refused_naming_the_key() {
        // Values serde accepts and core's validation refuses: core's ConfigError, exactly.
        for (json, w) in [(r#"0"#, 0.0), (r#"-1"#, -1.0), (r#"[20, 20, 20, 20, 20, -1]"#, -1.0)] {
            let e = scenario_from_json(&format!(r#"{{"controller": {{"omega_o": {json}}}}}"#)).unwrap_err();
            let mut bad = Scenario::default();
            bad.controller.omega_o =
                serde_json::from_str::<Vec<f64>>(json).map(|v| [v[0], v[1], v[2], v[3], v[4], v[5]]).unwrap_or([w; 6]);
            assert_eq!(e, bad.validate().unwrap_err().to_string());
            assert!(e.starts_with("invalid controller.omega_o[") && e.contains("omega_o > 0"), "{e}");
        }
        let e = scenario_from_json(r#"{"plant_max_step": -1}"#).unwrap_err();
        assert!(e.contains("plant_max_step = -1: allowed plant_max_step >= 0"), "{e}");
        // Values core's serde refuses: its message, at the key.
        let e = scenario_from_json(r#"{"controller": {"observer": "x"}}"#).unwrap_err();
        assert_eq!(e, "invalid controller.observer = \"x\": unknown variant `x`, expected `eso` or `discrete`");
        for bad in ["[1, 2, 3]", "null", "\"fast\""] {
            let e = patched(&Scenario::default(), &format!(r#"{{"controller": {{"omega_o": {bad}}}}}"#)).unwrap_err();
            assert!(
                e.starts_with("invalid controller.omega_o = ")
                    && e.ends_with("expected a number or an array of six numbers"),
                "{e}"
            );
        }
        let e = scenario_from_json(r#"{"controller": {"k1": 1.3, "law": "pid"}}"#).unwrap_err();
        assert!(e.starts_with("invalid controller.law = \"pid\": unknown variant `pid`"), "{e}");
    }

    #[test]
    fn sensors_and_declared_noise_are_cores_keys() {
        let json = r#"{"measurement": "sampled", "dt": 0.01,
            "sensors": {"position": "sbas", "attitude": "ahrs", "position_rate": 10, "outages": [[120, 130]]},
            "controller": {"measurement_noise": [0.4, 0.4, 0.4, 0.0035, 0.0035, 0.017], "disturbance_rate": 0.05}}"#;
        let p = scenario_from_json(json).unwrap();
        let direct: Scenario = serde_json::from_str(json).unwrap();
        assert_eq!(p, direct, "the same scenario as core's serde reads");
        assert_eq!(p.sensors.std(), [0.4, 0.4, 0.4, 0.0035, 0.0035, 0.017]);
        assert_eq!(p.sensors.outages.as_slice(), &[[120.0, 130.0]]);
        assert_eq!(p.controller.disturbance_rate, [0.05; 6], "one number sets all six");
        assert_eq!(scenario_from_json(&scenario_to_value(&p).to_string()).unwrap(), p, "round trip");
        // The page turns a sensor class off with null (a patch cannot delete a key).
        let off = patched(&p, r#"{"sensors": {"position": null, "attitude": null}}"#).unwrap();
        assert!(!off.sensors.has_noise());
        assert_eq!(off.sensors.position_rate, 10.0, "other sensor keys stay");
    }

    #[test]
    fn bad_sensor_keys_are_refused_in_cores_words() {
        let e = scenario_from_json(r#"{"sensors": {"positon": "gps"}}"#).unwrap_err();
        assert!(e.starts_with("invalid sensors.positon = \"gps\": unknown field `positon`, expected one of"), "{e}");
        let e = scenario_from_json(r#"{"sensors": {"position": "glonass"}}"#).unwrap_err();
        assert_eq!(
            e,
            "invalid sensors.position = \"glonass\": unknown variant `glonass`, expected one of `rtk`, `sbas`, `gps`"
        );
        // Values core's validation refuses: exactly core's message.
        for (json, field) in [
            (r#"{"measurement": "sampled", "dt": 0.01, "sensors": {"position_rate": 30}}"#, "position_rate"),
            (r#"{"sensors": {"attitude_std": [0, -1, 0]}}"#, "attitude_std"),
            (r#"{"measurement": "sampled", "sensors": {"outages": [[2, 1]]}}"#, "outages"),
        ] {
            let e = scenario_from_json(json).unwrap_err();
            let core = serde_json::from_str::<Scenario>(json).unwrap().validate().unwrap_err();
            assert_eq!(e, core.to_string());
            assert!(e.starts_with(&format!("invalid sensors.{field}")), "{e}");
        }
        let e = scenario_from_json(r#"{"controller": {"measurement_noise": [0, 0, 0, 0, 0, -0.1]}}"#).unwrap_err();
        assert_eq!(e, "invalid controller.measurement_noise[6] = -0.1: allowed >= 0 and finite");
    }

    #[test]
    fn unknown_keys_and_malformed_json_are_refused() {
        let e = scenario_from_json(r#"{"controler": {}}"#).unwrap_err();
        assert!(e.contains("unknown field `controler`"), "{e}");
        let e = scenario_from_json(r#"{"controller": {"omega": 1}}"#).unwrap_err();
        assert!(e.starts_with("invalid controller.omega = 1: unknown field `omega`"), "{e}");
        assert!(scenario_from_json("{").unwrap_err().starts_with("scenario:"));
        assert!(patched(&Scenario::default(), "[1]").unwrap_err().contains("expected an object"));
    }
}
