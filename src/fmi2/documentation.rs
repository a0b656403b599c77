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
breaker, after Xu et al. 2015 (rigid-flexible trip mechanism). The pole current is the input.</p>
<ul>
<li><b>Mechanism</b>: the planar trip mechanism of <code>resources/mccb.toml</code> (cradle, latch, toggle
links, main shaft, moving contact arm, armature, bimetal; a multibody model file that can be edited or
replaced) integrated by generalized-alpha with events for latch release, contact separation and the open
stop. With <code>flexible = true</code>, the default, the bodies the file declares flexible (arm, links,
cradle, latch) are Craig-Bampton beams in a floating frame; <code>flexible = false</code> makes them rigid
(the paper's comparison). The bimetal is a flexible cantilever in both cases.</li>
<li><b>Loads from the current</b>: the clapper armature's pull with a saturating iron circuit (Eq. (10))
against its return spring, whose preload is calibrated from Ii; the Holm repulsion at the contact point
with the mechanism's contact force (Eq. (15)); the loop force by Biot-Savart over the conductor path,
tabulated over the contact angle and projected onto the arm's modes (Eq. (16)); the bimetal's thermal
curvature (Eq. (11)) from a four-node thermal network (conductor path, bimetal, case, handle) with the
Holm constriction resistance. The dial gap between bimetal and trip bar is calibrated from Ir.</li>
<li><b>Arc</b>: from contact separation, electrode falls plus column plus splitter plates with a
first-order lag, extinction at a current zero once the gap exceeds its minimum, re-strike when current
flows through the open pole. <code>voltage</code> and <code>resistance</code> follow it.</li>
<li><b>Modes</b>: while latched and closed with the loads below what moves anything, the mechanism is held
in static equilibrium (re-solved while the bimetal pushes), so hour-long thermal runs take large steps;
it is integrated in time from the instant the armature pull or the electrodynamic force exceeds its
threshold. The thermal release acts when the bimetal's push reaches the limit point of the latched
creep path (with Coulomb friction on the latch face), which the breaker measures on its mechanism
(<code>latch.release_force</code>, <code>latch.release_travel</code>); the latch then lets go and the
opening is integrated.</li>
</ul>
<h2>Capabilities</h2>
<ul><li>Co-Simulation, variable communication step size, first-order input derivative of
<code>current</code> used inside the step (canInterpolateInputs)</li>
<li>FMU state get/set and serialization (portable, versioned format)</li>
<li>Directional derivatives of the outputs with respect to <code>current</code></li>
<li>No Model Exchange; several instances per process</li></ul>
<h2>Known limits</h2>
<ul><li>Not real time: a 10 us step while the mechanism moves takes about 0.08-0.2 ms (flexible; a mean of about 80 us in the 20 kA scenario), up to a few ms during impacts.</li>
<li>Flexible against rigid: after a magnetic (1.2 Ii) and after a thermal (3 Ir) release both open
alike, within one 10 us step, with a maximum contact speed of 0.999 x rigid; the paper's clearly slower
flexible opening (0.87 x) is not reproduced: the beams are stiff against the loads of the
opening.</li>
<li>The handle stands still during a trip; the main spring is sized to stay in tension over the whole
opening with its anchor fixed (7.7 N in the open position), and holds the arm on its 40 deg open stop
after the rebound. The cradle stays on its trip stop, and the returning latch rests with the flank of
its tip on the side of the cradle tip, as in a breaker that waits for the handle to reset it.</li></ul>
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
