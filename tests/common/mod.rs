//! Shared fixtures of the integration tests: a slender steel strip and the analytic beam formulas
//! (flexible bodies), and model-file loading (multibody engine).
#![allow(dead_code)]

use flextrip::flex::{BeamModel, CraigBampton, ModeSelection, Section, dofs_of_nodes};
use flextrip::mbd::model_file::ModelFile;

/// Beam length, m.
pub const L: f64 = 1.0;

/// A 10 mm x 10 mm steel section: E = 2.1e11 Pa, rho = 7850 kg/m^3.
pub fn steel() -> Section {
    Section::rectangle(2.1e11, 7850.0, 0.01, 0.01)
}

/// Straight uniform beam along x, `n` elements.
pub fn beam(n: usize) -> BeamModel {
    BeamModel::straight(L, n, steel()).unwrap()
}

/// Euler-Bernoulli bending frequency (beta_n L)^2 sqrt(EI / (rho A L^4)), rad/s.
pub fn bending_omega(beta_l: f64) -> f64 {
    let s = steel();
    beta_l * beta_l * (s.bending_stiffness() / (s.mass_per_length() * L.powi(4))).sqrt()
}

/// beta_n L of the clamped-free beam (roots of cos x cosh x = -1).
pub const CLAMPED_FREE: [f64; 4] = [1.875104, 4.694091, 7.854757, 10.995541];
/// beta_n L of the free-free beam (roots of cos x cosh x = 1).
pub const FREE_FREE: [f64; 3] = [4.730041, 7.853205, 10.995608];

/// Relative error |a - b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Craig-Bampton basis of the free 20-element beam with both ends as interface.
pub fn free_free_cb(modes: usize) -> (BeamModel, CraigBampton) {
    let fe = beam(20);
    let cb = CraigBampton::reduce(
        &fe.stiffness(),
        &fe.mass(),
        &[],
        &dofs_of_nodes(&[0, 20]),
        ModeSelection::Count(modes),
    )
    .unwrap();
    (fe, cb)
}

/// Load `tests/models/NAME.toml`.
pub fn model(name: &str) -> ModelFile {
    let path = format!("{}/tests/models/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    ModelFile::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// A run of a model file: the handled events (instant, function) and the state at its end, with
/// the statistics.
pub struct Run {
    pub events: Vec<(f64, usize)>,
    pub q: Vec<f64>,
    pub v: Vec<f64>,
    pub stats: flextrip::mbd::Stats,
}

/// The model `name` integrated to `t_end` (s) in `outputs` communication intervals, at `scale`
/// times the file's tolerances, with its settings changed by `adjust`.
pub fn run_model(
    name: &str,
    t_end: f64,
    outputs: usize,
    scale: f64,
    adjust: impl FnOnce(&mut flextrip::mbd::Settings),
) -> Run {
    use flextrip::mbd::{Integrator, Stop};
    let model = model(name);
    let mut sys = model.build().unwrap();
    let mut set = model.settings.clone();
    adjust(&mut set);
    set.rtol *= scale;
    set.atol_q *= scale;
    set.atol_v *= scale;
    let mut integ = Integrator::new(&mut sys, set).unwrap();
    let mut events = Vec::new();
    for k in 1..=outputs {
        let t_out = k as f64 * t_end / outputs as f64;
        while let Stop::Event { t, index } = integ.advance_to(&mut sys, t_out).unwrap() {
            events.push((t, index));
        }
    }
    let st = integ.state();
    Run {
        events,
        q: st.q.clone(),
        v: st.v.clone(),
        stats: st.stats.clone(),
    }
}

/// The largest difference of two vectors.
pub fn worst(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// A setting switched on and off on one model, against a run at a thousandth of the tolerances with
/// it off: the three runs, the largest difference of the event instants (on against off, s) and
/// each run's largest position difference from the tight run at the end (m or rad).
pub struct Switched {
    pub on: Run,
    pub off: Run,
    pub reference: Run,
    pub worst_t: f64,
    pub dev_on: f64,
    pub dev_off: f64,
}

/// [`Switched`] for the model `name` integrated to `t_end` (s) in `outputs` communication
/// intervals, `switch` setting the compared setting on (true) or off.
pub fn switched(
    name: &str,
    t_end: f64,
    outputs: usize,
    switch: fn(&mut flextrip::mbd::Settings, bool),
) -> Switched {
    let on = run_model(name, t_end, outputs, 1.0, |s| switch(s, true));
    let off = run_model(name, t_end, outputs, 1.0, |s| switch(s, false));
    let reference = run_model(name, t_end, outputs, 1e-3, |s| switch(s, false));
    let times = |r: &Run| r.events.iter().map(|e| e.0).collect::<Vec<_>>();
    let worst_t = worst(&times(&on), &times(&off));
    let (dev_on, dev_off) = (worst(&on.q, &reference.q), worst(&off.q, &reference.q));
    Switched {
        on,
        off,
        reference,
        worst_t,
        dev_on,
        dev_off,
    }
}
