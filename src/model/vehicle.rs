//! The assembled vehicle: kinematics, inertia, springs and aerodynamics of both wings.

use super::error::{ModelError, ParamError};
use super::params::Params;

/// Load torques at the crank [N m]: what the motor must supply (paper eq. 41).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LoadTorque {
    /// (D + J_drive) t1dd + C t1d^2.
    pub inertia: f64,
    /// G(t1).
    pub gravity: f64,
    /// -Q_aero: the aerodynamic flap moments reflected to the crank.
    pub aero: f64,
    /// -Q_spring.
    pub spring: f64,
    /// Sum of the four.
    pub total: f64,
}

/// Everything the model reports at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Snapshot {
    /// Crank angle t1 [rad], not wrapped.
    pub crank_angle: f64,
    /// Crank speed [rad/s].
    pub crank_speed: f64,
    /// Crank acceleration [rad/s^2].
    pub crank_acceleration: f64,
    /// Right coupler angle t2 [rad].
    pub coupler_angle_right: f64,
    /// Right rocker angle t3 [rad].
    pub rocker_angle_right: f64,
    /// Left coupler angle t4 [rad].
    pub coupler_angle_left: f64,
    /// Left rocker angle t5 [rad].
    pub rocker_angle_left: f64,
    /// Right flap angle phi_R (tip up positive) [rad].
    pub flap_angle_right: f64,
    /// Left flap angle phi_L (tip up positive) [rad].
    pub flap_angle_left: f64,
    /// Total lift [N].
    pub lift: f64,
    /// Total thrust [N].
    pub thrust: f64,
    /// Right wing lift [N].
    pub lift_right: f64,
    /// Left wing lift [N].
    pub lift_left: f64,
    /// Right wing thrust [N].
    pub thrust_right: f64,
    /// Left wing thrust [N].
    pub thrust_left: f64,
    /// Load torque components at the crank [N m].
    pub load: LoadTorque,
    /// Power delivered at the crank, load torque times crank speed [W].
    pub crank_power: f64,
    /// Power the flapping wings deliver to the air [W].
    pub aero_power: f64,
    /// Kinetic energy of links and drive [J].
    pub kinetic_energy: f64,
    /// Gravity potential energy (zero at O) plus spring energy [J].
    pub potential_energy: f64,
}

/// The vehicle with its parameters validated and the derived constants precomputed.
#[derive(Debug, Clone)]
pub struct Vehicle {
    params: Params,
}

impl Vehicle {
    /// Validates the parameters and precomputes the derived constants.
    pub fn new(params: Params) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Crank acceleration t1dd [rad/s^2] of the torque-driven crank at (t1, t1d) under the
    /// motor torque `crank_torque` [N m], solved consistently with the aerodynamic loads.
    pub fn crank_acceleration(&self, t1: f64, t1d: f64, crank_torque: f64) -> Result<f64, ModelError> {
        let _ = (t1, t1d, crank_torque);
        todo!()
    }

    /// Everything at (t1, t1d, t1dd).
    pub fn snapshot(&self, t1: f64, t1d: f64, t1dd: f64) -> Snapshot {
        let _ = (t1, t1d, t1dd);
        todo!()
    }

    /// Everything for the torque-driven crank (solves t1dd first).
    pub fn snapshot_torque_driven(&self, t1: f64, t1d: f64, crank_torque: f64) -> Result<Snapshot, ModelError> {
        let a = self.crank_acceleration(t1, t1d, crank_torque)?;
        Ok(self.snapshot(t1, t1d, a))
    }
}
