//! Quasi-static step growth (issue 5, DESIGN 6): the latch of tests/models/quasistatic_latch.toml
//! creeps for 100 s under a slowly ramped push, then releases the cradle, which swings in about 4 ms
//! to a rigid stop. The integrator must take large steps during the creep (the 4.4 kHz contact mode
//! and the stiff sticking friction are unresolved and numerically damped, not error), locate the
//! release at the quasi-static analytic time, restart with a small step, resolve the swing (impact
//! time as in a fine-step reference run and as the closed form of the free swing) and grow the step
//! again once the cradle rests on the stop. A flexible cantilever under a slow ramp
//! (tests/models/quasistatic_bimetal.toml) follows its static deflection at h_max steps.

mod common;

use flextrip::mbd::{Coefficients, EventSource, Integrator, Settings, State, Stop, System};

/// Model constants (see the model file): push ramp c_F (N/s), return spring k_r (N/m) and damping c
/// (N s/m), friction coefficient, latch travel to release d (m), cradle spring k_s (N m/rad) and
/// preload P (N m), cradle inertia J (kg m^2), tip radius L (m), stop depth (m).
const C_F: f64 = 0.013;
const K_R: f64 = 1000.0;
const C_R: f64 = 1.0;
const MU: f64 = 0.15;
const D: f64 = 1e-3;
const K_S: f64 = 0.01;
const P: f64 = 0.04;
const J: f64 = 1e-6;
const L: f64 = 0.02;
const Y_STOP: f64 = 0.006;

/// Coordinates: cradle (x, y, theta) = q[0..3], latch (x, y, theta) = q[3..6].
const THETA: usize = 2;

fn setup(settings: Option<Settings>) -> (System, Integrator) {
    let model = common::model("quasistatic_latch");
    let mut sys = model.build().unwrap();
    let integ = Integrator::new(&mut sys, settings.unwrap_or(model.settings)).unwrap();
    (sys, integ)
}

/// Advance to the next event before `t_end`; returns its time and source.
fn next_event(sys: &mut System, integ: &mut Integrator, t_end: f64) -> Option<(f64, EventSource)> {
    match integ.advance_to(sys, t_end).unwrap() {
        Stop::Event { t, index } => Some((t, sys.event_sources()[index])),
        Stop::Reached { .. } => None,
    }
}

/// Runs from a state at the release to the first stop impact; returns its time (s).
fn impact_time(sys: &mut System, integ: &mut Integrator) -> f64 {
    loop {
        match next_event(sys, integ, 200.0) {
            Some((t, EventSource::Stop(0))) => return t,
            Some(_) => {}
            None => panic!("no impact"),
        }
    }
}

