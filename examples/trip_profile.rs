//! The reproducer behind the instruction counts of `docs/mbd-benchmarks.md`: the 1.2 Ii magnetic trip
//! of the default breaker, stepped at 10 us from t = 0 until the mechanism leaves its static
//! equilibrium (the setup of `benches/dostep.rs`), then 800 doSteps of 10 us (8 ms of the opening).
//! It prints the integrator's counts over the 800 doSteps, a digest of the final state (FNV-1a over
//! `Simulation::serialize`: a change that is meant to leave the results bit-identical must leave it
//! unchanged), a digest of the final motion alone (the integrator's q, v, a, a~ and multipliers: the
//! same when a change stores something else but moves nothing) and the doSteps' wall times
//! (orientation only: the wall times of a shared machine are noisy).
//!
//! ```text
//! cargo build --release --example trip_profile
//! target/release/examples/trip_profile [flexible|rigid] [--phases] [--model-dir DIR] [--modes N] \
//!     [--rho-inf R] [--repeat N]
//! valgrind --tool=callgrind --collect-atstart=no --toggle-collect='*measured_do_steps*' \
//!     target/release/examples/trip_profile flexible
//! ```
//!
//! `--phases` adds a table per 0.1 ms of the opening (wall time, steps, rejected steps, Newton
//! iterations); `--model-dir DIR` loads `DIR/mccb.toml` instead of the packaged model file, so that a
//! setting can be varied without rebuilding; `--modes N` sets the FMI parameter `flex.modes`
//! (default 4) and `--rho-inf R` the parameter `solver.rho_inf` (default 0.8); `--repeat N` runs the
//! 800 doSteps N times more, each on a clone of the simulation taken at the release, and prints the
//! median and the minimum of the N totals: a wall time of the opening alone, without the setup, and
//! a run long enough for `perf record`. The instruction count is that of the callgrind run's
//! `measured_do_steps` (deterministic, unlike the wall times).

use flextrip::breaker::mechanism::Mode;
use flextrip::breaker::variables::ValueType;
use flextrip::cosim::Simulation;
use std::path::PathBuf;
use std::time::Instant;

const W: f64 = 2.0 * std::f64::consts::PI * 50.0;
const H: f64 = 1e-5;
const MEASURED: usize = 800;

/// One 10 us step of a 50 Hz sine of peak `amp` (A) at time `t` (s).
fn sine_step(s: &mut Simulation, amp: f64, t: f64) -> Result<(), String> {
    s.set_real(1, amp * (W * t).sin())
        .map_err(|e| e.to_string())?;
    s.set_input_derivative(1, 1, amp * W * (W * t).cos())
        .map_err(|e| e.to_string())?;
    s.do_step(t, H)
        .map_err(|e| format!("doStep at {t:.5} s: {e}"))
}

/// One measured doStep: its wall time (s) and the steps, rejected steps and Newton iterations it took.
struct Row {
    wall: f64,
    counts: [u64; 3],
}

#[inline(never)]
fn measured_do_steps(s: &mut Simulation, amp: f64, t0: f64) -> Result<Vec<Row>, String> {
    let mut rows = Vec::with_capacity(MEASURED);
    // time advanced by repeated addition, as in the setup and in benches/dostep.rs (t0 + k h differs
    // in the last bits, and so do the counts)
    let mut t = t0;
    for _ in 0..MEASURED {
        let before = s.breaker().mechanism().stats();
        let start = Instant::now();
        sine_step(s, amp, t)?;
        let wall = start.elapsed().as_secs_f64();
        let after = s.breaker().mechanism().stats();
        let counts = [0, 1, 2].map(|i| after[i] - before[i]);
        rows.push(Row { wall, counts });
        t += H;
    }
    Ok(rows)
}

