//! Rows of a variable table from core's parameter tables (`strato_core::schema`): each parameter
//! becomes one row per channel with core's key (`key`, or `key[i]` for i = 1.. per channel),
//! unit, variability, default, description and allowed range, so that no FMU parameter is written
//! twice. An integer code becomes an Enumeration whose type is named after its key and whose items
//! are core's code names (fmu/README.md, "Controller parameters").
use crate::unit::Unit;
use crate::variable::{Causality, Table, Value, Variability};
use strato_core::schema::{self, Kind, Parameter};
use strato_core::{AXES, INPUTS};

/// The FMU unit of a unit name of core's parameter tables. Every name core writes has one (a
/// test walks the tables); a new name is a build-time omission, reported when the table is built.
pub fn unit(name: &str) -> Unit {
    Unit::from_name(name).unwrap_or_else(|| panic!("unit {name:?} of core's parameter table has no FMU unit"))
}

/// The FMI variability of a parameter's.
pub fn variability(v: schema::Variability) -> Variability {
    match v {
        schema::Variability::Fixed => Variability::Fixed,
        schema::Variability::Tunable => Variability::Tunable,
    }
}

/// The Enumeration type of a code parameter: its key in CamelCase (`error_source` ->
/// `ErrorSource`).
pub fn enumeration_type(key: &str) -> String {
    key.split('_')
        .map(|word| {
            let mut chars = word.chars();
            chars.next().map(|c| c.to_ascii_uppercase().to_string() + chars.as_str()).unwrap_or_default()
        })
        .collect()
}

/// Directions of a three-channel (NED) parameter, such as the wind's.
pub const NED: [&str; 3] = ["north", "east", "down"];

/// What channel i of a parameter stands for: of six channels an input (Fx .. Mz) when its units
/// are the inputs' (the actuator limits), else an axis (x .. psi); of three a direction (north,
/// east, down); None for a single channel.
pub fn channel_label<C>(p: &Parameter<C>, i: usize) -> Option<&'static str> {
    match p.channels {
        6 if std::array::from_fn::<Unit, 6, _>(|k| unit(p.units[k])) == Unit::INPUT => Some(INPUTS[i]),
        6 => Some(AXES[i]),
        3 => Some(NED[i]),
        _ => None,
    }
}

/// Where the rows of one parameter table go: a name prefix (`wind.` for the airship's wind
/// field, "" for the controller's settings), the words before each description ("" for none),
/// and the role of channel i of parameter k.
pub struct Rows<'a, R> {
    /// Prepended to every key.
    pub prefix: &'a str,
    /// Prepended to every description as `what: `, unless empty.
    pub what: &'a str,
    /// The role of (parameter index in the table, channel).
    pub role: &'a dyn Fn(usize, usize) -> R,
}

/// Appends every parameter of `table` with its defaults from `defaults`: a code as one Integer
/// Enumeration row, a real as one Real row per channel (the channel's axis, input or direction
/// named in the description of multi-channel rows).
pub fn push_parameters<C, R: Copy>(t: &mut Table<R>, table: &[Parameter<C>], defaults: &C, rows: Rows<R>) {
    for (k, p) in table.iter().enumerate() {
        let described = |text: String| if rows.what.is_empty() { text } else { format!("{}: {text}", rows.what) };
        match p.kind {
            Kind::Code(codes) => {
                t.push(
                    format!("{}{}", rows.prefix, p.key),
                    Causality::Parameter,
                    variability(p.variability),
                    Unit::One,
                    Value::Integer((p.get)(defaults, 0) as i32),
                    described(p.description.to_string()),
                    p.allowed,
                    (rows.role)(k, 0),
                )
                .enumeration(enumeration_type(p.key), codes);
            }
            Kind::Real => {
                for i in 0..p.channels {
                    let text = match channel_label(p, i) {
                        Some(channel) => format!("{}, {channel}", p.description),
                        None => p.description.to_string(),
                    };
                    t.push(
                        format!("{}{}", rows.prefix, p.channel_name(i)),
                        Causality::Parameter,
                        variability(p.variability),
                        unit(p.units[i]),
                        Value::Real((p.get)(defaults, i)),
                        described(text),
                        p.allowed,
                        (rows.role)(k, i),
                    );
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use strato_core::schema::{controller_parameters, MODEL, WIND};

    #[test]
    fn every_unit_of_core_s_tables_is_an_fmu_unit_and_names_follow_the_keys() {
        // A unit core writes that the FMU lacks would panic when a table is built: caught here.
        for p in controller_parameters() {
            p.units.iter().take(p.channels).for_each(|u| assert!(Unit::from_name(u).is_some(), "{}: {u}", p.key));
        }
        for u in MODEL.iter().map(|p| p.units[0]).chain(WIND.iter().map(|p| p.units[0])) {
            assert!(Unit::from_name(u).is_some(), "{u}");
        }
        assert_eq!(enumeration_type("error_source"), "ErrorSource");
        assert_eq!(enumeration_type("law"), "Law");
        let limits = controller_parameters().find(|p| p.key == "u_max").unwrap();
        let omega = controller_parameters().find(|p| p.key == "omega_o").unwrap();
        assert_eq!((channel_label(limits, 3), channel_label(omega, 3)), (Some("Mx"), Some("phi")));
        let mean = WIND.iter().find(|p| p.key == "mean").unwrap();
        assert_eq!((channel_label(mean, 2), channel_label(&MODEL[0], 0)), (Some("down"), None));
    }
}
