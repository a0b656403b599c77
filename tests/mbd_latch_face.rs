//! Latch face with friction (issue 4): a block pressed on a compliant face by gravity (F_n = m g at the
//! static penetration) slides with regularized Coulomb friction (v >> v_reg, so F_t = mu m g), i.e.
//! x = v0 t - mu g t^2 / 2 exactly, and leaves the face at its end s_max = 0.05 m at
//! t_off = (v0 - sqrt(v0^2 - 2 mu g s_max)) / (mu g); the face-end event is located there.

mod common;

use flextrip::mbd::{EventSource, Integrator, Stop};

#[test]
fn block_slides_off_the_latch_face_at_the_analytic_time() {
    let (v0, mu, g, s_max) = (1.0_f64, 0.2_f64, 9.81_f64, 0.05_f64);
    let model = common::model("latch_face");
    let mut sys = model.build().unwrap();
    let mut integ = Integrator::new(&mut sys, model.settings.clone()).unwrap();
    let Stop::Event { t, index } = integ.advance_to(&mut sys, 1.0).unwrap() else {
        panic!("no event")
    };
    let t_off = (v0 - (v0 * v0 - 2.0 * mu * g * s_max).sqrt()) / (mu * g);
    let vx = integ.state().v[0];
    println!(
        "face end at {t:.12} s (analytic {t_off:.12}), vx = {vx:.12} (analytic {:.12}); {:?}",
        v0 - mu * g * t_off,
        integ.state().stats
    );
    assert_eq!(sys.event_sources()[index], EventSource::FaceEnd(0));
    assert!((t - t_off).abs() < 1e-9);
    // the unresolved vertical contact mode (830 rad/s, steps up to 1 ms) perturbs F_n slightly
    assert!((vx - (v0 - mu * g * t_off)).abs() < 1e-5 * v0);
}
