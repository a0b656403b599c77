//! Criterion benchmarks of one communication step of the co-simulation driver (what fmi2DoStep does
//! after its argument checks), per doStep:
//! - a 1 s thermal step at 3 Ir (mechanism held in static equilibrium);
//! - a 10 us step with a 200 A 50 Hz current (mechanism held);
//! - a 10 us step during a magnetic trip at 1.2 Ii (the mechanism integrated: from the latch release
//!   through contact separation and opening), rigid and flexible.
//!
//! Setup (building the instance, running it to the start of the measured stretch) is outside the timed
//! region (`iter_custom`).

use criterion::{Criterion, criterion_group, criterion_main};
use flextrip::breaker::variables::ValueType;
use flextrip::cosim::Simulation;
use std::hint::black_box;
use std::time::{Duration, Instant};

fn ready(flexible: bool) -> Simulation {
    let mut s = Simulation::new(flextrip::cosim::load_model(None).unwrap().0).unwrap();
    s.setup_experiment(0.0, None).unwrap();
    s.enter_initialization();
    s.set_value(1100, ValueType::Boolean, if flexible { 1.0 } else { 0.0 })
        .unwrap();
    s.exit_initialization().unwrap();
    s
}

const W: f64 = 2.0 * std::f64::consts::PI * 50.0;

/// One 10 us step of a 50 Hz sine of peak `amp` (A) at time `t`.
fn sine_step(s: &mut Simulation, amp: f64, t: f64) {
    s.set_real(1, amp * (W * t).sin()).unwrap();
    s.set_input_derivative(1, 1, amp * W * (W * t).cos())
        .unwrap();
    s.do_step(t, 1e-5).unwrap();
}

/// The instance stepped at 1.2 Ii until the mechanism has left its static equilibrium, and the time.
fn at_trip(flexible: bool) -> (Simulation, f64, f64) {
    let mut s = ready(flexible);
    let amp = 1.2 * s.breaker().params().ii() * std::f64::consts::SQRT_2;
    let mut t = 0.0;
    while s.breaker().mechanism().st.mode == flextrip::breaker::mechanism::Mode::Static {
        sine_step(&mut s, amp, t);
        t += 1e-5;
    }
    (s, t, amp)
}

fn bench(c: &mut Criterion) {
    c.bench_function("doStep 1 s at 3 Ir (thermal)", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            let mut done = 0;
            while done < iters {
                let mut s = ready(true);
                let mut t = 0.0;
                while done < iters && t < 30.0 {
                    s.set_real(1, 480.0).unwrap();
                    let start = Instant::now();
                    s.do_step(t, 1.0).unwrap();
                    total += start.elapsed();
                    black_box(s.breaker().voltage());
                    t += 1.0;
                    done += 1;
                }
            }
            total
        });
    });
    c.bench_function("doStep 10 us with 200 A 50 Hz (mechanism held)", |b| {
        let mut s = ready(true);
        let mut t = 0.0;
        b.iter(|| {
            sine_step(&mut s, 200.0, t);
            t += 1e-5;
            black_box(s.breaker().voltage())
        });
    });
    for flexible in [false, true] {
        let name = format!(
            "doStep 10 us during a 1.2 Ii trip, 8 ms from the armature's start ({})",
            if flexible { "flexible" } else { "rigid" }
        );
        let (start_sim, t0, amp) = at_trip(flexible);
        c.bench_function(&name, |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                let mut done = 0;
                while done < iters {
                    let mut s = start_sim.clone();
                    let mut t = t0;
                    for _ in 0..800 {
                        if done == iters {
                            break;
                        }
                        let start = Instant::now();
                        sine_step(&mut s, amp, t);
                        total += start.elapsed();
                        t += 1e-5;
                        done += 1;
                    }
                }
                total
            });
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
