//! Geometric stiffening (issue 3): the first bending frequency of a rotating cantilever rises with spin
//! speed as in the published tables, and an axially loaded beam follows the closed form.

mod common;

use common::*;
use flextrip::flex::{
    BeamModel, ModeSelection, Reduction, UnitLoad, dofs_of_nodes, fe_omegas,
    unit_geometric_stiffness,
};
use flextrip::math::{DMat, Vec2};

/// Non-dimensional fundamental flapwise frequency omega sqrt(rho A L^4 / EI) of a uniform cantilever
/// rotating about its root (zero hub radius) at the non-dimensional speed
/// Omega sqrt(rho A L^4 / EI): Hodges, D.H. and Rutkowski, M.J., "Free-vibration analysis of rotating
/// beams by a variable-order finite-element method", AIAA Journal 19(11), 1459-1466, 1981, Table 1;
/// the same values are in Wright, A.D., Smith, C.E., Thresher, R.W. and Wang, J.L.C., "Vibration
/// modes of centrifugally stiffened beams", J. Appl. Mech. 49, 197-202, 1982.
const HODGES_RUTKOWSKI_1981: [(f64, f64); 8] = [
    (0.0, 3.5160),
    (1.0, 3.6817),
    (2.0, 4.1373),
    (3.0, 4.7973),
    (4.0, 5.5850),
    (6.0, 7.3604),
    (8.0, 9.2568),
    (10.0, 11.2023),
];

#[test]
fn rotating_cantilever_first_frequency_follows_published_table_issue_3() {
    // The planar model bends in the plane of rotation (lead-lag). For the inextensible beam the
    // in-plane and out-of-plane (tabulated, flapwise) fundamental frequencies obey
    // omega_lag^2 = omega_flap^2 - Omega^2 (centrifugal softening), which we use to compare.
    let fe = beam(20);
    let body = Reduction::new(&[0], &[20], ModeSelection::Count(8))
        .reduce("blade", &fe)
        .unwrap();
    let geo = body.geometric.as_ref().unwrap();
    let s = steel();
    let t0 = (s.mass_per_length() * L.powi(4) / s.bending_stiffness()).sqrt();
    let k = body.mode_count();
    let inv = &body.invariants;
    let mut kg = DMat::zeros(k, k);
    let mut last = 0.0;
    for (lambda, table) in HODGES_RUTKOWSKI_1981 {
        let omega = lambda / t0;
        geo.assemble(omega, Vec2::zeros(), &[], &mut kg);
        // Linearized modal equations at constant spin (frame held by a motor):
        // q'' + 2 Omega G q' + (K_qq + K_geo - Omega^2 M_qq) q = 0, first order form.
        let mut a = DMat::zeros(2 * k, 2 * k);
        for i in 0..k {
            a[(i, k + i)] = 1.0;
            for j in 0..k {
                a[(k + i, j)] = -(body.modal_stiffness[(i, j)] + kg[(i, j)]
                    - omega * omega * inv.modal_mass[(i, j)]);
                a[(k + i, k + j)] = -2.0 * omega * inv.coriolis[(i, j)];
            }
        }
        let eig = a.eigenvalues().unwrap();
        let lag = eig
            .iter()
            .map(|z| z.im.abs())
            .filter(|w| *w > 1e-6)
            .fold(f64::INFINITY, f64::min);
        let flap = (lag * lag + omega * omega).sqrt() * t0;
        let e = rel(flap, table);
        println!(
            "spin {lambda:>4}: omega_lag*t0 = {:.4}, sqrt(omega_lag^2 + Omega^2)*t0 = {flap:.4}, \
             table {table:.4}, rel. error {e:.2e}",
            lag * t0
        );
        assert!(e < 2e-4, "spin {lambda}: {flap} vs {table}");
        assert!(flap > last);
        last = flap;
        // Without the geometric stiffness the linear floating frame softens and, above the first
        // bending frequency (lambda > 3.516), diverges: K_qq - Omega^2 M_qq is indefinite.
        let soft = DMat::from_fn(k, k, |i, j| {
            body.modal_stiffness[(i, j)] - omega * omega * inv.modal_mass[(i, j)]
        });
        let lowest = soft.self_adjoint_eigenvalues(faer::Side::Lower).unwrap()[0];
        assert_eq!(lowest < 0.0, lambda > 3.5160, "spin {lambda}");
    }
}

