//! Multibody engine benchmarks (issue 4): wall time to integrate Andrews' squeezing mechanism over
//! 3 ms (report per simulated second = time / 0.003), with the Newton matrix reused versus refreshed
//! in every iteration, the cost of one 10 us communication step of the driven slider-crank, and the
//! flexible slider-crank (tests/models/flexible_slider_crank.toml: 4 elements, 4 fixed-interface
//! modes, rtol 1e-6) over its first crank revolution, 2 pi / 150 s (report per simulated second =
//! time / 0.0418879).
//!
//! Issue 5 (DESIGN 6): the communication-step cases restore the state saved at t = 1 ms in every
//! sample and time ten 10 us steps (report time / 10), so that every sample times the same motion;
//! added: the flexible slider-crank and `tests/models/bench_mechanism.toml` (13 bodies, 3 flexible,
//! n_q = 47, n_c = 38) with their model settings, and one simulated second of the quasi-static latch
//! creep of `tests/models/quasistatic_latch.toml` (t = 50 .. 51 s, from a saved state).

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use flextrip::mbd::model_file::ModelFile;
use flextrip::mbd::{Integrator, JacobianStrategy, Settings, State, Stop, System};
use std::hint::black_box;
use std::time::Duration;

fn load(name: &str) -> ModelFile {
    ModelFile::load(&format!(
        "{}/tests/models/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn setup(model: &ModelFile, settings: Settings) -> (System, Integrator) {
    let mut sys = model.build().unwrap();
    let integ = Integrator::new(&mut sys, settings).unwrap();
    (sys, integ)
}

fn run_to(sys: &mut System, integ: &mut Integrator, t: f64) {
    while let Stop::Event { .. } = integ.advance_to(sys, t).unwrap() {}
}

fn andrews(c: &mut Criterion) {
    let model = load("andrews");
    // loose: rtol 1e-6; tight: the settings of tests/models/andrews.toml (rtol 1e-9, the accuracy of
    // tests/mbd_andrews.rs)
    let loose = Settings {
        rtol: 1e-6,
        atol_q: 1e-8,
        atol_v: 1e-5,
        ..model.settings.clone()
    };
    let tight = model.settings.clone();
    for (label, base, jac) in [
        (
            "andrews_3ms_rtol1e-6_reuse",
            &loose,
            JacobianStrategy::Reuse,
        ),
        (
            "andrews_3ms_rtol1e-6_refresh",
            &loose,
            JacobianStrategy::RefreshEveryIteration,
        ),
        (
            "andrews_3ms_rtol1e-9_reuse",
            &tight,
            JacobianStrategy::Reuse,
        ),
        (
            "andrews_3ms_rtol1e-9_refresh",
            &tight,
            JacobianStrategy::RefreshEveryIteration,
        ),
    ] {
        let settings = Settings {
            jacobian: jac,
            ..base.clone()
        };
        c.bench_function(label, |b| {
            b.iter_batched(
                || setup(&model, settings.clone()),
                |(mut sys, mut integ)| {
                    run_to(&mut sys, &mut integ, 0.003);
                    black_box(integ.state().q[2])
                },
                BatchSize::SmallInput,
            )
        });
    }
}

/// Ten 10 us communication steps from the state saved at `t0` (s); every sample restores the same
/// state, so all samples time the same 100 us of motion (report time / 10 per communication step).
fn ten_steps_of_10us(
    c: &mut Criterion,
    label: &str,
    model: &ModelFile,
    settings: Settings,
    t0: f64,
) {
    let (mut sys, mut integ) = setup(model, settings);
    run_to(&mut sys, &mut integ, t0);
    let saved: State = integ.state().clone();
    c.bench_function(label, |b| {
        b.iter_batched(
            || saved.clone(),
            |s| {
                integ.set_state(s).unwrap();
                for k in 1..=10 {
                    run_to(&mut sys, &mut integ, t0 + 1e-5 * f64::from(k));
                }
                black_box(integ.state().q[0])
            },
            BatchSize::SmallInput,
        )
    });
}

fn communication_step(c: &mut Criterion) {
    for name in ["slider_crank", "andrews"] {
        let model = load(name);
        let settings = Settings {
            rtol: 1e-6,
            atol_q: 1e-8,
            atol_v: 1e-5,
            h_max: 1e-3,
            ..model.settings.clone()
        };
        ten_steps_of_10us(
            c,
            &format!("{name}_10_steps_of_10us"),
            &model,
            settings,
            1e-3,
        );
    }
    // issue 5: flexible, with the model settings
    for name in ["flexible_slider_crank", "bench_mechanism"] {
        let model = load(name);
        let settings = model.settings.clone();
        ten_steps_of_10us(
            c,
            &format!("{name}_10_steps_of_10us"),
            &model,
            settings,
            1e-3,
        );
    }
}

fn creep(c: &mut Criterion) {
    let model = load("quasistatic_latch");
    let (mut sys, mut integ) = setup(&model, model.settings.clone());
    run_to(&mut sys, &mut integ, 50.0);
    let saved: State = integ.state().clone();
    c.bench_function("quasistatic_latch_creep_1s", |b| {
        b.iter_batched(
            || saved.clone(),
            |s| {
                integ.set_state(s).unwrap();
                run_to(&mut sys, &mut integ, 51.0);
                black_box(integ.state().q[3])
            },
            BatchSize::SmallInput,
        )
    });
}

fn flexible(c: &mut Criterion) {
    let model = load("flexible_slider_crank");
    let t_rev = 2.0 * std::f64::consts::PI / 150.0;
    c.bench_function("flexible_slider_crank_1rev", |b| {
        b.iter_batched(
            || setup(&model, model.settings.clone()),
            |(mut sys, mut integ)| {
                run_to(&mut sys, &mut integ, t_rev);
                black_box(integ.state().q[6])
            },
            BatchSize::SmallInput,
        )
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(3)).sample_size(10);
    targets = andrews, communication_step, flexible, creep
}
criterion_main!(benches);
