//! The thermal release of the default mechanism as the limit point of its latched creep path
//! (`Mechanism::creep`): the bimetal pushes the trip bar off its rest stop, the trip bar reaches the
//! latch, the latch breaks away against its spring and the Coulomb friction of the latch face and
//! slides until T reaches the rounded edge of the face; from there the dynamics integrate the latch
//! slipping off and the mechanism opening. Print the path with
//! `cargo test --release --test breaker_creep -- --nocapture`.

use flextrip::breaker::mechanism::{Creep, CreepPoint, LimitReason, Mode};
use flextrip::breaker::{Breaker, Params, TripCause};
use flextrip::mbd::model_file::ModelFile;

fn model() -> ModelFile {
    ModelFile::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fmu/resources/mccb.toml"
    ))
    .unwrap()
}

fn print(trace: &[CreepPoint], gap: f64, every: usize) {
    for p in trace.iter().step_by(every).chain(trace.last()) {
        println!(
            "f - gap {:9.3} um  push {:7.4} N  bar on latch {:7.4} N  latch face {:7.4} N  s {:9.3} um  \
             penetration {:7.4} um",
            (p.free_deflection - gap) * 1e6,
            p.push,
            p.bar_latch,
            p.latch_force,
            p.latch_s * 1e6,
            p.latch_penetration * 1e6
        );
    }
}

/// The path with friction ends where T reaches the rounded edge (face end 1 mm, edge 0.2 mm); the latch
/// breaks away at the quasi-static unlatching force (friction mu F_latch on the 15 mm lever of the face
/// plus the spring preload, on the 6 mm lift lever); the breaker's calibration values are the limit
/// point's.
#[test]
fn thermal_release_is_the_limit_point_of_the_creep_path() {
    let b = Breaker::new(Params::default(), &model()).unwrap();
    let gap = b.calibration().tripbar_gap;
    let mut m = b.mechanism().clone();
    let (trace, end) = m.creep_path(1e-5, gap + 3e-3, true, false);
    println!("with latch-face friction (dial gap {:.4} mm):", gap * 1e3);
    print(&trace, gap, 10);
    println!("{end:?}");
    let Creep::Limit { kappa, reason } = end else {
        panic!("no limit point")
    };
    assert_eq!(reason, LimitReason::EdgeReached);
    let last = trace.last().unwrap();
    assert!((last.latch_s - 0.8e-3).abs() < 1e-8, "s = {}", last.latch_s);
    assert!((kappa - last.kappa).abs() <= m.creep_tolerance());
    // the latch stays on its rest stop (s = 0) until the trip bar overcomes spring and friction
    let first = trace.iter().find(|p| p.latch_s > 1e-6).unwrap();
    let (mu, f_latch, r_face, r_lift, preload) = (0.15, first.latch_force, 15e-3, 6e-3, 2e-3);
    let breakaway = (mu * f_latch * r_face + preload) / r_lift;
    println!(
        "latch breakaway: trip bar on latch {:.4} N (estimate {breakaway:.4} N)",
        first.bar_latch
    );
    assert!((first.bar_latch - breakaway).abs() < 0.05 * breakaway);
    // the push rises monotonically along the path (no fold before the edge)
    assert!(trace.windows(2).all(|w| w[1].push >= w[0].push - 1e-9));
    // the calibration uses this limit point
    let p = b.params();
    let k_tip = p.bimetal.tip_stiffness();
    println!(
        "release push {:.4} N, tip travel {:.4} mm (params {:.4} N, {:.4} mm)",
        last.push,
        (last.free_deflection - gap - last.push / k_tip) * 1e3,
        p.latch_release_force,
        p.latch_release_travel * 1e3
    );
    assert!((last.push - p.latch_release_force).abs() < 1e-3 * p.latch_release_force);
    let travel = last.free_deflection - gap - last.push / k_tip;
    assert!((travel - p.latch_release_travel).abs() < 1e-3 * p.latch_release_travel);
}

