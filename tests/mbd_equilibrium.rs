//! Static equilibrium (issue 5, E1/E2): a lever pressed by a preloaded rotational spring onto a
//! compliant Hertz contact (`tests/models/lever_contact.toml`) against the scalar equilibrium
//! k phi + T0 = L cos(phi) k_c (-L sin(phi))^1.5 solved by bisection; the pivot reaction equals the
//! contact force; `settle_text` writes the settled angle back into the file text. A von Mises truss
//! of two flexible bars (`tests/models/von_mises_truss.toml`) against its analytic load-deflection
//! curve: settled up to its limit load, refused past it with the snap-through mode.

mod common;

use flextrip::mbd::{MbsProblem, System, Topology, settle_text, static_equilibrium};

const K: f64 = 0.1;
const T0: f64 = 0.05;
const L: f64 = 0.02;
const KC: f64 = 1e8;

/// Lever angle (rad) of the analytic equilibrium, by bisection on [-0.1, 0].
fn analytic_phi() -> f64 {
    let g = |phi: f64| K * phi + T0 - L * phi.cos() * KC * (-L * phi.sin()).max(0.0).powf(1.5);
    let (mut a, mut b) = (-0.1_f64, 0.0_f64);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if g(m) > 0.0 { b = m } else { a = m }
    }
    0.5 * (a + b)
}

/// The test model `name` built, with its initial topology and positions.
fn start(name: &str) -> (System, Topology, Vec<f64>) {
    let sys = common::model(name).build().unwrap();
    let topo = sys.initial_topology();
    let (q, _) = sys.initial_state();
    (sys, topo, q)
}

#[test]
fn lever_on_a_spring_and_a_compliant_contact_settles_at_the_analytic_angle() {
    let (mut sys, topo, mut q) = start("lever_contact");
    let rep = static_equilibrium(&mut sys, 0.0, &mut q, &topo, 1e-10, 100).unwrap();
    let lever = sys.body_index("lever").unwrap();
    let phi = q[sys.body_dof(lever) + 2];
    let phi_ref = analytic_phi();
    let v = vec![0.0; q.len()];
    let c = sys.contact_index("contact").unwrap();
    let f_c = sys.contact_force(c, &q, &v, &topo);
    let reaction = rep.lambda.iter().map(|l| l * l).sum::<f64>().sqrt();
    println!(
        "phi = {phi:.12e} rad (analytic {phi_ref:.12e}), F_c = {f_c:.6} N, |lambda| = {reaction:.6} N, {} iterations, residual {:.2e}",
        rep.iterations, rep.residual
    );
    assert!(
        (phi - phi_ref).abs() < 1e-9 * phi_ref.abs().max(1e-6),
        "phi {phi} vs {phi_ref}"
    );
    assert!(rep.residual <= 1e-10);
    // the spring is a pure torque: the pivot carries the contact force
    assert!(
        (reaction - f_c).abs() < 1e-6 * f_c,
        "pivot {reaction} vs contact {f_c}"
    );
    assert!(f_c > 2.0 && f_c < 3.0, "contact force {f_c}");
}

#[test]
fn settle_writes_the_equilibrium_back_into_the_model_text() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/models/lever_contact.toml"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let (new, rep) = settle_text(&text, None).unwrap();
    assert!(rep.residual <= flextrip::mbd::SETTLE_TOL);
    // comments are kept, the angle line is replaced
    assert!(new.contains("# settled value written here by `flextrip settle`"));
    assert_eq!(new.lines().count(), text.lines().count());
    let model = flextrip::mbd::model_file::ModelFile::parse(&new).unwrap();
    let phi = model.bodies[0].angle;
    assert!((phi - analytic_phi()).abs() < 1e-9 * phi.abs());
    // settling the settled file changes nothing: it is already in equilibrium
    let (again, rep2) = settle_text(&new, None).unwrap();
    assert!(rep2.iterations <= 2, "{} iterations", rep2.iterations);
    let phi2 = flextrip::mbd::model_file::ModelFile::parse(&again)
        .unwrap()
        .bodies[0]
        .angle;
    assert!((phi2 - phi).abs() < 1e-12);
}

