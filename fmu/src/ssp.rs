//! `StratoLoop.ssp`: the closed loop of the two FMUs as an SSP 1.0 system (fmu/README.md, "The
//! closed loop as SSP"). `SystemStructure.ssd` wires the airship's x1 (`x` .. `psi`) to the
//! controller's `y.*` and the controller's `u.*` to the airship's `u.*`, binds the parameters
//! both FMUs must agree on (the nominal model of the controller is the airship's model, the
//! initial state is the scenario's) to the same values, and both FMUs sit in `resources/`.
use crate::package::write_zip;
use std::fmt::Write as _;
use std::path::Path;
use strato_airship::INITIAL;
use strato_core::schema::MODEL;
use strato_core::{InitialState, ModelParams, AXES, INPUTS};

/// Component names in the system (result columns are `StratoLoop.<component>.<variable>`).
pub const CONTROLLER: &str = "controller";
/// The plant component.
pub const AIRSHIP: &str = "airship";
/// Name of the system.
pub const SYSTEM: &str = "StratoLoop";
/// The experiment the SSD declares: the paper's 200 s.
pub const STOP_TIME: f64 = 200.0;

fn connector(out: &mut String, name: &str, kind: &str) {
    let _ = writeln!(out, "          <ssd:Connector name=\"{name}\" kind=\"{kind}\"><ssc:Real/></ssd:Connector>");
}

/// A parameter value of the SSD.
#[derive(Debug, Clone, Copy)]
enum Start {
    Real(f64),
    Boolean(bool),
}

fn parameter(out: &mut String, name: &str, value: Start) {
    let value = match value {
        Start::Real(v) => format!("<ssv:Real value=\"{v:?}\"/>"),
        Start::Boolean(b) => format!("<ssv:Boolean value=\"{b}\"/>"),
    };
    let _ = writeln!(out, "                <ssv:Parameter name=\"{name}\">{value}</ssv:Parameter>");
}

fn binding(out: &mut String, set: &str, parameters: &[(String, Start)]) {
    out.push_str(
        "        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n",
    );
    let _ = writeln!(
        out,
        "              <ssv:ParameterSet version=\"1.0\" name=\"{set}\">\n                <ssv:Parameters>"
    );
    for (name, value) in parameters {
        parameter(out, name, *value);
    }
    out.push_str("                </ssv:Parameters>\n              </ssv:ParameterSet>\n");
    out.push_str(
        "            </ssd:ParameterValues>\n          </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n",
    );
}

