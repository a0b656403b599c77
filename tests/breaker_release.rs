//! The release of the breaker through its mechanism against the IEC 60947-2 conventional currents and
//! the time-current bands of the issue, directly on the Rust model (the fmpy tests repeat this through
//! the packaged FMU).

use flextrip::breaker::{Breaker, Params, TripCause};
use flextrip::mbd::model_file::ModelFile;

fn model() -> ModelFile {
    let path = std::env::var("FLEXTRIP_MODEL").unwrap_or_else(|_| {
        concat!(env!("CARGO_MANIFEST_DIR"), "/fmu/resources/mccb.toml").to_string()
    });
    ModelFile::load(&path).unwrap()
}

/// Runs a constant current `i` (A) for at most `t_max` s in `dt` steps; returns the trip time if any.
fn run_dc(b: &mut Breaker, t0: f64, i: f64, t_max: f64, dt: f64) -> Option<f64> {
    let mut t = t0;
    while t < t0 + t_max {
        b.state.current = i;
        b.advance(t, t + dt).unwrap();
        t += dt;
        if b.state.tripped {
            return Some(b.state.trip_time - t0);
        }
    }
    None
}

#[test]
fn conventional_non_tripping_and_tripping_currents() {
    let p = Params::default();
    let ir = p.ir();
    let mut b = Breaker::new(p, &model()).unwrap();
    assert_eq!(
        run_dc(&mut b, 0.0, 1.05 * ir, 7200.0, 1.0),
        None,
        "1.05 Ir must not trip in 2 h"
    );
    let t = run_dc(&mut b, 7200.0, 1.30 * ir, 7200.0, 1.0).expect("1.30 Ir must trip within 2 h");
    println!("1.30 Ir from hot: {t:.1} s");
    assert_eq!(b.state.trip_cause, TripCause::Thermal);
}

#[test]
fn trip_times_lie_in_manufacturer_like_bands() {
    for (x, lo, hi) in [(2.0, 60.0, 200.0), (3.0, 25.0, 110.0), (6.0, 5.0, 20.0)] {
        let p = Params::default();
        let ir = p.ir();
        let mut b = Breaker::new(p, &model()).unwrap();
        let t = run_dc(&mut b, 0.0, x * ir, 600.0, 0.1).expect("must trip");
        println!("{x} Ir: {t:.2} s");
        assert!(
            t > lo && t < hi,
            "{x} Ir trips after {t} s, outside [{lo}, {hi}]"
        );
    }
}

#[test]
fn trip_time_does_not_depend_on_the_step_size() {
    let times: Vec<f64> = [0.05, 1.0, 7.0]
        .iter()
        .map(|&dt| {
            let p = Params::default();
            let ir = p.ir();
            let mut b = Breaker::new(p, &model()).unwrap();
            run_dc(&mut b, 0.0, 3.0 * ir, 600.0, dt).unwrap()
        })
        .collect();
    // The sub-steps treat R(T) trapezoidally with up to 5 K per sub-step: measured 1.4e-5 relative at
    // 1 s steps and 1.6e-4 at 7 s steps against 0.05 s steps.
    for t in &times[1..] {
        assert!((t - times[0]).abs() < 3e-4 * times[0], "{times:?}");
    }
}

#[test]
fn instantaneous_release_at_1_2_ii_but_not_at_0_8_ii() {
    for (x, trips) in [(0.8, false), (1.2, true)] {
        let p = Params::default();
        let ii = p.ii();
        let mut b = Breaker::new(p, &model()).unwrap();
        let (mut t, dt) = (0.0, 1e-4);
        while t < 0.2 - 1e-12 && !b.state.tripped {
            // 50 Hz sine of rms x Ii, linear between samples through the input derivative
            let w = 2.0 * std::f64::consts::PI * 50.0;
            let amp = x * ii * std::f64::consts::SQRT_2;
            b.state.current = amp * (w * t).sin();
            b.state.current_derivative = (amp * (w * (t + dt)).sin() - b.state.current) / dt;
            b.advance(t, t + dt).unwrap();
            t += dt;
        }
        assert_eq!(b.state.tripped, trips, "{x} Ii");
        if trips {
            assert_eq!(b.state.trip_cause, TripCause::Magnetic);
            // the armature starts at sqrt(2) Ii (3.136 ms into the first half-wave); at 1.2 Ii its
            // pull is only a little above the preload, and the latch goes within the first period
            println!("1.2 Ii: released at {:.4} ms", b.state.trip_time * 1e3);
            assert!(b.state.trip_time < 0.02);
        }
    }
}

