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
    assert!(log.iter().any(|e| matches!(
        e,
        Event::ContactSeparated {
            blow_open: false,
            ..
        }
    )));
    let st = b.mechanism().stats();
    println!(
        "max angle {:.1} deg; mechanism steps {}, rejected {}, Newton iterations {} over 30 ms",
        max_angle.to_degrees(),
        st[0],
        st[1],
        st[2]
    );
}

/// A 1.2 Ii trip through the cosim driver, saved (serialized) between contact separation and the open
/// stop, then continued from the restored copy: every output stays bit-identical.
#[test]
fn state_saved_mid_opening_continues_bit_identically() {
    use flextrip::breaker::variables::{Access, VARIABLES, Value};
    use flextrip::cosim::Simulation;
    let mut a = Simulation::new(std::sync::Arc::new(model())).unwrap();
    a.setup_experiment(0.0, None).unwrap();
    a.exit_initialization().unwrap();
    let ii = a.breaker().params().ii();
    let amp = 1.2 * ii * std::f64::consts::SQRT_2;
    let w = 2.0 * std::f64::consts::PI * 50.0;
    let dt = 1e-5;
    let step = |s: &mut Simulation, t: f64| {
        s.set_real(1, amp * (w * t).sin()).unwrap();
        s.set_input_derivative(1, 1, amp * w * (w * t).cos())
            .unwrap();
        s.do_step(t, dt).unwrap();
    };
    let outputs = |s: &mut Simulation| -> Vec<u64> {
        VARIABLES
            .iter()
            .filter(|v| matches!(v.access, Access::Computed(_)))
            .map(|v| match s.get(v.vr, v.ty).unwrap() {
                Value::Real(x) => x.to_bits(),
                Value::Integer(x) => x as u64,
                Value::Boolean(x) => u64::from(x),
            })
            .collect()
    };
    let mut t = 0.0;
    // until the contacts have parted by 1 mm (between separation and full opening)
    while a.breaker().mechanism().st.kin.gap < 1e-3 {
        step(&mut a, t);
        t += dt;
        assert!(t < 0.03, "no opening");
    }
    let bytes = a.serialize();
    let mut b = a.deserialize(&bytes).unwrap();
    let mut c = a.clone();
    println!(
        "saved at t = {:.3} ms, gap {:.3} mm, {} bytes",
        t * 1e3,
        a.breaker().mechanism().st.kin.gap * 1e3,
        bytes.len()
    );
    for _ in 0..600 {
        step(&mut a, t);
        step(&mut b, t);
        step(&mut c, t);
        t += dt;
        let (oa, ob, oc) = (outputs(&mut a), outputs(&mut b), outputs(&mut c));
        assert_eq!(oa, ob, "deserialized copy at t = {t}");
        assert_eq!(oa, oc, "cloned copy at t = {t}");
    }
    assert!(a.breaker().mechanism().st.kin.gap > 5e-3);
}

/// The default (rigid) mechanism under the forced prospective current of a 20 kA, 400 V, pf 0.25 short
/// circuit closing at a voltage zero (the arc's limiting is the master's business, see the fmpy
/// scenario): blown open and tripped, the integration does not fail.
#[test]
fn default_mechanism_survives_a_forced_20_ka_current() {
    let m = ModelFile::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fmu/resources/mccb.toml"
    ))
    .unwrap();
    let mut b = Breaker::new(Params::default(), &m).unwrap();
    let (u, ip, pf) = (400.0_f64, 20e3_f64, 0.25_f64);
    let z = u / ip;
    let (r, x) = (z * pf, z * (1.0 - pf * pf).sqrt());
    let w = 2.0 * std::f64::consts::PI * 50.0;
    let phi = x.atan2(r);
    let tau = x / w / r;
    let amp = std::f64::consts::SQRT_2 * ip;
    let i_at = |t: f64| amp * ((w * t - phi).sin() + phi.sin() * (-t / tau).exp());
    let (mut t, dt) = (0.0, 1e-5);
    let mut events = Vec::new();
    while t < 0.02 {
        b.state.current = i_at(t);
        b.state.current_derivative = (i_at(t + dt) - i_at(t)) / dt;
        b.advance(t, t + dt).unwrap();
        events.extend(b.drain_events());
        t += dt;
    }
    let k = b.mechanism().st.kin;
    println!(
        "angle {:.1} deg, tripped at {:.3} ms, cause {:?}",
        k.angle.to_degrees(),
        b.state.trip_time * 1e3,
        b.state.trip_cause
    );
    assert!(b.state.tripped && k.gap > 5e-3);
    // the contacts are blown open: the arm leaves the shaft's carry, which is still near its closed
    // position (the mechanism needs 1-3 ms from the latch release to bring the shaft to the arm)
    let (sep, blown) = events
        .iter()
        .find_map(|e| match e {
            Event::ContactSeparated {
                time, blow_open, ..
            } => Some((*time, *blow_open)),
            _ => None,
        })
        .unwrap();
    println!("separation {:.3} ms, blown open {blown}", sep * 1e3);
    assert!(
        blown,
        "separation at {sep} s, latch release {} s: not blown open",
        b.state.trip_time
    );
    assert!(sep < b.state.trip_time + 1e-3);
}

