//! Time to reduce a 40-element cantilever with the tip as interface and 6 fixed-interface modes
//! (issue 3), plus the per-step evaluations the engine does in its hot loop.
//!
//! `cargo bench --bench flex_reduce -- --warm-up-time 1 --measurement-time 3` on the shared 2-core
//! development machine (2026-12-14), criterion medians: Craig-Bampton + orthogonalization 1.31 ms;
//! the complete `ReducedBody` (plus invariants and three geometric unit load cases) 2.31 ms;
//! M(q) + quadratic-velocity forces for 9 modes 322 ns.

use criterion::{Criterion, criterion_group, criterion_main};
use flextrip::flex::{BeamModel, CraigBampton, ModeSelection, Reduction, Section, dofs_of_nodes};
use flextrip::math::DMat;
use std::hint::black_box;

fn model() -> BeamModel {
    BeamModel::straight(1.0, 40, Section::rectangle(2.1e11, 7850.0, 0.01, 0.01)).unwrap()
}

fn bench(c: &mut Criterion) {
    let fe = model();
    c.bench_function("cb_orthogonalize_40el_6modes", |b| {
        b.iter(|| {
            let cb = CraigBampton::reduce(
                &fe.stiffness(),
                &fe.mass(),
                &dofs_of_nodes(&[0]),
                &dofs_of_nodes(&[40]),
                ModeSelection::Count(6),
            )
            .unwrap();
            black_box(cb.orthogonalize(0).unwrap())
        });
    });
    let reduction = Reduction::new(&[0], &[40], ModeSelection::Count(6));
    c.bench_function("reduce_body_40el_6modes", |b| {
        b.iter(|| black_box(reduction.reduce("beam", black_box(&fe)).unwrap()));
    });
    let body = reduction.reduce("beam", &fe).unwrap();
    let n = body.coordinate_count();
    let q: Vec<f64> = (0..body.mode_count()).map(|j| 1e-4 * j as f64).collect();
    let mut m = DMat::zeros(n, n);
    let mut qv = vec![0.0; n];
    c.bench_function("mass_matrix_and_qv_eval_9modes", |b| {
        b.iter(|| {
            body.mass_matrix(black_box(0.3), &q, &mut m);
            body.quadratic_velocity_forces(0.3, 5.0, &q, &q, &mut qv);
            black_box((&m, &qv));
        });
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
