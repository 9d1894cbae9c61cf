//! The doc comments of the config fields in strato.h are core's parameter table's words
//! (`strato_core::schema`): description, unit, allowed range and default, for every setting of
//! `strato_controller_config`, every parameter of `strato_model_params`, every key of the wind
//! table in `strato_wind` and the airship's `atmosphere`. A field that drifts
//! from the table, a table entry without its field, or a field the table does not know (other
//! than the C-only ones) fails here.
//! Print the expected comments: `STRATO_PRINT_SCHEMA_DOCS=1 cargo test -p strato-ffi --test schema_docs -- --nocapture`.
use std::collections::BTreeMap;
use std::path::Path;
use strato_core::schema::{self, Kind, Parameter};
use strato_core::{Atmosphere, ControllerConfig, ModelParams, WindConfig};

/// The sentence a field's comment must begin with, from its table entry and its default.
fn expected<C: 'static>(p: &Parameter<C>, default: &C, default_note: &str) -> String {
    let mut first = p.description.chars();
    let mut text: String = first.next().map(|c| c.to_uppercase().chain(first).collect()).unwrap_or_default();
    if p.channels == 6 {
        text += ", per channel";
    }
    if let Kind::Real = p.kind {
        let units = &p.units[..p.channels];
        if units.iter().all(|u| *u == units[0]) {
            text += &format!(" [{}]", units[0]);
        } else {
            text += &format!(" [{}]", units.join(", "));
        }
    }
    text += &format!(". Allowed: {}.", p.allowed);
    let values: Vec<f64> = (0..p.channels).map(|i| (p.get)(default, i)).collect();
    let shown = match p.kind {
        Kind::Code(_) => format!("{} ({})", values[0], p.code_name(values[0] as i32).unwrap_or("?")),
        Kind::Real if values.iter().all(|v| v.to_bits() == values[0].to_bits()) => {
            format!("{}{}", values[0], if p.channels == 6 { " on every channel" } else { "" })
        }
        Kind::Real => values.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(", "),
    };
    text + &format!(" Default: {shown}{default_note}.")
}

/// Field name -> its doc comment (whitespace-normalised), for one struct of the header.
fn field_docs(header: &str, name: &str) -> BTreeMap<String, String> {
    let start = header.find(&format!("typedef struct {name} {{")).unwrap_or_else(|| panic!("{name} not in strato.h"));
    let body = &header[start..start + header[start..].find("} ").unwrap()];
    let mut docs = BTreeMap::new();
    let mut pending = String::new();
    for line in body.lines().skip(1) {
        let t = line.trim();
        if t.starts_with("/**") || t.starts_with('*') && !t.starts_with("*/") {
            let text = t.trim_start_matches("/**").trim_start_matches('*').trim();
            if !text.is_empty() {
                pending += text;
                pending.push(' ');
            }
        } else if t.ends_with(';') {
            let decl = t.trim_end_matches(';');
            let field = decl.rsplit(' ').next().unwrap().split('[').next().unwrap();
            docs.insert(field.to_owned(), pending.trim().to_owned());
            pending.clear();
        }
    }
    docs
}

fn check<C: 'static>(
    struct_name: &str,
    table: impl Iterator<Item = &'static Parameter<C>>,
    default: &C,
    note: &str,
    c_only: &[&str],
    print: bool,
) -> usize {
    let header = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("include/strato.h")).unwrap();
    let mut docs = field_docs(&header, struct_name);
    let mut problems = Vec::new();
    let mut checked = 0;
    for p in table {
        let want = expected(p, default, note);
        if print {
            println!("{struct_name}.{}: {want}", p.key);
        }
        match docs.remove(p.key) {
            None => problems.push(format!("{struct_name} has no field {}", p.key)),
            Some(doc) if !doc.starts_with(&want) => {
                problems.push(format!("{struct_name}.{}:\n  header: {doc}\n  table:  {want}", p.key))
            }
            Some(_) => checked += 1,
        }
    }
    for field in c_only {
        assert!(
            docs.remove(*field).is_some_and(|d| !d.is_empty()),
            "{struct_name}.{field}: C-only field without a comment"
        );
    }
    assert!(docs.is_empty(), "{struct_name} fields the table does not know: {:?}", docs.keys());
    assert!(problems.is_empty(), "comments differ from strato_core::schema:\n{}", problems.join("\n"));
    checked
}

