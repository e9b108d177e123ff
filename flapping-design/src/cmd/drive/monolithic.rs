//! The monolithic coupled reference: one ODE for crank, state of charge and every energy
//! integral, from rest, and the rows of `drive.csv`.

use std::f64::consts::PI;

use anyhow::{anyhow, Result};
use dc_motor_drive::{operating_point, soc_rate, DriveParams, Operating};
use flapping_wing::model::{Snapshot, Vehicle};
use flapping_wing::solver::Options as SolverOptions;
use serde::Serialize;

use crate::grid::{integrate_on_grid, GridStats};

/// One row of `drive.csv` (the serde names are the column names).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Row {
    /// Time [s].
    pub time_s: f64,
    /// Crank angle, continuous [rad].
    pub crank_angle_rad: f64,
    /// Crank speed [rad/s].
    pub crank_speed_rad_s: f64,
    /// Crank speed / 2 pi [Hz].
    #[serde(rename = "crank_frequency_Hz")]
    pub crank_frequency_hz: f64,
    /// Motor torque at the crank [N m].
    #[serde(rename = "crank_torque_Nm")]
    pub crank_torque_nm: f64,
    /// Lift [N].
    #[serde(rename = "lift_N")]
    pub lift_n: f64,
    /// Thrust [N].
    #[serde(rename = "thrust_N")]
    pub thrust_n: f64,
    /// Aerodynamic power [W].
    #[serde(rename = "aero_power_W")]
    pub aero_power_w: f64,
    /// Kinetic energy [J].
    #[serde(rename = "kinetic_energy_J")]
    pub kinetic_energy_j: f64,
    /// Potential energy [J].
    #[serde(rename = "potential_energy_J")]
    pub potential_energy_j: f64,
    /// State of charge [-].
    pub state_of_charge: f64,
    /// Battery terminal voltage [V].
    #[serde(rename = "battery_voltage_V")]
    pub battery_voltage_v: f64,
    /// Open-circuit voltage [V].
    #[serde(rename = "open_circuit_voltage_V")]
    pub open_circuit_voltage_v: f64,
    /// Battery current [A].
    #[serde(rename = "battery_current_A")]
    pub battery_current_a: f64,
    /// Motor current [A].
    #[serde(rename = "motor_current_A")]
    pub motor_current_a: f64,
    /// Motor speed [rad/s].
    pub motor_speed_rad_s: f64,
    /// Battery energy, int V_oc i_b dt [J].
    #[serde(rename = "battery_energy_J")]
    pub battery_energy_j: f64,
    /// Battery (internal resistance) loss [J].
    #[serde(rename = "battery_loss_J")]
    pub battery_loss_j: f64,
    /// Copper loss [J].
    #[serde(rename = "copper_loss_J")]
    pub copper_loss_j: f64,
    /// Motor friction loss [J].
    #[serde(rename = "friction_loss_J")]
    pub friction_loss_j: f64,
    /// Gear loss [J].
    #[serde(rename = "gear_loss_J")]
    pub gear_loss_j: f64,
    /// Work at the crank shaft [J].
    #[serde(rename = "shaft_work_J")]
    pub shaft_work_j: f64,
    /// Aerodynamic work [J].
    #[serde(rename = "aero_work_J")]
    pub aero_work_j: f64,
    /// Lift impulse [N s].
    #[serde(rename = "lift_impulse_Ns")]
    pub lift_impulse_ns: f64,
    /// Thrust impulse [N s].
    #[serde(rename = "thrust_impulse_Ns")]
    pub thrust_impulse_ns: f64,
    /// Battery energy minus aero work, losses and stored change [J].
    #[serde(rename = "energy_residual_J")]
    pub energy_residual_j: f64,
    /// Shaft work minus aero work and stored change [J].
    #[serde(rename = "shaft_residual_J")]
    pub shaft_residual_j: f64,
}

impl Row {
    /// Kinetic plus potential energy [J].
    pub fn stored_energy(&self) -> f64 {
        self.kinetic_energy_j + self.potential_energy_j
    }

