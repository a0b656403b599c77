//! The reduced floating-frame body: inertia invariants of a uniform straight beam against closed
//! forms, the Coriolis matrix, M(q), quadratic-velocity forces against finite differences of M(q),
//! node Jacobians, and load projection against static beam formulas (issue 3).

mod common;

use common::*;
use flextrip::flex::{ModeSelection, ReducedBody, Reduction};
use flextrip::math::{DMat, Vec2};

/// Cantilever clamped at x = 0, no interface: the pure fixed-interface (cantilever) FE modes.
fn cantilever_modes(modes: usize) -> ReducedBody {
    Reduction::new(&[0], &[], ModeSelection::Count(modes))
        .reduce("cantilever", &beam(20))
        .unwrap()
}

fn sigma(bl: f64) -> f64 {
    (bl.sinh() - bl.sin()) / (bl.cosh() + bl.cos())
}

#[test]
fn invariants_of_uniform_cantilever_match_closed_forms_issue_3() {
    let body = cantilever_modes(10);
    let inv = &body.invariants;
    let s = steel();
    let mu = s.mass_per_length();
    let m = mu * L;
    assert!(rel(inv.mass, m) < 1e-14);
    assert!(rel(inv.first_moment.x, m * L / 2.0) < 1e-14 && inv.first_moment.y.abs() < 1e-14 * m);
    assert!(rel(inv.polar_moment, m * L * L / 3.0) < 1e-13);
    // Bending modes 1 and 2 (psi = cosh - cos - sigma (sinh - sin), int psi^2 = L):
    // E_bar_y = sqrt(m) 2 sigma / (beta L), g0 = sqrt(m) 2 L / (beta L)^2, J1 = 0, E_bar_x = 0.
    for (n, &bl) in CLAMPED_FREE.iter().enumerate().take(2) {
        let ey = inv.modal_first_moment[1][n];
        let sign = ey.signum();
        let e1 = rel(sign * ey, m.sqrt() * 2.0 * sigma(bl) / bl);
        let e2 = rel(
            sign * inv.rotation_coupling[n],
            m.sqrt() * 2.0 * L / (bl * bl),
        );
        println!(
            "bending mode {}: E_bar_y rel. error {e1:.2e}, g0 rel. error {e2:.2e}",
            n + 1
        );
        assert!(e1 < 1e-6 && e2 < 1e-6, "mode {}", n + 1);
        assert!(inv.modal_first_moment[0][n].abs() < 1e-12 * m.sqrt());
        assert!(inv.polar_moment_modal[n].abs() < 1e-12 * m.sqrt() * L);
    }
    // First axial mode u = sqrt(2/m) sin(pi x / 2L): E_bar_x = sqrt(2m) 2/pi, J1 = sqrt(2m) 8L/pi^2.
    let pi = std::f64::consts::PI;
    let ax = (0..body.mode_count())
        .max_by(|a, b| {
            let f = |j: usize| inv.modal_first_moment[0][j].abs();
            f(*a).total_cmp(&f(*b))
        })
        .unwrap();
    let ex = inv.modal_first_moment[0][ax];
    let e3 = rel(ex.abs(), (2.0 * m).sqrt() * 2.0 / pi);
    let e4 = rel(
        ex.signum() * inv.polar_moment_modal[ax],
        (2.0 * m).sqrt() * 8.0 * L / pi / pi,
    );
    println!("axial mode (index {ax}): E_bar_x rel. error {e3:.2e}, J1 rel. error {e4:.2e}");
    assert!(e3 < 1e-5 && e4 < 1e-5);
    // Modal mass identity, Coriolis skew, and zero between two pure bending modes.
    let k = body.mode_count();
    for i in 0..k {
        for j in 0..k {
            let id = if i == j { 1.0 } else { 0.0 };
            assert!((inv.modal_mass[(i, j)] - id).abs() < 1e-10);
            assert!((inv.coriolis[(i, j)] + inv.coriolis[(j, i)]).abs() < 1e-15);
        }
    }
    assert!(inv.coriolis[(0, 1)].abs() < 1e-12);
    // Bending-axial coupling G_1a = int rho A v_1 u_a dx, by direct integration of the analytic shapes
    // (composite Simpson, 2000 intervals) with the signs of the FE modes.
    let (bl, n_int) = (CLAMPED_FREE[0], 2000);
    let psi = |x: f64| {
        let z = bl * x / L;
        z.cosh() - z.cos() - sigma(bl) * (z.sinh() - z.sin())
    };
    let f = |x: f64| psi(x) * (pi * x / (2.0 * L)).sin();
    let h = L / n_int as f64;
    let simpson: f64 = (0..=n_int)
        .map(|i| {
            let w = if i == 0 || i == n_int {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            w * f(i as f64 * h)
        })
        .sum::<f64>()
        * h
        / 3.0;
    let signs = inv.modal_first_moment[1][0].signum() * ex.signum();
    let g_exact = signs * 2f64.sqrt() / L * simpson;
    let e5 = rel(inv.coriolis[(0, ax)], g_exact);
    println!(
        "Coriolis G(bending 1, axial 1) = {:.6e}, rel. error {e5:.2e}",
        inv.coriolis[(0, ax)]
    );
    assert!(e5 < 1e-5);
}

fn floating() -> ReducedBody {
    Reduction::new(&[], &[0, 20], ModeSelection::Count(6))
        .reduce("link", &beam(20))
        .unwrap()
}

#[test]
fn floating_body_modes_satisfy_mean_axis_conditions() {
    let body = floating();
    let inv = &body.invariants;
    // Modes orthogonal to the rigid modes: no modal first moment, no rotation coupling.
    for j in 0..body.mode_count() {
        assert!(inv.modal_first_moment[0][j].abs() < 1e-9);
        assert!(inv.modal_first_moment[1][j].abs() < 1e-9);
        assert!(inv.rotation_coupling[j].abs() < 1e-9);
    }
}

fn sample_q(k: usize, scale: f64) -> Vec<f64> {
    (0..k)
        .map(|j| scale * ((j as f64 + 1.3) * 2.1).sin())
        .collect()
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_issue_3() {
    for body in [floating(), cantilever_modes(6)] {
        let n = body.coordinate_count();
        let mut m = DMat::zeros(n, n);
        for (theta, scale) in [(0.0, 0.0), (0.7, 0.01), (-2.5, 0.1)] {
            let q = sample_q(body.mode_count(), scale);
            body.mass_matrix(theta, &q, &mut m);
            for i in 0..n {
                for j in 0..n {
                    assert_eq!(m[(i, j)], m[(j, i)]);
                }
            }
            let eig = m.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
            println!(
                "{}: theta {theta}, smallest eigenvalue of M(q) {:.3e}",
                body.name, eig[0]
            );
            assert!(eig[0] > 0.0);
        }
    }
}

/// T(xi, xi_dot) = 1/2 xi_dot^T M(xi) xi_dot.
fn kinetic(body: &ReducedBody, xi: &[f64], v: &[f64]) -> f64 {
    let n = body.coordinate_count();
    let mut m = DMat::zeros(n, n);
    body.mass_matrix(xi[2], &xi[3..], &mut m);
    let mut t = 0.0;
    for i in 0..n {
        for j in 0..n {
            t += 0.5 * v[i] * m[(i, j)] * v[j];
        }
    }
    t
}

#[test]
fn quadratic_velocity_forces_are_lagrange_consistent_with_mass_matrix() {
    for body in [floating(), cantilever_modes(6)] {
        let n = body.coordinate_count();
        let k = body.mode_count();
        let mut xi = vec![0.1, -0.2, 0.8];
        xi.extend(sample_q(k, 0.05));
        let mut v = vec![0.3, 0.5, 7.0];
        v.extend(sample_q(k, 2.0).iter().rev());
        let mut qv = vec![0.0; n];
        body.quadratic_velocity_forces(xi[2], v[2], &xi[3..], &v[3..], &mut qv);
        // Q_v = dT/dxi - (dM/dxi . xi_dot) xi_dot, by central differences.
        let eps = 1e-6;
        let shifted = |dir: &[f64], s: f64| -> Vec<f64> {
            xi.iter().zip(dir).map(|(a, d)| a + s * d).collect()
        };
        let mut mp = DMat::zeros(n, n);
        let mut mm = DMat::zeros(n, n);
        let xp = shifted(&v, eps);
        let xm = shifted(&v, -eps);
        body.mass_matrix(xp[2], &xp[3..], &mut mp);
        body.mass_matrix(xm[2], &xm[3..], &mut mm);
        let scale: f64 = qv.iter().map(|x| x.abs()).fold(0.0, f64::max);
        for i in 0..n {
            let mut e = vec![0.0; n];
            e[i] = 1.0;
            let dt = (kinetic(&body, &shifted(&e, eps), &v)
                - kinetic(&body, &shifted(&e, -eps), &v))
                / (2.0 * eps);
            let mdot_v: f64 = (0..n)
                .map(|j| (mp[(i, j)] - mm[(i, j)]) / (2.0 * eps) * v[j])
                .sum();
            let fd = dt - mdot_v;
            assert!(
                (qv[i] - fd).abs() < 1e-6 * scale,
                "{} coord {i}: {} vs {fd}",
                body.name,
                qv[i]
            );
        }
    }
}

#[test]
fn node_jacobian_and_bias_match_finite_differences() {
    let body = floating();
    let n = body.coordinate_count();
    let k = body.mode_count();
    let mut xi = vec![0.1, -0.2, 0.8];
    xi.extend(sample_q(k, 0.01));
    let pos = |x: &[f64]| body.node_position(20, Vec2::new(x[0], x[1]), x[2], &x[3..]);
    let mut jac = DMat::zeros(3, n);
    body.node_jacobian(20, xi[2], &xi[3..], &mut jac);
    let eps = 1e-7;
    for c in 0..n {
        let mut p = xi.clone();
        let mut m = xi.clone();
        p[c] += eps;
        m[c] -= eps;
        let d = (pos(&p) - pos(&m)) / (2.0 * eps);
        let ds =
            (body.node_slope(20, p[2], &p[3..]) - body.node_slope(20, m[2], &m[3..])) / (2.0 * eps);
        assert!((d.x - jac[(0, c)]).abs() < 1e-7 && (d.y - jac[(1, c)]).abs() < 1e-7);
        assert!((ds - jac[(2, c)]).abs() < 1e-7);
    }
    // Bias = d/dt(J) xi_dot: second difference of the position along a path xi + t v.
    let mut v = vec![0.0, 0.0, 3.0];
    v.extend(sample_q(k, 0.5));
    let h = 1e-4;
    let at = |t: f64| {
        pos(&xi
            .iter()
            .zip(&v)
            .map(|(a, b)| a + t * b)
            .collect::<Vec<_>>())
    };
    let acc = (at(h) - at(0.0) * 2.0 + at(-h)) / (h * h);
    let bias = body.node_acceleration_bias(20, xi[2], v[2], &xi[3..], &v[3..]);
    assert!((acc - bias).norm() < 1e-5 * bias.norm(), "{acc} vs {bias}");
}

/// Static modal response K_qq q = Q_q of a clamped body.
fn static_q(body: &ReducedBody, modal: &[f64]) -> Vec<f64> {
    use faer::prelude::Solve;
    let k = body.mode_count();
    let rhs = DMat::from_fn(k, 1, |i, _| modal[i]);
    let x = body.modal_stiffness.partial_piv_lu().solve(&rhs);
    (0..k).map(|i| x[(i, 0)]).collect()
}

#[test]
fn projected_loads_give_static_cantilever_deflections() {
    let fe = beam(20);
    let body = Reduction::new(&[0], &[20], ModeSelection::Count(4))
        .reduce("cantilever", &fe)
        .unwrap();
    let s = steel();
    let ei = s.bending_stiffness();
    let tip = |q: &[f64]| body.node_position(20, Vec2::zeros(), 0.0, q) - Vec2::new(L, 0.0);
    // Tip force: F L^3 / (3 EI), exact with the tip as interface.
    let f = 10.0;
    let load = body
        .project_nodal_load(&fe.point_load(20, Vec2::new(0.0, f), 0.0))
        .unwrap();
    let q = static_q(&body, &load.modal);
    assert!(rel(tip(&q).y, f * L.powi(3) / (3.0 * ei)) < 1e-9);
    // Thermal curvature kappa: tip deflection kappa L^2 / 2 and slope kappa L.
    let kappa = 0.05;
    let load = body
        .project_nodal_load(&fe.thermal_curvature_load(kappa))
        .unwrap();
    let q = static_q(&body, &load.modal);
    assert!(rel(tip(&q).y, kappa * L * L / 2.0) < 1e-9);
    assert!(rel(body.node_slope(20, 0.0, &q), kappa * L) < 1e-9);
    // Uniform load w: w L^4 / (8 EI). The constraint modes make CB a Guyan condensation plus
    // modes, which is statically exact at the boundary (the interior is not).
    let w = 5.0;
    let load = body
        .project_nodal_load(&fe.distributed_load(0..20, |_, _| Vec2::new(0.0, w)))
        .unwrap();
    assert!(rel(load.force.y, w * L) < 1e-14 && rel(load.moment, w * L * L / 2.0) < 1e-13);
    let q = static_q(&body, &load.modal);
    let e = rel(tip(&q).y, w * L.powi(4) / (8.0 * ei));
    println!("uniform load, CB tip + 4 modes: tip deflection rel. error {e:.2e}");
    assert!(e < 1e-9);
    // The generalized force equals J^T F for a point load (node_force path).
    let mut a = vec![0.0; body.coordinate_count()];
    let mut b = vec![0.0; body.coordinate_count()];
    let qs = sample_q(body.mode_count(), 0.01);
    let theta = 0.4;
    let fb = Vec2::new(1.0, 2.0);
    body.project_nodal_load(&fe.point_load(20, fb, 0.3))
        .unwrap()
        .add_generalized_force(theta, &qs, 1.0, &mut a);
    body.add_node_force(20, theta, &qs, flextrip::math::rot(theta) * fb, 0.3, &mut b);
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-12, "{a:?} vs {b:?}");
    }
}

#[test]
fn truncated_body_is_the_leading_block_of_the_full_one() {
    let full = floating();
    let cut = full.truncated(4);
    assert_eq!(cut.mode_count(), 4);
    let q4 = sample_q(4, 0.02);
    let mut qfull = q4.clone();
    qfull.resize(full.mode_count(), 0.0);
    let (n, nc) = (full.coordinate_count(), cut.coordinate_count());
    let mut mf = DMat::zeros(n, n);
    let mut mc = DMat::zeros(nc, nc);
    full.mass_matrix(0.4, &qfull, &mut mf);
    cut.mass_matrix(0.4, &q4, &mut mc);
    for i in 0..nc {
        for j in 0..nc {
            assert!((mf[(i, j)] - mc[(i, j)]).abs() < 1e-15);
        }
    }
    assert_eq!(cut.geometric.as_ref().unwrap().centrifugal.nrows(), 4);
    assert_eq!(cut.omegas[..], full.omegas[..4]);
}