#[test]
fn hotter_ambient_trips_sooner() {
    let trip = |t_amb: f64| {
        let p = Params {
            ambient_temperature: t_amb,
            ..Params::default()
        };
        let ir = p.ir();
        let mut b = Breaker::new(p, &model()).unwrap();
        run_dc(&mut b, 0.0, 1.3 * ir, 7200.0, 1.0).unwrap()
    };
    let (t40, t50) = (trip(313.15), trip(323.15));
    println!("1.30 Ir cold: {t40:.1} s at 40 degC, {t50:.1} s at 50 degC");
    assert!(t50 < t40);
}

/// The thermal calibration places the dial with two properties of the mechanism (the bimetal's push at
/// the latch release in quasi-static creep and the tip travel from first touch to release), which the
/// breaker measures on its mechanism as the limit point of the creep path: the last held state of a
/// 2 Ir run before the release must agree with them.
#[test]
fn thermal_calibration_values_match_the_mechanism() {
    use flextrip::breaker::mechanism::Mode;
    use flextrip::physics::thermal::BIMETAL;
    let p = Params::default();
    let ir = p.ir();
    let mut b = Breaker::new(p, &model()).unwrap();
    let (mut push, mut travel) = (0.0, 0.0);
    let mut t = 0.0;
    while b.mechanism().st.mode == Mode::Static && t < 600.0 {
        // the last held state before the mechanism moves
        let bim = &b.params().bimetal;
        let f = bim.free_deflection(b.state.temperatures[BIMETAL]);
        push = b.bimetal_force();
        travel = f - push / bim.tip_stiffness() - b.calibration().tripbar_gap;
        b.state.current = 2.0 * ir;
        b.advance(t, t + 0.5).unwrap();
        t += 0.5;
    }
    let p = b.params();
    println!(
        "push at release {push:.4} N (parameter {:.4} N), tip travel {:.4} mm (parameter {:.4} mm)",
        p.latch_release_force,
        travel * 1e3,
        p.latch_release_travel * 1e3
    );
    assert!((push - p.latch_release_force).abs() < 0.05 * p.latch_release_force);
    assert!((travel - p.latch_release_travel).abs() < 0.05 * p.latch_release_travel);
}

/// The operation check of the instantaneous release (`Breaker::instantaneous_release_check`, run by
/// fmi2ExitInitializationMode): with the default magnet the latch releases in the first current loop
/// of 1.2 Ii (4.07 ms after the current zero, as scenario (b) through fmpy); without iron
/// (`magnet.mu_r` = 1, found by a parameter sweep) the calibrated preload is 0.18 N and the armature
/// does not get through the trip bar and the latch in the check's 0.2 s (IEC 60947-2). A magnet that
/// saturates at 0.3 T releases late, 67 ms after the current zero: inside the 0.2 s, so the check
/// finds it (it did not when it covered only the first cycle). The check leaves the breaker as it was.
#[test]
fn the_instantaneous_release_check_finds_a_magnet_without_iron_and_a_late_release() {
    for flexible in [true, false] {
        let p = Params {
            flexible,
            ..Params::default()
        };
        let b = Breaker::new(p.clone(), &model()).unwrap();
        let before = format!("{:?}", b.state);
        let t = b
            .instantaneous_release_check()
            .unwrap()
            .expect("the default magnet releases the latch at 1.2 Ii");
        println!(
            "flexible {flexible}: released {:.4} ms after the current zero",
            t * 1e3
        );
        assert!(t > 3.5e-3 && t < 4.5e-3, "release at {t} s");
        assert_eq!(format!("{:?}", b.state), before);
        assert!(!b.has_events());
        let mut weak = p;
        weak.magnet.mu_r = 1.0;
        let b = Breaker::new(weak, &model()).unwrap();
        assert!(b.calibration().armature_preload < 0.2);
        assert_eq!(b.instantaneous_release_check().unwrap(), None);
        let mut late = Params {
            flexible,
            ..Params::default()
        };
        late.magnet.saturation = 0.3;
        let b = Breaker::new(late, &model()).unwrap();
        let t = b
            .instantaneous_release_check()
            .unwrap()
            .expect("a late release");
        assert!(t > 0.06 && t < 0.075, "release at {t} s");
    }
}