/// SystemStructure.ssd.
pub fn system_structure() -> String {
    let model = ModelParams::strato80();
    let nominal: Vec<(String, Start)> =
        MODEL.iter().map(|p| (p.key.to_string(), Start::Real((p.get)(&model, 0)))).collect();
    let init = InitialState::default().state();
    let mut ship_parameters = nominal.clone();
    for (i, name) in INITIAL.iter().enumerate() {
        ship_parameters.push((name.to_string(), Start::Real(if i < 6 { init.x1[i] } else { init.nu[i - 6] })));
    }
    let mut ctrl_parameters = nominal;
    for (i, a) in AXES.iter().enumerate() {
        // The first measurement the controller sees if a tool reads start values before the
        // first exchange: the airship's initial position.
        ctrl_parameters.push((format!("y.{a}"), Start::Real(init.x1[i])));
    }
    // A Jacobi master (fmpy.ssp) reads u right after the controller's step and sets the next y
    // only before the next step: u must then be the command of the sample just taken, not one
    // recomputed from the previous y at the new time (fmu/README.md, "The closed loop as SSP").
    ctrl_parameters.push(("hold_output".to_string(), Start::Boolean(true)));
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    s.push_str(
        "<ssd:SystemStructureDescription xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" \
         xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" \
         xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" version=\"1.0\" name=\"StratoLoop\" \
         generationTool=\"strato-fmu\">\n",
    );
    let _ = writeln!(
        s,
        "  <ssd:System name=\"{SYSTEM}\" description=\"StratoController closing the loop around StratoAirship: y = x1, u = sat(u)\">"
    );
    s.push_str("    <ssd:Elements>\n");
    for (name, source, inputs, outputs, parameters) in [
        (
            CONTROLLER,
            "resources/StratoController.fmu",
            AXES.iter().map(|a| format!("y.{a}")).collect::<Vec<_>>(),
            // err.* is connected to nothing: it puts the tracking error of each sample into a
            // runner's results (with the hold, the value read after the step at t_k is e1(t_k)).
            INPUTS.iter().map(|u| format!("u.{u}")).chain(AXES.iter().map(|a| format!("err.{a}"))).collect::<Vec<_>>(),
            &ctrl_parameters,
        ),
        (
            AIRSHIP,
            "resources/StratoAirship.fmu",
            INPUTS.iter().map(|u| format!("u.{u}")).collect(),
            AXES.iter().map(|a| a.to_string()).collect(),
            &ship_parameters,
        ),
    ] {
        let _ = writeln!(
            s,
            "      <ssd:Component name=\"{name}\" type=\"application/x-fmu-sharedlibrary\" source=\"{source}\">"
        );
        s.push_str("        <ssd:Connectors>\n");
        for i in &inputs {
            connector(&mut s, i, "input");
        }
        for o in &outputs {
            connector(&mut s, o, "output");
        }
        s.push_str("        </ssd:Connectors>\n");
        binding(&mut s, &format!("{name}_parameters"), parameters);
        s.push_str("      </ssd:Component>\n");
    }
    s.push_str("    </ssd:Elements>\n    <ssd:Connections>\n");
    for a in AXES {
        let _ = writeln!(
            s,
            "      <ssd:Connection startElement=\"{AIRSHIP}\" startConnector=\"{a}\" endElement=\"{CONTROLLER}\" endConnector=\"y.{a}\"/>"
        );
    }
    for u in INPUTS {
        let _ = writeln!(
            s,
            "      <ssd:Connection startElement=\"{CONTROLLER}\" startConnector=\"u.{u}\" endElement=\"{AIRSHIP}\" endConnector=\"u.{u}\"/>"
        );
    }
    s.push_str("    </ssd:Connections>\n  </ssd:System>\n");
    let _ = writeln!(s, "  <ssd:DefaultExperiment startTime=\"0.0\" stopTime=\"{STOP_TIME:?}\"/>");
    s.push_str("</ssd:SystemStructureDescription>\n");
    s
}

/// Writes `out` (the .ssp) with the two FMUs as its resources.
pub fn write_ssp(controller: &Path, airship: &Path, out: &Path) -> std::io::Result<()> {
    let read =
        |p: &Path| std::fs::read(p).map_err(|e| std::io::Error::new(e.kind(), format!("reading {}: {e}", p.display())));
    let entries = vec![
        ("SystemStructure.ssd".to_string(), system_structure().into_bytes(), 0o644),
        ("resources/StratoController.fmu".to_string(), read(controller)?, 0o644),
        ("resources/StratoAirship.fmu".to_string(), read(airship)?, 0o644),
    ];
    write_zip(&entries, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ssd_wires_x1_to_y_and_u_to_u_and_binds_one_model() {
        let s = system_structure();
        for a in AXES {
            assert!(s.contains(&format!(
                "startElement=\"airship\" startConnector=\"{a}\" endElement=\"controller\" endConnector=\"y.{a}\""
            )));
        }
        for u in INPUTS {
            assert!(s.contains(&format!("startConnector=\"u.{u}\" endElement=\"airship\" endConnector=\"u.{u}\"")));
        }
        // Both components bind every model parameter to the same value.
        for p in MODEL.iter() {
            let line = format!(
                "<ssv:Parameter name=\"{}\"><ssv:Real value=\"{:?}\"/>",
                p.key,
                (p.get)(&ModelParams::strato80(), 0)
            );
            assert_eq!(s.matches(&line).count(), 2, "{}", p.key);
        }
    }
}
