//! Human documentation generated from the variable table: `documentation/index.html` inside each
//! FMU (variables, units, defaults, allowed ranges, an example) and the Markdown table of the
//! README, so that neither can drift from what the FMU does.
use strato_fmi2::model::Model;
use strato_fmi2::variable::{Causality, Table};

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// One line per variable: name, causality, variability, type, unit, start, description.
fn rows<R: Copy>(table: &Table<R>) -> Vec<[String; 7]> {
    table
        .rows()
        .iter()
        .map(|v| {
            [
                v.name.clone(),
                v.causality.name().into(),
                v.variability.name().into(),
                v.kind.name().into(),
                if v.unit.name().is_empty() { "-".into() } else { v.unit.name().into() },
                v.start.map(|s| s.text()).unwrap_or_else(|| "(computed)".into()),
                v.full_description(),
            ]
        })
        .collect()
}

const HEADER: [&str; 7] = ["name", "causality", "variability", "type", "unit", "start", "description"];

/// The Markdown variable table of model M.
pub fn markdown_table<M: Model>() -> String {
    let mut out = format!("| {} |\n|{}\n", HEADER.join(" | "), "---|".repeat(HEADER.len()));
    for r in rows(&M::table()) {
        let cells: Vec<String> = r.iter().map(|c| c.replace('|', "\\|")).collect();
        out.push_str(&format!("| `{}` | {} |\n", cells[0], cells[1..].join(" | ")));
    }
    out
}

/// The example embedded in both FMUs' documentation (the same loop as the README's).
pub const EXAMPLE: &str = include_str!("../../tests/fmu/example_closed_loop.py");

/// documentation/index.html of model M.
pub fn html<M: Model>() -> String {
    let table = M::table();
    let mut t = String::new();
    for r in rows(&table) {
        t.push_str("<tr>");
        for (i, c) in r.iter().enumerate() {
            if i == 0 {
                t.push_str(&format!("<td><code>{}</code></td>", escape(c)));
            } else {
                t.push_str(&format!("<td>{}</td>", escape(c)));
            }
        }
        t.push_str("</tr>\n");
    }
    let n = |c: Causality| table.rows().iter().filter(|v| v.causality == c).count();
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{id}</title>
<style>body{{font-family:sans-serif;max-width:70em;margin:2em auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:2px 6px;font-size:90%}}pre{{background:#f4f4f4;padding:1em}}</style>
</head><body>
<h1>{id}</h1>
<p>{desc}</p>
<p>FMI 2.0 co-simulation, GUID <code>{guid}</code>. {inputs} inputs, {outputs} outputs, {params} parameters.
Communication step = sample time; variable steps are allowed. Parameters are validated at
<code>fmi2ExitInitializationMode</code> (and when a tunable one changes); a bad value is an
<code>fmi2Error</code> whose message names the variable, the value and the allowed range.
Non-finite inputs are refused with <code>fmi2Discard</code>. A step whose result would be non-finite or
diverged returns <code>fmi2Discard</code> from <code>fmi2DoStep</code> itself, the state unchanged and
<code>fmi2LastSuccessfulTime</code> the step's start. Advice (e.g. a sample time the observer is not meant
for) is logged once with category <code>logStatusWarning</code> and status <code>fmi2OK</code>; no call
returns <code>fmi2Warning</code>. FMU state can be saved, restored and serialised.
Log categories: <code>logStatusError</code>, <code>logStatusWarning</code>, <code>logEvents</code>, <code>logAll</code>.</p>
<h2>Variables</h2>
<table><tr><th>{h}</th></tr>
{t}</table>
<h2>Example: closed loop with the airship FMU in Python (fmpy)</h2>
<pre>{ex}</pre>
</body></html>
"#,
        id = M::IDENTIFIER,
        desc = escape(M::DESCRIPTION),
        guid = table.guid(M::IDENTIFIER),
        inputs = n(Causality::Input),
        outputs = n(Causality::Output),
        params = n(Causality::Parameter),
        h = HEADER.join("</th><th>"),
        t = t,
        ex = escape(EXAMPLE),
    )
}