#[test]
fn creep_takes_large_steps_release_is_quasi_static_and_the_swing_is_resolved() {
    let (mut sys, mut integ) = setup(None);
    let theta0 = integ.state().q[THETA];
    // normal force of the cradle tip on the face while the latch slides, N: the moment balance about
    // the pivot includes the friction force mu F_n at the tip, 1.6 um below the pivot height
    let f_n = (P + K_S * theta0) / (L * (theta0.cos() - MU * theta0.sin()));
    let t_rel_analytic = (K_R * D + MU * f_n) / C_F + C_R / K_R;

    // creep: the only event before the release is the face start (s reaches s_min)
    let (t_rel, src) = next_event(&mut sys, &mut integ, 200.0).expect("release");
    let creep = integ.state().stats.clone();
    let mean_step = t_rel / creep.steps as f64;
    println!(
        "release at {t_rel:.9} s (analytic {t_rel_analytic:.9} s), creep: {} steps, mean {:.3e} s, \
         {} rejected, {} Newton iterations, {} matrix builds",
        creep.steps,
        mean_step,
        creep.rejected_steps,
        creep.newton_iterations,
        creep.jacobian_evaluations
    );
    assert_eq!(src, EventSource::FaceStart(0));
    // tolerance: the position tolerance atol_q over the creep speed c_F / k_r (7.7e-5 s)
    let model = common::model("quasistatic_latch");
    let dt_tol = model.settings.atol_q / (C_F / K_R);
    assert!(
        (t_rel - t_rel_analytic).abs() < dt_tol,
        "release {t_rel} s vs {t_rel_analytic} s"
    );
    assert!(mean_step >= 1e-3, "mean creep step {mean_step:e} s");
    // large steps must stay cheap: the reused Newton matrix carries the creep (measured: 1.03
    // iterations per step, a matrix build every 145 steps)
    let iterations = creep.newton_iterations as f64 / creep.steps as f64;
    let builds = creep.jacobian_evaluations as f64 / creep.steps as f64;
    assert!(
        iterations < 1.5,
        "{iterations} Newton iterations per creep step"
    );
    assert!(builds < 0.02, "{builds} matrix builds per creep step");
    // the event restarts the step small
    let h_restart = integ.state().h;
    println!("proposed step after the release: {h_restart:e} s");
    assert!(h_restart <= 1e-5, "restart step {h_restart:e} s");

    // fast phase: the free swing theta(t) = theta_eq + A cos(w t) + B sin(w t) from the released state
    let at_release: State = integ.state().clone();
    let (theta_r, omega_r) = (at_release.q[THETA], at_release.v[THETA]);
    // The located step ends just past the face end, and the implicit step already applies the free
    // end-of-step forces over its length: the cradle leaves with the angular speed a_free h of that
    // step instead of at rest (the face extent is evaluated from the state, not switched as part of
    // the topology). The error control accepts the step while its error estimate c h^3 |jerk|, with
    // the jerk a_free / h of the acceleration's jump, stays within sqrt(n) times the angle's weight w
    // (the estimate is the RMS over the n coordinates, and only the angle's is large), so
    // h <= sqrt(sqrt(n) w / (c a_free)) and the speed is at most sqrt(sqrt(n) w a_free / c). The
    // weight: the engine's (`Settings::scaled_angles`), atol_q / L + rtol for the cradle of radius L
    // (its tip marker), or atol_q + rtol |theta| near the release angle. Measured: 0.22 rad/s
    // against a bound of 1.09 rad/s (4.4 mm/s at the tip, against the 3 m/s of the impact); with
    // `scaled_angles = false` 0.030 rad/s against 0.035 rad/s.
    let set = &model.settings;
    let w_angle = |theta: f64| {
        if set.scaled_angles {
            set.atol_q / L + set.rtol
        } else {
            set.atol_q + set.rtol * theta.abs()
        }
    };
    let co = Coefficients::new(set.rho_inf);
    let c = (co.beta + 0.5 * (co.alpha_m - co.alpha_f) - 1.0 / 6.0).abs();
    let n = at_release.q.len() as f64;
    let omega_max = (n.sqrt() * w_angle(theta_r) * (P / J) / c).sqrt();
    println!("angular speed at the release {omega_r:e} rad/s (bound {omega_max:e} rad/s)");
    assert!(omega_r.abs() < omega_max, "release speed {omega_r} rad/s");
    let (w, theta_eq) = ((K_S / J).sqrt(), -P / K_S);
    let (a, b) = (theta_r - theta_eq, omega_r / w);
    let theta_s = (-Y_STOP / L).asin();
    let swing = (b.atan2(a) + ((theta_s - theta_eq) / a.hypot(b)).acos()) / w;
    let before = integ.state().stats.clone();
    let t_imp = impact_time(&mut sys, &mut integ);
    let fast = integ.state().stats.clone();
    // fine-step reference from the same state: tight tolerances and steps of at most 1 us
    let fine = Settings {
        rtol: 1e-10,
        atol_q: 1e-13,
        atol_v: 1e-9,
        h_max: 1e-6,
        ..model.settings.clone()
    };
    let (mut sys_ref, mut integ_ref) = setup(Some(fine));
    integ_ref.set_state(at_release).unwrap();
    let t_imp_ref = impact_time(&mut sys_ref, &mut integ_ref);
    println!(
        "impact at {t_imp:.12} s, fine reference {t_imp_ref:.12} s, closed form {:.12} s; \
         swing: {} steps, {} rejected; tip speed {:.3} m/s",
        t_rel + swing,
        fast.steps - before.steps,
        fast.rejected_steps - before.rejected_steps,
        integ.state().v[THETA].abs() * L
    );
    // resolved: within the global error of the swing's steps, each within the angle's weight at the
    // stop, over the angular speed at the impact (measured with scaled angles: 26 steps, 114 ns off
    // the reference, bound 179 ns)
    let steps = (fast.steps - before.steps) as f64;
    let dt_swing = steps * w_angle(theta_s) / (w * a.hypot(b) * (w * swing).sin());
    println!("impact tolerance {dt_swing:e} s");
    assert!(
        (t_imp - t_imp_ref).abs() < dt_swing,
        "impact {t_imp} vs {t_imp_ref}"
    );
    assert!((t_imp_ref - (t_rel + swing)).abs() < 1e-9);

    // bounces, then rest on the stop: the step grows back to large values
    let t_rest = t_imp + 0.05;
    let mut bounces = 0;
    while let Some((_, src)) = next_event(&mut sys, &mut integ, t_rest) {
        assert_eq!(src, EventSource::Stop(0));
        bounces += 1;
    }
    let stop = sys.constraint_index("stop").unwrap();
    assert!(integ.state().topology.active[stop], "resting on the stop");
    // rebound speeds 0.3^k of the 3.06 m/s impact: below rest_speed = 1e-3 m/s after 7 bounces
    assert_eq!(bounces, 6, "bounces after the first impact");
    let s0 = integ.state().stats.clone();
    while next_event(&mut sys, &mut integ, t_rest + 1.0).is_some() {}
    let s1 = integ.state().stats.clone();
    let mean_rest = 1.0 / (s1.steps - s0.steps) as f64;
    println!(
        "resting: {} steps in 1 s (mean {mean_rest:.3e} s), last proposed step {:e} s; {:?}",
        s1.steps - s0.steps,
        integ.state().h,
        s1
    );
    assert!(mean_rest >= 1e-3, "mean step at rest {mean_rest:e} s");
}

