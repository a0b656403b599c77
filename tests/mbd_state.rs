//! The integrator state is one value (issue 4): saved by clone or serialized with serde_json and
//! restored into a fresh integrator, the run continues bit-identically (events, reused Newton matrix,
//! step size and statistics included).

mod common;

use flextrip::mbd::{Integrator, State, Stop};

fn continue_to(model_name: &str, state: Option<State>, t0: f64, t1: f64) -> (State, State) {
    continue_with(model_name, false, state, t0, t1)
}

/// `continue_to` with or without the Newton matrix rebuilt from its kept parts
/// (`Settings::jacobian_rescale`).
fn continue_with(
    model_name: &str,
    rescale: bool,
    state: Option<State>,
    t0: f64,
    t1: f64,
) -> (State, State) {
    let model = common::model(model_name);
    let mut sys = model.build().unwrap();
    let mut settings = model.settings.clone();
    settings.jacobian_rescale = rescale;
    let mut integ = Integrator::new(&mut sys, settings).unwrap();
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

#[test]
fn a_state_without_the_multipliers_history_is_restored_without_it() {
    // states saved before session 22 carry no `lambda_prev`: the predictor then starts without a
    // multiplier history (it keeps the multipliers for the first step), and the state is accepted
    let (saved, _) = continue_to("falling_stop", None, 0.3, 0.3);
    assert!(!saved.lambda.is_empty(), "the model has constraint rows");
    assert_eq!(
        saved.lambda_prev.len(),
        saved.lambda.len(),
        "a history value per row"
    );
    let mut json: serde_json::Value = serde_json::to_value(&saved).unwrap();
    json.as_object_mut().unwrap().remove("lambda_prev").unwrap();
    let old: State = serde_json::from_value(json).unwrap();
    assert!(old.lambda_prev.is_empty());
    let (restored, end) = continue_to("falling_stop", Some(old), 0.3, 1.5);
    assert_eq!(restored.lambda_prev, vec![0.0; saved.lambda.len()]);
    assert_eq!(restored.q, saved.q);
    assert!(end.t >= 1.5 - 1e-12, "continued to {} s", end.t);
    // a history of the wrong length is refused, not used
    let mut bad = saved.clone();
    bad.lambda_prev.push(0.0);
    let model = common::model("falling_stop");
    let mut sys = model.build().unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    assert!(integ.set_state(bad).is_err());
}

#[test]
fn a_state_with_malformed_factors_is_refused() {
    // the reused Newton matrix's factors come from outside with a state: a permutation that is not
    // one, a column beyond the matrix or a row without its diagonal would index out of the solve or
    // the refactorization, so such a state is refused and the integrator keeps its own
    let (saved, _) = continue_to("andrews", None, 0.01, 0.01);
    assert!(saved.newton.valid && saved.newton.lu.is_factored());
    let model = common::model("andrews");
    let mut sys = model.build().unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    let own = integ.state().clone();
    let mut broken = Vec::new();
    let mut bad = saved.clone();
    bad.newton.lu.piv[0] = bad.newton.lu.piv[1];
    broken.push(bad);
    let mut bad = saved.clone();
    let last = bad.newton.lu.cols.len() - 1;
    bad.newton.lu.cols[last] = bad.newton.lu.n;
    broken.push(bad);
    let mut bad = saved.clone();
    bad.newton.lu.dpos[2] = bad.newton.lu.start[3];
    broken.push(bad);
    let mut bad = saved.clone();
    bad.newton.lu.vals.pop();
    broken.push(bad);
    for (k, bad) in broken.into_iter().enumerate() {
        let err = integ.set_state(bad).unwrap_err().to_string();
        assert!(err.contains("factors are malformed"), "{k}: {err}");
        assert_eq!(
            integ.state(),
            &own,
            "{k}: the integrator's own state is kept"
        );
    }
    // and the saved state itself is accepted
    integ.set_state(saved).unwrap();
}

#[test]
fn the_kept_parts_of_the_newton_matrix_survive_a_state_round_trip() {
    // with `jacobian_rescale` the state carries the mass, damping and stiffness of the last
    // evaluated build (serialized as their nonzeros): restored from JSON, the run rescales from the
    // same parts and continues bit-identically
    let (t0, t1) = (0.02, 0.05);
    let (saved, reference) = continue_with("flexible_slider_crank", true, None, t0, t1);
    assert!(!saved.newton.parts.is_empty(), "no parts kept");
    assert!(
        reference.stats.rescaled_builds > saved.stats.rescaled_builds,
        "no rescaled build after the save"
    );
    let json = serde_json::to_string(&saved).unwrap();
    let restored: State = serde_json::from_str(&json).unwrap();
    assert_eq!(restored, saved, "JSON round trip");
    let (_, again) = continue_with("flexible_slider_crank", true, Some(restored), t0, t1);
    assert_eq!(again, reference, "continuation differs");
    let n = saved.q.len();
    let kept = saved
        .newton
        .parts
        .mass()
        .iter()
        .filter(|x| **x != 0.0)
        .count();
    println!(
        "flexible slider-crank: {} bytes of JSON, {kept} of {} mass entries nonzero, {} builds \
         rescaled after the save",
        json.len(),
        n * n,
        reference.stats.rescaled_builds - saved.stats.rescaled_builds
    );
    // parts that do not fit the system are refused, and so are malformed serialized parts
    let model = common::model("flexible_slider_crank");
    let mut sys = model.build().unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    let mut bad = saved.clone();
    let p = &saved.newton.parts;
    bad.newton.parts = flextrip::mbd::MatrixParts::new(
        p.mass().to_vec(),
        p.damping().to_vec(),
        p.stiffness()[1..].to_vec(),
    );
    let err = integ.set_state(bad).unwrap_err().to_string();
    assert!(err.contains("kept parts"), "{err}");
    // a state saved before the parts existed has none: it is read, and its next build evaluates
    // the Jacobians
    let mut value: serde_json::Value = serde_json::to_value(&saved).unwrap();
    value["newton"]
        .as_object_mut()
        .unwrap()
        .remove("parts")
        .unwrap();
    let old: State = serde_json::from_value(value).unwrap();
    assert!(old.newton.parts.is_empty());
    let (_, end) = continue_with("flexible_slider_crank", true, Some(old), t0, t1);
    assert!(end.t >= t1 - 1e-12, "continued to {} s", end.t);
    let mut value: serde_json::Value = serde_json::to_value(&saved).unwrap();
    let idx = &mut value["newton"]["parts"]["idx"][0];
    *idx = serde_json::json!(n * n);
    let err = serde_json::from_value::<State>(value)
        .unwrap_err()
        .to_string();
    assert!(err.contains("outside"), "{err}");
}