#[test]
fn axial_end_load_stiffens_pinned_beam_as_closed_form() {
    // Pinned-pinned beam, axial force P at the roller end: omega^2 = omega_0^2 (1 + P L^2 / (pi^2 EI)),
    // omega_0 = (pi / L)^2 sqrt(EI / rho A); compression P = -pi^2 EI / L^2 buckles it (omega -> 0).
    let n = 20;
    let fe: BeamModel = beam(n);
    let s = steel();
    let pi = std::f64::consts::PI;
    let [u0, v0, _] = BeamModel::node_dofs(0);
    let [_, vn, _] = BeamModel::node_dofs(n);
    let supports = vec![u0, v0, vn];
    let kg = unit_geometric_stiffness(
        &fe,
        &supports,
        &UnitLoad::NodeForce {
            node: n,
            direction: Vec2::x(),
        },
    )
    .unwrap();
    let (k, m) = (fe.stiffness(), fe.mass());
    let pcr = pi * pi * s.bending_stiffness() / (L * L);
    let w0 = (pi / L).powi(2) * (s.bending_stiffness() / s.mass_per_length()).sqrt();
    for ratio in [-0.5, 0.0, 0.5, 2.0] {
        let p = ratio * pcr;
        let kt = DMat::from_fn(k.nrows(), k.ncols(), |i, j| k[(i, j)] + p * kg[(i, j)]);
        let w = fe_omegas(&kt, &m, &supports).unwrap()[0];
        let exact = w0 * (1.0 + ratio).sqrt();
        let e = rel(w, exact);
        println!("P/P_cr = {ratio:>4}: rel. error {e:.2e}");
        assert!(e < 1e-5, "P/Pcr {ratio}: {w} vs {exact}");
    }
    // The clamped-frame path: dofs_of_nodes is the clamp of a node.
    assert_eq!(dofs_of_nodes(&[2]), vec![6, 7, 8]);
}

#[test]
fn unit_load_axial_forces_match_closed_forms() {
    // Cantilever along +x clamped at x = 0: the centrifugal case (1 rad/s) has
    // N(x) = rho A (L^2 - x^2) / 2; a frame acceleration of 1 m/s^2 along -x loads it with +rho A
    // along x, N(x) = rho A (L - x). K_g from the static unit solution must equal K_g of these laws.
    let fe = beam(10);
    let mu = steel().mass_per_length();
    let supports = dofs_of_nodes(&[0]);
    let x = |e: usize, xi: f64| {
        fe.nodes[fe.elements[e].nodes[0]].x * (1.0 - xi) + fe.nodes[fe.elements[e].nodes[1]].x * xi
    };
    let cases = [
        (
            UnitLoad::Centrifugal,
            fe.geometric_stiffness(|e, xi| 0.5 * mu * (L * L - x(e, xi).powi(2))),
        ),
        (
            UnitLoad::FrameAcceleration {
                direction: -Vec2::x(),
            },
            fe.geometric_stiffness(|e, xi| mu * (L - x(e, xi))),
        ),
        (
            UnitLoad::NodeForce {
                node: 10,
                direction: Vec2::x(),
            },
            fe.geometric_stiffness(|_, _| 1.0),
        ),
    ];
    for (load, exact) in cases {
        let kg = unit_geometric_stiffness(&fe, &supports, &load).unwrap();
        let scale = (0..kg.nrows())
            .map(|i| exact[(i, i)].abs())
            .fold(0.0, f64::max);
        for i in 0..kg.nrows() {
            for j in 0..kg.ncols() {
                assert!(
                    (kg[(i, j)] - exact[(i, j)]).abs() < 1e-9 * scale,
                    "{load:?} [{i},{j}]"
                );
            }
        }
    }
}
