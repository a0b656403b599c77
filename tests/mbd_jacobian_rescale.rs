//! The Newton matrix rebuilt for a longer step from the parts of its last evaluated build
//! (`Settings::jacobian_rescale`) against a rebuild from Jacobians evaluated at the present iterate:
//! the same events, and the motion as close to a run at a thousandth of the tolerances. The parts
//! only change how fast Newton converges, not what it converges to.

mod common;

use common::{Switched, switched};

/// Compares both builds on one model at the file's tolerances: the same event functions in the same
/// order, instants within `dt` (s), and positions at `t_end` no farther from the tight run (without
/// the rescaled builds) than 1.5 times the evaluated builds' distance, or than `dq` (m or rad), a
/// floor for runs at the tolerance level. Returns the rescaled builds.
fn compare(name: &str, t_end: f64, outputs: usize, dt: f64, dq: f64) -> u64 {
    let Switched {
        on,
        off,
        worst_t,
        dev_on,
        dev_off,
        ..
    } = switched(name, t_end, outputs, |set, on| set.jacobian_rescale = on);
    println!(
        "{name}: {} events, instants at most {worst_t:.3e} s apart; positions at {t_end} s from \
         the tight run {dev_on:.3e} rescaled, {dev_off:.3e} evaluated; steps {} / {}, Newton \
         iterations {} / {}, builds {} ({} rescaled) / {}",
        on.events.len(),
        on.stats.steps,
        off.stats.steps,
        on.stats.newton_iterations,
        off.stats.newton_iterations,
        on.stats.jacobian_evaluations,
        on.stats.rescaled_builds,
        off.stats.jacobian_evaluations,
    );
    assert_eq!(off.stats.rescaled_builds, 0, "{name}: rescaled while off");
    let kinds = |r: &common::Run| r.events.iter().map(|e| e.1).collect::<Vec<_>>();
    assert_eq!(kinds(&on), kinds(&off), "{name}: the events differ");
    assert!(worst_t <= dt, "{name}: instants {worst_t:.3e} s apart");
    assert!(
        dev_on <= (1.5 * dev_off).max(dq),
        "{name}: {dev_on:.3e} from the tight run against {dev_off:.3e}"
    );
    on.stats.rescaled_builds
}

/// Smooth stiff motion: Andrews' squeezer (index-3, rtol 1e-9 in its file), the flexible
/// slider-crank, whose step sizes grow and shrink with the crank angle, and the 47-coordinate
/// mechanism of the benchmarks (both together with Andrews' in one system).
#[test]
fn smooth_mechanisms_move_alike_with_rescaled_builds() {
    for (name, t_end, outputs, dq) in [
        ("andrews", 0.03, 30, 1e-9),
        ("flexible_slider_crank", 0.1, 100, 1e-7),
        ("bench_mechanism", 0.01, 100, 1e-6),
    ] {
        let rescaled = compare(name, t_end, outputs, 0.0, dq);
        assert!(rescaled > 0, "{name}: no rescaled build");
    }
}

/// Events: a flexible frame rebounding on a stop (26 events, steps that grow back after each
/// restart) and a block sliding off a latch face's rounded end.
#[test]
fn mechanisms_with_events_meet_them_alike_with_rescaled_builds() {
    for (name, t_end, outputs, dt, dq) in [
        ("flexible_stop", 0.3, 300, 1e-8, 1e-6),
        ("latch_edge", 0.2, 300, 1e-8, 1e-6),
    ] {
        let rescaled = compare(name, t_end, outputs, dt, dq);
        assert!(rescaled > 0, "{name}: no rescaled build");
    }
}