fn run() -> Result<(), String> {
    let mut flexible = true;
    let mut phases = false;
    let mut model_dir: Option<PathBuf> = None;
    let mut modes: Option<f64> = None;
    let mut rho_inf: Option<f64> = None;
    let mut repeat = 0usize;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "flexible" => flexible = true,
            "rigid" => flexible = false,
            "--phases" => phases = true,
            "--model-dir" => {
                model_dir = Some(args.next().ok_or("--model-dir needs a directory")?.into());
            }
            "--modes" => {
                let n = args.next().ok_or("--modes needs a count")?;
                modes = Some(
                    n.parse()
                        .map_err(|_| format!("--modes {n:?}: not a number"))?,
                );
            }
            "--rho-inf" => {
                let r = args.next().ok_or("--rho-inf needs a value")?;
                rho_inf = Some(
                    r.parse()
                        .map_err(|_| format!("--rho-inf {r:?}: not a number"))?,
                );
            }
            "--repeat" => {
                let n = args.next().ok_or("--repeat needs a count")?;
                repeat = n
                    .parse()
                    .map_err(|_| format!("--repeat {n:?}: not a count"))?;
            }
            other => {
                return Err(format!(
                    "unknown argument {other:?}; usage: trip_profile [flexible|rigid] [--phases] \
                     [--model-dir DIR] [--modes N] [--rho-inf R] [--repeat N]"
                ));
            }
        }
    }
    let (model, _) =
        flextrip::cosim::load_model(model_dir.as_deref()).map_err(|e| e.to_string())?;
    let mut s = Simulation::new(model).map_err(|e| e.to_string())?;
    s.setup_experiment(0.0, None).map_err(|e| e.to_string())?;
    s.enter_initialization();
    s.set_value(1100, ValueType::Boolean, if flexible { 1.0 } else { 0.0 })
        .map_err(|e| e.to_string())?;
    if let Some(n) = modes {
        s.set_value(1101, ValueType::Integer, n)
            .map_err(|e| e.to_string())?;
    }
    if let Some(r) = rho_inf {
        // the parameter's own range check applies ([0, 1])
        s.set_value(1103, ValueType::Real, r)
            .map_err(|e| e.to_string())?;
    }
    s.exit_initialization().map_err(|e| e.to_string())?;
    let amp = 1.2 * s.breaker().params().ii() * std::f64::consts::SQRT_2;
    let mut t = 0.0;
    while s.breaker().mechanism().st.mode == Mode::Static {
        sine_step(&mut s, amp, t)?;
        t += H;
        if t > 0.1 {
            return Err("the mechanism did not leave its static equilibrium within 100 ms".into());
        }
    }
    let base = s
        .breaker()
        .mechanism_state()
        .integrator
        .ok_or("no integrator state after the release")?
        .stats;
    let at_release = (repeat > 0).then(|| s.clone());
    let rows = measured_do_steps(&mut s, amp, t)?;
    let end = s
        .breaker()
        .mechanism_state()
        .integrator
        .ok_or("no integrator state at the end")?
        .stats;
    println!(
        "{} 1.2 Ii trip, {MEASURED} doSteps of 10 us from the release at {:.2} ms:",
        if flexible { "flexible" } else { "rigid" },
        t * 1e3
    );
    println!(
        "  steps {}, rejected {}, Newton iterations {}, Newton matrix builds {} ({} refactorized \
         in the kept order, {} rescaled for a new step size), events {} ({} smooth)",
        end.steps - base.steps,
        end.rejected_steps - base.rejected_steps,
        end.newton_iterations - base.newton_iterations,
        end.jacobian_evaluations - base.jacobian_evaluations,
        end.refactorizations - base.refactorizations,
        end.rescaled_builds - base.rescaled_builds,
        end.events - base.events,
        end.smooth_events - base.smooth_events
    );
    // FNV-1a over the serialized state after the 800 doSteps (the FMU state's bytes): equal digests
    // mean a change left every bit of the trip as it was
    let digest = s
        .serialize()
        .iter()
        .fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| {
            (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
        });
    println!("  digest of the final state {digest:016x}");
    // and over the integrator's q, v, a, a~ and multipliers alone: the same when a change leaves the
    // trajectory as it was but stores something else (the factorization's layout, a counter)
    let ms = s.breaker().mechanism_state();
    let motion = ms.integrator.as_ref().map_or(0, |st| {
        [&st.q, &st.v, &st.a, &st.a_aux, &st.lambda]
            .iter()
            .flat_map(|x| x.iter())
            .flat_map(|x| x.to_bits().to_le_bytes())
            .fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
                (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
            })
    });
    println!("  digest of the final motion {motion:016x}");
    let mut walls: Vec<f64> = rows.iter().map(|r| r.wall).collect();
    walls.sort_by(f64::total_cmp);
    let mean = walls.iter().sum::<f64>() / walls.len() as f64;
    println!(
        "  wall per doStep (noisy): mean {:.1} us, median {:.1} us, worst {:.1} us",
        mean * 1e6,
        walls[walls.len() / 2] * 1e6,
        walls[walls.len() - 1] * 1e6
    );
    if let Some(start) = at_release {
        let mut totals = Vec::with_capacity(repeat);
        for _ in 0..repeat {
            let mut c = start.clone();
            let again = measured_do_steps(&mut c, amp, t)?;
            // a clone continues bit-identically (scenario (e)), so every repeat takes the same steps
            if again.iter().zip(&rows).any(|(a, b)| a.counts != b.counts) {
                return Err("a repeat on a clone took other steps than the first run".into());
            }
            totals.push(again.iter().map(|r| r.wall).sum::<f64>());
        }
        totals.sort_by(f64::total_cmp);
        println!(
            "  {repeat} repeats of the {MEASURED} doSteps (noisy): median {:.2} ms, minimum {:.2} ms \
             ({:.1} / {:.1} us per doStep)",
            totals[totals.len() / 2] * 1e3,
            totals[0] * 1e3,
            totals[totals.len() / 2] * 1e6 / MEASURED as f64,
            totals[0] * 1e6 / MEASURED as f64
        );
    }
    if phases {
        println!("  from release, ms | wall, us | steps | rejected | Newton iterations");
        for (k, chunk) in rows.chunks(10).enumerate() {
            let wall: f64 = chunk.iter().map(|r| r.wall).sum();
            let sum = |i: usize| chunk.iter().map(|r| r.counts[i]).sum::<u64>();
            println!(
                "  {:5.1} | {:8.0} | {:5} | {:8} | {:5}",
                k as f64 * 0.1,
                wall * 1e6,
                sum(0),
                sum(1),
                sum(2)
            );
        }
    }
    Ok(())
}

fn main() {
    if let Err(e) = run() {
        eprintln!("trip_profile: {e}");
        std::process::exit(1);
    }
}
