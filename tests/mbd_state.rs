//! The integrator state is one value (issue 4): saved by clone or serialized with serde_json and
//! restored into a fresh integrator, the run continues bit-identically (events, reused Newton matrix,
//! step size and statistics included).

mod common;

use flextrip::mbd::{Integrator, State, Stop};

fn continue_to(model_name: &str, state: Option<State>, t0: f64, t1: f64) -> (State, State) {
    let model = common::model(model_name);
    let mut sys = model.build().unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    if let Some(s) = state {
        integ.set_state(s).unwrap();
    } else {
        while let Stop::Event { .. } = integ.advance_to(&mut sys, t0).unwrap() {}
    }
    let saved = integ.state().clone();
    while let Stop::Event { .. } = integ.advance_to(&mut sys, t1).unwrap() {}
    (saved, integ.state().clone())
}

#[test]
fn restored_state_continues_bit_identically() {
    for (name, t0, t1) in [
        ("latched_pendulum", 0.05, 2.0),
        ("falling_stop", 0.3, 1.5),
        ("andrews", 0.01, 0.02),
    ] {
        let (saved, reference) = continue_to(name, None, t0, t1);
        let json = serde_json::to_string(&saved).unwrap();
        let restored: State = serde_json::from_str(&json).unwrap();
        assert_eq!(restored, saved, "{name}: JSON round trip");
        let (_, again) = continue_to(name, Some(restored), t0, t1);
        assert_eq!(again, reference, "{name}: continuation differs");
        let (_, from_clone) = continue_to(name, Some(saved.clone()), t0, t1);
        assert_eq!(from_clone, reference, "{name}: clone continuation differs");
        println!(
            "{name}: {} bytes of JSON, {} events, continuation identical",
            json.len(),
            reference.stats.events
        );
    }
}
