//! The coupling itself, the one place it is written down: the two components, the
//! output-to-input connections, the default experiment and the start values of the spin-up
//! from rest.

/// A component of the system: its instance name and the FMU it instantiates.
#[derive(Debug, Clone, Copy)]
pub struct Component {
    /// Instance name (the SSD's `Component/@name`).
    pub name: &'static str,
    /// The FMU's model identifier: `resources/<ID>.fmu`.
    pub model_identifier: &'static str,
}

/// One end of a connection: component name and variable name.
#[derive(Debug, Clone, Copy)]
pub struct End {
    /// Component name.
    pub element: &'static str,
    /// Variable (connector) name.
    pub connector: &'static str,
}

/// An output-to-input connection.
#[derive(Debug, Clone, Copy)]
pub struct Connection {
    /// The output.
    pub from: End,
    /// The input it feeds.
    pub to: End,
}

/// A start value of the spin-up from rest.
#[derive(Debug, Clone, Copy)]
pub struct Start {
    /// Component name.
    pub element: &'static str,
    /// Parameter or input name.
    pub name: &'static str,
    /// Value, in the variable's unit.
    pub value: f64,
}

/// The system's name (the package is `<NAME>.ssp`).
pub const SYSTEM: &str = "FlappingVehicle";

/// The vehicle and its drive.
pub const COMPONENTS: [Component; 2] = [
    Component {
        name: "vehicle",
        model_identifier: "FlappingWing",
    },
    Component {
        name: "motor",
        model_identifier: "DcMotorDrive",
    },
];

/// The drive's torque drives the crank; the crank's speed loads the drive.
pub const CONNECTIONS: [Connection; 2] = [
    Connection {
        from: End {
            element: "motor",
            connector: "crankTorque",
        },
        to: End {
            element: "vehicle",
            connector: "crankTorque",
        },
    },
    Connection {
        from: End {
            element: "vehicle",
            connector: "crankSpeed",
        },
        to: End {
            element: "motor",
            connector: "crankSpeed",
        },
    },
];

/// Default experiment: start [s], stop [s], communication step [s] (fixed-step Jacobi).
pub const EXPERIMENT: (f64, f64, f64) = (0.0, 5.0, 1e-3);

/// Relative tolerance a host passes to the FMUs (`fmi2SetupExperiment`), written to the
/// SSD's OMSimulator annotation: the FMUs' own default, ode-solver's `rtol` (1e-8). Set, it
/// also sets the FMUs' absolute tolerance to 1e-2 of it (1e-10, their default too).
pub fn tolerance() -> f64 {
    ode_solver::Options::default().rtol
}

/// Throttle of the delivered run: 22 rad/s (3.5 Hz) at the constant-speed mean load on a
/// fresh battery (`flapping-design drive` uses the same).
pub const THROTTLE: f64 = 0.843;

/// The vehicle's `driveInertia` [kg m^2]: the drive's rotor inertia reflected to the crank,
/// computed by the same function the DcMotorDrive FMU evaluates for its `reflectedInertia`
/// output (the drive crate's defaults, which are the FMU's parameter start values).
pub fn drive_inertia() -> f64 {
    dc_motor_drive::DriveParams::default().reflected_inertia()
}

/// The start values of the spin-up from rest.
pub fn starts() -> Vec<Start> {
    vec![
        Start {
            element: "vehicle",
            name: "crankSpeedStart",
            value: 0.0,
        },
        Start {
            element: "vehicle",
            name: "driveInertia",
            value: drive_inertia(),
        },
        Start {
            element: "motor",
            name: "throttle",
            value: THROTTLE,
        },
    ]
}