/// A body under gravity with nothing to hold it (the ball of `falling_stop.toml`, its floor stop
/// inactive at the start) has no static equilibrium: the solver says so, with the residual it
/// reached, instead of the message of a failed projection onto the constraints that it gave before.
#[test]
fn a_body_with_nothing_to_hold_it_is_reported_as_having_no_static_equilibrium() {
    let (mut sys, topo, mut q) = start("falling_stop");
    let err = static_equilibrium(&mut sys, 0.0, &mut q, &topo, 1e-10, 50).unwrap_err();
    let msg = err.to_string();
    println!("{msg}");
    match err {
        flextrip::mbd::MbdError::NoEquilibrium {
            residual,
            constraint_residual,
            ..
        } => {
            // the weight (9.81 N) stands unbalanced: the residual relative to it is 1
            assert!((residual - 1.0).abs() < 1e-12, "residual {residual}");
            assert!(constraint_residual <= 1e-12);
        }
        other => panic!("expected NoEquilibrium, got {other:?}"),
    }
    assert!(msg.contains("no static equilibrium found"), "{msg}");
    assert!(!msg.contains("projected"), "{msg}");
}

/// The breaker's mechanism (`fmu/resources/mccb.toml`) with both toggle links five times softer
/// (E 42 GPa) and their modal start coordinates zeroed, settled from there (what `flextrip settle`
/// does for an edited file): the full Newton step overshoots at first, and with a shifted step in its
/// place the iteration converged only linearly (15 iterations); halving the Newton step instead keeps
/// it quadratic (8 iterations measured; 5 since the projection onto the constraints uses the mass
/// metric).
#[test]
fn the_mechanism_with_softer_links_settles_in_a_few_newton_iterations() {
    let mut model = flextrip::mbd::model_file::ModelFile::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fmu/resources/mccb.toml"
    ))
    .unwrap();
    let mut softened = 0;
    for b in &mut model.flex_bodies {
        if b.spec.name.ends_with("_link") {
            for s in &mut b.spec.sections {
                s.youngs_modulus *= 0.2;
            }
            b.modal.iter_mut().for_each(|x| *x = 0.0);
            softened += 1;
        }
    }
    assert_eq!(softened, 2);
    let mut sys = model.build().unwrap();
    let topo = sys.initial_topology();
    let (mut q, _) = sys.initial_state();
    let rep = static_equilibrium(&mut sys, 0.0, &mut q, &topo, 1e-12, 200).unwrap();
    println!(
        "settled in {} iterations, force residual {:.2e}, constraint residual {:.2e}",
        rep.iterations, rep.residual, rep.constraint_residual
    );
    assert!(rep.iterations <= 10, "{} iterations", rep.iterations);
}

/// Half span a, apex rise h0 (m) and axial stiffness EA (N) of `tests/models/von_mises_truss.toml`.
const TRUSS_A: f64 = 0.05;
const TRUSS_H0: f64 = 0.002;
const TRUSS_EA: f64 = 2.1e11 * 6.4e-5;

/// The load the truss holds with its apex at height h (m): P(h) = 2 k (L0 - L) h / L, N.
fn truss_load(h: f64) -> f64 {
    let l0 = TRUSS_A.hypot(TRUSS_H0);
    let l = TRUSS_A.hypot(h);
    2.0 * TRUSS_EA / l0 * (l0 - l) * h / l
}

/// The apex height of the maximum of P(h) on (0, h0) (golden section) and the limit load there.
fn truss_limit() -> (f64, f64) {
    let (mut a, mut b) = (0.0, TRUSS_H0);
    let g = 0.5 * (5.0_f64.sqrt() - 1.0);
    for _ in 0..200 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if truss_load(c) > truss_load(d) {
            b = d
        } else {
            a = c
        }
    }
    let h = 0.5 * (a + b);
    (h, truss_load(h))
}

/// The apex height of the stable equilibrium under the load p (N): the root of P(h) = p between the
/// limit point and h0 (bisection; P falls from the limit load to 0 there).
fn truss_stable_height(p: f64) -> f64 {
    let (mut a, mut b) = (truss_limit().0, TRUSS_H0);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if truss_load(m) > p { a = m } else { b = m }
    }
    0.5 * (a + b)
}

