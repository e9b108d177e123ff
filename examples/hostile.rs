//! The hostile-host runner for FlappingWing (scripts/hostile.sh): random call sequences in
//! child processes, a soak, 8 threads against serial. Usage: see `fmi2_slave::hostile`.

use flapping_wing::fmi2::VehicleFmu;
use fmi2_slave::hostile::{main_for, Profile};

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
};

fn main() {
    std::process::exit(main_for::<VehicleFmu>(&PROFILE));
}
