//! The error weight of a body's angle (`Settings::scaled_angles`): the same motion described with the
//! body frame turned by pi (the angle's zero elsewhere, the markers turned with it) must be integrated
//! with the same steps. With the weight atol_q + rtol |theta| of a length it is not: the swing's angle
//! within 1 rad of zero and the same angle within 1 rad of pi get weights two to four times apart.
//! The pendulum of tests/models/pendulum.toml at the breaker's tolerances, from rest at 1 rad.

mod common;

use flextrip::mbd::model_file::MarkerSpec;
use flextrip::mbd::{Integrator, Settings};
use std::f64::consts::PI;

/// Coordinates of the bob: (x, y, theta) = q[0..3].
const THETA: usize = 2;
/// End of the run, two thirds of the pendulum's 1.54 s period at 1 rad, s.
const T_END: f64 = 1.05;

/// Integrates the pendulum (its angle's zero turned by `turn`, rad) to `T_END`; returns the accepted
/// steps and the final (x, y, theta - turn).
fn run(scaled_angles: bool, turn: f64) -> (u64, [f64; 3]) {
    let mut model = common::model("pendulum");
    model.switches.clear();
    model.settings = Settings {
        rtol: 1e-6,
        atol_q: 1e-9,
        atol_v: 1e-5,
        h_init: 1e-6,
        scaled_angles,
        ..model.settings.clone()
    };
    let bob = &mut model.bodies[0];
    bob.angle += turn;
    // the marker's body-frame point turned back by `turn`, so that it stays where it was
    let (c, s) = (turn.cos(), turn.sin());
    for m in bob.markers.values_mut() {
        if let MarkerSpec::Point(p) = m {
            *p = [c * p[0] + s * p[1], -s * p[0] + c * p[1]];
        }
    }
    let mut sys = model.build().unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    integ.advance_to(&mut sys, T_END).unwrap();
    let st = integ.state();
    (st.stats.steps, [st.q[0], st.q[1], st.q[THETA] - turn])
}

#[test]
fn a_body_angle_is_weighted_alike_wherever_its_zero_lies() {
    let (steps, end) = run(true, 0.0);
    let (steps_turned, end_turned) = run(true, PI);
    let (steps_old, _) = run(false, 0.0);
    let (steps_old_turned, _) = run(false, PI);
    println!(
        "steps: scaled angles {steps} / turned {steps_turned}; atol_q + rtol |theta| {steps_old} / \
         turned {steps_old_turned}; final angle {:.9} / {:.9} rad",
        end[2], end_turned[2]
    );
    // the same motion: the same steps, the same end to round-off
    assert_eq!(steps, steps_turned);
    for k in 0..3 {
        assert!(
            (end[k] - end_turned[k]).abs() < 1e-9,
            "{end:?} / {end_turned:?}"
        );
    }
    // the check can fail: the weight of a length makes the steps depend on the angle's zero
    // (measured: 277 steps against 270 turned; 271 both with scaled angles)
    assert_ne!(steps_old, steps_old_turned);
}
