//! `documentation/index.html` of the FMU, generated from the variable table: what the model is, every
//! variable with unit and meaning, the capability flags.

use super::description::LOG_CATEGORIES;
use crate::breaker::variables::{Causality, VARIABLES, Value};

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The HTML page. `extra` is appended before the end of the body (e.g. figures).
#[must_use]
pub fn index_html(extra: &str) -> String {
    let mut rows = String::new();
    for v in VARIABLES {
        let start = match v.start() {
            Some(Value::Real(x)) => format!("{x}"),
            Some(Value::Integer(x)) => x.to_string(),
            Some(Value::Boolean(x)) => x.to_string(),
            None => String::new(),
        };
        let causality = match v.causality {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculated parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{causality}</td><td>{:?}</td><td>{}</td><td>{start}</td><td>{}</td></tr>\n",
            esc(v.name),
            v.vr,
            v.variability,
            v.unit.unwrap_or("-"),
            esc(v.description)
        ));
    }
    let cats: String = LOG_CATEGORIES
        .iter()
        .map(|(n, d)| format!("<li><code>{n}</code>: {}</li>", esc(d)))
        .collect();
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>FlexTrip</title>
<style>body{{font-family:sans-serif;max-width:70em;margin:2em auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:2px 6px;font-size:90%}}</style>
</head><body>
<h1>FlexTrip {version}</h1>
<p>An FMI 2.0 Co-Simulation model of one pole of a 160 A / 400 V thermal-magnetic moulded-case circuit
breaker. The pole current is the input. Inside: a four-node thermal network (conductor path, bimetal,
case, handle) with Joule heating of the path, the Holm constriction resistance of the closed contacts
and the directly heated bimetal; the cantilevered bimetal's thermal bending against the trip bar
(Eq. (11) of Xu et al. 2015); the clapper magnetic release with a saturating iron circuit (Eq. (10));
the Holm repulsion of the closed contacts (Eq. (15)). The settings Ir and Ii are calibrated at
initialization into the trip-bar gap and the armature spring preload.</p>
<p><b>Present scope.</b> The latch release is decided quasi-statically: thermal when the bimetal's push
reaches the latch release load, magnetic when the armature pull at its rest gap reaches its preload.
The opening mechanism (the rigid-flexible multibody linkage), the contact opening, the loop force and
the arc are not in this version: after release the contacts stay closed, and <code>voltage</code> is
the drop across the closed pole.</p>
<h2>Capabilities</h2>
<ul><li>Co-Simulation, variable communication step size, first-order input derivative of
<code>current</code> used inside the step (canInterpolateInputs)</li>
<li>FMU state get/set and serialization (portable, versioned format)</li>
<li>Directional derivatives of the outputs with respect to <code>current</code></li>
<li>No Model Exchange; several instances per process</li></ul>
<h2>Log categories</h2><ul>{cats}</ul>
<h2>Variables</h2>
<table><tr><th>name</th><th>vr</th><th>causality</th><th>variability</th><th>unit</th><th>start</th><th>meaning</th></tr>
{rows}</table>
{extra}
</body></html>
"#,
        version = env!("CARGO_PKG_VERSION")
    )
}
