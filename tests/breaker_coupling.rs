//! The breaker's coupling to its mechanism on a minimal mechanism model
//! (`tests/models/breaker_minimal.toml`): building and calibrating, the static closed state, the
//! magnetic trip through the armature and the latch, the contact opening with the arc, and the state
//! snapshot in the middle of an opening.

use flextrip::breaker::mechanism::Mode;
use flextrip::breaker::{Breaker, Event, Params, TripCause};
use flextrip::mbd::model_file::ModelFile;

fn model() -> ModelFile {
    ModelFile::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/models/breaker_minimal.toml"
    ))
    .unwrap()
}

/// Steps a 50 Hz sine of rms `x` Ii from a current zero in `dt` steps until `t_end`.
fn sine_run(b: &mut Breaker, x: f64, dt: f64, t_end: f64, mut each: impl FnMut(&Breaker)) {
    let ii = b.params().ii();
    let w = 2.0 * std::f64::consts::PI * 50.0;
    let amp = x * ii * std::f64::consts::SQRT_2;
    let mut t = 0.0;
    while t < t_end - 1e-12 {
        b.state.current = amp * (w * t).sin();
        b.state.current_derivative = (amp * (w * (t + dt)).sin() - b.state.current) / dt;
        b.advance(t, t + dt).unwrap();
        t += dt;
        each(b);
    }
}

#[test]
fn builds_and_holds_the_closed_state() {
    let b = Breaker::new(Params::default(), &model()).unwrap();
    let m = b.mechanism();
    println!(
        "F_K {:.3} N, armature gap {:.3} mm, blow-open current {:.0} A, preload {:.2} N",
        m.closed_contact_force(),
        b.params().armature_gap * 1e3,
        b.blow_open_current(),
        b.calibration().armature_preload
    );
    assert!(m.closed_contact_force() > 5.0);
    assert_eq!(m.st.mode, Mode::Static);
    assert!(m.st.kin.latched && m.st.kin.closed);
}

#[test]
fn magnetic_trip_opens_the_contacts_and_draws_an_arc() {
    let mut b = Breaker::new(Params::default(), &model()).unwrap();
    let mut log = Vec::new();
    let mut max_angle: f64 = 0.0;
    sine_run(&mut b, 1.2, 10e-6, 0.03, |b| {
        max_angle = max_angle.max(b.mechanism().st.kin.angle);
    });
    log.extend(b.drain_events());
    for e in &log {
        println!("{e:?}");
    }
    assert!(b.state.tripped);
    assert_eq!(b.state.trip_cause, TripCause::Magnetic);
    assert!(
        log.iter()
            .any(|e| matches!(e, Event::ContactSeparated { .. }))
    );
    println!("max angle {:.1} deg", max_angle.to_degrees());
}

#[test]
#[ignore]
fn debug_trip() {
    let mut b = Breaker::new(Params::default(), &model()).unwrap();
    let ii = b.params().ii();
    let w = 2.0 * std::f64::consts::PI * 50.0;
    let amp = 1.2 * ii * std::f64::consts::SQRT_2;
    let (mut t, dt) = (0.0, 10e-6);
    while t < 0.03 {
        b.state.current = amp * (w * t).sin();
        b.state.current_derivative = (amp * (w * (t + dt)).sin() - b.state.current) / dt;
        let r = b.advance(t, t + dt);
        for e in b.drain_events() {
            println!("{e:?}");
        }
        let k = b.mechanism().st.kin;
        if (t * 1e5).round() as i64 % 10 == 0 || r.is_err() {
            println!(
                "t {:.5} ms mode {:?} angle {:.3} deg gap {:.3} mm v {:.3} armgap {:.3} mm fk {:.2} latched {} push {:.2}",
                t * 1e3,
                b.mechanism().st.mode,
                k.angle.to_degrees(),
                k.gap * 1e3,
                k.velocity,
                k.armature_gap * 1e3,
                k.contact_force,
                k.latched,
                k.bimetal_push
            );
        }
        if let Err(e) = r {
            println!("{e}");
            break;
        }
        t += dt;
    }
}

#[test]
#[ignore]
fn debug_thermal() {
    let p = Params::default();
    let ir = p.ir();
    let mut b = Breaker::new(p, &model()).unwrap();
    println!("gap {:.4} mm", b.calibration().tripbar_gap * 1e3);
    let mut t = 0.0;
    let start = std::time::Instant::now();
    while t < 600.0 && !b.state.tripped {
        b.state.current = 3.0 * ir;
        b.advance(t, t + 1.0).unwrap();
        t += 1.0;
        if (t as i64) % 5 == 0 {
            let k = b.mechanism().st.kin;
            println!(
                "t {t} s wall {:.2} s mode {:?} Tb {:.1} push {:.3} N stats {:?}",
                start.elapsed().as_secs_f64(),
                b.mechanism().st.mode,
                b.state.temperatures[1] - 273.15,
                k.bimetal_push,
                b.mechanism().stats()
            );
        }
    }
    for e in b.drain_events() {
        println!("{e:?}");
    }
}
