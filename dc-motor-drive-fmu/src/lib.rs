//! The DcMotorDrive FMU: the binding of the drive physics of [`dc_motor_drive`] to the
//! generic FMI layer of `fmi-export`. No motor equations and no FMI machinery here.
//!
//! - [`variables`]: THE variable table (value references, names, units, start values).
//! - [`DriveFmu`]: the [`Model`] implementation (continuous states, derivatives, outputs).
//!
//! The `extern "C"` functions are emitted by [`fmi_export::export_fmi2!`] in the cdylib-only
//! crate `dc-motor-drive-cdylib` (`dc-motor-drive-cdylib/`): this rlib exports no symbol.
//!
//! The parameters are [`DriveParams`] (the OCV table stays at its sourced default). Inputs:
//! `crankSpeed` [rad/s] and `throttle` [1] (clamped to [0, 1] by the physics). Continuous
//! states: `stateOfCharge` [1] and six energy integrals [J]: `batteryEnergy` (chemical power
//! V_oc i_b), `batteryLoss`, `copperLoss`, `frictionLoss`, `gearLoss` and `shaftWork` (crank
//! torque x crank speed). Their derivatives are [`soc_rate`] and the power terms of
//! [`dc_motor_drive::Operating`], so batteryEnergy = batteryLoss + copperLoss + frictionLoss
//! + gearLoss + shaftWork holds to rounding: every stage of the integrator sees the identity.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod variables;

pub use fmi_export::types;

use dc_motor_drive::{operating_point, soc_rate, DriveParams, Operating};
use fmi_export::variables::{Bounds, Unit, Variable};
use fmi_export::Model;

/// The continuous states: state of charge [1], then the energies [J] battery (chemical),
/// battery loss, copper loss, friction loss, gear loss and shaft work.
pub type DriveStates = [f64; 7];

/// What the outputs are read from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveOutputs {
    /// The drive's operating point at the current state of charge and inputs.
    pub op: Operating,
    /// The continuous states (stateOfCharge and the energy integrals).
    pub x: DriveStates,
    /// Derivatives of the continuous states.
    pub derivatives: DriveStates,
    /// Rotor inertia reflected to the crank, N^2 J_rotor [kg m^2].
    pub reflected_inertia: f64,
}

/// The drive as the FMI layer sees it: validated parameters.
pub struct DriveFmu {
    params: DriveParams,
}

impl DriveFmu {
    /// The operating point and the state derivatives at `x` under the inputs
    /// `u = [crankSpeed, throttle]`.
    fn evaluate(&self, x: &DriveStates, u: &[f64]) -> (Operating, DriveStates) {
        let op = operating_point(&self.params, x[0], u[1], u[0]);
        let dx = [
            soc_rate(&self.params, &op),
            op.chemical_power,
            op.battery_loss,
            op.copper_loss,
            op.friction_loss,
            op.gear_loss,
            op.shaft_power,
        ];
        (op, dx)
    }
}

impl Model for DriveFmu {
    type Settings = DriveParams;
    type States = DriveStates;
    type Outputs = DriveOutputs;

    const MODEL_IDENTIFIER: &'static str = "DcMotorDrive";
    const DESCRIPTION: &'static str = "Battery-fed coreless DC motor with gearbox driving the flapping-wing crank (FAULHABER 1524 T 003 SR, 45:1 at 70 %, 1S 240 mAh LiPo; average-value PWM, inductance neglected); OCV table fixed at its sourced default";
    const VERSION: &'static str = env!("CARGO_PKG_VERSION");
    const GENERATION_TOOL: &'static str = concat!("dc-motor-drive-fmu ", env!("CARGO_PKG_VERSION"));
    const DEFAULT_EXPERIMENT: (f64, f64, f64) = (0.0, 5.0, 1e-3);

    fn variables() -> &'static [Variable<DriveParams, DriveOutputs>] {
        variables::VARIABLES
    }

    fn units() -> &'static [Unit] {
        variables::UNITS
    }

    /// From the validators' table ([`dc_motor_drive::bounds_of`]); the input `throttle`
    /// publishes the duty cycle's [`dc_motor_drive::THROTTLE_RANGE`], which the model clamps
    /// to (a value beyond it is accepted and saturates: docs/coupling.md).
    fn bounds(v: &Variable<DriveParams, DriveOutputs>) -> Bounds {
        if v.vr == variables::VR_THROTTLE {
            let (min, max) = dc_motor_drive::THROTTLE_RANGE;
            return Bounds {
                min: Some(min),
                max: Some(max),
            };
        }
        v.field
            .and_then(dc_motor_drive::bounds_of)
            .map_or(Bounds::NONE, |(min, max)| Bounds { min, max })
    }

    fn guid_text() -> String {
        variables::table().canonical_text("DcMotorDrive FMI 2.0 model exchange and co-simulation")
    }

    fn build(settings: &DriveParams) -> Result<Self, String> {
        settings.validate().map_err(|e| variables::explain(&e))?;
        Ok(Self {
            params: settings.clone(),
        })
    }

    fn initial_states(s: &DriveParams) -> DriveStates {
        [s.battery.initial_soc, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    }

    fn derivatives(&self, _t: f64, x: &DriveStates, u: &[f64]) -> Result<DriveStates, String> {
        Ok(self.evaluate(x, u).1)
    }

    fn outputs(&self, _t: f64, x: &DriveStates, u: &[f64]) -> Result<DriveOutputs, String> {
        let (op, derivatives) = self.evaluate(x, u);
        Ok(DriveOutputs {
            op,
            x: *x,
            derivatives,
            reflected_inertia: self.params.reflected_inertia(),
        })
    }

    fn describe(&self, x: &DriveStates) -> String {
        format!(
            "state of charge {}, open-circuit voltage {} V",
            x[0],
            self.params.open_circuit_voltage(x[0])
        )
    }
}
