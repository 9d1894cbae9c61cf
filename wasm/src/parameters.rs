//! Every controller setting, model parameter and wind key as core's parameter tables define them
//! (`strato_core::schema::CONTROLLER`, `CONTROLLER_INITIAL`, `MODEL`, `WIND` and the mean wind's
//! `WIND_DERIVED` speed and direction): found by key, read and set on a scenario, and listed for
//! JavaScript with their units, meaning, allowed range and codes.
//! Nothing about a parameter is written here; a refused value is refused by core's table and
//! core's validation, in core's words.
use serde::Serialize;
use strato_core::schema::{self, Kind, Parameter, Variability};
use strato_core::{ConfigError, ControllerConfig, ModelParams, Scenario, WindConfig};

/// One value given for a channel: a number, or the name of a code (`"bsmc"`, `"discrete"`).
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A number (a code as its number).
    Number(f64),
    /// A name, looked up in the parameter's code table.
    Name(String),
}

/// An entry of core's tables, with the scenario section its values live in.
#[derive(Debug, Clone, Copy)]
pub enum Entry {
    /// A controller setting: `scenario.controller`.
    Controller(&'static Parameter<ControllerConfig>),
    /// A model parameter: `scenario.model` (the controller's nominal model, and the plant's
    /// before mismatch).
    Model(&'static Parameter<ModelParams>),
    /// A key of the wind field: `scenario.wind` (`derived`: the mean wind's speed or direction,
    /// which sets `mean` and is not a key of the scenario file).
    Wind {
        /// The table entry.
        p: &'static Parameter<WindConfig>,
        /// True for `WIND_DERIVED`'s speed and direction.
        derived: bool,
    },
}

/// The same field of either table's entry.
macro_rules! field {
    ($entry:expr, $f:ident) => {
        match $entry {
            Entry::Controller(p) => p.$f,
            Entry::Model(p) => p.$f,
            Entry::Wind { p, .. } => p.$f,
        }
    };
}

/// Every entry, controller settings first, then the model, then the wind, each table in its own
/// order.
pub fn all() -> impl Iterator<Item = Entry> {
    schema::controller_parameters()
        .map(Entry::Controller)
        .chain(schema::MODEL.iter().map(Entry::Model))
        .chain(schema::WIND.iter().map(|p| Entry::Wind { p, derived: false }))
        .chain(schema::WIND_DERIVED.iter().map(|p| Entry::Wind { p, derived: true }))
}

/// The entry of `key`; an unknown key is refused by name, with the keys there are.
pub fn find(key: &str) -> Result<Entry, String> {
    all().find(|e| e.key() == key).ok_or_else(|| {
        let mut message = format!("unknown parameter `{key}`, expected one of ");
        for (i, e) in all().enumerate() {
            let sep = if i == 0 { "" } else { ", " };
            message += &format!("{sep}`{}`", e.key());
        }
        message
    })
}

impl Entry {
    /// The scenario key (= C field, FMU name).
    pub fn key(self) -> &'static str {
        field!(self, key)
    }

    /// The scenario section the key sits in: `controller`, `model` or `wind`.
    pub fn section(self) -> &'static str {
        match self {
            Entry::Controller(_) => "controller",
            Entry::Model(_) => "model",
            Entry::Wind { .. } => "wind",
        }
    }

    /// True for a quantity derived from scenario keys (the mean wind's speed and direction).
    pub fn derived(self) -> bool {
        matches!(self, Entry::Wind { derived: true, .. })
    }

    /// 1 or 6.
    pub fn channels(self) -> usize {
        field!(self, channels)
    }

