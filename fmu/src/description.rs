//! modelDescription.xml, built from the variable table with the `fmi-schema` crate's FMI 2 types
//! (so the document is schema-shaped by construction). Units are carried by one `<SimpleType>`
//! per quantity (fmi-schema's ScalarVariable has no unit attribute; declaredType is the standard
//! way), integer ranges by a `<SimpleType>` with min/max, mode codes (law, observer, switching,
//! reference_source) by an Enumeration type whose items are core's code names.
use fmi_schema::fmi2 as schema;
use fmi_schema::traits::FmiModelDescription;
use strato_fmi2::logger::Category;
use strato_fmi2::model::{Feedthrough, Model};
use strato_fmi2::variable::{Causality, Initial, Kind, Table, Unit, Value, Variability};

fn causality(c: Causality) -> schema::Causality {
    match c {
        Causality::Parameter => schema::Causality::Parameter,
        Causality::Input => schema::Causality::Input,
        Causality::Output => schema::Causality::Output,
    }
}

fn variability(v: Variability) -> schema::Variability {
    match v {
        Variability::Fixed => schema::Variability::Fixed,
        Variability::Tunable => schema::Variability::Tunable,
        Variability::Discrete => schema::Variability::Discrete,
        Variability::Continuous => schema::Variability::Continuous,
    }
}

/// Name of the SimpleType of an integer variable: its enumeration type, else `<name>_code`.
pub fn range_type_name<R>(v: &strato_fmi2::variable::Variable<R>) -> String {
    match &v.items {
        Some((ty, _)) => ty.clone(),
        None => format!("{}_code", v.name),
    }
}

/// What `generationDateAndTime` says (xs:dateTime, UTC), reproducibly: `SOURCE_DATE_EPOCH` when
/// set (the reproducible-builds convention), else the commit time of the source tree's HEAD
/// (git), else [`FALLBACK_DATE`].
pub fn generation_date_and_time() -> String {
    let from_env = std::env::var("SOURCE_DATE_EPOCH").ok().and_then(|s| s.trim().parse::<i64>().ok());
    let from_git = || {
        let out = std::process::Command::new("git")
            .args(["-C", env!("CARGO_MANIFEST_DIR"), "log", "-1", "--format=%ct"])
            .output()
            .ok()?;
        String::from_utf8(out.stdout).ok()?.trim().parse::<i64>().ok()
    };
    from_env.or_else(from_git).map(utc_date_time).unwrap_or_else(|| FALLBACK_DATE.into())
}

/// `generationDateAndTime` when neither SOURCE_DATE_EPOCH nor git gives a time (a source
/// tarball): the Unix epoch, which no real build has.
pub const FALLBACK_DATE: &str = "1970-01-01T00:00:00Z";

