//! Spin-up beam (issue 4, flexible must-show): Kane, Ryan & Banerjee, "Dynamics of a cantilever beam
//! attached to a moving base", J. Guidance 10(2), 1987, and Simo & Vu-Quoc, "On the dynamics of
//! flexible beams under large overall motions — the plane case", J. Appl. Mech. 53, 1986. A 10 m
//! cantilever is spun up to W = 6 rad/s in T = 15 s (above its first bending frequency, 3.8 rad/s);
//! no modal damping, as in the references.
//! With geometric (centrifugal) stiffening the tip deflection in the hub frame stays bounded and
//! returns toward zero after the spin-up; the linear floating-frame model without it diverges.

mod common;

use flextrip::mbd::model_file::ModelFile;
use flextrip::mbd::{Integrator, MbdError, Stop, System};

struct Run {
    /// (time s, tip deflection in the hub frame m).
    samples: Vec<(f64, f64)>,
    max_residual: f64,
    error: Option<MbdError>,
}

fn tip_deflection(sys: &System, q: &[f64]) -> f64 {
    let part = sys.flex_part(0).unwrap();
    let d = sys.body_dof(0);
    let k = part.reduced.mode_count();
    let tip = part.reduced.nodes.len() - 1;
    part.reduced.nodes[tip].displacement(&q[d + 3..d + 3 + k]).y
}

fn run(elements: usize, modes: usize, rtol: f64, geometric: bool, t_end: f64) -> Run {
    let mut model: ModelFile = common::model("spin_up");
    let fb = &mut model.flex_bodies[0];
    fb.spec.subdivide = elements;
    fb.spec.modes = Some(modes);
    fb.geometric_stiffening = geometric;
    model.settings.rtol = rtol;
    let mut sys = model.build().unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    let mut samples = Vec::new();
    let n = (t_end / 0.05).round() as usize;
    let mut error = None;
    for i in 1..=n {
        let t = t_end * i as f64 / n as f64;
        match integ.advance_to(&mut sys, t) {
            Ok(Stop::Reached { .. }) => {}
            Ok(other) => panic!("unexpected stop {other:?}"),
            Err(e) => {
                error = Some(e);
                break;
            }
        }
        let d = tip_deflection(&sys, &integ.state().q);
        samples.push((t, d));
        if d.abs() > 20.0 {
            break;
        }
    }
    Run {
        samples,
        max_residual: integ.state().stats.max_constraint_residual,
        error,
    }
}

fn peak(r: &Run) -> (f64, f64) {
    r.samples
        .iter()
        .copied()
        .fold((0.0, 0.0), |a, s| if s.1.abs() > a.1.abs() { s } else { a })
}

#[test]
fn spin_up_beam_with_geometric_stiffening_stays_bounded_and_converges() {
    let t_end = 25.0;
    let base = run(8, 4, 1e-6, true, t_end);
    let fine = run(16, 4, 1e-6, true, t_end);
    let few = run(8, 2, 1e-6, true, t_end);
    let tight = run(8, 4, 1e-8, true, t_end);
    for r in [&base, &fine, &few, &tight] {
        assert!(r.error.is_none(), "{:?}", r.error);
        assert_eq!(r.samples.len(), 500);
        assert!(r.max_residual < 1e-10, "residual {}", r.max_residual);
    }
    let (tp, dp) = peak(&base);
    let diff = |a: &Run, b: &Run| {
        a.samples
            .iter()
            .zip(&b.samples)
            .map(|(x, y)| (x.1 - y.1).abs())
            .fold(0.0, f64::max)
    };
    let (d_mesh, d_modes, d_tol) = (diff(&base, &fine), diff(&base, &few), diff(&base, &tight));
    let late = base
        .samples
        .iter()
        .filter(|s| s.0 > 20.0)
        .map(|s| s.1.abs())
        .fold(0.0, f64::max);
    println!(
        "spin-up with stiffening: peak tip deflection {dp:.4} m at t = {tp:.2} s (16 el: {:?}); \
         max diff 8 vs 16 el {d_mesh:.2e} m, 4 vs 2 modes {d_modes:.2e} m, rtol 1e-6 vs 1e-8 \
         {d_tol:.2e} m; max |tip| for t > 20 s {late:.4} m; residual {:.1e}",
        peak(&fine),
        base.max_residual
    );
    for (t, d) in base.samples.iter().step_by(20) {
        println!("t = {t:6.2} s  tip = {d:+.5} m");
    }
    // bounded, peaking during the ramp, and returning toward zero at constant speed
    assert!(dp.abs() > 0.1 && dp.abs() < 2.0);
    assert!(tp > 2.0 && tp < 12.0);
    assert!(late < 0.5 * dp.abs());
    // converged in mesh, modes and tolerance
    assert!(d_mesh < 0.02 * dp.abs());
    assert!(d_modes < 0.05 * dp.abs());
    assert!(d_tol < 0.01 * dp.abs());
}

#[test]
fn spin_up_beam_without_geometric_stiffening_diverges() {
    let r = run(8, 4, 1e-6, false, 25.0);
    let (tp, dp) = peak(&r);
    println!(
        "spin-up without stiffening: max |tip| {:.3} m at t = {tp:.2} s, stopped: {:?}",
        dp.abs(),
        r.error
    );
    assert!(dp.abs() > 10.0 || r.error.is_some());
}
