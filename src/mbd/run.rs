//! Standalone runs of a model file (`flextrip simulate`): build, integrate to t_end, sample the
//! requested outputs at the output interval and write them as CSV.

use super::contact::Contact;
use super::error::MbdError;
use super::integrator::{Integrator, State, Stop};
use super::model_file::{Coord, ModelFile, OutputSpec};
use super::system::System;

/// What one output column measures (resolved indices).
#[derive(Clone, Debug, PartialEq)]
enum Channel {
    Position(usize),
    Velocity(usize),
    Marker(usize, usize),
    RelativeAngle(usize, usize),
    Gap(usize),
    Multiplier(usize),
    Energy,
}

/// Resolved output channels of a model file.
#[derive(Clone, Debug, PartialEq)]
pub struct Recorder {
    names: Vec<String>,
    channels: Vec<Channel>,
}

fn coord_name(c: Coord) -> &'static str {
    match c {
        Coord::X => "x",
        Coord::Y => "y",
        Coord::Theta => "theta",
    }
}

impl Recorder {
    /// Resolve the output specs of `model` against the built system.
    pub fn new(model: &ModelFile, sys: &System) -> Result<Self, MbdError> {
        let mut names = Vec::new();
        let mut channels = Vec::new();
        for (k, o) in model.outputs.iter().enumerate() {
            let field = |s: &str| format!("outputs[{k}].{s}");
            let unknown = |s: &str, what: &str, n: &str| MbdError::Model {
                field: field(s),
                reason: format!("unknown {what} `{n}`"),
            };
            let coord_idx = |c: Coord| match c {
                Coord::X => 0,
                Coord::Y => 1,
                Coord::Theta => 2,
            };
            let (name, ch) = match o {
                OutputSpec::Coordinate { body, coord, name } => {
                    let b = sys
                        .body_index(body)
                        .ok_or_else(|| unknown("body", "body", body))?;
                    (
                        name.clone()
                            .unwrap_or(format!("{body}.{}", coord_name(*coord))),
                        Channel::Position(sys.body_dof(b) + coord_idx(*coord)),
                    )
                }
                OutputSpec::Velocity { body, coord, name } => {
                    let b = sys
                        .body_index(body)
                        .ok_or_else(|| unknown("body", "body", body))?;
                    (
                        name.clone()
                            .unwrap_or(format!("{body}.{}_dot", coord_name(*coord))),
                        Channel::Velocity(sys.body_dof(b) + coord_idx(*coord)),
                    )
                }
                OutputSpec::Marker { marker, axis, name } => {
                    let m = sys
                        .marker_index(marker)
                        .ok_or_else(|| unknown("marker", "marker", marker))?;
                    if *axis == Coord::Theta {
                        return Err(MbdError::Model {
                            field: field("axis"),
                            reason: "must be `x` or `y`".into(),
                        });
                    }
                    (
                        name.clone()
                            .unwrap_or(format!("{marker}.{}", coord_name(*axis))),
                        Channel::Marker(m, coord_idx(*axis)),
                    )
                }
                OutputSpec::RelativeAngle { i, j, name } => {
                    let mi = sys
                        .marker_index(i)
                        .ok_or_else(|| unknown("i", "marker", i))?;
                    let mj = sys
                        .marker_index(j)
                        .ok_or_else(|| unknown("j", "marker", j))?;
                    (
                        name.clone().unwrap_or(format!("angle({i},{j})")),
                        Channel::RelativeAngle(mi, mj),
                    )
                }
                OutputSpec::Gap { contact, name } => {
                    let c = sys
                        .contacts
                        .iter()
                        .position(|c: &Contact| &c.name == contact)
                        .ok_or_else(|| unknown("contact", "contact", contact))?;
                    (
                        name.clone().unwrap_or(format!("gap({contact})")),
                        Channel::Gap(c),
                    )
                }
                OutputSpec::Multiplier {
                    constraint,
                    row,
                    name,
                } => {
                    let c = sys
                        .constraint_index(constraint)
                        .ok_or_else(|| unknown("constraint", "constraint", constraint))?;
                    if *row >= sys.constraints[c].rows() {
                        return Err(MbdError::Model {
                            field: field("row"),
                            reason: format!(
                                "constraint `{constraint}` has {} rows",
                                sys.constraints[c].rows()
                            ),
                        });
                    }
                    (
                        name.clone()
                            .unwrap_or(format!("lambda({constraint},{row})")),
                        Channel::Multiplier(sys.constraint_row(c) + row),
                    )
                }
                OutputSpec::Energy { name } => {
                    (name.clone().unwrap_or("energy".into()), Channel::Energy)
                }
            };
            names.push(name);
            channels.push(ch);
        }
        Ok(Self { names, channels })
    }

