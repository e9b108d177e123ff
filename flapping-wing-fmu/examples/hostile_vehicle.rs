//! The hostile-host runner for FlappingWing (scripts/hostile.sh): random call sequences in
//! child processes, a soak, 8 threads against serial. Usage: see `fmi_check::hostile`.

use flapping_wing_fmu::VehicleFmu;
use fmi_check::hostile::{main_for, Profile, Worst};

/// Default inputs (the start crankTorque); work at the crank = air work + kinetic and
/// potential energy gained.
static PROFILE: Profile = Profile {
    soak_inputs: &[],
    balance: &[
        ("crankWork", 1.0),
        ("aeroWork", -1.0),
        ("kineticEnergy", -1.0),
        ("potentialEnergy", -1.0),
    ],
    bounds: &[],
    worst: &[
        w("defaults, step 0.5 s (no discard expected)", &[], &[], &[], 0.5, 4),
        w("strips = 1e9", &[], &[("strips", 1_000_000_000)], &[], 1e-3, 5),
        w("strips = 2^31-1", &[], &[("strips", i32::MAX)], &[], 1e-3, 5),
        w("strips = 1e6", &[], &[("strips", 1_000_000)], &[], 1e-3, 5),
        w("strips = 1000 (the maximum)", &[], &[("strips", 1000)], &[], 1e-3, 5),
        w("strips = 1000, crankTorque = 1e12, step 10 s", &[], &[("strips", 1000)], &[("crankTorque", 1e12)], 10.0, 1),
        w("suctionEfficiency = 1e300", &[("suctionEfficiency", 1e300)], &[], &[], 1e-3, 10),
        w("frictionCoefficient = 1e300", &[("frictionCoefficient", 1e300)], &[], &[], 1e-3, 10),
        w("step 1e9 s", &[], &[], &[], 1e9, 1),
        w("crankTorque = 1e12, step 10 s", &[], &[], &[("crankTorque", 1e12)], 10.0, 1),
        w("crankTorque = -1e12, step 1 s", &[], &[], &[("crankTorque", -1e12)], 1.0, 1),
        w("suctionEfficiency = 1, crossFlowDrag = 5, airDensity = 10, flightSpeed = 100, step 1 s", &[("suctionEfficiency", 1.0), ("crossFlowDrag", 5.0), ("airDensity", 10.0), ("flightSpeed", 100.0)], &[], &[], 1.0, 1),
        // Prescribed speed: the first steps build the revolution table within the budget.
        p("prescribed speed, step 1e9 s", &[], &[], 1e9, 3),
        p("prescribed speed, strips = 1000, step 10 s (the table in budgeted parts)", &[], &[("strips", 1000)], 10.0, 8),
        p("prescribed speed, flappingFrequency = 1000 Hz, strips = 1000, step 1 s", &[("flappingFrequency", 1000.0)], &[("strips", 1000)], 1.0, 8),
    ],
};

const fn w(
    label: &'static str,
    reals: &'static [(&'static str, f64)],
    ints: &'static [(&'static str, i32)],
    inputs: &'static [(&'static str, f64)],
    step: f64,
    steps: u32,
) -> Worst {
    Worst {
        label,
        reals,
        ints,
        bools: &[],
        inputs,
        step,
        steps,
    }
}

/// A case at prescribed speed.
const fn p(
    label: &'static str,
    reals: &'static [(&'static str, f64)],
    ints: &'static [(&'static str, i32)],
    step: f64,
    steps: u32,
) -> Worst {
    Worst {
        bools: &[("prescribedSpeed", true)],
        ..w(label, reals, ints, &[], step, steps)
    }
}

fn main() {
    std::process::exit(main_for::<VehicleFmu>(&PROFILE));
}
