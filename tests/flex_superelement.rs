//! Superelement round trip (issue 3): our Craig-Bampton matrices written to Matrix Market files and
//! read back as an external superelement give the same frequencies and invariants.

mod common;

use common::*;
use flextrip::flex::{
    CraigBampton, FlexError, ModeSelection, ReducedBody, Reduction, Superelement, dofs_of_nodes,
};
use flextrip::math::Vec2;
use std::path::PathBuf;

fn tmp(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("{}_{name}", std::process::id()))
}

fn round_trip(se: &Superelement, tag: &str) -> Superelement {
    let (m, k, s) = (
        tmp(&format!("{tag}_m.mtx")),
        tmp(&format!("{tag}_k.mtx")),
        tmp(&format!("{tag}_s.mtx")),
    );
    se.write(&m, &k, Some(&s)).unwrap();
    let back = Superelement::read(&m, &k, Some(&s), se.boundary_nodes.clone()).unwrap();
    for p in [m, k, s] {
        std::fs::remove_file(p).unwrap();
    }
    back
}

fn same_bodies(a: &ReducedBody, b: &ReducedBody) {
    assert_eq!(a.mode_count(), b.mode_count());
    for (x, y) in a.omegas.iter().zip(&b.omegas) {
        assert!(rel(*x, *y) < 1e-10, "{x} vs {y}");
    }
    let (ia, ib) = (&a.invariants, &b.invariants);
    assert!(rel(ia.mass, ib.mass) < 1e-12);
    assert!(rel(ia.polar_moment, ib.polar_moment) < 1e-12);
    assert!((ia.first_moment - ib.first_moment).norm() < 1e-12 * ia.mass);
    // Modes are defined up to sign: compare through the sign of a non-zero pattern per mode.
    let scale = ia.mass.sqrt();
    for j in 0..a.mode_count() {
        let pairs = [
            (ia.rotation_coupling[j], ib.rotation_coupling[j]),
            (ia.polar_moment_modal[j], ib.polar_moment_modal[j]),
            (ia.modal_first_moment[1][j], ib.modal_first_moment[1][j]),
        ];
        for (x, y) in pairs {
            assert!(
                (x.abs() - y.abs()).abs() < 1e-8 * scale,
                "mode {j}: {x} vs {y}"
            );
        }
        for i in 0..a.mode_count() {
            let (x, y) = (ia.coriolis[(i, j)], ib.coriolis[(i, j)]);
            assert!((x.abs() - y.abs()).abs() < 1e-8, "G[{i},{j}]: {x} vs {y}");
        }
    }
}

#[test]
fn floating_superelement_round_trip_gives_same_frequencies_issue_3() {
    let fe = beam(20);
    let boundary = [0, 20];
    let cb = CraigBampton::reduce(
        &fe.stiffness(),
        &fe.mass(),
        &[],
        &dofs_of_nodes(&boundary),
        ModeSelection::Count(6),
    )
    .unwrap();
    let ours = Reduction::new(&[], &boundary, ModeSelection::Count(6))
        .reduce("link", &fe)
        .unwrap();
    let positions: Vec<Vec2> = boundary.iter().map(|&n| fe.nodes[n]).collect();
    let se = Superelement::from_craig_bampton(&cb, Some(&fe.skew_mass()), positions);
    let back = round_trip(&se, "floating");
    assert_eq!(back.mass, se.mass);
    assert_eq!(back.stiffness, se.stiffness);
    let theirs = back.reduce("link", &[], &[]).unwrap();
    println!("floating link, retained Hz: {:?}", theirs.frequencies_hz());
    same_bodies(&ours, &theirs);
    // Node shapes at the boundary agree up to the sign of each mode (superelement node 1 = FE 20).
    let (a, b) = (&ours.nodes[20], &theirs.nodes[1]);
    assert_eq!(a.position, b.position);
    for j in 0..ours.mode_count() {
        for (x, y) in [
            (a.translation[0][j], b.translation[0][j]),
            (a.translation[1][j], b.translation[1][j]),
            (a.rotation[j], b.rotation[j]),
        ] {
            assert!(
                (x.abs() - y.abs()).abs() < 1e-9 * (1.0 + x.abs()),
                "mode {j}"
            );
        }
    }
}

#[test]
fn clamped_superelement_matches_clamped_reduction() {
    let (fe, cb) = free_free_cb(4);
    let se = Superelement::from_craig_bampton(
        &cb,
        Some(&fe.skew_mass()),
        vec![fe.nodes[0], fe.nodes[20]],
    );
    let theirs = round_trip(&se, "clamped").reduce("arm", &[0], &[]).unwrap();
    let ours = Reduction::new(&[0], &[20], ModeSelection::Count(4))
        .reduce("arm", &fe)
        .unwrap();
    same_bodies(&ours, &theirs);
    assert!(rel(theirs.omegas[0], bending_omega(CLAMPED_FREE[0])) < 1e-5);
}

#[test]
fn superelement_size_errors_are_reported() {
    let fe = beam(4);
    let r = Superelement::new(fe.mass(), fe.stiffness(), None, vec![Vec2::zeros(); 6]);
    assert!(matches!(r, Err(FlexError::DimensionMismatch { .. })));
    let missing = Superelement::read(&tmp("nope_m.mtx"), &tmp("nope_k.mtx"), None, vec![]);
    assert!(matches!(missing, Err(FlexError::Io { .. })));
}