#[test]
fn config_comments_are_the_parameter_table() {
    let print = std::env::var_os("STRATO_PRINT_SCHEMA_DOCS").is_some();
    let n = check(
        "strato_controller_config",
        schema::controller_parameters(),
        &ControllerConfig::default(),
        "",
        &["size", "sample_time", "reference_source", "helix", "hold", "route", "nominal"],
        print,
    );
    assert_eq!(n, schema::CONTROLLER.len() + schema::CONTROLLER_INITIAL.len());
    let m = check("strato_model_params", schema::MODEL.iter(), &ModelParams::strato80(), " (strato80)", &[], print);
    assert_eq!(m, 21);
    let w =
        check("strato_wind", schema::WIND.iter(), &WindConfig::default(), "", &["profile", "profile_points"], print);
    assert_eq!(w, schema::WIND.len());
    let a = check(
        "strato_airship_config",
        schema::ATMOSPHERE.iter(),
        &Atmosphere::default(),
        "",
        &[
            "size",
            "params",
            "initial_x1",
            "initial_nu",
            "disturbance",
            "disturbance_scale",
            "disturbance_frequency_scale",
            "max_step",
            "wind",
        ],
        print,
    );
    assert_eq!(a, 1);
    // strato_hold and strato_route: the [reference] table's hold and route keys.
    let reference = |keys: &'static [&'static str]| schema::REFERENCE.iter().filter(move |p| keys.contains(&p.key));
    let defaults = strato_core::reference::ReferenceConfig::default();
    let h = check("strato_hold", reference(&["point", "heading"]), &defaults, "", &[], print);
    let r = check(
        "strato_route",
        reference(&["speed", "blend_time"]),
        &defaults,
        "",
        &["waypoints", "waypoint_count"],
        print,
    );
    assert_eq!((h, r), (2, 2));
}

#[test]
fn code_macros_are_the_table_codes() {
    // STRATO_LAW_*, STRATO_OBSERVER_*, STRATO_SWITCHING_* and STRATO_REFERENCE_* are core's codes.
    use strato::*;
    let c_codes: [(&str, &[(i32, &str)]); 6] = [
        ("law", &[(STRATO_LAW_BNFTSMC, "bnftsmc"), (STRATO_LAW_BSMC, "bsmc")]),
        ("observer", &[(STRATO_OBSERVER_ESO, "eso"), (STRATO_OBSERVER_DISCRETE, "discrete")]),
        (
            "switching",
            &[(STRATO_SWITCHING_SIGN, "sign"), (STRATO_SWITCHING_SAT, "sat"), (STRATO_SWITCHING_TANH, "tanh")],
        ),
        (
            "error_source",
            &[(STRATO_ERROR_SOURCE_MEASUREMENT, "measurement"), (STRATO_ERROR_SOURCE_ESTIMATE, "estimate")],
        ),
        (
            "disturbance_model",
            &[(STRATO_DISTURBANCE_MODEL_CONSTANT, "constant"), (STRATO_DISTURBANCE_MODEL_RAMP, "ramp")],
        ),
        (
            "reference",
            &[
                (STRATO_REFERENCE_HELIX, "helix"),
                (STRATO_REFERENCE_EXTERNAL, "external"),
                (STRATO_REFERENCE_HOLD, "hold"),
                (STRATO_REFERENCE_ROUTE, "route"),
            ],
        ),
    ];
    assert_eq!(
        [(STRATO_ATMOSPHERE_CONSTANT, "constant"), (STRATO_ATMOSPHERE_ISA, "isa")].as_slice(),
        Atmosphere::CODES,
        "atmosphere"
    );
    for (key, codes) in c_codes {
        let table = match key {
            "reference" => strato_core::ReferenceKind::PARAMETRIC,
            _ => match schema::find(&schema::CONTROLLER, key).unwrap().kind {
                Kind::Code(codes) => codes,
                Kind::Real => panic!("{key} is not a code"),
            },
        };
        assert_eq!(codes, table, "{key}");
    }
}
