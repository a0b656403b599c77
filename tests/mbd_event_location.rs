//! Events located on the step's interpolant (`Settings::interpolant_location`, DESIGN section 6;
//! impacts on stops refined with steps where the step to the interpolant's crossing ends off the
//! crossing) against events located with steps (each iterate a step of that size): the same
//! events, at instants that agree to the interpolant's error, the same motion at the accuracy of
//! the tolerances, and fewer Newton iterations.

mod common;

use common::{Switched, switched, worst};

/// Compares the two locations on one model at the file's tolerances: the same sequence of event
/// functions, instants within `dt` (s) of each other; and the positions at `t_end` against a run
/// at a thousandth of the tolerances (events located with steps): on the interpolant no farther
/// from it than 1.1 times the steps' distance, or than `dq` (m or rad), a floor for runs that are
/// both at the round-off or tolerance level.
/// Returns the Newton iterations (interpolant, steps).
fn compare(name: &str, t_end: f64, outputs: usize, dt: f64, dq: f64) -> (u64, u64) {
    let Switched {
        on,
        off: steps,
        reference,
        worst_t,
        dev_on,
        dev_off: dev_steps,
    } = switched(name, t_end, outputs, |set, on| {
        set.interpolant_location = on
    });
    println!(
        "{name}: {} events, instants at most {worst_t:.3e} s apart; positions at {t_end} s from \
         the tight run {dev_on:.3e} on the interpolant, {dev_steps:.3e} with steps (velocities \
         {:.3e}, {:.3e}); Newton iterations {} and {}, builds {} and {}",
        on.events.len(),
        worst(&on.v, &reference.v),
        worst(&steps.v, &reference.v),
        on.stats.newton_iterations,
        steps.stats.newton_iterations,
        on.stats.jacobian_evaluations,
        steps.stats.jacobian_evaluations,
    );
    let kinds = |r: &common::Run| r.events.iter().map(|e| e.1).collect::<Vec<_>>();
    assert_eq!(kinds(&on), kinds(&steps), "{name}: the events differ");
    assert!(!on.events.is_empty(), "{name}: no event");
    assert!(worst_t <= dt, "{name}: instants {worst_t:.3e} s apart");
    assert!(
        dev_on <= (1.1 * dev_steps).max(dq),
        "{name}: {dev_on:.3e} from the tight run against {dev_steps:.3e}"
    );
    (on.stats.newton_iterations, steps.stats.newton_iterations)
}

/// Free flight is a parabola, which the cubic interpolant reproduces: the impact on the rigid stop
/// (inactive until the event, so the step that crosses is free flight too) comes out at the
/// instant the steps find, to the location tolerance (6.3e-11 s measured). The compliant contact's
/// events lie in steps that carry the contact force on one side of the crossing, which the
/// interpolant through the step's ends only approximates: 1.0e-9 s measured.
#[test]
fn a_ball_meets_a_rigid_stop_and_a_compliant_contact_at_the_instants_steps_find() {
    for (name, dt) in [("falling_stop", 2e-10), ("falling_contact", 1e-8)] {
        let (on, steps) = compare(name, 0.9, 9, dt, 1e-7);
        assert!(on < steps, "{name}: {on} iterations against {steps}");
    }
}

/// A flexible frame rebounding on a stop (26 events), a block sliding off a latch face's sharp end
/// and off a rounded one: paths the interpolant approximates to its O(h^4) error. On the stop the
/// interpolant's crossing lay up to 6.2e-7 s from the steps' (steps up to 1 ms, a train of ever
/// smaller rebounds); an impact is therefore located again with steps where the step to it ends
/// off the crossing, and the instants agree to 2.1e-9 s. The face ends stay on the interpolant
/// (8e-12 and 7e-14 s from the steps' instants).
#[test]
fn a_flexible_body_on_a_stop_and_a_block_off_a_latch_face_meet_them_within_the_interpolants_error()
{
    for (name, t_end, dt) in [
        ("flexible_stop", 0.3, 1e-8),
        ("latch_face", 0.3, 1e-10),
        ("latch_edge", 0.2, 1e-10),
    ] {
        let (on, steps) = compare(name, t_end, 300, dt, 1e-6);
        assert!(on <= steps, "{name}: {on} iterations against {steps}");
    }
}
