//! Variable topology (paper Eqs. (7)-(8), issue 4): a pendulum held at 1 rad by a latch (a revolute
//! driver) that a time switch releases at 0.1 s. While latched it is static and the latch carries the
//! gravity torque m g l sin(theta0); the release is located to 1e-9 s and the pendulum then swings
//! as if released from rest at 0.1 s: its centre of mass passes below the pivot a quarter of the exact
//! period later (period as in tests/mbd_pendulum.rs).

mod common;

use flextrip::mbd::{Integrator, Stop};

#[test]
fn latch_release_switches_the_topology_at_the_located_time() {
    let model = common::model("latched_pendulum");
    let mut sys = model.build().unwrap();
    let latch = sys.constraint_index("latch").unwrap();
    let row = sys.constraint_row(latch);
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    // static holding torque: the multiplier of the driver row equals the gravity moment about O
    let (m, l, g, th0, j) = (1.0_f64, 0.5_f64, 9.81_f64, 1.0_f64, 0.01_f64);
    let lam = integ.state().lambda[row];
    assert!(
        (lam.abs() - m * g * l * th0.sin()).abs() < 1e-9,
        "holding torque {lam}"
    );
    let mut events = Vec::new();
    while events.len() < 2 {
        match integ.advance_to(&mut sys, 1.0).unwrap() {
            Stop::Event { t, index } => events.push((t, index, integ.state().q[2])),
            Stop::Reached { .. } => break,
        }
    }
    let leq = (j + m * l * l) / (m * l);
    let k = (th0 / 2.0).sin();
    let mut a = 1.0;
    let mut b = (1.0 - k * k).sqrt();
    for _ in 0..40 {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    let quarter = (leq / g).sqrt() * std::f64::consts::PI / (2.0 * a);
    println!(
        "events {events:?}; expected release at 0.1 s, bottom at {:.12} s",
        0.1 + quarter
    );
    assert_eq!(events.len(), 2);
    assert!((events[0].0 - 0.1).abs() < 1e-9);
    assert!(
        (events[0].2 - th0).abs() < 1e-12,
        "still at the latched angle when released"
    );
    assert!(!integ.state().topology.active[latch]);
    assert!(((events[1].0 - 0.1) - quarter).abs() < 1e-6 * quarter);
    assert!(integ.state().stats.max_constraint_residual < 1e-10);
}

/// Two events at one instant: a second switch on the same function as `bottom` (the bob's x falling
/// through 0) is handled too, right after the first, at the same time. Before, the event located
/// first won, and the second, found across at the located time as well, took its new sign unhandled
/// (in the breaker, a latch face's end and the flank that continues it: the latch release was never
/// reported).
#[test]
fn two_events_at_one_instant_are_both_handled() {
    use flextrip::mbd::model_file::{ConditionSpec, SwitchSpec};
    let mut model = common::model("latched_pendulum");
    let bottom = model.switches.iter().find(|s| s.name == "bottom").unwrap();
    let twin = SwitchSpec {
        name: "bottom_twin".into(),
        ..bottom.clone()
    };
    assert!(matches!(twin.when, ConditionSpec::Coordinate { .. }));
    model.switches.push(twin);
    let mut sys = model.build().unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    let mut events = Vec::new();
    while let Stop::Event { t, index } = integ.advance_to(&mut sys, 0.6).unwrap() {
        events.push((t, format!("{:?}", sys.event_sources()[index])));
    }
    println!("events up to 0.6 s: {events:?}");
    // release at 0.1 s, then the bottom (0.4856 s) seen by both switches
    assert_eq!(events.len(), 3, "{events:?}");
    assert!((events[1].0 - events[2].0).abs() < 1e-9, "{events:?}");
    assert_ne!(events[1].1, events[2].1);
}
