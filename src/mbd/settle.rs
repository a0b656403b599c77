//! `flextrip settle`: the static equilibrium ([`super::static_equilibrium`]) of a model file's
//! initial state (drivers and switches as at t = 0, stops as given by their `active` flags) written
//! back into the file text: the `position`, `angle` (and for flexible bodies `modal`) lines of every
//! `[[bodies]]` and `[[flex_bodies]]` entry are replaced in place (their trailing comments kept) or
//! inserted after the entry's `name` line. Everything else in the text is untouched.

use super::equilibrium::{EquilibriumReport, static_equilibrium};
use super::error::MbdError;
use super::model_file::ModelFile;
use super::problem::MbsProblem;
use crate::math::Vec2;

/// Settled frame of one body of the file: origin (m), angle (rad), modal coordinates.
struct Settled {
    position: Vec2,
    angle: f64,
    modal: Option<Vec<f64>>,
}

/// Force tolerance of the settle, N or N m.
pub const SETTLE_TOL: f64 = 1e-9;

/// Settle the model given by its text `text` (`base_dir` resolves superelement paths): returns the
/// rewritten text and the equilibrium report.
///
/// # Errors
/// Parse and build errors of the model, and those of [`static_equilibrium`].
pub fn settle_text(
    text: &str,
    base_dir: Option<std::path::PathBuf>,
) -> Result<(String, EquilibriumReport), MbdError> {
    let mut model = ModelFile::parse(text)?;
    model.base_dir = base_dir;
    let mut sys = model.build()?;
    let topo = sys.initial_topology();
    let (mut q, _) = sys.initial_state();
    let report = static_equilibrium(&mut sys, 0.0, &mut q, &topo, SETTLE_TOL, 200)?;
    let frame = |name: &str| -> Option<Settled> {
        let k = sys.body_index(name)?;
        let (position, angle) = sys.body_frame(k, &q);
        let modal = sys.flex_part(k).map(|p| {
            let d = sys.body_dof(k) + 3;
            q[d..d + p.reduced.mode_count()].to_vec()
        });
        Some(Settled {
            position,
            angle,
            modal,
        })
    };
    let bodies: Vec<Option<Settled>> = model.bodies.iter().map(|b| frame(&b.name)).collect();
    let flex: Vec<Option<Settled>> = model
        .flex_bodies
        .iter()
        .map(|b| frame(&b.spec.name))
        .collect();
    Ok((rewrite(text, &bodies, &flex), report))
}

fn num(x: f64) -> String {
    format!("{x:.17e}")
}

fn key_of(line: &str) -> Option<&str> {
    let t = line.trim_start();
    let k = t.split('=').next()?.trim();
    (t.contains('=') && !t.starts_with('#') && !t.starts_with('[')).then_some(k)
}

/// Keep `# comment` at the end of a replaced line.
fn with_comment(new: String, old: &str) -> String {
    // values written here are numbers and arrays of numbers: the first '#' starts the comment
    match old.find('#') {
        Some(i) => format!("{new}   {}", old[i..].trim_start()),
        None => new,
    }
}

fn rewrite(text: &str, bodies: &[Option<Settled>], flex: &[Option<Settled>]) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let mut out: Vec<String> = Vec::with_capacity(lines.len() + 8);
    let mut current: Option<&Settled> = None;
    let (mut nb, mut nf) = (0usize, 0usize);
    let mut written = [false; 3];
    let flush = |out: &mut Vec<String>, cur: Option<&Settled>, written: &mut [bool; 3]| {
        let Some(s) = cur else { return };
        // insert what was not replaced right after the entry's `name` line
        let at = out
            .iter()
            .rposition(|l| key_of(l) == Some("name"))
            .map_or(out.len(), |i| i + 1);
        let mut add = Vec::new();
        if !written[0] {
            add.push(format!(
                "position = [{}, {}]",
                num(s.position.x),
                num(s.position.y)
            ));
        }
        if !written[1] {
            add.push(format!("angle = {}", num(s.angle)));
        }
        if let (false, Some(m)) = (written[2], &s.modal)
            && !m.is_empty()
        {
            let v: Vec<String> = m.iter().map(|x| num(*x)).collect();
            add.push(format!("modal = [{}]", v.join(", ")));
        }
        for (k, l) in add.into_iter().enumerate() {
            out.insert(at + k, l);
        }
        *written = [false; 3];
    };
    let mut in_top = false;
    for line in &lines {
        let t = line.trim_start();
        if t.starts_with('[') {
            let header = t.split('#').next().unwrap_or("").trim();
            let entry = match header {
                "[[bodies]]" => {
                    nb += 1;
                    Some(bodies.get(nb - 1).and_then(Option::as_ref))
                }
                "[[flex_bodies]]" => {
                    nf += 1;
                    Some(flex.get(nf - 1).and_then(Option::as_ref))
                }
                _ => None,
            };
            if entry.is_some() || in_top {
                flush(&mut out, current, &mut written);
            }
            match entry {
                Some(e) => {
                    current = e;
                    in_top = true;
                }
                None => {
                    current = None;
                    in_top = false;
                }
            }
            out.push((*line).to_string());
            continue;
        }
        if let (true, Some(s), Some(k)) = (in_top, current, key_of(line)) {
            let replaced = match k {
                "position" => {
                    written[0] = true;
                    Some(format!(
                        "position = [{}, {}]",
                        num(s.position.x),
                        num(s.position.y)
                    ))
                }
                "angle" => {
                    written[1] = true;
                    Some(format!("angle = {}", num(s.angle)))
                }
                "modal" => {
                    written[2] = true;
                    s.modal.as_ref().map(|m| {
                        let v: Vec<String> = m.iter().map(|x| num(*x)).collect();
                        format!("modal = [{}]", v.join(", "))
                    })
                }
                _ => None,
            };
            if let Some(r) = replaced {
                out.push(with_comment(r, line));
                continue;
            }
        }
        out.push((*line).to_string());
    }
    if in_top {
        flush(&mut out, current, &mut written);
    }
    let mut s = out.join("\n");
    if text.ends_with('\n') {
        s.push('\n');
    }
    s
}
