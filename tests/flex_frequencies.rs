//! Full-FE and Craig-Bampton frequencies of straight uniform beams against the Euler-Bernoulli closed
//! forms (issue 3, "Must show" items 1-3).

mod common;

use common::*;
use faer::prelude::Solve;
use flextrip::flex::{BeamModel, CraigBampton, ModeSelection, dofs_of_nodes, fe_omegas};

#[test]
fn clamped_free_full_fe_bending_and_axial_frequencies_issue_3() {
    let fe = beam(20);
    let (k, m) = (fe.stiffness(), fe.mass());
    let fixed = dofs_of_nodes(&[0]);
    let w = fe_omegas(&k, &m, &fixed).unwrap();
    let tol = [1e-5, 1e-4, 1e-4, 1e-4];
    for (n, bl) in CLAMPED_FREE.iter().enumerate() {
        let e = rel(w[n], bending_omega(*bl));
        println!("clamped-free bending mode {}: rel. error {e:.3e}", n + 1);
        assert!(e < tol[n], "mode {} error {e}", n + 1);
    }
    // Axial: hold every transverse DOF so that only the bar modes remain.
    let mut bar_fixed = fixed.clone();
    for node in 1..fe.nodes.len() {
        let [_, v, phi] = BeamModel::node_dofs(node);
        bar_fixed.extend([v, phi]);
    }
    let wa = fe_omegas(&k, &m, &bar_fixed).unwrap()[0];
    let s = steel();
    let exact = std::f64::consts::FRAC_PI_2 * (s.youngs_modulus / s.density).sqrt() / L;
    let e = rel(wa, exact);
    println!("clamped-free first axial mode: rel. error {e:.3e}");
    // Linear bar elements with consistent mass overestimate omega by about (k h)^2 / 24 = 2.6e-4.
    assert!(e < 3e-4, "axial error {e}");
    // The same axial frequency is found in the coupled model.
    let coupled = fe_omegas(&k, &m, &fixed).unwrap();
    assert!(coupled.iter().any(|w| rel(*w, wa) < 1e-9));
}

fn cb_cantilever(modes: usize) -> Vec<f64> {
    let fe = beam(20);
    let tip = dofs_of_nodes(&[20]);
    let cb = CraigBampton::reduce(
        &fe.stiffness(),
        &fe.mass(),
        &dofs_of_nodes(&[0]),
        &tip,
        ModeSelection::Count(modes),
    )
    .unwrap();
    cb.orthogonalize(0).unwrap().omegas
}

#[test]
fn craig_bampton_tip_interface_four_modes_issue_3() {
    let w = cb_cantilever(4);
    assert_eq!(w.len(), 3 + 4);
    let tol = [1e-5, 3e-4, 1e-3, 3e-3];
    for (n, bl) in CLAMPED_FREE.iter().enumerate() {
        let e = rel(w[n], bending_omega(*bl));
        println!(
            "CB (tip + 4 modes) bending mode {}: rel. error {e:.3e}",
            n + 1
        );
        assert!(e < tol[n], "mode {} error {e}", n + 1);
    }
}

#[test]
fn craig_bampton_error_falls_as_modes_are_added() {
    let mut last = [f64::INFINITY; 4];
    for modes in [1, 2, 4, 6, 8] {
        let w = cb_cantilever(modes);
        for n in 0..4 {
            let e = rel(w[n], bending_omega(CLAMPED_FREE[n]));
            println!("CB tip + {modes} modes, bending mode {}: {e:.3e}", n + 1);
            // Rayleigh-Ritz: a larger basis never raises a frequency (1e-12 for round-off).
            assert!(e <= last[n] + 1e-12, "modes {modes}, mode {}", n + 1);
            last[n] = e;
        }
    }
    // With 8 fixed-interface modes all four are within 3e-4 (measured 2.5e-4 for mode 4).
    assert!(last.iter().all(|e| *e < 3e-4), "{last:?}");
}

