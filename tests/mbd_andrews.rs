//! Andrews' squeezing mechanism (issue 4): seven bodies, ten revolute joints, a spring and a motor
//! torque; the seven angles at t = 0.03 s against the reference solution of the IVP test set
//! (Mazzia & Magherini, Test Set for IVP Solvers, release 2.4, problem "andrews": PSIDE at
//! rtol = atol = 1e-14 on a Cray C90; also Hairer & Wanner, Solving ODEs II, section VII.7).
//! The model file maps the test set's relative angles to absolute body coordinates; the outputs map
//! them back (relative angles of markers).

mod common;

use flextrip::mbd::{Integrator, Recorder, Settings, Stats, Stop};

/// Test set reference y(1..7) at t = 0.03 s (subroutine SOLN of andrews.f).
const REFERENCE: [f64; 7] = [
    0.1581077119629904e2,
    -0.1575637105984298e2,
    0.4082224013073101e-1,
    -0.5347301163226948,
    0.5244099658805304,
    0.5347301163226948,
    0.1048080741042263e1,
];

#[test]
fn andrews_initial_accelerations_match_the_test_set() {
    let model = common::model("andrews");
    let mut sys = model.build().unwrap();
    let integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    let a = &integ.state().a;
    // test set initial y(15), y(16): beta'' and Theta''; all other angles start at rest with zero
    // acceleration. In absolute coordinates theta1'' = beta'', theta2'' = beta'' + Theta''.
    let beta = 14_222.443_919_954_114;
    let theta = -10_666.832_939_965_585;
    assert!((a[2] - beta).abs() < 1e-9 * beta.abs(), "{}", a[2]);
    assert!(
        (a[5] - (beta + theta)).abs() < 1e-9 * beta.abs(),
        "{}",
        a[5]
    );
    for k in [8, 11, 14, 17, 20] {
        assert!(a[k].abs() < 1e-6, "theta''[{k}] = {}", a[k]);
    }
}

/// The worst relative error of the seven angles at 30 ms against the test set, and the integrator's
/// statistics, with `settings` changed by `edit`.
fn angles_at_30_ms(edit: impl FnOnce(&mut Settings)) -> (f64, Stats) {
    let model = common::model("andrews");
    let mut sys = model.build().unwrap();
    let rec = Recorder::new(&model, &sys).unwrap();
    let mut settings = model.settings.clone();
    edit(&mut settings);
    let mut integ = Integrator::new(&mut sys, settings).unwrap();
    assert!(matches!(
        integ.advance_to(&mut sys, 0.03).unwrap(),
        Stop::Reached { .. }
    ));
    let mut y = Vec::new();
    rec.values(&sys, integ.state(), &mut y);
    let stats = integ.state().stats.clone();
    let mut worst: f64 = 0.0;
    for (k, (got, want)) in y.iter().zip(REFERENCE).enumerate() {
        let rel = (got - want).abs() / want.abs();
        println!(
            "angle {}: {got:.12} reference {want:.12} rel. error {rel:.2e}",
            k + 1
        );
        worst = worst.max(rel);
    }
    println!("worst relative error {worst:.2e}; stats {stats:?}");
    (worst, stats)
}

#[test]
fn andrews_angles_at_30_ms_agree_with_the_test_set_to_1e_5() {
    let (worst, stats) = angles_at_30_ms(|_| {});
    assert!(worst < 1e-5);
    assert!(stats.max_constraint_residual < 1e-10);
}

/// Without the multipliers' term in the Newton matrix the iteration must converge to the same
/// solution on a second model besides the breaker, for which the term was measured: the squeezer's
/// result must still meet the test set.
#[test]
fn andrews_without_the_multipliers_hessian_agrees_with_the_test_set_as_well() {
    let (worst, stats) = angles_at_30_ms(|s| s.constraint_hessian = false);
    let (worst_full, stats_full) = angles_at_30_ms(|_| {});
    println!(
        "Newton iterations {} ({} with the term), builds {} ({}), steps {} ({})",
        stats.newton_iterations,
        stats_full.newton_iterations,
        stats.jacobian_evaluations,
        stats_full.jacobian_evaluations,
        stats.steps,
        stats_full.steps
    );
    assert!(worst < 1e-5, "{worst} ({worst_full} with the term)");
    assert!(stats.max_constraint_residual < 1e-10);
}