/// The limit point does not depend on the increments that led to it: the path in increments of
/// 10 um of free deflection and in the calibration's 0.5 mm both end at T on the start of the face's
/// edge, at curvatures within two creep tolerances of each other (each is within one of the
/// crossing), and every accepted increment of both keeps within the continuity bounds (T's slide
/// 20 um, the push's change 0.2 N) that tell a neighbouring equilibrium from a jump.
#[test]
fn the_limit_point_does_not_depend_on_the_increments() {
    let b = Breaker::new(Params::default(), &model()).unwrap();
    let gap = b.calibration().tripbar_gap;
    let tol = b.mechanism().creep_tolerance();
    let mut ends = Vec::new();
    for step in [1e-5, 5e-4] {
        let mut m = b.mechanism().clone();
        let (trace, end) = m.creep_path(step, gap + 3e-3, true, false);
        let Creep::Limit { kappa, reason } = end else {
            panic!("no limit point in increments of {step} m")
        };
        assert_eq!(reason, LimitReason::EdgeReached);
        let last = trace.last().unwrap();
        let (slide, push) = trace.windows(2).fold((0.0_f64, 0.0_f64), |(s, f), w| {
            (
                s.max((w[1].latch_s - w[0].latch_s).abs()),
                f.max((w[1].push - w[0].push).abs()),
            )
        });
        println!(
            "increments of {:.0} um: {} equilibria, limit at {kappa:.9} 1/m, s {:.4} um, push {:.6} N; \
             largest slide {:.2} um, largest push change {:.4} N",
            step * 1e6,
            trace.len(),
            last.latch_s * 1e6,
            last.push,
            slide * 1e6,
            push
        );
        assert!((last.latch_s - 0.8e-3).abs() < 1e-8, "s = {}", last.latch_s);
        assert!(slide <= 2e-5 && push <= 0.2);
        ends.push(kappa);
    }
    assert!(
        (ends[0] - ends[1]).abs() <= 2.0 * tol,
        "limit points {:.9} and {:.9} 1/m, tolerance {tol:.3e}",
        ends[0],
        ends[1]
    );
}

/// Diagnosis of the static solve before the continuation (the release push of 3.07-3.19 N): the
/// engine's regularized friction vanishes at zero speed, so the static solve had a frictionless latch.
/// It leaves its rest stop at a much smaller push, reaches the edge at 2.8 N, and the static solver then
/// follows the edge ramp (penetration growing from 0.85 um) until Newton stalls just above its
/// tolerance at 3.1-3.3 N: the ramp's s-derivative is left out of the contact tangent, the path has no
/// fold there.
#[test]
fn frictionless_static_path_and_the_edge_ramp() {
    let b = Breaker::new(Params::default(), &model()).unwrap();
    let gap = b.calibration().tripbar_gap;
    let (trace, end) = b
        .mechanism()
        .clone()
        .creep_path(1e-5, gap + 3e-3, false, true);
    println!("without friction, into the edge ramp:");
    print(&trace, gap, 10);
    println!("{end:?}");
    let edge = trace.iter().find(|p| p.latch_s >= 0.8e-3).unwrap();
    let last = trace.last().unwrap();
    println!(
        "edge start at push {:.4} N, solver stalls at push {:.4} N, s = {:.2} um, penetration {:.2} um",
        edge.push,
        last.push,
        last.latch_s * 1e6,
        last.latch_penetration * 1e6
    );
    assert!(edge.push < 0.6 * b.params().latch_release_force);
    assert!(matches!(
        end,
        Creep::Limit {
            reason: LimitReason::NoEquilibrium(_),
            ..
        }
    ));
    assert!(last.latch_s > 0.8e-3 && last.latch_penetration > 5.0 * edge.latch_penetration);
    // where in the ramp Newton stalls depends on the increments and the dial (measured 3.18 N at the
    // previous calibration's dial, 3.27 N at this one): a solver stall, not a property of the mechanism
    assert!(last.push > edge.push && last.push < 3.5, "{}", last.push);
}

/// A 2 Ir overload: the mechanism follows the creep path in Static and releases at its limit point:
/// the last held push lies just below the release push, the release is at the instant the mechanism
/// goes dynamic, and the mechanism opens.
#[test]
fn thermal_trip_at_the_limit_point_of_the_creep_path() {
    let p = Params::default();
    let ir = p.ir();
    let mut b = Breaker::new(p, &model()).unwrap();
    let (mut t, dt) = (0.0, 0.5);
    let mut push = 0.0;
    let mut t_dynamic = None;
    while !b.state.tripped && t < 600.0 {
        b.state.current = 2.0 * ir;
        b.advance(t, t + dt).unwrap();
        for e in b.drain_events() {
            if let flextrip::breaker::Event::MechanismMoving { time, cause, .. } = e {
                assert_eq!(cause, TripCause::Thermal);
                t_dynamic = Some(time);
            }
        }
        if b.mechanism().st.mode == Mode::Static {
            push = b.bimetal_force();
        }
        t += dt;
    }
    let t_dyn = t_dynamic.expect("the mechanism went dynamic");
    let f_rel = b.params().latch_release_force;
    println!(
        "dynamic from {t_dyn:.4} s, latch released at {:.4} s; last held push {push:.4} N, release push {f_rel:.4} N",
        b.state.trip_time
    );
    assert_eq!(b.state.trip_cause, TripCause::Thermal);
    assert_eq!(b.state.trip_time, t_dyn);
    assert!(push <= f_rel * (1.0 + 1e-6) && push > 0.99 * f_rel);
    for _ in 0..4 {
        b.advance(t, t + 0.01).unwrap();
        t += 0.01;
    }
    println!(
        "mode {:?}, gap {:.3} mm",
        b.mechanism().st.mode,
        b.mechanism().st.kin.gap * 1e3
    );
    assert!(b.mechanism().st.kin.gap > 8e-3);
}