/// The flexible cantilever of tests/models/quasistatic_bimetal.toml under a tip load ramped over
/// 100 s follows the static deflection F(t) L^3 / (3 EI) with steps at h_max: its modes (410 Hz
/// and up) are not resolved and not taken for error.
#[test]
fn flexible_cantilever_under_a_slow_ramp_follows_the_static_deflection_at_large_steps() {
    let (c_f, l, ei) = (1e-3_f64, 0.03_f64, 1.7e11 * 5.208333333e-14);
    let model = common::model("quasistatic_bimetal");
    let mut sys = model.build().unwrap();
    let tip = sys.marker_index("bimetal/tip").unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    let y0 = sys.markers[tip]
        .eval(&integ.state().q, &integ.state().v)
        .r
        .y;
    let mut worst: f64 = 0.0;
    for k in 1..=10 {
        let t = 10.0 * f64::from(k);
        while next_event(&mut sys, &mut integ, t).is_some() {}
        let st = integ.state();
        let y = sys.markers[tip].eval(&st.q, &st.v).r.y - y0;
        let y_static = c_f * t * l.powi(3) / (3.0 * ei);
        worst = worst.max((y - y_static).abs() / y_static);
    }
    let st = integ.state();
    let mean_step = 100.0 / st.stats.steps as f64;
    println!(
        "worst relative deviation from the static deflection {worst:.2e}; mean step {mean_step:.3e} s; {:?}",
        st.stats
    );
    assert!(mean_step >= 1e-3, "mean step {mean_step:e} s");
    // the quasi-static lag of the damped first mode, 2 zeta / omega_1 = 1.6e-5 s, is 1.6e-6 of the
    // deflection at 10 s (measured 1.5e-6); bound: ten times that
    assert!(worst < 1.6e-5, "deviation {worst:e}");
}
