//! The hostile-host runner for DcMotorDrive (scripts/hostile.sh): random call sequences in
//! child processes, a soak, 8 threads against serial. Usage: see `fmi_check::hostile`.

use dc_motor_drive_fmu::DriveFmu;
use fmi_check::hostile::{main_for, Profile, Worst};

/// The crank held at 22 rad/s at throttle 0.85: the 240 mAh battery runs empty within the
/// hour, so the soak crosses the cutoff. Chemical energy = losses + shaft work.
static PROFILE: Profile = Profile {
    soak_inputs: &[("crankSpeed", 22.0), ("throttle", 0.85)],
    balance: &[
        ("batteryEnergy", 1.0),
        ("batteryLoss", -1.0),
        ("copperLoss", -1.0),
        ("frictionLoss", -1.0),
        ("gearLoss", -1.0),
        ("shaftWork", -1.0),
    ],
    bounds: &[("stateOfCharge", 0.0, 1.0)],
    worst: &[
        Worst {
            label: "gearRatio = 1e300",
            reals: &[("gearRatio", 1e300)],
            ints: &[],
            bools: &[],
            inputs: &[],
            step: 1e-3,
            steps: 5,
        },
        Worst {
            label: "step 1e9 s stalled at full throttle",
            reals: &[],
            ints: &[],
            bools: &[],
            inputs: &[("throttle", 1.0)],
            step: 1e9,
            steps: 1,
        },
        Worst {
            label: "crankSpeed = 1e12, throttle 1, step 10 s",
            reals: &[],
            ints: &[],
            bools: &[],
            inputs: &[("crankSpeed", 1e12), ("throttle", 1.0)],
            step: 10.0,
            steps: 1,
        },
    ],
};

fn main() {
    std::process::exit(main_for::<DriveFmu>(&PROFILE));
}