    /// The code table, for a code.
    pub fn codes(self) -> Option<&'static [(i32, &'static str)]> {
        match field!(self, kind) {
            Kind::Code(codes) => Some(codes),
            Kind::Real => None,
        }
    }

    /// The value of every channel in `scenario` (a code as its number).
    pub fn get(self, scenario: &Scenario) -> Vec<f64> {
        (0..self.channels())
            .map(|i| match self {
                Entry::Controller(p) => (p.get)(&scenario.controller, i),
                Entry::Model(p) => (p.get)(&scenario.model, i),
                Entry::Wind { p, .. } => (p.get)(&scenario.wind, i),
            })
            .collect()
    }

    /// What a value of this parameter looks like, for a value of another type.
    pub fn shape_error(self) -> String {
        let expected = match (self.codes(), self.channels()) {
            (Some(_), _) => format!("a code or its name, allowed {}", field!(self, allowed)),
            (None, 1) => "a number".to_owned(),
            (None, n) => format!("a number or an array of {n} numbers"),
        };
        format!("invalid {}.{}: expected {expected}", self.section(), self.key())
    }

    /// `scenario` with this parameter set to `values`: one value (for every channel) or one per
    /// channel. Only the table's own checks are applied here (a code must be one of its
    /// table, since core's setter keeps the old value otherwise; a wind key always, since its
    /// checks do not depend on the rest and core's setters drop what they cannot store: the
    /// seed, or the speed and direction, which validation would not see); the caller has core
    /// validate the whole scenario, so every range is core's and every message is core's.
    pub fn assign(self, scenario: &Scenario, values: &[Value]) -> Result<Scenario, String> {
        let n = self.channels();
        let values = match values.len() {
            1 => vec![values[0].clone(); n],
            k if k == n => values.to_vec(),
            k => {
                let what = if self.codes().is_some() { "code" } else { "number" };
                let count = if n == 1 { String::new() } else { format!(" or {n}") };
                return Err(format!("invalid {}.{}: expected one {what}{count}, got {k}", self.section(), self.key()));
            }
        };
        let mut next = *scenario;
        for (i, value) in values.iter().enumerate() {
            let v = self.number(i, value)?;
            if self.codes().is_some() || matches!(self, Entry::Wind { .. }) {
                let allowed = match self {
                    Entry::Controller(p) => (p.check)(&next.controller, i, v),
                    Entry::Model(p) => (p.check)(&next.model, i, v),
                    Entry::Wind { p, .. } => (p.check)(&next.wind, i, v),
                };
                if !allowed {
                    return Err(self.error(i, v).to_string());
                }
            }
            match self {
                Entry::Controller(p) => (p.set)(&mut next.controller, i, v),
                Entry::Model(p) => (p.set)(&mut next.model, i, v),
                Entry::Wind { p, .. } => (p.set)(&mut next.wind, i, v),
            }
        }
        Ok(next)
    }

    /// A value as the number core's table stores; a name must be one of the code table's.
    fn number(self, i: usize, value: &Value) -> Result<f64, String> {
        match value {
            Value::Number(v) => Ok(*v),
            Value::Name(name) => {
                let code = self.codes().and_then(|codes| codes.iter().find(|(_, n)| n == name));
                match code {
                    Some((code, _)) => Ok(f64::from(*code)),
                    None if self.codes().is_some() => Err(format!(
                        "invalid {}.{} = {name:?}: allowed {}",
                        self.section(),
                        self.name(i),
                        field!(self, allowed)
                    )),
                    None => Err(self.shape_error()),
                }
            }
        }
    }

    /// The key of channel i as core's messages write it: `key` or `key[i+1]`.
    fn name(self, i: usize) -> String {
        match self {
            Entry::Controller(p) => p.channel_name(i),
            Entry::Model(p) => p.channel_name(i),
            Entry::Wind { p, .. } => p.channel_name(i),
        }
    }

    /// Core's error for value v of channel i, located in the scenario's section.
    fn error(self, i: usize, v: f64) -> ConfigError {
        let allowed = field!(self, allowed);
        let e = if self.channels() == 1 {
            ConfigError::new(self.key(), v, allowed)
        } else {
            ConfigError::at(self.key(), i, v, allowed)
        };
        e.in_section(self.section())
    }
}

/// One entry as `parameters()` lists it for JavaScript.
#[derive(Debug, Serialize)]
struct Listed {
    key: &'static str,
    section: &'static str,
    channels: usize,
    units: &'static [&'static str],
    description: &'static str,
    allowed: &'static str,
    kind: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    codes: Option<Vec<Code>>,
    variability: &'static str,
    /// True for the mean wind's speed and direction (set through `setParameter`, not keys of
    /// the scenario's `wind` table).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    derived: bool,
}

