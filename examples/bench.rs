//! Benchmarks of the model (run with `cargo run --release --example bench`).
//!
//! Prints the time of one constant-speed cycle (360 samples, 20 strips per wing), of one
//! torque-driven right-hand side, and of a 10 s torque-driven run, each the best of several
//! repetitions, with ratios to the real time they simulate.
use flapping_wing::model::cycle::{constant_speed_cycle, DEFAULT_SAMPLES};
use flapping_wing::model::{Params, Vehicle};
use flapping_wing::solver::{integrate, Options};
use std::f64::consts::PI;
use std::hint::black_box;
use std::time::{Duration, Instant};

fn best<T>(reps: usize, mut f: impl FnMut() -> T) -> Duration {
    (0..reps)
        .map(|_| {
            let t = Instant::now();
            black_box(f());
            t.elapsed()
        })
        .min()
        .unwrap_or_default()
}

fn main() {
    let v = Vehicle::new(Params::default()).expect("defaults are valid");
    let cycle = best(50, || constant_speed_cycle(&v, DEFAULT_SAMPLES));
    let period = 1.0 / v.params().drive.frequency;
    println!(
        "constant-speed cycle, 360 samples x 2 wings x 20 strips: {:.3} ms ({:.0}x faster than the {:.3} s it describes)",
        cycle.as_secs_f64() * 1e3,
        period / cycle.as_secs_f64(),
        period
    );
    let n = 2000;
    let rhs = best(5, || {
        (0..n)
            .map(|k| {
                v.crank_acceleration(2.0 * PI * k as f64 / n as f64, 22.0, 0.065)
                    .unwrap_or(0.0)
            })
            .sum::<f64>()
    });
    println!(
        "torque-driven right-hand side: {:.2} us per call",
        rhs.as_secs_f64() * 1e6 / n as f64
    );
    let opts = Options {
        rtol: 1e-6,
        atol: 1e-8,
        ..Options::default()
    };
    let mut steps = (0, 0, 0);
    let run = best(3, || {
        let f = |_t: f64, y: &[f64; 2]| v.crank_acceleration(y[0], y[1], 0.065).map(|a| [y[1], a]);
        let (mut y, mut h) = ([0.0, 22.0], 0.0);
        steps = (0, 0, 0);
        for k in 0..10_000 {
            let out = integrate(f, k as f64 * 1e-3, y, (k + 1) as f64 * 1e-3, h, &opts)
                .expect("integrates");
            (y, h) = (out.y, out.h_next);
            steps = (
                steps.0 + out.accepted,
                steps.1 + out.rejected,
                steps.2 + out.evaluations,
            );
        }
        y
    });
    println!(
        "torque-driven 10 s in 1 ms communication steps (rtol 1e-6): {:.3} s, {:.1}x real time; {} accepted, {} rejected steps, {} evaluations",
        run.as_secs_f64(),
        10.0 / run.as_secs_f64(),
        steps.0,
        steps.1,
        steps.2
    );
}
