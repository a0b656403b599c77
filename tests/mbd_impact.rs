//! Impact of a falling body on a stop (issue 4). Free fall from rest through h = 1 m under g = 9.81
//! m/s^2 meets the stop at t1 = sqrt(2 h / g) with speed v1 = sqrt(2 g h) (exact for the integrator:
//! generalized-alpha integrates constant accelerations exactly). A rigid stop rebounds with Newton's
//! law v+ = -e v- (e = 0.8), so the next impact is at t1 + 2 e v1 / g. A compliant Hunt-Crossley
//! contact with the Flores et al. damping (Nonlinear Dyn. 2011, 25:357) rebounds with about e v1.

mod common;

use flextrip::mbd::{Integrator, Stop};

const H: f64 = 1.0;
const G: f64 = 9.81;
const E: f64 = 0.8;

#[test]
fn rigid_stop_is_hit_at_the_analytic_time_and_rebounds_with_the_restitution() {
    let model = common::model("falling_stop");
    let mut sys = model.build().unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    let t1 = (2.0 * H / G).sqrt();
    let v1 = (2.0 * G * H).sqrt();
    let t2 = t1 + 2.0 * E * v1 / G;
    let mut events = Vec::new();
    while events.len() < 2 {
        match integ.advance_to(&mut sys, 2.0).unwrap() {
            Stop::Event { t, .. } => events.push((t, integ.state().v[1])),
            Stop::Reached { .. } => break,
        }
    }
    println!("impacts at {:?}; analytic {t1:.12} and {t2:.12} s", events);
    assert_eq!(events.len(), 2);
    assert!(
        (events[0].0 - t1).abs() < 1e-9,
        "first impact {} vs {t1}",
        events[0].0
    );
    assert!(
        (events[0].1 - E * v1).abs() < 1e-9 * v1,
        "rebound {} vs {}",
        events[0].1,
        E * v1
    );
    assert!(
        (events[1].0 - t2).abs() < 1e-9,
        "second impact {} vs {t2}",
        events[1].0
    );
    assert!((events[1].1 - E * E * v1).abs() < 1e-8 * v1);
    assert!(integ.state().stats.max_constraint_residual < 1e-10);
    // an impact on a rigid stop jumps the velocities: not a smooth event
    assert_eq!(integ.state().stats.smooth_events, 0);
}

/// The contact's beginning located with steps lies within 1e-9 s of the analytic instant; located
/// on the interpolant (the default) 1.45e-9 s from it: the step that crosses carries the contact
/// force after the crossing, which the cubic interpolant through its two ends follows only
/// approximately (the free flight before it alone would be reproduced exactly).
#[test]
fn compliant_contact_begins_at_the_analytic_time_and_rebounds_near_the_restitution() {
    for (interpolant, dt) in [(false, 1e-9), (true, 2e-9)] {
        let model = common::model("falling_contact");
        let mut sys = model.build().unwrap();
        let mut set = model.settings.clone();
        set.interpolant_location = interpolant;
        let mut integ = Integrator::new(&mut sys, set).unwrap();
        let t1 = (2.0 * H / G).sqrt();
        let v1 = (2.0 * G * H).sqrt();
        let mut events = Vec::new();
        while events.len() < 2 {
            match integ.advance_to(&mut sys, 1.0).unwrap() {
                Stop::Event { t, .. } => events.push((t, integ.state().v[1])),
                Stop::Reached { .. } => break,
            }
        }
        let ratio = events[1].1 / v1;
        println!(
            "on the interpolant {interpolant}: contact from {:.12} s (analytic {t1:.12}) to {:.9} \
             s, rebound ratio {ratio:.4} (nominal {E}); {:?}",
            events[0].0,
            events[1].0,
            integ.state().stats
        );
        assert!((events[0].0 - t1).abs() < dt, "{} s", events[0].0 - t1);
        assert!((events[0].1 + v1).abs() < 1e-8 * v1);
        assert!((ratio - E).abs() < 0.05 * E, "{ratio}");
        // the contact's force is zero where its gap closes and opens: both events are smooth, and
        // the integrator crosses them without a restart
        assert_eq!(integ.state().stats.smooth_events, 2);
    }
}