    /// Column names (without the leading time column).
    #[must_use]
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Values of every channel at the given state (units of each channel).
    pub fn values(&self, sys: &System, st: &State, out: &mut Vec<f64>) {
        out.clear();
        for ch in &self.channels {
            out.push(match *ch {
                Channel::Position(k) => st.q[k],
                Channel::Velocity(k) => st.v[k],
                Channel::Marker(m, ax) => sys.markers[m].eval(&st.q, &st.v).r[ax],
                Channel::RelativeAngle(i, j) => {
                    sys.markers[j].eval(&st.q, &st.v).phi - sys.markers[i].eval(&st.q, &st.v).phi
                }
                Channel::Gap(c) => sys.contacts[c].state(&sys.markers, &st.q, &st.v).gap.value,
                Channel::Multiplier(r) => st.lambda[r],
                Channel::Energy => sys.mechanical_energy(&st.q, &st.v),
            });
        }
    }
}

/// Result of a model run: CSV text, final state and statistics live in `state`.
pub struct RunResult {
    /// Column names including `t`.
    pub header: Vec<String>,
    /// Rows of (t, channels...).
    pub rows: Vec<Vec<f64>>,
    /// Final integrator state.
    pub state: State,
    /// Located events (time s, event index).
    pub events: Vec<(f64, usize)>,
}

/// Integrate a parsed model to `t_end` (s) sampling its outputs every `output_interval`.
pub fn run_model(model: &ModelFile, t_end: f64) -> Result<RunResult, MbdError> {
    let mut sys = model.build()?;
    let rec = Recorder::new(model, &sys)?;
    let mut integ = Integrator::new(&mut sys, model.settings.clone())?;
    let dt = model.output_interval.unwrap_or(t_end / 1000.0);
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(MbdError::Model {
            field: "output_interval".into(),
            reason: "must be positive".into(),
        });
    }
    let mut header = vec!["t".to_string()];
    header.extend(rec.names().iter().cloned());
    let mut rows = Vec::new();
    let mut events = Vec::new();
    let mut vals = Vec::new();
    let mut push = |integ: &Integrator, sys: &System, rows: &mut Vec<Vec<f64>>| {
        rec.values(sys, integ.state(), &mut vals);
        let mut r = vec![integ.state().t];
        r.extend_from_slice(&vals);
        rows.push(r);
    };
    push(&integ, &sys, &mut rows);
    let n_out = (t_end / dt).round().max(1.0) as usize;
    for k in 1..=n_out {
        let target = if k == n_out { t_end } else { k as f64 * dt };
        while let Stop::Event { t, index } = integ.advance_to(&mut sys, target)? {
            events.push((t, index));
        }
        push(&integ, &sys, &mut rows);
    }
    Ok(RunResult {
        header,
        rows,
        state: integ.state().clone(),
        events,
    })
}

/// `flextrip simulate MODEL --t-end T --out FILE.csv`: run a model file and write the CSV.
pub fn run_model_file(path: &str, t_end: f64, out: &str) -> Result<RunResult, MbdError> {
    if !(t_end > 0.0 && t_end.is_finite()) {
        return Err(MbdError::Model {
            field: "--t-end".into(),
            reason: format!("must be a positive time in s, got {t_end}"),
        });
    }
    let model = ModelFile::load(path)?;
    let res = run_model(&model, t_end)?;
    let mut text = res.header.join(",");
    text.push('\n');
    for r in &res.rows {
        let line: Vec<String> = r.iter().map(|x| format!("{x:.17e}")).collect();
        text.push_str(&line.join(","));
        text.push('\n');
    }
    std::fs::write(out, text).map_err(|e| MbdError::Io {
        path: out.to_string(),
        reason: e.to_string(),
    })?;
    Ok(res)
}
