//! A distributed load on a flexible body through a [`ForceCallback`] (issue 4, item 2): a uniform
//! transverse load w on the 10 m cantilever of the spin-up model, hub held at rest, ramped slowly
//! (quasi-static) over 20 s and held. The tip settles at the Euler-Bernoulli static deflection
//! w L^4 / (8 EI) (e.g. Timoshenko & Gere, Mechanics of Materials, cantilever table).

mod common;

use flextrip::flex::ProjectedLoad;
use flextrip::math::Vec2;
use flextrip::mbd::{ForceCallback, Integrator, Profile, Stop};

#[derive(Clone)]
struct Uniform {
    load: ProjectedLoad,
    dof: usize,
    modes: usize,
    w: f64,
}

impl ForceCallback for Uniform {
    fn add_forces(&mut self, t: f64, q: &[f64], _v: &[f64], f: &mut [f64]) {
        let (d, k) = (self.dof, self.modes);
        let scale = self.w * (t / 20.0).min(1.0);
        self.load.add_generalized_force(
            q[d + 2],
            &q[d + 3..d + 3 + k],
            scale,
            &mut f[d..d + 3 + k],
        );
    }
}

#[test]
fn uniform_load_on_a_flexible_cantilever_gives_the_static_deflection() {
    let mut model = common::model("spin_up");
    model.drivers[0].profile = Profile::Polynomial { coeffs: vec![0.0] };
    // 2 % modal damping (the spin-up model is undamped) so that the ramp's small vibration decays
    model.flex_bodies[0].spec.damping_ratios = vec![0.02];
    let spec = model.flex_bodies[0].spec.clone();
    let mut sys = model.build().unwrap();
    let fe = spec.beam_model().unwrap();
    let nodal = fe.distributed_load(0..fe.elements.len(), |_, _| Vec2::new(0.0, 1.0));
    let part = sys.flex_part(0).unwrap();
    let load = part.reduced.project_nodal_load(&nodal).unwrap();
    let (dof, modes) = (sys.body_dof(0), part.reduced.mode_count());
    let tip = part.reduced.nodes.len() - 1;
    let w = 1.0; // N/m
    sys.add_callback(Box::new(Uniform {
        load,
        dof,
        modes,
        w,
    }));
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    assert!(matches!(
        integ.advance_to(&mut sys, 40.0).unwrap(),
        Stop::Reached { .. }
    ));
    let st = integ.state();
    let part = sys.flex_part(0).unwrap();
    let y = part.reduced.nodes[tip]
        .displacement(&st.q[dof + 3..dof + 3 + modes])
        .y;
    let exact = w * 10.0_f64.powi(4) / (8.0 * 1.4e4);
    println!(
        "tip {y:.6} m, w L^4/(8 EI) = {exact:.6} m, rel. error {:.2e}; residual {:.1e}",
        (y - exact).abs() / exact,
        st.stats.max_constraint_residual
    );
    assert!((y - exact).abs() < 0.01 * exact);
    assert!(st.stats.max_constraint_residual < 1e-10);
}