    /// Motor, gear and battery losses [J].
    pub fn losses(&self) -> f64 {
        self.battery_loss_j + self.copper_loss_j + self.friction_loss_j + self.gear_loss_j
    }
}

/// State of the monolithic ODE: crank angle and speed, state of charge, then the integrals
/// battery energy (V_oc i_b), battery, copper, friction and gear losses, shaft work, aero
/// work, lift and thrust impulses.
const N_STATE: usize = 12;

fn rhs(
    v: &Vehicle,
    motor: &DriveParams,
    throttle: f64,
    y: &[f64; N_STATE],
) -> Result<([f64; N_STATE], Operating, Snapshot), String> {
    let op = operating_point(motor, y[2], throttle, y[1]);
    let s = v
        .snapshot_torque_driven(y[0], y[1], op.crank_torque)
        .map_err(|e| e.to_string())?;
    Ok((
        [
            y[1],
            s.crank_acceleration,
            soc_rate(motor, &op),
            op.chemical_power,
            op.battery_loss,
            op.copper_loss,
            op.friction_loss,
            op.gear_loss,
            op.shaft_power,
            s.aero_power,
            s.lift,
            s.thrust,
        ],
        op,
        s,
    ))
}

/// Integrates the coupled vehicle `v` (drive inertia already the motor's reflected inertia)
/// from rest at state of charge `soc0` over `steps` intervals of `dt` ending at `t_end`;
/// returns the rows at t = 0 and every grid point, and the integrator's counts.
pub fn run_from_rest(
    v: &Vehicle,
    motor: &DriveParams,
    throttle: f64,
    soc0: f64,
    (dt, steps, t_end): (f64, usize, f64),
    sopts: &SolverOptions,
) -> Result<(Vec<Row>, GridStats)> {
    let mut y = [0.0; N_STATE];
    y[2] = soc0;
    let mut rows = Vec::with_capacity(steps + 1);
    let e0 = {
        let (_, _, s) = rhs(v, motor, throttle, &y).map_err(|e| anyhow!("{e}"))?;
        s.kinetic_energy + s.potential_energy
    };
    let row = |t: f64, y: &[f64; N_STATE]| -> Result<Row> {
        let (_, op, s) = rhs(v, motor, throttle, y).map_err(|e| anyhow!("at t = {t} s: {e}"))?;
        let stored = s.kinetic_energy + s.potential_energy - e0;
        let losses = y[4] + y[5] + y[6] + y[7];
        Ok(Row {
            time_s: t,
            crank_angle_rad: y[0],
            crank_speed_rad_s: y[1],
            crank_frequency_hz: y[1] / (2.0 * PI),
            crank_torque_nm: op.crank_torque,
            lift_n: s.lift,
            thrust_n: s.thrust,
            aero_power_w: s.aero_power,
            kinetic_energy_j: s.kinetic_energy,
            potential_energy_j: s.potential_energy,
            state_of_charge: y[2],
            battery_voltage_v: op.battery_voltage,
            open_circuit_voltage_v: op.open_circuit_voltage,
            battery_current_a: op.battery_current,
            motor_current_a: op.motor_current,
            motor_speed_rad_s: op.motor_speed,
            battery_energy_j: y[3],
            battery_loss_j: y[4],
            copper_loss_j: y[5],
            friction_loss_j: y[6],
            gear_loss_j: y[7],
            shaft_work_j: y[8],
            aero_work_j: y[9],
            lift_impulse_ns: y[10],
            thrust_impulse_ns: y[11],
            energy_residual_j: y[3] - (y[9] + losses + stored),
            shaft_residual_j: y[8] - (y[9] + stored),
        })
    };
    let (_, stats) = integrate_on_grid(
        |_t, y: &[f64; N_STATE]| rhs(v, motor, throttle, y).map(|r| r.0),
        y,
        (dt, steps, t_end),
        sopts,
        |t, y| {
            rows.push(row(t, y)?);
            Ok(())
        },
    )?;
    Ok((rows, stats))
}
