//! Flexible slider-crank (issue 4, flexible must-show): rigid crank 0.15 m driven at 150 rad/s, steel
//! rod 0.30 m of 6 mm diameter, slider of half the rod mass, rod initially straight — the benchmark of
//! Song & Haug, "Dynamic analysis of planar flexible mechanisms", Comput. Methods Appl. Mech. Eng. 24
//! (1980), used again by Simo & Vu-Quoc and in Bauchau's flexible-mechanism examples. Measured: the
//! midpoint transverse deflection of the rod relative to its chord, divided by the rod length, over
//! the first crank revolution, converged in mesh (4 vs 8 elements), modes (2 vs 4 fixed-interface
//! modes) and tolerance (rtol 1e-6 vs 1e-8).

mod common;

use flextrip::math::cross;
use flextrip::mbd::model_file::{FlexMarkerSpec, ModelFile};
use flextrip::mbd::{Integrator, Stop, System};

/// Midpoint deflection relative to the chord, / L (positive to the left of A -> B).
fn deflection(sys: &System, q: &[f64], v: &[f64]) -> f64 {
    let m = |n: &str| sys.markers[sys.marker_index(n).unwrap()].eval(q, v).r;
    let (a, mid, b) = (m("rod/A"), m("rod/M"), m("rod/B"));
    let chord = b - a;
    cross(chord / chord.norm(), mid - a) / 0.3
}

struct Run {
    /// (crank angle rad, deflection / L).
    samples: Vec<(f64, f64)>,
    max_residual: f64,
    stats: flextrip::mbd::Stats,
}

fn run(elements: usize, modes: usize, rtol: f64) -> Run {
    let mut model: ModelFile = common::model("flexible_slider_crank");
    let fb = &mut model.flex_bodies[0];
    fb.spec.subdivide = elements;
    fb.spec.modes = Some(modes);
    fb.markers
        .insert("M".into(), FlexMarkerSpec::Node(elements / 2));
    fb.markers
        .insert("B".into(), FlexMarkerSpec::Node(elements));
    model.settings.rtol = rtol;
    model.settings.atol_q = 1e-3 * rtol;
    let mut sys = model.build().unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    let w = 150.0;
    let t_rev = 2.0 * std::f64::consts::PI / w;
    let n = 360;
    let mut samples = Vec::with_capacity(n);
    for k in 1..=n {
        let t = t_rev * k as f64 / n as f64;
        assert!(matches!(
            integ.advance_to(&mut sys, t).unwrap(),
            Stop::Reached { .. }
        ));
        let st = integ.state();
        samples.push((w * t, deflection(&sys, &st.q, &st.v)));
    }
    Run {
        samples,
        max_residual: integ.state().stats.max_constraint_residual,
        stats: integ.state().stats.clone(),
    }
}

fn extremes(r: &Run) -> ((f64, f64), (f64, f64)) {
    let mut lo = (0.0, f64::INFINITY);
    let mut hi = (0.0, f64::NEG_INFINITY);
    for &(th, d) in &r.samples {
        if d < lo.1 {
            lo = (th, d);
        }
        if d > hi.1 {
            hi = (th, d);
        }
    }
    (lo, hi)
}

#[test]
fn flexible_slider_crank_midpoint_deflection_converges() {
    let base = run(4, 4, 1e-6);
    let fine = run(8, 4, 1e-6);
    let few = run(4, 2, 1e-6);
    let tight = run(4, 4, 1e-8);
    for r in [&base, &fine, &few, &tight] {
        assert!(r.max_residual < 1e-10, "residual {}", r.max_residual);
    }
    let diff = |a: &Run, b: &Run| {
        a.samples
            .iter()
            .zip(&b.samples)
            .map(|(x, y)| (x.1 - y.1).abs())
            .fold(0.0, f64::max)
    };
    let (lo, hi) = extremes(&fine);
    let amp = lo.1.abs().max(hi.1.abs());
    let deg = |x: f64| x.to_degrees();
    println!(
        "flexible slider-crank (8 el, 4 modes): min deflection/L {:.4e} at crank {:.1} deg, max {:.4e} at {:.1} deg; \
         4-el extremes {:?}; max diff 4 vs 8 el {:.2e}, 2 vs 4 modes {:.2e}, rtol 1e-6 vs 1e-8 {:.2e}; residual {:.1e}",
        lo.1,
        deg(lo.0),
        hi.1,
        deg(hi.0),
        extremes(&base),
        diff(&base, &fine),
        diff(&base, &few),
        diff(&base, &tight),
        fine.max_residual
    );
    println!("stats 4 el: {:?}\nstats 8 el: {:?}", base.stats, fine.stats);
    for (th, d) in fine.samples.iter().step_by(30) {
        println!("crank {:6.1} deg  deflection/L = {d:+.4e}", deg(*th));
    }
    assert!(amp > 1e-4 && amp < 5e-2, "amplitude {amp}");
    assert!(diff(&base, &fine) < 0.05 * amp);
    assert!(diff(&base, &few) < 0.05 * amp);
    assert!(diff(&base, &tight) < 0.02 * amp);
}
