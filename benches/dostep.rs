//! Criterion benchmarks of one communication step of the co-simulation driver (what fmi2DoStep does
//! after its argument checks): a 1 s thermal step at 3 Ir and a 10 us step with a 50 Hz current.

use criterion::{Criterion, criterion_group, criterion_main};
use flextrip::cosim::Simulation;
use std::hint::black_box;

fn ready() -> Simulation {
    let mut s = Simulation::new(flextrip::cosim::load_model(None).unwrap().0).unwrap();
    s.setup_experiment(0.0, None).unwrap();
    s.enter_initialization();
    s.exit_initialization().unwrap();
    s
}

fn bench(c: &mut Criterion) {
    c.bench_function("doStep 1 s at 3 Ir (thermal)", |b| {
        let mut s = ready();
        let mut t = 0.0;
        b.iter(|| {
            s.set_real(1, 480.0).unwrap();
            s.do_step(t, 1.0).unwrap();
            t += 1.0;
            if s.breaker().state.tripped || t > 30.0 {
                s = ready();
                t = 0.0;
            }
            black_box(s.breaker().voltage())
        });
    });
    c.bench_function("doStep 10 us with 50 Hz current", |b| {
        let mut s = ready();
        let mut t = 0.0;
        let w = 2.0 * std::f64::consts::PI * 50.0;
        b.iter(|| {
            s.set_real(1, 200.0 * (w * t).sin()).unwrap();
            s.set_input_derivative(1, 1, 200.0 * w * (w * t).cos())
                .unwrap();
            s.do_step(t, 1e-5).unwrap();
            t += 1e-5;
            black_box(s.breaker().voltage())
        });
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
