//! The `flextrip modes MODEL` report: for each flexible body of a model file, the retained
//! (orthogonalized Craig-Bampton, Eqs. (4)-(5)) frequencies beside the full-FE ones. By the
//! Rayleigh-Ritz property each retained frequency is an upper bound of the full-FE one of equal rank.

use super::FlexError;
use super::spec::{FlexBodySpec, read_flex_bodies};
use std::fmt::Write as _;
use std::path::Path;

/// Formats the table of one body; `base_dir` resolves superelement paths.
///
/// # Errors
/// Any error building the body.
pub fn body_modes_report(spec: &FlexBodySpec, base_dir: &Path) -> Result<String, FlexError> {
    let body = spec.build(base_dir)?;
    let full = spec.full_fe_frequencies_hz()?;
    let kind = if spec.clamped_nodes.is_empty() {
        "floating, rigid-body modes removed"
    } else {
        "clamped"
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        "body '{}' ({kind}): {} retained modes",
        spec.name,
        body.mode_count()
    );
    let _ = writeln!(s, "  mode   retained [Hz]    full FE [Hz]   rel. diff");
    for (j, f) in body.frequencies_hz().iter().enumerate() {
        match full.as_ref().and_then(|v| v.get(j)) {
            Some(g) => {
                let _ = writeln!(
                    s,
                    "  {:>4}  {f:>13.4}  {g:>14.4}   {:.2e}",
                    j + 1,
                    (f - g) / g
                );
            }
            None => {
                let _ = writeln!(s, "  {:>4}  {f:>13.4}  {:>14}", j + 1, "-");
            }
        }
    }
    Ok(s)
}

/// Reads a model file and reports every flexible body's frequencies.
///
/// # Errors
/// File, parse and build errors, naming the body.
pub fn modes_report(path: &Path) -> Result<String, FlexError> {
    let specs = read_flex_bodies(path)?;
    let base = path.parent().unwrap_or(Path::new("."));
    let mut out = String::new();
    if specs.is_empty() {
        out.push_str("no [[flex_bodies]] in the model\n");
    }
    for spec in &specs {
        out.push_str(&body_modes_report(spec, base)?);
    }
    Ok(out)
}
