//! Scenarios as JSON: the keys and defaults of the TOML scenario file (the serde form of
//! [`Scenario`]), and deep patches (`{"controller": {"k2": 1.1}}`) applied to a scenario. Every
//! result goes through core's validation, so a bad value is reported as core words it.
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
        return Err(format!(
            "patch: expected an object of scenario keys, got {patch}"
        ));
    }
    let mut merged = scenario_to_value(scenario);
    merge(&mut merged, patch);
    let next: Scenario = serde_json::from_value(merged).map_err(|e| format!("scenario: {e}"))?;
    next.validate().map_err(|e| e.to_string())?;
    Ok(next)
}

fn merge(into: &mut Value, patch: Value) {
    match (into, patch) {
        // A tagged object of another kind (e.g. disturbance "paper" -> "none") has other keys:
        // it replaces the old one instead of inheriting its fields.
        (Value::Object(a), Value::Object(b))
            if b.get("kind").is_some_and(|k| a.get("kind") != Some(k)) =>
        {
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
        let p = patched(
            &s,
            r#"{"duration": 60, "controller": {"k2": 1.1}, "disturbance": {"scale": 2}}"#,
        )
        .unwrap();
        assert_eq!(p.duration, 60.0);
        assert_eq!(p.controller.k2, 1.1);
        assert_eq!(
            p.controller.k1, s.controller.k1,
            "untouched keys keep their values"
        );
        assert_eq!(
            p.disturbance,
            strato_core::Disturbance::Paper {
                scale: 2.0,
                frequency_scale: 1.0
            }
        );
        assert_eq!(s, Scenario::default(), "the input is not modified");
    }

    #[test]
    fn bad_values_carry_cores_message() {
        let e = patched(&Scenario::default(), r#"{"controller": {"k2": 2.5}}"#).unwrap_err();
        let mut bad = Scenario::default();
        bad.controller.k2 = 2.5;
        assert_eq!(
            e,
            bad.validate().unwrap_err().to_string(),
            "exactly core's words"
        );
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
        assert_eq!(
            p.disturbance,
            strato_core::Disturbance::Paper {
                scale: 0.5,
                frequency_scale: 1.0
            }
        );
    }

    #[test]
    fn unknown_keys_and_malformed_json_are_refused() {
        let e = scenario_from_json(r#"{"controler": {}}"#).unwrap_err();
        assert!(e.contains("unknown field `controler`"), "{e}");
        assert!(scenario_from_json("{")
            .unwrap_err()
            .starts_with("scenario:"));
        assert!(patched(&Scenario::default(), "[1]")
            .unwrap_err()
            .contains("expected an object"));
    }
}
