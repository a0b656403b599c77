//! Static equilibrium (issue 5, E1/E2): a lever pressed by a preloaded rotational spring onto a
//! compliant Hertz contact (`tests/models/lever_contact.toml`) against the scalar equilibrium
//! k phi + T0 = L cos(phi) k_c (-L sin(phi))^1.5 solved by bisection; the pivot reaction equals the
//! contact force; `settle_text` writes the settled angle back into the file text.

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
/// it quadratic (8 iterations measured).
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
