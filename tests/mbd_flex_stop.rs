//! A rigid stop on a flexible body (README, Known limits: the engine once lost the sign of a released
//! stop's gap on a flexible body). The soft pinned beam of tests/models/flexible_stop.toml swings down
//! onto the floor line y = -0.5 m with its tip; Newton's impact law (restitution 0.5) throws it back,
//! and the bending vibration each impact excites lifts the tip off and brings it back again and again
//! until the beam rests on the floor. Every lift-off releases the stop of a deformed body, every return
//! has to be caught: the tip must never go below the floor by more than 10 atol_q (1e-8 m, where the
//! integrator's check for a missed crossing begins), and at the end the stop holds the beam at rest
//! in the 30 deg position its geometry gives.

mod common;

use flextrip::mbd::{Integrator, Stop};

#[test]
fn a_flexible_beam_bouncing_on_a_rigid_stop_never_passes_through_it_and_comes_to_rest_on_it() {
    let model = common::model("flexible_stop");
    let mut sys = model.build().unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    let tip = sys.marker_index("beam/T").expect("marker beam/T");
    let stop = sys.constraint_index("floor").expect("stop floor");
    let floor = -0.5;
    let tip_y =
        |sys: &flextrip::mbd::System, q: &[f64]| sys.markers[tip].eval(q, &vec![0.0; q.len()]).r.y;
    let (mut lowest, mut first_impact, mut events) = (f64::INFINITY, None, 0usize);
    let mut outputs = 0usize;
    let t_end = 3.0;
    let mut t_out = 1e-3;
    while outputs < 3000 {
        match integ.advance_to(&mut sys, t_out).unwrap() {
            Stop::Event { t, .. } => {
                events += 1;
                first_impact.get_or_insert(t);
            }
            Stop::Reached { .. } => {
                outputs += 1;
                t_out = (outputs + 1) as f64 * t_end / 3000.0;
            }
        }
        let st = integ.state();
        lowest = lowest.min(tip_y(&sys, &st.q) - floor);
    }
    let st = integ.state();
    let d = sys.body_dof(0);
    let angle = st.q[d + 2].to_degrees();
    // |v| over every coordinate (m/s, rad/s and the modal rates): the beam still vibrates on the stop
    let speed: f64 = st.v.iter().map(|x| x * x).sum::<f64>().sqrt();
    println!(
        "first impact at {:.6} s, {events} events, lowest tip height over the floor {lowest:.3e} m; \
         at {t_end} s: frame angle {angle:.4} deg, |v| {speed:.3e}, stop active {}; {:?}",
        first_impact.unwrap_or(f64::NAN),
        st.topology.active[stop],
        st.stats
    );
    assert!(first_impact.is_some(), "the beam never met the floor");
    assert!(
        events >= 4,
        "only {events} events: the beam must bounce and vibrate on the stop"
    );
    assert!(
        lowest > -1e-8,
        "the tip went {:.3e} m below the floor",
        -lowest
    );
    assert!(
        st.topology.active[stop],
        "the beam does not rest on the stop at the end"
    );
    // a rigid beam with its tip on the floor stands at asin(-0.5) = -30 deg; the flexible one's frame
    // differs by its deflection
    assert!(
        (angle + 30.0).abs() < 0.5,
        "frame angle {angle} deg at the end"
    );
    assert_eq!(st.stats.penetrations, 0, "a penetration had to be caught");
}