/// Seconds since the Unix epoch as xs:dateTime in UTC (proleptic Gregorian calendar).
pub fn utc_date_time(secs: i64) -> String {
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Days to civil date (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z", rem / 3600, rem % 3600 / 60, rem % 60)
}

/// The model description of M as the fmi-schema structure.
pub fn model_description<M: Model + Feedthrough>() -> schema::Fmi2ModelDescription {
    let table = M::table();
    build(&table, M::IDENTIFIER, M::DESCRIPTION, M::STEP_SIZE, M::STOP_TIME, M::dependencies)
}

fn build<R: Copy>(
    table: &Table<R>,
    id: &str,
    description: &str,
    step: f64,
    stop: f64,
    deps: fn(&str) -> Vec<String>,
) -> schema::Fmi2ModelDescription {
    let used: Vec<Unit> = Unit::ALL.into_iter().filter(|u| table.rows().iter().any(|v| v.unit == *u)).collect();
    let units = used
        .iter()
        .map(|u| {
            let nz = |x: i32| (x != 0).then_some(x);
            schema::Fmi2Unit {
                name: u.name().into(),
                // m/s2.5 has a half-integer exponent, which <BaseUnit> cannot hold: name only.
                base_unit: u.base().map(|[kg, m, s, rad]| schema::BaseUnit {
                    kg: nz(kg),
                    m: nz(m),
                    s: nz(s),
                    rad: nz(rad),
                    ..Default::default()
                }),
                display_unit: vec![],
            }
        })
        .collect();
    let mut types: Vec<schema::SimpleType> = used
        .iter()
        .map(|u| schema::SimpleType {
            name: u.quantity().into(),
            description: None,
            elem: schema::SimpleTypeElement::Real(schema::RealAttributes {
                quantity: Some(u.quantity().into()),
                unit: Some(u.name().into()),
                ..Default::default()
            }),
        })
        .collect();
    for v in table.rows() {
        if let Some((lo, hi)) = v.int_range {
            let name = range_type_name(v);
            if types.iter().any(|t| t.name == name) {
                continue;
            }
            types.push(schema::SimpleType {
                name,
                description: Some(v.description.clone()),
                elem: schema::SimpleTypeElement::Integer(schema::IntegerAttributes {
                    quantity: None,
                    min: Some(lo as f64),
                    max: Some(hi as f64),
                }),
            });
        }
    }
    let variables = table
        .rows()
        .iter()
        .map(|v| {
            let elem = match (v.kind, v.start) {
                (Kind::Real, start) => schema::ScalarVariableElement::Real(schema::Real {
                    declared_type: (v.unit != Unit::One).then(|| v.unit.quantity().to_string()),
                    start: match start {
                        Some(Value::Real(x)) => Some(x),
                        _ => None,
                    },
                    derivative: None,
                    reinit: None,
                }),
                (Kind::Integer, start) => schema::ScalarVariableElement::Integer(schema::Integer {
                    declared_type: v.int_range.map(|_| range_type_name(v)),
                    start: match start {
                        Some(Value::Integer(i)) => Some(i),
                        _ => None,
                    },
                }),
                (Kind::Boolean, start) => schema::ScalarVariableElement::Boolean(schema::Boolean {
                    declared_type: None,
                    start: match start {
                        Some(Value::Boolean(b)) => Some(b),
                        _ => None,
                    },
                }),
            };
            schema::ScalarVariable {
                name: v.name.clone(),
                value_reference: v.vr,
                description: Some(v.full_description()),
                causality: causality(v.causality),
                variability: Some(variability(v.variability)),
                initial: v.initial().map(|i| match i {
                    Initial::Exact => schema::Initial::Exact,
                    Initial::Calculated => schema::Initial::Calculated,
                }),
                elem,
            }
        })
        .collect();
    let outputs: Vec<_> = table.rows().iter().filter(|v| v.causality == Causality::Output).collect();
    let unknown = |name: &str, dependencies: Vec<u32>| schema::Fmi2VariableDependency {
        index: table.index_of(name).expect("own variable") as u32,
        dependencies,
        dependencies_kind: vec![],
    };
    let model_structure = schema::ModelStructure {
        outputs: schema::Outputs {
            unknowns: outputs
                .iter()
                .map(|v| {
                    unknown(
                        &v.name,
                        deps(&v.name).iter().map(|d| table.index_of(d).expect("own input") as u32).collect(),
                    )
                })
                .collect(),
        },
        derivatives: schema::Derivatives::default(),
        // No dependencies attribute: in initialization mode every output may depend on every
        // exact parameter and input (the conservative, always-correct statement).
        initial_unknowns: schema::InitialUnknowns {
            unknowns: outputs.iter().map(|v| unknown(&v.name, vec![])).collect(),
        },
    };
    schema::Fmi2ModelDescription {
        fmi_version: "2.0".into(),
        model_name: id.into(),
        guid: table.guid(id),
        description: Some(description.into()),
        author: Some("Strato project".into()),
        version: Some(env!("CARGO_PKG_VERSION").into()),
        license: Some("MIT OR Apache-2.0".into()),
        generation_tool: Some(format!("strato-fmu {}", env!("CARGO_PKG_VERSION"))),
        generation_date_and_time: Some(generation_date_and_time()),
        variable_naming_convention: Some("structured".into()),
        co_simulation: Some(schema::CoSimulation {
            model_identifier: id.into(),
            needs_execution_tool: Some(false),
            can_handle_variable_communication_step_size: Some(true),
            can_interpolate_inputs: Some(false),
            max_output_derivative_order: Some(0),
            can_run_asynchronuously: Some(false),
            can_be_instantiated_only_once_per_process: Some(false),
            can_not_use_memory_management_functions: Some(true),
            can_get_and_set_fmu_state: Some(true),
            can_serialize_fmu_state: Some(true),
            provides_directional_derivative: Some(false),
            source_files: None,
        }),
        log_categories: Some(schema::LogCategories {
            categories: Category::ALL
                .iter()
                .map(|c| schema::Category { name: c.name().into(), description: Some(c.description().into()) })
                .collect(),
        }),
        default_experiment: Some(schema::DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(stop),
            tolerance: None,
            step_size: Some(step),
        }),
        unit_definitions: Some(schema::UnitDefinitions { units }),
        type_definitions: Some(schema::TypeDefinitions { types }),
        model_variables: schema::ModelVariables { variables },
        model_structure,
        ..Default::default()
    }
}