/// The contact's beginning and end are smooth events, crossed without a restart: the rebound speed,
/// the instant the contact ends and the height in the free flight after it are as close to a run at
/// tolerances a thousand times tighter as with a restart after each event (measured: 3.77e-7 s,
/// 7.7e-4 m/s and 3.45e-4 m without the restarts, 3.79e-7 s, 7.9e-4 m/s and 3.56e-4 m with them).
#[test]
fn a_compliant_contact_is_crossed_without_a_restart_as_accurately_as_with_one() {
    let run = |scale: f64, smooth: bool| {
        let model = common::model("falling_contact");
        let mut sys = model.build().unwrap();
        let mut set = model.settings.clone();
        set.rtol *= scale;
        set.atol_q *= scale;
        set.atol_v *= scale;
        set.smooth_events = smooth;
        let mut integ = Integrator::new(&mut sys, set).unwrap();
        let mut events = Vec::new();
        while events.len() < 2 {
            match integ.advance_to(&mut sys, 1.0).unwrap() {
                Stop::Event { t, .. } => events.push((t, integ.state().v[1])),
                Stop::Reached { .. } => break,
            }
        }
        // and on through the free flight after the rebound
        integ.advance_to(&mut sys, 0.9).unwrap();
        let st = integ.state();
        ([events[1].0, events[1].1, st.q[1]], st.stats.clone())
    };
    let (reference, _) = run(1e-3, true);
    let (smooth, stats) = run(1.0, true);
    let (restarted, stats_restarted) = run(1.0, false);
    let dev = |x: [f64; 3]| [0, 1, 2].map(|k| (x[k] - reference[k]).abs());
    let (d, d_restarted) = (dev(smooth), dev(restarted));
    println!(
        "end of contact, rebound speed, height at 0.9 s: reference {reference:?}; deviations without \
         restarts {d:?} ({stats:?}), with restarts {d_restarted:?} ({stats_restarted:?})"
    );
    assert_eq!((stats.smooth_events, stats_restarted.smooth_events), (2, 0));
    for k in 0..3 {
        assert!(
            d[k] <= 1.1 * d_restarted[k],
            "quantity {k}: {d:?} against {d_restarted:?}"
        );
    }
    // and both at the accuracy the file's tolerances ask for
    assert!(
        d[0] < 1e-6 && d[1] < 1e-3 * reference[1] && d[2] < 1e-3,
        "{d:?}"
    );
}

/// With `opening_event = false` only the contact's beginning is located: the end of the contact is
/// stepped over (the force is zero there, and C1 in the penetration at the exponent 1.5), and the
/// flight after the rebound comes out as with the end located, at the accuracy of the tolerances.
#[test]
fn a_contact_without_its_opening_event_rebounds_as_with_it() {
    let run = |opening: bool| {
        let mut model = common::model("falling_contact");
        model.contacts[0].opening_event = opening;
        let mut sys = model.build().unwrap();
        let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
        let mut events = 0;
        while let Stop::Event { .. } = integ.advance_to(&mut sys, 0.9).unwrap() {
            events += 1;
        }
        let st = integ.state();
        (events, st.q[1], st.v[1])
    };
    let (events, y, v) = run(false);
    let (events_located, y_located, v_located) = run(true);
    println!(
        "without the opening event: {events} events, y(0.9 s) {y:.9} m, v {v:.9} m/s; with it: \
         {events_located} events, {y_located:.9} m, {v_located:.9} m/s"
    );
    assert_eq!((events, events_located), (1, 2));
    // they differ by 4.7e-6 m and 1.1e-5 m/s; both are about 3.5e-4 m from a tight reference (the
    // test above)
    assert!((y - y_located).abs() < 5e-5, "height");
    assert!((v - v_located).abs() < 1e-4, "speed");
}

/// A plastic impact (restitution 0) makes the stop active; when the applied forces already pull the
/// body off the stop at that instant, the multiplier of the new active row pulls from the start and
/// its lift-off event (a sign change of -lambda) can never fire. The integrator must release the stop
/// at the event. Here an upward force of 20 N (against m g = 9.81 N) is ramped in over the last 11 ms
/// before the landing: the ball hits at about 4.3 m/s, the stop catches it, and it must then rise
/// with the net 10.19 m/s^2. Without the release it stayed glued to the floor at y = 0.
#[test]
fn a_stop_caught_by_a_plastic_impact_lets_go_when_the_forces_pull_it_off() {
    use flextrip::math::Vec2;
    use flextrip::mbd::{ForceElement, Profile};
    let model = common::model("falling_stop");
    let mut sys = model.build().unwrap();
    sys.stops[0].restitution = 0.0;
    let ball = sys.marker_index("ball/P").unwrap();
    sys.add_force(ForceElement::PointForce {
        marker: ball,
        direction: Vec2::new(0.0, 1.0),
        body_frame: false,
        profile: Profile::Table {
            t: vec![0.0, 0.44, 0.45],
            value: vec![0.0, 0.0, 20.0],
        },
    });
    let k = sys.constraint_index("floor").unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    let mut impact = None;
    loop {
        match integ.advance_to(&mut sys, 0.6).unwrap() {
            Stop::Event { t, .. } if impact.is_none() => impact = Some(t),
            Stop::Event { .. } => {}
            Stop::Reached { .. } => break,
        }
    }
    let t1 = impact.expect("the ball reaches the floor");
    println!("landing at {t1:.6} s");
    // after the catch the ball starts from rest on the floor with a = 20 / 1 - 9.81 m/s^2 up
    assert_free_rise(integ.state(), k, 0.6 - t1);
}