/// The truss under the downward load p (N) at its apex, solved from the undeformed arch: the apex
/// height (m), or the solver's error.
fn settle_truss(p: f64) -> Result<f64, flextrip::mbd::MbdError> {
    use flextrip::mbd::Profile;
    use flextrip::mbd::model_file::ForceSpec;
    let mut model = common::model("von_mises_truss");
    match &mut model.forces[0] {
        ForceSpec::Force { profile, .. } => *profile = Profile::Constant { value: p },
        other => panic!("the truss's load is not a point force: {other:?}"),
    }
    let mut sys = model.build().unwrap();
    let topo = sys.initial_topology();
    let (mut q, _) = sys.initial_state();
    static_equilibrium(&mut sys, 0.0, &mut q, &topo, 1e-10, 200)?;
    let apex = sys.marker_index("left_bar/B").unwrap();
    Ok(sys.markers[apex].eval(&q, &vec![0.0; q.len()]).r.y)
}

/// Below its limit load the flexible truss settles on the stable branch of the analytic P(h), up to
/// 0.999 of the limit load: the bars' axial stiffness and the rotation of their frames are what the
/// toggle of the breaker rests on. Before the projection onto the constraints used the mass metric,
/// the solve from the undeformed arch failed at 0.98 of the limit load (200 iterations).
#[test]
fn a_von_mises_truss_below_its_limit_load_settles_at_the_analytic_apex_height() {
    let (h_cr, p_max) = truss_limit();
    println!(
        "limit load {p_max:.3} N at h = {:.6} mm (shallow-arch estimate {:.3} N)",
        h_cr * 1e3,
        2.0 / (3.0 * 3.0_f64.sqrt()) * TRUSS_EA / TRUSS_A.hypot(TRUSS_H0) * TRUSS_H0.powi(3)
            / (TRUSS_A * TRUSS_A + TRUSS_H0 * TRUSS_H0)
    );
    for frac in [0.3, 0.7, 0.9, 0.98, 0.995, 0.999] {
        let p = frac * p_max;
        let h = settle_truss(p).unwrap_or_else(|e| panic!("{frac} P_max: {e}"));
        let h_ref = truss_stable_height(p);
        println!(
            "P = {frac} P_max = {p:.3} N: apex {:.6} mm, analytic {:.6} mm, difference {:.2e} m",
            h * 1e3,
            h_ref * 1e3,
            h - h_ref
        );
        // measured: at most 1.9e-13 m (0.9 P_max; the force tolerance 1e-10 of the solve)
        assert!(
            (h - h_ref).abs() < 1e-8 * TRUSS_H0,
            "{frac}: {h} vs {h_ref}"
        );
    }
}

/// Past its limit load the truss has no equilibrium near the arch (it snaps through): the solver says
/// so, and names the reason, a negative eigenvalue of the static stiffness in a mode shared by both
/// bars. From 1.001 of the analytic limit load on: with 0.999 settling (the test above), the engine's
/// limit load is the analytic one to 0.1 %.
#[test]
fn a_von_mises_truss_past_its_limit_load_is_refused_with_its_snap_through_mode() {
    let (_, p_max) = truss_limit();
    for frac in [1.001, 1.02, 1.2, 2.0] {
        let err = settle_truss(frac * p_max).unwrap_err();
        let msg = err.to_string();
        println!("{frac} P_max: {msg}");
        match err {
            flextrip::mbd::MbdError::NoEquilibrium {
                softest: Some(mode),
                ..
            } => {
                assert!(mode.omega2 < -1e-12 * mode.scale, "{mode:?}");
                let names: Vec<&str> = mode.parts.iter().map(|(n, _)| n.as_str()).collect();
                assert_eq!(names.len(), 2, "{mode:?}");
                assert!(names.contains(&"left_bar") && names.contains(&"right_bar"));
                assert!(
                    mode.parts.iter().all(|(_, s)| (s - 0.5).abs() < 0.1),
                    "{mode:?}"
                );
            }
            other => panic!("expected NoEquilibrium with its softest mode, got {other:?}"),
        }
        assert!(msg.contains("negative eigenvalue"), "{msg}");
        assert!(msg.contains("snaps"), "{msg}");
    }
}