#[derive(Debug, Serialize)]
struct Code {
    code: i32,
    name: &'static str,
}

/// Every entry as a JSON array of `{key, section, channels, units, description, allowed, kind,
/// codes?, variability, derived?}` (`units`: one per channel; `kind`: `real` or `code`; `codes`:
/// `[{code, name}]`; `variability`: `fixed` or `tunable`, as the FMU exposes it; `derived`: true
/// for the mean wind's speed and direction).
pub fn listing_json() -> String {
    let listed: Vec<Listed> = all()
        .map(|e| {
            let units: &'static [&'static str; 6] = match e {
                Entry::Controller(p) => &p.units,
                Entry::Model(p) => &p.units,
                Entry::Wind { p, .. } => &p.units,
            };
            Listed {
                key: e.key(),
                section: e.section(),
                channels: e.channels(),
                units: &units[..e.channels()],
                description: field!(e, description),
                allowed: field!(e, allowed),
                kind: if e.codes().is_some() { "code" } else { "real" },
                codes: e.codes().map(|codes| codes.iter().map(|&(code, name)| Code { code, name }).collect()),
                variability: match field!(e, variability) {
                    Variability::Fixed => "fixed",
                    Variability::Tunable => "tunable",
                },
                derived: e.derived(),
            }
        })
        .collect();
    // Strings, numbers and arrays: serialization cannot fail.
    serde_json::to_string(&listed).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::Value as Json;

    fn listing() -> Vec<Json> {
        serde_json::from_str::<Json>(&listing_json()).unwrap().as_array().unwrap().clone()
    }

    #[test]
    fn the_listing_is_cores_tables_entry_by_entry() {
        // Nothing is written twice: every listed fact is read from core's table.
        let listed = listing();
        let controller: Vec<_> = schema::controller_parameters().collect();
        assert_eq!(
            listed.len(),
            controller.len() + schema::MODEL.len() + schema::WIND.len() + schema::WIND_DERIVED.len()
        );
        let expect = |l: &Json,
                      key: &str,
                      section: &str,
                      channels: usize,
                      units: &[&str],
                      description: &str,
                      allowed: &str,
                      kind: &Kind,
                      variability: &Variability| {
            assert_eq!(l["key"], key);
            assert_eq!(l["section"], section);
            assert_eq!(l["channels"], channels);
            assert_eq!(l["units"], serde_json::json!(&units[..channels]));
            assert_eq!(l["description"], description);
            assert_eq!(l["allowed"], allowed);
            match kind {
                Kind::Real => {
                    assert_eq!(l["kind"], "real");
                    assert!(l.get("codes").is_none());
                }
                Kind::Code(codes) => {
                    assert_eq!(l["kind"], "code");
                    let want: Vec<Json> =
                        codes.iter().map(|(c, n)| serde_json::json!({"code": c, "name": n})).collect();
                    assert_eq!(l["codes"], Json::Array(want), "{key}");
                }
            }
            let v = match variability {
                Variability::Fixed => "fixed",
                Variability::Tunable => "tunable",
            };
            assert_eq!(l["variability"], v, "{key}");
        };
        for (l, p) in listed.iter().zip(&controller) {
            expect(l, p.key, "controller", p.channels, &p.units, p.description, p.allowed, &p.kind, &p.variability);
        }
        for (l, p) in listed[controller.len()..].iter().zip(&schema::MODEL) {
            expect(l, p.key, "model", p.channels, &p.units, p.description, p.allowed, &p.kind, &p.variability);
        }
        let wind = &listed[controller.len() + schema::MODEL.len()..];
        for (l, p) in wind.iter().zip(schema::WIND.iter().chain(&schema::WIND_DERIVED)) {
            expect(l, p.key, "wind", p.channels, &p.units, p.description, p.allowed, &p.kind, &p.variability);
            let derived = schema::WIND_DERIVED.iter().any(|d| d.key == p.key);
            assert_eq!(l.get("derived").is_some(), derived, "{}", p.key);
        }
    }

    #[test]
    fn keys_are_unique_across_both_tables() {
        // A key alone names an entry (the binding takes keys without their section).
        let mut keys: Vec<_> = all().map(Entry::key).collect();
        let n = keys.len();
        keys.sort_unstable();
        keys.dedup();
        assert_eq!(keys.len(), n);
    }

    #[test]
    fn every_key_and_channel_round_trips_through_the_scenario() {
        // The wind's keys have values of their own (a code-like probability, a whole seed, and a
        // direction that needs a speed): a mean wind, so that turbulence has an airspeed.
        let mut s = Scenario::default();
        s.wind.mean = [3.0, 4.0, 0.0];
        // (The derived speed and direction go through trigonometry: speed_then_direction_...)
        for e in all().filter(|e| !e.derived()) {
            let now = e.get(&s);
            assert_eq!(now.len(), e.channels());
            for i in 0..e.channels() {
                // A value core accepts, different from the current one (a code: another code).
                let v = match (e.codes(), e.key()) {
                    (Some(codes), _) => codes.iter().map(|(c, _)| f64::from(*c)).find(|c| *c != now[i]).unwrap(),
                    (None, "turbulence_probability") => 1e-3,
                    (None, "seed") => 7.0,
                    (None, _) if now[i] == 0.0 => 0.5,
                    (None, _) => now[i] * 1.01,
                };
                let mut values: Vec<Value> = now.iter().map(|x| Value::Number(*x)).collect();
                values[i] = Value::Number(v);
                let next = e.assign(&s, &values).unwrap();
                let mut want = now.clone();
                want[i] = v;
                assert_eq!(e.get(&next), want, "{}[{i}]", e.key());
                next.validate().unwrap_or_else(|err| panic!("{}: {err}", e.key()));
                let back = e.assign(&next, &now.iter().map(|x| Value::Number(*x)).collect::<Vec<_>>()).unwrap();
                assert_eq!(back, s, "{} set back", e.key());
            }
        }
    }

    #[test]
    fn names_are_the_code_tables_and_cores_serde_names() {
        let s = Scenario::default();
        for e in all() {
            let Some(codes) = e.codes() else { continue };
            for (code, name) in codes {
                let next = e.assign(&s, &[Value::Name((*name).to_owned())]).unwrap();
                assert_eq!(e.get(&next), vec![f64::from(*code)]);
                // The scenario file writes the same name.
                let json = crate::scenario_json::scenario_to_value(&next);
                assert_eq!(json[e.section()][e.key()], *name, "{}", e.key());
            }
        }
    }

    #[test]
    fn refusals_are_cores_messages() {
        let s = Scenario::default();
        // Reals: the scenario set directly and validated by core gives the same words.
        for e in all().filter(|e| e.codes().is_none() && !matches!(e, Entry::Wind { .. })) {
            for i in 0..e.channels() {
                let mut values: Vec<Value> = e.get(&s).into_iter().map(Value::Number).collect();
                values[i] = Value::Number(f64::NAN);
                let next = e.assign(&s, &values).unwrap();
                let mut direct = s;
                match e {
                    Entry::Controller(p) => (p.set)(&mut direct.controller, i, f64::NAN),
                    Entry::Model(p) => (p.set)(&mut direct.model, i, f64::NAN),
                    Entry::Wind { .. } => unreachable!(),
                }
                // Debug text: NaN is not equal to itself.
                assert_eq!(format!("{next:?}"), format!("{direct:?}"), "{}[{i}]", e.key());
                assert!(next.validate().is_err(), "{} NaN", e.key());
            }
        }
        // Codes: a number outside the table, a fraction, an unknown name.
        let law = find("law").unwrap();
        assert_eq!(
            law.assign(&s, &[Value::Number(3.0)]).unwrap_err(),
            "invalid controller.law = 3: allowed 1 (bnftsmc) or 2 (bsmc)"
        );
        let observer = find("observer").unwrap();
        assert_eq!(
            observer.assign(&s, &[Value::Number(1.5)]).unwrap_err(),
            "invalid controller.observer = 1.5: allowed 1 (eso) or 2 (discrete)"
        );
        assert_eq!(
            find("switching").unwrap().assign(&s, &[Value::Name("x".into())]).unwrap_err(),
            "invalid controller.switching = \"x\": allowed 1 (sign), 2 (sat) or 3 (tanh)"
        );
        // The error of a code is the one core's table gives when validating it.
        let mut c = s.controller;
        c.law = strato_core::Law::Bsmc;
        let p = schema::find(&schema::CONTROLLER, "law").unwrap();
        assert!(!(p.check)(&c, 0, 3.0));
        assert_eq!(law.error(0, 3.0), ConfigError::new("law", 3.0, p.allowed).in_section("controller"));
        // Shapes.
        assert_eq!(
            find("omega_o").unwrap().assign(&s, &[Value::Number(1.0), Value::Number(2.0)]).unwrap_err(),
            "invalid controller.omega_o: expected one number or 6, got 2"
        );
        assert_eq!(
            find("k2").unwrap().assign(&s, &[Value::Name("fast".into())]).unwrap_err(),
            "invalid controller.k2: expected a number"
        );
        assert_eq!(
            find("omega_o").unwrap().shape_error(),
            "invalid controller.omega_o: expected a number or an array of 6 numbers"
        );
        let e = find("kk").unwrap_err();
        assert!(e.starts_with("unknown parameter `kk`, expected one of `law`, `observer`"), "{e}");
        assert!(e.ends_with("`Cnr`, `mean`, `turbulence_probability`, `turbulence_altitude`, `turbulence_sigma`, `turbulence_length`, `turbulence_airspeed`, `turbulence_step`, `seed`, `gust_start`, `gust_duration`, `gust_amplitude`, `speed`, `direction`"), "{e}");
    }

    #[test]
    fn wind_keys_are_checked_by_cores_table_before_they_are_set() {
        // Core's setters drop what they cannot store (a seed of 1.5, a NaN speed would make the
        // mean NaN only through trigonometry): every wind value is refused in core's words, at
        // its key in section wind, before anything changes.
        let s = Scenario::default();
        let cases = [
            ("seed", 1.5, "invalid wind.seed = 1.5: allowed a whole number 0 <= seed < 2^53"),
            ("speed", -1.0, "invalid wind.speed = -1: allowed >= 0 and finite"),
            ("direction", f64::NAN, "invalid wind.direction = NaN: allowed a finite number"),
            (
                "turbulence_probability",
                0.5,
                "invalid wind.turbulence_probability = 0.5: allowed 0 or one of 2e-1, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6",
            ),
        ];
        for (key, v, message) in cases {
            assert_eq!(find(key).unwrap().assign(&s, &[Value::Number(v)]).unwrap_err(), message);
        }
        let mean = find("mean").unwrap();
        assert_eq!(
            mean.assign(&s, &[Value::Number(1.0), Value::Number(f64::INFINITY), Value::Number(0.0)]).unwrap_err(),
            "invalid wind.mean[2] = inf: allowed a finite number"
        );
    }

    #[test]
    fn speed_then_direction_set_the_mean_wind() {
        // The page's wind control: 10 m/s blowing to the east (pi/2 from north, clockwise).
        let s = Scenario::default();
        let s = find("speed").unwrap().assign(&s, &[Value::Number(10.0)]).unwrap();
        let s = find("direction").unwrap().assign(&s, &[Value::Number(core::f64::consts::FRAC_PI_2)]).unwrap();
        assert!((s.wind.mean[0]).abs() < 1e-12 && (s.wind.mean[1] - 10.0).abs() < 1e-12, "{:?}", s.wind.mean);
        assert_eq!(s.wind.mean[2], 0.0);
        assert!((find("speed").unwrap().get(&s)[0] - 10.0).abs() < 1e-12);
        s.validate().unwrap();
    }
}
