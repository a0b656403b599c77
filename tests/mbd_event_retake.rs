//! The step to a located event is taken again from the start of the step before the event is
//! handled. That re-take can fail to converge although the location converged a step of the same size
//! (the reused Newton matrix and its rate estimate have moved on in between). It used to end the run
//! with "step size below h_min"; the integrator now keeps the converged end of the location's step.
//!
//! The test makes every such re-take fail: a wrapper around the falling ball of tests/mbd_impact.rs
//! returns NaN forces at a time at which the event functions were already evaluated (a step ended
//! there: only a re-take steps to it again), until the event is handled. The run must get through,
//! use the fallback, and give the impacts of the undisturbed run.

mod common;

use std::cell::RefCell;

use flextrip::mbd::{
    ConstraintEval, Direction, EventResponse, Integrator, MbdError, MbsProblem, Stop, System,
    Topology,
};

/// `sys` whose forces are NaN at a step end time that is stepped to again (see the module comment).
struct FailingRetake {
    sys: System,
    /// Times at which the event functions were evaluated since the last handled event.
    ended: RefCell<Vec<f64>>,
    /// Time of the last handled event: its consistent state is evaluated there, unpoisoned.
    handled: Option<f64>,
    poisoned_calls: usize,
}

impl FailingRetake {
    fn new(sys: System) -> Self {
        Self {
            sys,
            ended: RefCell::new(Vec::new()),
            handled: None,
            poisoned_calls: 0,
        }
    }
}

impl MbsProblem for FailingRetake {
    fn n_q(&self) -> usize {
        self.sys.n_q()
    }
    fn n_c(&self) -> usize {
        self.sys.n_c()
    }
    fn n_events(&self) -> usize {
        self.sys.n_events()
    }
    fn initial_topology(&self) -> Topology {
        self.sys.initial_topology()
    }
    fn initial_state(&self) -> (Vec<f64>, Vec<f64>) {
        self.sys.initial_state()
    }
    fn mass(&self, q: &[f64], m: &mut [f64]) {
        self.sys.mass(q, m);
    }
    fn forces(&mut self, t: f64, q: &[f64], v: &[f64], topo: &Topology, f: &mut [f64]) {
        self.sys.forces(t, q, v, topo, f);
        if self.handled != Some(t) && self.ended.borrow().contains(&t) {
            f.iter_mut().for_each(|x| *x = f64::NAN);
            self.poisoned_calls += 1;
        }
    }
    fn force_jacobians(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        topo: &Topology,
        k: &mut [f64],
        c: &mut [f64],
    ) {
        self.sys.force_jacobians(t, q, v, topo, k, c);
    }
    fn constraints(
        &self,
        t: f64,
        q: &[f64],
        v: &[f64],
        lambda: Option<&[f64]>,
        topo: &Topology,
        out: &mut ConstraintEval,
    ) {
        self.sys.constraints(t, q, v, lambda, topo, out);
    }
    fn events(&self, t: f64, q: &[f64], v: &[f64], lambda: &[f64], topo: &Topology, g: &mut [f64]) {
        self.ended.borrow_mut().push(t);
        self.sys.events(t, q, v, lambda, topo, g);
    }
    fn event_direction(&self, i: usize) -> Direction {
        self.sys.event_direction(i)
    }
    fn handle_event(
        &mut self,
        i: usize,
        t: f64,
        q: &[f64],
        v: &[f64],
        lambda: &[f64],
        topo: &mut Topology,
    ) -> EventResponse {
        self.ended.borrow_mut().clear();
        self.handled = Some(t);
        self.sys.handle_event(i, t, q, v, lambda, topo)
    }
    fn release_pulling(&mut self, lambda: &[f64], topo: &mut Topology) -> Vec<usize> {
        self.sys.release_pulling(lambda, topo)
    }
}

/// The first `count` impacts (time, s, and rebound speed, m/s) of the falling ball.
fn impacts<P: MbsProblem>(p: &mut P, count: usize) -> Result<(Vec<(f64, f64)>, u64), MbdError> {
    let model = common::model("falling_stop");
    let mut integ = Integrator::new(p, model.settings.clone())?;
    let mut out = Vec::new();
    while out.len() < count {
        match integ.advance_to(p, 3.0)? {
            Stop::Event { t, .. } => out.push((t, integ.state().v[1])),
            Stop::Reached { .. } => break,
        }
    }
    Ok((out, integ.state().stats.event_step_fallbacks))
}

#[test]
fn a_located_event_step_that_does_not_converge_again_keeps_the_located_one() {
    let model = common::model("falling_stop");
    let (clean, clean_fallbacks) = impacts(&mut model.build().unwrap(), 6).unwrap();
    let mut failing = FailingRetake::new(model.build().unwrap());
    let (got, fallbacks) = impacts(&mut failing, 6).unwrap_or_else(|e| {
        panic!("the run with failing re-takes stopped: {e}");
    });
    println!(
        "undisturbed: {clean:?} ({clean_fallbacks} fallbacks)\nfailing re-takes: {got:?} \
         ({fallbacks} fallbacks, {} poisoned force evaluations)",
        failing.poisoned_calls
    );
    assert_eq!(clean_fallbacks, 0);
    assert!(
        fallbacks > 0,
        "no re-take failed: the test does not test the fallback"
    );
    assert_eq!(got.len(), clean.len());
    for ((t0, v0), (t1, v1)) in clean.iter().zip(&got) {
        assert!((t0 - t1).abs() < 1e-9, "impact at {t1} s against {t0} s");
        assert!(
            (v0 - v1).abs() < 1e-8 * v0.abs(),
            "rebound {v1} against {v0} m/s"
        );
    }
}