#[test]
fn a_spring_parameter_without_its_spring_in_the_model_is_an_error() {
    // the minimal model's arm sits fixed on the shaft: no `contact_spring` for spring.contact.* to
    // act on; at their start values they are not applied, any other value is refused
    let mut p = Params::default();
    p.springs.contact_preload = 0.4;
    let e = Breaker::new(p, &model()).expect_err("refused");
    assert!(
        e.to_string()
            .contains("no rotational spring `contact_spring`"),
        "{e}"
    );
}

#[test]
fn the_main_contacts_and_the_latch_face_must_locate_their_openings() {
    // the latch release is read from the latch face's opening, the contact separation from the
    // main contacts': a model file that does not locate them is refused with the reason
    for (name, what) in [
        ("contact_K", "contact separation"),
        ("latch_face", "latch release"),
    ] {
        let mut m = model();
        let c = m.contacts.iter_mut().find(|c| c.name == name).unwrap();
        c.opening_event = false;
        let e = Breaker::new(Params::default(), &m).expect_err("refused");
        assert!(
            e.to_string()
                .contains(&format!("contact `{name}`: opening_event = false"))
                && e.to_string().contains(what),
            "{e}"
        );
    }
}

/// A master that ends its communication step at a current zero (the voltage-coupled master of
/// scenario (c) does) passes the slope (0 - i0) / h. In the breaker, i0 + di (t1 - t0) then comes
/// out at the round-off of the current and the times instead of zero, and of either sign: when it
/// kept the sign of i0, the arc did not see the zero in this step and burnt on to the next one
/// (the interruption of scenario (c) moved by one communication step with the last bits of a run).
/// The current at the step's end is now exactly zero when it lies within that round-off.
#[test]
fn a_step_that_ends_at_a_current_zero_extinguishes_the_arc_at_its_end() {
    use flextrip::physics::arc::ArcPhase;
    let mut b = Breaker::new(Params::default(), &model()).unwrap();
    let (dt, mut t) = (10e-6, 0.0);
    let ii = b.params().ii();
    let (w, amp) = (
        2.0 * std::f64::consts::PI * 50.0,
        1.2 * ii * std::f64::consts::SQRT_2,
    );
    // on to a burning arc with the contacts well apart, before the sine's own zero at 10 ms
    while !(b.state.arc.phase == ArcPhase::Arcing && b.mechanism().st.kin.gap > 2e-3) {
        assert!(t < 9e-3, "no arc with the contacts 2 mm apart by {t} s");
        b.state.current = amp * (w * t).sin();
        b.state.current_derivative = (amp * (w * (t + dt)).sin() - b.state.current) / dt;
        b.advance(t, t + dt).unwrap();
        t += dt;
    }
    b.drain_events().for_each(drop);
    let i0 = amp * (w * t).sin();
    // a step length whose end current, as the breaker computes it, keeps the sign of i0
    let h = (1..1000)
        .map(|k| dt * (1.0 + f64::from(k) * 1e-3))
        .find(|&h| {
            let x = i0 + (-i0 / h) * ((t + h) - t);
            x != 0.0 && x.signum() == i0.signum()
        })
        .expect("a step whose end current is round-off of the sign of i0");
    b.state.current = i0;
    b.state.current_derivative = -i0 / h;
    b.advance(t, t + h).unwrap();
    let out: Vec<f64> = b
        .drain_events()
        .filter_map(|e| match e {
            Event::ArcExtinguished { time, .. } => Some(time),
            _ => None,
        })
        .collect();
    println!("i0 {i0:.3} A, step {h:e} s: extinctions at {out:?}");
    assert_eq!(out, vec![t + h]);
    assert_eq!(b.state.arc.phase, ArcPhase::Open);
    assert_eq!(b.state.current, 0.0);
}