/// The ball is off the stop (row `k`) and has risen freely from rest with 20 N up for `dt` s.
fn assert_free_rise(st: &flextrip::mbd::State, k: usize, dt: f64) {
    let up = 0.5 * (20.0 - G) * dt * dt;
    println!(
        "after {dt:.6} s of rise y = {:.6} m (free rise from rest: {up:.6} m), stop active: {}",
        st.q[1], st.topology.active[k]
    );
    assert!(!st.topology.active[k], "the stop still holds the ball");
    assert!(
        (st.q[1] - up).abs() < 1e-6,
        "y = {} m, expected {up} m",
        st.q[1]
    );
}

/// The same pull on a stop that the model file gives as active at t = 0: the ball rests on the floor
/// with 20 N up against m g = 9.81 N, so the stop's multiplier pulls from the start. The integrator
/// must let go when it starts; then the ball rises from rest with the net 10.19 m/s^2.
#[test]
fn a_stop_active_at_the_start_lets_go_when_the_forces_pull_it_off() {
    use flextrip::math::Vec2;
    use flextrip::mbd::{ForceElement, Profile};
    let mut model = common::model("falling_stop");
    model.bodies[0].position = [0.0, 0.0];
    model.stops[0].active = true;
    let mut sys = model.build().unwrap();
    let ball = sys.marker_index("ball/P").unwrap();
    sys.add_force(ForceElement::PointForce {
        marker: ball,
        direction: Vec2::new(0.0, 1.0),
        body_frame: false,
        profile: Profile::Constant { value: 20.0 },
    });
    let k = sys.constraint_index("floor").unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    while let Stop::Event { .. } = integ.advance_to(&mut sys, 0.2).unwrap() {}
    assert_free_rise(integ.state(), k, 0.2);
}

/// A stop let go with its gap at the round-off level on the closed side, while the forces push the
/// body straight back in: the gap never becomes positive, so it never crosses zero from the free side,
/// and before session 14 the integrator let the body through the stop (in the 1.2 Ii trip the
/// armature, released from its rest stop by a spurious lift-off while the returning trip bar pressed
/// it on, turned 200 deg on its return spring). Here the ball starts 1e-12 m below the floor line,
/// moving down at 0.1 m/s under gravity: the first accepted step finds it below the inactive stop by
/// more than the coordinate tolerance, the integrator takes that as the missed crossing, and the ball
/// bounces (restitution 0.8) instead of falling on.
#[test]
fn an_inactive_stop_entered_from_the_round_off_level_still_catches_the_body() {
    let mut model = common::model("falling_stop");
    model.bodies[0].position = [0.0, -1e-12];
    model.bodies[0].velocity = [0.0, -0.1];
    let mut sys = model.build().unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    let mut lowest = f64::INFINITY;
    let mut events = 0;
    loop {
        let stop = integ.advance_to(&mut sys, 0.05).unwrap();
        lowest = lowest.min(integ.state().q[1]);
        match stop {
            Stop::Event { .. } => events += 1,
            Stop::Reached { .. } => break,
        }
    }
    let st = integ.state();
    println!(
        "lowest y {lowest:.3e} m, y at 0.05 s {:.6} m, {events} events, {} penetrations caught",
        st.q[1], st.stats.penetrations
    );
    assert_eq!(st.stats.penetrations, 1);
    // caught within the first step (h_init = 1 ms at 0.1 m/s: 0.1 mm), then thrown up at 0.08 m/s:
    // free flight for 2 x 0.08 / g = 16.3 ms, so the ball is above the floor at 0.05 s
    assert!(lowest > -2e-4, "the ball went {lowest} m below the floor");
    assert!(st.q[1] > 0.0, "the ball is at y = {} m", st.q[1]);
}

#[test]
fn the_step_after_a_restart_may_grow_eightfold() {
    // after the impact the integrator restarts at h_init (1 ms here) without a step history; in free
    // flight the error estimate is round-off, so the controller may take RADAU5's largest growth,
    // 8, at once (2 on later steps) instead of coming back in three doublings
    let model = common::model("falling_stop");
    let mut sys = model.build().unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    let t1 = loop {
        if let Stop::Event { t, .. } = integ.advance_to(&mut sys, 2.0).unwrap() {
            break t;
        }
    };
    let h_init = model.settings.h_init;
    assert!(
        integ.state().h <= h_init,
        "restart step {}",
        integ.state().h
    );
    assert!(matches!(
        integ.advance_to(&mut sys, t1 + h_init).unwrap(),
        Stop::Reached { .. }
    ));
    let h1 = integ.state().h;
    println!("restart step {h_init} s, proposal after it {h1} s");
    assert!(
        (h1 - 8.0 * h_init).abs() < 1e-12,
        "proposal after the restart step {h1} s"
    );
}
