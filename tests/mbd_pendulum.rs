//! Rigid pendulum (issue 4): the period against the exact elliptic-integral value and the energy drift
//! of the undamped, non-dissipative (rho_inf = 1) generalized-alpha scheme over 100 periods.
//! Exact period of a physical pendulum released from rest at theta0: T = 4 sqrt(L/g) K(k),
//! k = sin(theta0/2), L = (J + m l^2)/(m l) (Landau & Lifshitz, Mechanics, section 11, problem 1);
//! K by the arithmetic-geometric mean, K(k) = pi / (2 AGM(1, sqrt(1 - k^2))) (Abramowitz & Stegun 17.6).

mod common;

use flextrip::mbd::{Integrator, Settings, Stop};

fn agm(mut a: f64, mut b: f64) -> f64 {
    for _ in 0..40 {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    a
}

/// Model data of tests/models/pendulum.toml.
const M: f64 = 1.0;
const J: f64 = 0.01;
const L: f64 = 0.5;
const G: f64 = 9.81;
const THETA0: f64 = 1.0;

fn exact_period() -> f64 {
    let leq = (J + M * L * L) / (M * L);
    let k = (THETA0 / 2.0).sin();
    let kk = std::f64::consts::PI / (2.0 * agm(1.0, (1.0 - k * k).sqrt()));
    4.0 * (leq / G).sqrt() * kk
}

/// Runs `periods` exact periods; returns the event times (x of the centre of mass falling through 0),
/// the largest energy error relative to the swing energy m g l (1 - cos theta0), and the state.
fn run(settings: Settings, periods: f64, switches: bool) -> (Vec<f64>, f64, flextrip::mbd::State) {
    let mut model = common::model("pendulum");
    if !switches {
        model.switches.clear();
    }
    let mut sys = model.build().unwrap();
    let mut integ = Integrator::new(&mut sys, settings).unwrap();
    let e0 = sys.mechanical_energy(&integ.state().q, &integ.state().v);
    let swing = M * G * L * (1.0 - THETA0.cos());
    let mut crossings = Vec::new();
    let mut max_drift: f64 = 0.0;
    let t_end = periods * exact_period();
    let n_out = (periods * 40.0) as usize;
    for k in 1..=n_out {
        let target = t_end * k as f64 / n_out as f64;
        while let Stop::Event { t, .. } = integ.advance_to(&mut sys, target).unwrap() {
            crossings.push(t);
        }
        let st = integ.state();
        max_drift = max_drift.max((sys.mechanical_energy(&st.q, &st.v) - e0).abs() / swing);
    }
    (crossings, max_drift, integ.state().clone())
}

#[test]
fn pendulum_period_matches_the_elliptic_integral() {
    let settings = common::model("pendulum").settings;
    let (crossings, _, st) = run(settings, 10.5, true);
    let t_ref = exact_period();
    let n = crossings.len();
    assert_eq!(
        n, 11,
        "one crossing per period, the first at T/4: {crossings:?}"
    );
    let mean = (crossings[n - 1] - crossings[0]) / (n - 1) as f64;
    let rel = (mean - t_ref).abs() / t_ref;
    println!(
        "exact T = {t_ref:.12} s, measured {mean:.12} s, rel. error {rel:.2e}; stats {:?}",
        st.stats
    );
    assert!(rel < 1e-6);
    // the quarter period: first crossing at T/4
    assert!((crossings[0] - t_ref / 4.0).abs() / t_ref < 1e-6);
    assert!(st.stats.max_constraint_residual < 1e-10);
}

#[test]
fn pendulum_energy_drift_over_100_periods_is_below_1e_6_with_rho_inf_1() {
    // constant step T/8000 landing exactly on the output times (every 200 steps), no events. With
    // rho_inf = 1 the index-3 accelerations and multipliers are undamped (the trapezoidal rule is
    // weakly unstable on index-3 constraints, Cardona & Geradin 1989): without the velocity projection
    // after each step they grow until Newton fails (t = 5..8 s here); with it the run is stable.
    let h = exact_period() / 8000.0;
    let settings = Settings {
        rho_inf: 1.0,
        error_control: false,
        h_init: h,
        h_max: h,
        rtol: 1e-9,
        atol_q: 1e-11,
        atol_v: 1e-5,
        max_newton: 20,
        newton_tol: 1e-6,
        project_velocities: true,
        ..Settings::default()
    };
    let (_, drift, st) = run(settings, 100.0, false);
    println!(
        "h = {h:.6e} s: max |E - E0| / (m g l (1 - cos theta0)) over 100 periods = {drift:.3e}; stats {:?}",
        st.stats
    );
    assert!(drift < 1e-6);
    assert!(st.stats.max_constraint_residual < 1e-10);
}

#[test]
fn constant_step_recovers_its_size_after_a_newton_failure() {
    // two Newton corrections per attempt at T/20: some steps fail and are cut by 4; the constant-step
    // mode must double the step back to h_init afterwards (it used to keep the cut step for the rest
    // of the run: 4.7 ms instead of 75 us per 10 us doStep of the breaker in that mode)
    let h = exact_period() / 20.0;
    let settings = Settings {
        error_control: false,
        h_init: h,
        h_max: h,
        max_newton: 2,
        ..Settings::default()
    };
    let mut model = common::model("pendulum");
    model.switches.clear();
    let mut sys = model.build().unwrap();
    let mut integ = Integrator::new(&mut sys, settings).unwrap();
    let (mut recovered, mut first_cut) = (false, None);
    for k in 1..=80 {
        integ.advance_to(&mut sys, h * f64::from(k)).unwrap();
        let st = integ.state();
        if st.stats.rejected_steps > 0 {
            first_cut.get_or_insert(k);
            recovered |= (st.h - h).abs() <= 1e-12 * h;
        }
    }
    let st = integ.state();
    println!(
        "h_init = T/20, 2 Newton corrections: {} accepted, {} rejected steps over 4 periods; first cut \
         before t = {:?} h_init; proposal back at h_init afterwards: {recovered}",
        st.stats.steps, st.stats.rejected_steps, first_cut
    );
    assert!(
        first_cut.is_some(),
        "no Newton failure: the test does not test the recovery"
    );
    assert!(recovered);
}
