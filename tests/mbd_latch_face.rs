//! Latch face with friction (issue 4): a block pressed on a compliant face by gravity (F_n = m g at the
//! static penetration) slides with regularized Coulomb friction (v >> v_reg, so F_t = mu m g), i.e.
//! x = v0 t - mu g t^2 / 2 exactly, and leaves the face at its end s_max = 0.05 m at
//! t_off = (v0 - sqrt(v0^2 - 2 mu g s_max)) / (mu g); the face-end event is located there.

mod common;

use flextrip::mbd::{EventSource, Integrator, Stop};

#[test]
fn block_slides_off_the_latch_face_at_the_analytic_time() {
    let (v0, mu, g, s_max) = (1.0_f64, 0.2_f64, 9.81_f64, 0.05_f64);
    let model = common::model("latch_face");
    let mut sys = model.build().unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    let Stop::Event { t, index } = integ.advance_to(&mut sys, 1.0).unwrap() else {
        panic!("no event")
    };
    let t_off = (v0 - (v0 * v0 - 2.0 * mu * g * s_max).sqrt()) / (mu * g);
    let vx = integ.state().v[0];
    println!(
        "face end at {t:.12} s (analytic {t_off:.12}), vx = {vx:.12} (analytic {:.12}); {:?}",
        v0 - mu * g * t_off,
        integ.state().stats
    );
    assert_eq!(sys.event_sources()[index], EventSource::FaceEnd(0));
    assert!((t - t_off).abs() < 1e-9);
    // the unresolved vertical contact mode (830 rad/s, steps up to 1 ms) perturbs F_n slightly
    assert!((vx - (v0 - mu * g * t_off)).abs() < 1e-5 * v0);
}

/// Steps, rejected steps and the largest jump of the face force between output samples of the
/// block sliding off the face of `model` (0.2 s, 1 ms samples), the block's final height, and the
/// events and smooth events of the run.
fn slide_off(edge: f64) -> (u64, u64, f64, f64, (u64, u64)) {
    let mut model = common::model("latch_edge");
    model.contacts[0].edge = edge;
    let mut sys = model.build().unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    let mut f_last = sys.contact_force(
        0,
        &integ.state().q,
        &integ.state().v,
        &integ.state().topology,
    );
    let mut jump: f64 = 0.0;
    for k in 1..=200 {
        while let Stop::Event { .. } = integ.advance_to(&mut sys, k as f64 * 1e-3).unwrap() {}
        let st = integ.state();
        let f = sys.contact_force(0, &st.q, &st.v, &st.topology);
        jump = jump.max((f - f_last).abs());
        f_last = f;
    }
    let st = integ.state();
    (
        st.stats.steps,
        st.stats.rejected_steps,
        jump,
        st.q[1],
        (st.stats.events, st.stats.smooth_events),
    )
}

#[test]
fn rounded_face_end_releases_the_block_without_a_step_size_collapse_issue_5() {
    let m_g = 0.1 * 9.81;
    let (steps, rejected, jump, y, events) = slide_off(2e-3);
    let (steps0, rejected0, jump0, _, events0) = slide_off(0.0);
    println!(
        "rounded edge: {steps} steps, {rejected} rejected, largest force change per ms {jump:.4} N, \
         (events, smooth) {events:?}; sharp edge: {steps0} steps, {rejected0} rejected, {jump0:.4} N, \
         {events0:?}"
    );
    // the rounded end takes the force to zero at the face end: nothing jumps there, and the
    // integrator goes on without a restart; at the sharp end the force drops and it restarts
    assert!(events.0 >= 1 && events.1 == events.0, "{events:?}");
    assert!(events0.0 >= 1 && events0.1 < events0.0, "{events0:?}");
    // the block left the face and fell (0.2 s - t_off of free fall below the face)
    assert!(y < -0.05, "block height {y}");
    // the face force falls to zero over the 2 mm edge (about 2 ms at 0.9 m/s): never the full m g at once
    assert!(jump < 0.7 * m_g, "force jump {jump} N");
    assert!(
        jump0 > 0.9 * m_g,
        "the sharp edge drops the full force: {jump0} N"
    );
    assert!(
        rejected <= rejected0 + 2 && rejected < 20,
        "{rejected} rejected steps"
    );
}

/// The block of `face_behind.toml` from `position` (m) at `velocity` (m/s), run for 0.2 s: its final
/// position and velocity, whether the contact ended blocked, and the largest face force seen at the
/// 1 ms samples (N).
fn meet_face(position: [f64; 2], velocity: [f64; 2]) -> ([f64; 2], [f64; 2], bool, f64) {
    let mut model = common::model("face_behind");
    model.bodies[0].position = position;
    model.bodies[0].velocity = velocity;
    let mut sys = model.build().unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    let mut f_max: f64 = 0.0;
    let mut blocked = false;
    for k in 1..=200 {
        while let Stop::Event { .. } = integ.advance_to(&mut sys, k as f64 * 1e-3).unwrap() {}
        let st = integ.state();
        f_max = f_max.max(sys.contact_force(0, &st.q, &st.v, &st.topology));
        blocked |= st.topology.is_blocked(0);
    }
    let st = integ.state();
    (
        [st.q[0], st.q[1]],
        [st.v[0], st.v[1]],
        blocked && st.topology.is_blocked(0),
        f_max,
    )
}

#[test]
fn a_point_coming_onto_a_face_from_its_end_below_the_edge_passes_behind_it() {
    // 5 mm below the surface, deeper than the 2 mm edge: the block has met the part's end, not the
    // face. Without this memory the face reads the 5 mm as penetration (Hertz 3.5e5 N at full
    // weight of the ramp) and the edge ramp throws the block up: 0.625 m/s, 0.107 m above the face
    // at 0.2 s (measured with `behind_face` returning false)
    let (q, v, blocked, f_max) = meet_face([-0.02, -5e-3], [1.0, 0.0]);
    println!("behind: q = {q:?}, v = {v:?}, blocked at the end {blocked}, largest force {f_max} N");
    assert!(blocked, "the contact is not blocked behind the face");
    assert_eq!(f_max, 0.0);
    assert!(
        (v[0] - 1.0).abs() < 1e-9 && v[1].abs() < 1e-9,
        "velocity {v:?}"
    );
    assert!((q[1] + 5e-3).abs() < 1e-9 && q[0] > 0.1, "position {q:?}");
}

#[test]
fn a_point_coming_onto_a_face_from_its_end_within_the_edge_is_lifted_by_the_rounded_edge() {
    // 0.5 mm below the surface, within the 2 mm edge radius: the rounded edge catches it and pushes it
    // out to the free side
    let (q, v, blocked, f_max) = meet_face([-0.02, -5e-4], [1.0, 0.0]);
    println!("edge: q = {q:?}, v = {v:?}, blocked at the end {blocked}, largest force {f_max} N");
    assert!(!blocked);
    assert!(
        v[1] > 0.0 && q[1] > 0.0,
        "the block was not lifted: q = {q:?}, v = {v:?}"
    );
}

#[test]
fn a_point_falling_onto_a_face_from_its_free_side_rebounds() {
    let (q, v, blocked, f_max) = meet_face([0.05, 0.01], [0.0, -1.0]);
    println!("front: q = {q:?}, v = {v:?}, blocked at the end {blocked}, largest force {f_max} N");
    assert!(!blocked);
    // restitution 0.5 of the Flores law: it leaves upwards at about half the approach speed
    assert!(
        v[1] > 0.3 && v[1] < 0.7 && q[1] > 0.0,
        "q = {q:?}, v = {v:?}"
    );
}
