//! Criterion benches of the FlappingWing model (issue 8): the constant-speed cycle, one
//! evaluation of the state derivatives, and one 1 ms co-simulation step through the FMI
//! layer (torque-driven and prescribed speed). `cargo bench -p flapping-wing-fmu --bench model`.
//! Per-call instruction counts of the packaged binary: scripts/bench.sh.

use criterion::{criterion_group, criterion_main, Criterion};
use flapping_wing::model::cycle::{constant_speed_cycle, DEFAULT_SAMPLES};
use flapping_wing::model::{Params, Vehicle};
use flapping_wing_fmu::settings::crank_torque_start;
use flapping_wing_fmu::VehicleFmu;
use fmi_export::instance::{Instance, Quiet};
use std::hint::black_box;

/// A co-simulation instance initialised at the defaults, tolerance unset.
fn instance(prescribed: bool) -> Instance<VehicleFmu> {
    let mut i = Instance::<VehicleFmu>::new("bench", Box::new(Quiet), false);
    i.set_boolean(&[200], &[prescribed]).unwrap();
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i
}

fn benches(c: &mut Criterion) {
    let v = Vehicle::new(Params::default()).unwrap();
    c.bench_function("cycle (360 samples, 2 x 20 strips)", |b| {
        b.iter(|| constant_speed_cycle(black_box(&v), DEFAULT_SAMPLES).summary)
    });
    let torque = crank_torque_start();
    c.bench_function("one evaluation, torque-driven", |b| {
        b.iter(|| v.rates_torque_driven(black_box(0.7), black_box(21.9), torque))
    });
    c.bench_function("one evaluation, prescribed speed", |b| {
        b.iter(|| v.rates_prescribed(black_box(0.7), black_box(21.9)))
    });
    for (name, prescribed) in [("torque-driven", false), ("prescribed speed", true)] {
        let mut i = instance(prescribed);
        let mut k = 0u64;
        c.bench_function(&format!("one 1 ms doStep, {name}"), |b| {
            b.iter(|| {
                i.do_step(k as f64 * 1e-3, 1e-3).unwrap();
                k += 1;
            })
        });
    }
}

criterion_group!(model, benches);
criterion_main!(model);
