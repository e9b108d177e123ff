//! The hostile-host runner for DcMotorDrive (scripts/hostile.sh): random call sequences in
//! child processes, a soak, 8 threads against serial. Usage: see `fmi2_slave::hostile`.

use dc_motor_drive_fmu::DriveFmu;
use fmi2_slave::hostile::{main_for, Profile};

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
};

fn main() {
    std::process::exit(main_for::<DriveFmu>(&PROFILE));
}
