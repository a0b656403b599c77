//! Physical invariants of the reduced-body equations M(q) xi'' = Q_v + Q_e: a free, undamped,
//! spinning and vibrating flexible link conserves energy, linear momentum and angular momentum.

mod common;

use common::*;
use faer::prelude::Solve;
use flextrip::flex::{ModeSelection, ReducedBody, Reduction};
use flextrip::math::{DMat, Vec2, cross};

fn link() -> ReducedBody {
    let mut r = Reduction::new(&[], &[0, 20], ModeSelection::Count(4));
    r.damping_ratios = vec![0.0];
    r.geometric = None;
    r.reduce("link", &beam(20)).unwrap()
}

/// xi'' from M(q) xi'' = Q_v + Q_e.
fn accel(body: &ReducedBody, x: &[f64], v: &[f64]) -> Vec<f64> {
    let n = body.coordinate_count();
    let mut m = DMat::zeros(n, n);
    body.mass_matrix(x[2], &x[3..], &mut m);
    let mut f = vec![0.0; n];
    body.quadratic_velocity_forces(x[2], v[2], &x[3..], &v[3..], &mut f);
    let mut fe = vec![0.0; n - 3];
    body.elastic_forces(&x[3..], &v[3..], &mut fe);
    for (a, b) in f[3..].iter_mut().zip(&fe) {
        *a += b;
    }
    let rhs = DMat::from_fn(n, 1, |i, _| f[i]);
    let a = m.partial_piv_lu().solve(&rhs);
    (0..n).map(|i| a[(i, 0)]).collect()
}

/// (energy J, linear momentum N.s, angular momentum about the ground origin N.m.s).
fn invariants(body: &ReducedBody, x: &[f64], v: &[f64]) -> (f64, Vec2, f64) {
    let n = body.coordinate_count();
    let mut m = DMat::zeros(n, n);
    body.mass_matrix(x[2], &x[3..], &mut m);
    let p: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| m[(i, j)] * v[j]).sum())
        .collect();
    let t: f64 = 0.5 * p.iter().zip(v).map(|(a, b)| a * b).sum::<f64>();
    let lin = Vec2::new(p[0], p[1]);
    (
        t + body.strain_energy(&x[3..]),
        lin,
        cross(Vec2::new(x[0], x[1]), lin) + p[2],
    )
}

#[test]
fn free_spinning_flexible_link_conserves_energy_and_momenta() {
    let body = link();
    let n = body.coordinate_count();
    let mut x = vec![0.02, -0.01, 0.3];
    x.extend((0..body.mode_count()).map(|j| 2e-4 / (j as f64 + 1.0)));
    let mut v = vec![1.0, 0.5, 30.0];
    v.extend((0..body.mode_count()).map(|j| 0.05 * (j as f64 - 2.0)));
    let start = invariants(&body, &x, &v);
    // Classical RK4 over 5 ms; the highest retained mode is about 2.3e4 rad/s, omega dt = 0.09.
    let dt = 4e-6;
    for _ in 0..1250 {
        let k1v = accel(&body, &x, &v);
        let k1x = v.clone();
        let step = |a: &[f64], b: &[f64], h: f64| -> Vec<f64> {
            a.iter().zip(b).map(|(p, q)| p + h * q).collect()
        };
        let (x2, v2) = (step(&x, &k1x, dt / 2.0), step(&v, &k1v, dt / 2.0));
        let (k2x, k2v) = (v2.clone(), accel(&body, &x2, &v2));
        let (x3, v3) = (step(&x, &k2x, dt / 2.0), step(&v, &k2v, dt / 2.0));
        let (k3x, k3v) = (v3.clone(), accel(&body, &x3, &v3));
        let (x4, v4) = (step(&x, &k3x, dt), step(&v, &k3v, dt));
        let (k4x, k4v) = (v4.clone(), accel(&body, &x4, &v4));
        for i in 0..n {
            x[i] += dt / 6.0 * (k1x[i] + 2.0 * k2x[i] + 2.0 * k3x[i] + k4x[i]);
            v[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
        }
    }
    let end = invariants(&body, &x, &v);
    let de = rel(end.0, start.0);
    let dp = (end.1 - start.1).norm() / start.1.norm();
    let dh = rel(end.2, start.2);
    println!("after 5 ms: energy {de:.2e}, linear momentum {dp:.2e}, angular momentum {dh:.2e}");
    assert!(de < 1e-8 && dp < 1e-10 && dh < 1e-8, "{de} {dp} {dh}");
    // The body did spin: theta advanced by about 30 rad/s x 5 ms = 0.15 rad.
    assert!(x[2] > 0.4);
}
