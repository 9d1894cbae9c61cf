//! Scenario files: the default scenario printed as commented TOML (every parameter, its spec
//! default and its unit), and loading a file with errors that name the key, the value and the
//! allowed range.
use strato_core::schema::{self, Kind, Parameter};
use strato_core::Scenario;

/// Units (and a word of meaning) per `section.key`, for the comments of `--print-default`; the
/// keys of \[controller\] and \[model\] are commented from core's parameter table instead.
const UNITS: &[(&str, &str)] = &[
    ("duration", "s, simulated time"),
    ("dt", "s, sample time and RK4 step"),
    ("plant_max_step", "s, longest plant RK4 substep in sampled measurement; 0 = controller.max_step"),
    ("measurement", "\"continuous\" (the paper's analysis) or \"sampled\" (a digital controller)"),
    ("initial.position", "m, NED (z = -altitude)"),
    ("initial.attitude", "rad, (phi, theta, psi)"),
    ("initial.velocity", "m/s, body frame (u, v, w)"),
    ("initial.angular_velocity", "rad/s, body frame (p, q, r)"),
    ("reference.radius", "m"),
    ("reference.omega", "rad/s"),
    ("reference.climb_rate", "m/s"),
    ("reference.altitude", "m at t = 0"),
    ("reference.waypoints", "m, [[north, east, down], ...]: 2 to 8 route waypoints"),
    ("reference.file", "a CSV of t, x, y, z, phi, theta, psi (s, m, rad), relative to this file"),
    ("disturbance.kind", "\"paper\" (eq. 60), \"none\" or \"custom\""),
    ("disturbance.scale", "-, amplitude factor"),
    ("disturbance.frequency_scale", "-, frequency factor"),
    ("noise.std", "m, m, m, rad, rad, rad: white noise on y"),
    ("noise.seed", "-"),
    (
        "sensors.position_rate",
        "Hz, GNSS rate, 0 = every sample; also position = \"rtk\" | \"sbas\" | \"gps\" or position_std (m)",
    ),
    ("sensors.attitude_rate", "Hz, AHRS rate, 0 = every sample; also attitude = \"ahrs\" or attitude_std (rad)"),
    ("sensors.outages", "s, [[t0, t1], ...]: no new position measurement for t0 <= t < t1"),
];

/// The comment of a parameter-table entry: its unit (or its names, for a code), what it is and
/// what is allowed.
fn schema_comment<C>(p: &Parameter<C>) -> String {
    let what = match p.kind {
        Kind::Code(codes) => {
            let names: Vec<String> = codes.iter().map(|(_, n)| format!("\"{n}\"")).collect();
            format!("{}; {}", names.join(" or "), p.description)
        }
        Kind::Real => {
            let units: Vec<&str> = p.units[..p.channels].iter().map(|u| if *u == "1" { "-" } else { u }).collect();
            // Distinct units in channel order: "m/s | rad/s" for (x, y, z | phi, theta, psi).
            let mut distinct: Vec<&str> = Vec::new();
            for u in units {
                if distinct.last() != Some(&u) {
                    distinct.push(u);
                }
            }
            let unit = distinct.join(" | ");
            format!("{unit}, {}", p.description)
        }
    };
    format!("{what} (allowed: {})", p.allowed)
}

fn unit(section: &str, key: &str) -> Option<String> {
    match section {
        "controller" => return schema::controller_parameters().find(|p| p.key == key).map(schema_comment),
        "model" => return schema::find(&schema::MODEL, key).map(schema_comment),
        _ => {}
    }
    let full = if section.is_empty() { key.to_string() } else { format!("{section}.{key}") };
    let base = if section == "mismatch" { Some("-, relative: plant = model (1 + mismatch)") } else { None };
    let listed = UNITS.iter().find(|(k, _)| *k == full).map(|(_, u)| *u).or(base).map(String::from);
    // The other reference kinds' keys are commented from core's table.
    listed.or_else(|| (section == "reference").then(|| schema::find(&schema::REFERENCE, key).map(schema_comment))?)
}

/// The default scenario as TOML, every key commented with its unit.
pub fn default_toml() -> String {
    render(&Scenario::default())
}