#[test]
fn free_free_beam_has_three_rigid_modes_then_bending_issue_3() {
    let fe = beam(20);
    let w = fe_omegas(&fe.stiffness(), &fe.mass(), &[]).unwrap();
    let first = bending_omega(FREE_FREE[0]);
    let zeros = w.iter().filter(|w| **w < 1e-3 * first).count();
    println!("free-free lowest omegas (rad/s): {:?}", &w[..6]);
    assert_eq!(zeros, 3, "rigid-body modes");
    for (n, bl) in FREE_FREE.iter().enumerate() {
        let e = rel(w[3 + n], bending_omega(*bl));
        println!("free-free bending mode {}: rel. error {e:.3e}", n + 1);
        assert!(e < 1e-4, "mode {} error {e}", n + 1);
    }
    // The floating CB body (both ends as interface) drops exactly those three.
    let (_, cb) = free_free_cb(6);
    let modal = cb.orthogonalize(3).unwrap();
    assert_eq!(modal.omegas.len(), 6 + 6 - 3);
    for (n, bl) in FREE_FREE.iter().enumerate() {
        let e = rel(modal.omegas[n], bending_omega(*bl));
        println!(
            "free-free CB (both ends + 6 modes) bending mode {}: {e:.3e}",
            n + 1
        );
        // 6 + 6 - 3 = 9 coordinates: a truncation error, not FE error (measured 8.8e-5 .. 1.3e-3).
        assert!(e < 2e-3, "mode {} error {e}", n + 1);
    }
}

#[test]
fn orthogonalization_keeps_frequencies_and_makes_mass_identity() {
    let fe = beam(20);
    let (k, m) = (fe.stiffness(), fe.mass());
    let cb = CraigBampton::reduce(
        &k,
        &m,
        &dofs_of_nodes(&[0]),
        &dofs_of_nodes(&[10, 20]),
        ModeSelection::Count(4),
    )
    .unwrap();
    let modal = cb.orthogonalize(0).unwrap();
    let n = modal.omegas.len();
    assert_eq!(n, 6 + 4);
    // Reduced mass and stiffness in the orthogonal basis: I and diag(omega^2).
    let phi = &modal.shapes;
    let mm = phi.transpose() * (&m * phi);
    let kk = phi.transpose() * (&k * phi);
    let w_max2 = modal.omegas[n - 1].powi(2);
    for i in 0..n {
        for j in 0..n {
            let id = if i == j { 1.0 } else { 0.0 };
            assert!(
                (mm[(i, j)] - id).abs() < 1e-10,
                "M*[{i},{j}] = {}",
                mm[(i, j)]
            );
            let kd = if i == j { modal.omegas[i].powi(2) } else { 0.0 };
            assert!((kk[(i, j)] - kd).abs() < 1e-10 * w_max2, "K*[{i},{j}]");
        }
    }
    // The frequencies are those of the non-orthogonal CB pair (K^, M^): compare Rayleigh quotients
    // of the CB coordinates of each mode, which do not depend on the basis.
    for (c, w) in modal.omegas.iter().enumerate() {
        let x = solve_coordinates(&cb, phi, c);
        let kx = &cb.k_hat * &x;
        let mx = &cb.m_hat * &x;
        let rq = (x.transpose() * &kx)[(0, 0)] / (x.transpose() * &mx)[(0, 0)];
        assert!(rel(rq.sqrt(), *w) < 1e-10, "mode {c}");
    }
}

/// CB coordinates x of FE vector column `c` of `phi`: the boundary rows of the basis are identity,
/// the modal ones follow from M_nn-orthonormality of the fixed-interface modes.
fn solve_coordinates(
    cb: &CraigBampton,
    phi: &flextrip::math::DMat,
    c: usize,
) -> flextrip::math::DMat {
    // Least squares via normal equations Phi_s^T Phi_s x = Phi_s^T v.
    let b = &cb.basis;
    let v = phi.subcols(c, 1).to_owned();
    let ata = b.transpose() * b;
    let atv = b.transpose() * &v;
    ata.partial_piv_lu().solve(&atv)
}
