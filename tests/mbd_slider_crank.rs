//! Rigid slider-crank under a prescribed crank speed (issue 4) against its closed-form kinematics:
//! with crank angle theta = omega t, crank r and rod l, the slider is at
//! x = r cos(theta) + sqrt(l^2 - r^2 sin^2(theta)) with speed
//! dx/dt = -r omega sin(theta) (1 + r cos(theta) / sqrt(l^2 - r^2 sin^2(theta))), and the rod angle is
//! phi = -asin(r sin(theta) / l) (e.g. Shabana, Computational Dynamics, 3rd ed., section 3.4).

mod common;

use flextrip::mbd::{Integrator, Recorder, Stop};

#[test]
fn slider_crank_follows_closed_form_kinematics_over_one_revolution() {
    let (r, l, w) = (0.15_f64, 0.30_f64, 150.0_f64);
    let model = common::model("slider_crank");
    let mut sys = model.build().unwrap();
    let rec = Recorder::new(&model, &sys).unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    let t_rev = 2.0 * std::f64::consts::PI / w;
    let (mut ex, mut ev, mut ephi): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let mut y = Vec::new();
    let n = 400;
    for k in 1..=n {
        let t = t_rev * k as f64 / n as f64;
        assert!(matches!(
            integ.advance_to(&mut sys, t).unwrap(),
            Stop::Reached { .. }
        ));
        rec.values(&sys, integ.state(), &mut y);
        let th = w * t;
        let s = (l * l - r * r * th.sin().powi(2)).sqrt();
        let x = r * th.cos() + s;
        let xd = -r * w * th.sin() * (1.0 + r * th.cos() / s);
        let phi = -(r * th.sin() / l).asin();
        ex = ex.max((y[0] - x).abs());
        ev = ev.max((y[1] - xd).abs());
        ephi = ephi.max((y[2] - phi).abs());
    }
    let stats = &integ.state().stats;
    println!(
        "max |x - x_exact| = {ex:.2e} m, max |v - v_exact| = {ev:.2e} m/s (r omega = {:.3} m/s), max |phi - phi_exact| = {ephi:.2e} rad; {stats:?}",
        r * w
    );
    assert!(ex < 1e-10);
    assert!(ephi < 1e-9);
    assert!(ev < 1e-5 * r * w);
    assert!(stats.max_constraint_residual < 1e-10);
}
