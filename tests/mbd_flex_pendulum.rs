//! Energy conservation of a flexible body (issue 4): a soft pinned beam swinging under gravity with
//! no modal damping and rho_inf = 1. The kinetic energy (1/2) v^T M(q) v, the strain energy and the
//! gravity potential of the deformed body ([`System::mechanical_energy`]) must stay constant, which
//! checks M(q), the quadratic-velocity forces (Q_v = dT/dxi - M_dot xi_dot), the elastic forces and
//! the gravity forces of the floating frame against each other.

mod common;

use flextrip::mbd::{Integrator, Stop, System};

#[test]
fn flexible_pendulum_conserves_energy() {
    let model = common::model("flexible_pendulum");
    let mut sys: System = model.build().unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    let e0 = {
        let st = integ.state();
        sys.mechanical_energy(&st.q, &st.v)
    };
    let (mut drift, mut max_strain): (f64, f64) = (0.0, 0.0);
    let scale = 1.0 * 9.81 * 0.5; // m g L/2: the energy exchanged in the swing, J
    for k in 1..=200 {
        let t = 0.01 * k as f64;
        assert!(matches!(
            integ.advance_to(&mut sys, t).unwrap(),
            Stop::Reached { .. }
        ));
        let st = integ.state();
        drift = drift.max((sys.mechanical_energy(&st.q, &st.v) - e0).abs() / scale);
        let part = sys.flex_part(0).unwrap();
        let d = sys.body_dof(0);
        let k = part.reduced.mode_count();
        max_strain = max_strain.max(part.reduced.strain_energy(&st.q[d + 3..d + 3 + k]));
    }
    let st = integ.state();
    println!(
        "flexible pendulum over 2 s: max |E - E0| / (m g L/2) = {drift:.2e}, max strain energy {max_strain:.3e} J; {:?}",
        st.stats
    );
    assert!(max_strain > 1e-3 * scale, "the beam must actually bend");
    assert!(drift < 1e-5);
    assert!(st.stats.max_constraint_residual < 1e-10);
}