/// A scenario as commented TOML.
pub fn render(s: &Scenario) -> String {
    let body = toml::to_string(s).expect("a scenario always serialises");
    let mut out = String::from(
        "# Strato scenario: the paper's scenario (docs/scenario.md) with every default.\n\
         # Run it with `strato simulate FILE`. Units in the comments; SI throughout.\n",
    );
    let mut section = String::new();
    for line in body.lines() {
        if let Some(name) = line.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
            section = name.to_string();
            out.push('\n');
            out.push_str(line);
            out.push('\n');
            continue;
        }
        match line.split_once(" = ") {
            Some((key, _)) => match unit(&section, key.trim()) {
                Some(u) => out.push_str(&format!("{line}  # {u}\n")),
                None => {
                    out.push_str(line);
                    out.push('\n');
                }
            },
            None => {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    out
}

/// Why a scenario file was refused.
#[derive(Debug)]
pub struct ScenarioError(pub String);

impl std::fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// Parses and validates a scenario file.
pub fn parse(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
    let s = parse_unvalidated(text, origin)?;
    s.validate().map_err(|e| ScenarioError(format!("{origin}: {e}")))?;
    Ok(s)
}

fn parse_unvalidated(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
    toml::from_str(text).map_err(|e| ScenarioError(format!("{origin}: {e}")))
}

fn text_of(path: &std::path::Path) -> Result<String, ScenarioError> {
    std::fs::read_to_string(path).map_err(|e| ScenarioError(format!("{}: {e}", path.display())))
}

/// Reads, parses and validates a scenario file (with its reference table, if it has one).
pub fn load(path: &std::path::Path) -> Result<Scenario, ScenarioError> {
    let s = read(path)?;
    s.validate().map_err(|e| ScenarioError(format!("{}: {e}", path.display())))?;
    Ok(s)
}

/// Reads and parses a scenario file whose command-line overrides come before its validation
/// (`simulate --measurement sampled` on a file with sensor rates is valid as run); a
/// `kind = "table"` reference's CSV is read relative to the file.
pub fn read(path: &std::path::Path) -> Result<Scenario, ScenarioError> {
    let mut s = parse_unvalidated(&text_of(path)?, &path.display().to_string())?;
    let dir = path.parent().unwrap_or(std::path::Path::new("."));
    crate::reference_table::load(&mut s, dir).map_err(ScenarioError)?;
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_round_trips() {
        // What --print-default prints is the default scenario, bit for bit.
        assert_eq!(parse(&default_toml(), "default").unwrap(), Scenario::default());
    }

    #[test]
    fn every_key_has_a_unit() {
        for line in default_toml().lines() {
            if line.contains(" = ") && !line.starts_with('#') {
                assert!(line.contains("  # "), "no unit comment: {line}");
            }
        }
    }

    #[test]
    fn the_observer_keys_are_explained() {
        // Users must learn from the file itself that observer acts on sampled runs only.
        let text = default_toml();
        let line =
            |key: &str| text.lines().find(|l| l.starts_with(key)).unwrap_or_else(|| panic!("no {key}")).to_string();
        let observer = line("observer = \"discrete\"");
        assert!(
            observer.contains("sampled runs")
                && observer.contains("continuous measurement always integrates the paper's ESO")
        );
        assert!(observer.contains("\"eso\" or \"discrete\""), "the file's names, not the codes: {observer}");
        assert!(line("omega_o = ").contains("rad/s"));
        assert!(line("plant_max_step = 0.0").contains("0 = controller.max_step"));
    }

    #[test]
    fn controller_and_model_comments_come_from_the_parameter_table() {
        // One source: every [controller] and [model] key is commented with its table entry.
        let text = default_toml();
        let mut section = "";
        let mut seen = 0;
        for line in text.lines() {
            if let Some(name) = line.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
                section = name;
                continue;
            }
            let Some((key, _)) = line.split_once(" = ") else { continue };
            let entry = match section {
                "controller" => schema::controller_parameters().find(|p| p.key == key).map(schema_comment),
                "model" => schema::find(&schema::MODEL, key).map(schema_comment),
                _ => continue,
            };
            let entry = entry.unwrap_or_else(|| panic!("[{section}] {key} is not in the parameter table"));
            assert!(line.ends_with(&format!("  # {entry}")), "{line}");
            seen += 1;
        }
        assert_eq!(seen, schema::controller_parameters().count() + schema::MODEL.len());
        assert!(text.contains("m = 1489.") && text.contains("# kg, mass (allowed: m > 0)"), "{text}");
        assert!(text.contains("u_max = [") && text.contains("# N | N.m, upper actuator limit"));
    }

    #[test]
    fn omega_o_takes_one_number_or_six() {
        let s = parse("[controller]\nomega_o = 5.0\n", "f").unwrap();
        assert_eq!(s.controller.omega_o, [5.0; 6]);
        let s = parse("[controller]\nomega_o = [5.0, 5.0, 5.0, 20.0, 20.0, 20.0]\n", "f").unwrap();
        assert_eq!(s.controller.omega_o, [5.0, 5.0, 5.0, 20.0, 20.0, 20.0]);
        let e = parse("[controller]\nomega_o = [5.0, 5.0, 0.0, 20.0, 20.0, 20.0]\n", "f").unwrap_err().0;
        assert!(e.contains("controller.omega_o[3]") && e.contains("= 0"), "{e}");
        let e = parse("[controller]\nobserver = \"kalman\"\n", "f").unwrap_err().0;
        assert!(e.contains("kalman") && e.contains("discrete"), "{e}");
    }

    #[test]
    fn errors_name_the_key() {
        let e = parse("[controller]\nk2 = 2.5\n", "f").unwrap_err().0;
        assert!(e.contains("controller.k2") && e.contains("2.5") && e.contains("1 < k2 < 2"), "{e}");
        let e = parse("[controller]\nbogus = 1\n", "f").unwrap_err().0;
        assert!(e.contains("bogus"), "{e}");
        let e = parse("dt = \"fast\"\n", "f").unwrap_err().0;
        assert!(e.contains("dt"), "{e}");
        let e = parse("[model]\nm = -1.0\n", "f").unwrap_err().0;
        assert!(e.contains("model.m") && e.contains("m > 0"), "{e}");
    }
}