/// modelDescription.xml of M as text.
///
/// Three corrections to fmi-schema's writer, each checked by the fmpy validation test: it emits
/// `<LogCategories>` and `<DefaultExperiment>` before `<UnitDefinitions>` (the FMI 2 schema wants
/// them after `<TypeDefinitions>`), an empty `<Derivatives/>` (the schema requires at least one
/// Unknown inside), and no `dependencies` attribute for an empty list (FMI 2 reads a missing
/// attribute as "depends on every input"; the state outputs depend on none).
pub fn model_description_xml<M: Model + Feedthrough>() -> String {
    let mut md = model_description::<M>();
    let categories = md.log_categories.take().map(|c| hard_xml::XmlWrite::to_string(&c).expect("serialises"));
    let experiment = md.default_experiment.take().map(|d| hard_xml::XmlWrite::to_string(&d).expect("serialises"));
    let mut body = md.serialize().expect("the model description serialises");
    let late = format!("{}{}", categories.unwrap_or_default(), experiment.unwrap_or_default());
    body = body.replacen("<ModelVariables>", &format!("{late}<ModelVariables>"), 1);
    body = body.replacen("<Derivatives/>", "", 1);
    for u in &md.model_structure.outputs.unknowns {
        if u.dependencies.is_empty() {
            let plain = format!("<Unknown index=\"{}\"/>", u.index);
            let explicit = format!("<Unknown index=\"{}\" dependencies=\"\"/>", u.index);
            // The first occurrence is the one in <Outputs> (it precedes <InitialUnknowns>).
            body = body.replacen(&plain, &explicit, 1);
        }
    }
    // Enumerations: fmi-schema has no items for them, so each code type is written as an
    // Integer with min/max and turned into an Enumeration of core's code names here.
    let table = M::table();
    let mut done = Vec::new();
    for v in table.rows() {
        let Some((ty, codes)) = &v.items else { continue };
        body = body.replace(&format!("<Integer declaredType=\"{ty}\""), &format!("<Enumeration declaredType=\"{ty}\""));
        if done.contains(ty) {
            continue;
        }
        done.push(ty.clone());
        let open = format!("<SimpleType name=\"{ty}\"");
        let at = body.find(&open).expect("the enumeration's SimpleType is written");
        let end = at + body[at..].find("</SimpleType>").expect("closed") + "</SimpleType>".len();
        let items: String =
            codes.iter().map(|(code, name)| format!("<Item name=\"{name}\" value=\"{code}\"/>")).collect();
        let element = format!(
            "<SimpleType name=\"{ty}\" description=\"{}\"><Enumeration>{items}</Enumeration></SimpleType>",
            escape(&v.description)
        );
        body.replace_range(at..end, &element);
    }
    format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n")
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::str::FromStr;
    use strato_airship::AirshipModel;
    use strato_controller::ControllerModel;

    /// The XML, read back by fmi-schema, says exactly what the table says, row by row.
    fn xml_agrees_with_table<M: Model + Feedthrough>() {
        let xml = model_description_xml::<M>();
        let md = schema::Fmi2ModelDescription::from_str(&xml).expect("our XML parses");
        let table = M::table();
        assert_eq!(md.guid, table.guid(M::IDENTIFIER));
        assert_eq!(md.model_variables.variables.len(), table.rows().len());
        let unit_of = |ty: &Option<String>| -> String {
            let Some(ty) = ty else { return String::new() };
            let t = md
                .type_definitions
                .as_ref()
                .unwrap()
                .types
                .iter()
                .find(|t| &t.name == ty)
                .expect("declared type exists");
            match &t.elem {
                schema::SimpleTypeElement::Real(a) => a.unit.clone().unwrap_or_default(),
                _ => String::new(),
            }
        };
        for (x, v) in md.model_variables.variables.iter().zip(table.rows()) {
            assert_eq!(x.name, v.name);
            assert_eq!(x.value_reference, v.vr, "{}", v.name);
            assert_eq!(x.causality.to_string(), v.causality.name(), "{}", v.name);
            assert_eq!(x.variability.unwrap().to_string(), v.variability.name(), "{}", v.name);
            assert_eq!(
                x.initial.as_ref().map(|i| i.to_string()),
                v.initial().map(|i| i.name().to_string()),
                "{}",
                v.name
            );
            assert_eq!(x.description.as_deref(), Some(v.full_description().as_str()));
            match (&x.elem, v.start) {
                (schema::ScalarVariableElement::Real(r), s) => {
                    assert_eq!(v.kind, Kind::Real);
                    assert_eq!(r.start.map(Value::Real), s, "{}", v.name);
                    assert_eq!(unit_of(&r.declared_type), v.unit.name(), "{}", v.name);
                }
                (schema::ScalarVariableElement::Integer(i), s) => {
                    assert!(v.items.is_none(), "{}", v.name);
                    assert_eq!(i.start.map(Value::Integer), s)
                }
                // fmi-schema reads no attributes of an Enumeration; the text is checked below.
                (schema::ScalarVariableElement::Enumeration, Some(Value::Integer(start))) => {
                    let (ty, _) = v.items.clone().expect("an enumeration row");
                    assert!(
                        xml.contains(&format!("<Enumeration declaredType=\"{ty}\" start=\"{start}\"/>")),
                        "{}",
                        v.name
                    );
                }
                (schema::ScalarVariableElement::Boolean(b), s) => assert_eq!(b.start.map(Value::Boolean), s),
                _ => panic!("unexpected element for {}", v.name),
            }
        }
        let outputs: Vec<_> = table.rows().iter().filter(|v| v.causality == Causality::Output).collect();
        assert_eq!(md.model_structure.outputs.unknowns.len(), outputs.len());
        for (u, v) in md.model_structure.outputs.unknowns.iter().zip(&outputs) {
            assert_eq!(u.index as usize, table.index_of(&v.name).unwrap());
            let deps: Vec<u32> = M::dependencies(&v.name).iter().map(|d| table.index_of(d).unwrap() as u32).collect();
            assert_eq!(u.dependencies, deps, "{}", v.name);
            if deps.is_empty() {
                assert!(xml.contains(&format!("<Unknown index=\"{}\" dependencies=\"\"/>", u.index)), "{}", v.name);
            }
        }
        let cs = md.co_simulation.as_ref().unwrap();
        assert_eq!(cs.model_identifier, M::IDENTIFIER);
        assert_eq!(cs.can_handle_variable_communication_step_size, Some(true));
        assert_eq!(cs.can_get_and_set_fmu_state, Some(true));
        assert_eq!(cs.can_serialize_fmu_state, Some(true));
        assert_eq!(cs.can_not_use_memory_management_functions, Some(true));
    }

    #[test]
    fn dates_are_utc_xs_date_times() {
        // Known instants: the epoch, a leap day, the end of a year.
        assert_eq!(utc_date_time(0), "1970-01-01T00:00:00Z");
        assert_eq!(utc_date_time(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(utc_date_time(1_798_761_599), "2026-12-31T23:59:59Z");
    }

    #[test]
    fn the_mode_codes_are_enumerations_of_core_s_names() {
        let xml = model_description_xml::<ControllerModel>();
        assert!(xml.contains("<SimpleType name=\"Observer\""), "{xml}");
        assert!(xml.contains("<Item name=\"eso\" value=\"1\"/><Item name=\"discrete\" value=\"2\"/>"));
        assert!(xml.contains("<Item name=\"helix\" value=\"1\"/><Item name=\"external\" value=\"2\"/>"));
        assert!(xml.contains("<Enumeration declaredType=\"Law\" start=\"1\"/>"));
        assert!(xml.contains("generationDateAndTime=\""));
    }

    #[test]
    fn controller_xml_agrees_with_its_table() {
        xml_agrees_with_table::<ControllerModel>();
        // u and err feed through from y (and ref); est is state.
        let deps = ControllerModel::dependencies("u.Fx");
        assert!(deps.contains(&"y.theta".to_string()) && deps.contains(&"ref.ddpsi".to_string()));
        assert!(ControllerModel::dependencies("est.Dx").is_empty());
    }

    #[test]
    fn airship_xml_agrees_with_its_table() {
        xml_agrees_with_table::<AirshipModel>();
        assert!(AirshipModel::dependencies("x").is_empty());
    }
}
