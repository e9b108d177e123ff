//! The algebraic drive model: average-value PWM, battery with internal resistance, motor with
//! resistance and smooth Coulomb friction (inductance neglected), lossy gearbox.

use serde::{Deserialize, Serialize};

use crate::{DriveError, DriveParams};

/// The throttle's range [-]: the PWM duty cycle of the bridge, 0 (off, terminals shorted) to
/// 1 (full battery voltage). [`operating_point`] clamps a throttle outside it (a PWM duty
/// saturates), and the FMU publishes it as the input's `min` and `max`.
pub const THROTTLE_RANGE: (f64, f64) = (0.0, 1.0);

/// Everything the drive does at one instant. Powers are in W, positive in the direction of
/// the named loss or flow; they satisfy exactly (up to rounding)
/// `chemical_power = battery_loss + copper_loss + friction_loss + gear_loss + shaft_power`.
#[derive(Serialize, Deserialize, Clone, Copy, PartialEq, Debug)]
pub struct Operating {
    /// PWM duty cycle d [-]: the throttle clamped to [0, 1].
    pub duty: f64,
    /// Torque the drive applies to the crank [N m] (positive drives the crank forwards).
    pub crank_torque: f64,
    /// Crank speed used [rad/s] (the input, or 0 if it was not finite).
    pub crank_speed: f64,
    /// Motor speed N x crank speed [rad/s].
    pub motor_speed: f64,
    /// Motor (armature) current [A]; negative when generating.
    pub motor_current: f64,
    /// Battery current d x motor current [A]; negative when charging (regeneration).
    pub battery_current: f64,
    /// Average motor terminal voltage d x battery voltage [V].
    pub motor_voltage: f64,
    /// Battery terminal voltage V_oc - R_b i_b [V].
    pub battery_voltage: f64,
    /// Battery open-circuit voltage V_oc(SOC) [V].
    pub open_circuit_voltage: f64,
    /// Electromagnetic torque k_t i_m [N m].
    pub electromagnetic_torque: f64,
    /// Friction torque k_t I0 tanh(w_m / w_s) [N m] (opposes the motor speed).
    pub friction_torque: f64,
    /// Net motor shaft torque into the gearbox, electromagnetic - friction [N m].
    pub motor_shaft_torque: f64,
    /// Chemical power V_oc i_b [W] (negative: the battery is being charged).
    pub chemical_power: f64,
    /// Battery resistive loss R_b i_b^2 [W] (>= 0).
    pub battery_loss: f64,
    /// Winding (copper) loss R_m i_m^2 [W] (>= 0).
    pub copper_loss: f64,
    /// Friction loss friction torque x w_m [W] (>= 0).
    pub friction_loss: f64,
    /// Gear loss [W] (>= 0): (1 - eta) |tau w_m| driving, (1/eta - 1) |tau w_m| back-driven.
    pub gear_loss: f64,
    /// Mechanical power delivered to the crank, crank torque x crank speed [W].
    pub shaft_power: f64,
    /// The bridge is open (battery protection): empty battery (state of charge <= 0) or a
    /// loaded terminal voltage below the cut-off while discharging, or a full battery
    /// (state of charge >= 1) while regenerating. Then no motor current flows, the
    /// electromagnetic torque is 0 and only friction acts.
    pub cut_off: bool,
}

impl Operating {
    /// `chemical_power - (sum of losses + shaft_power)` [W]; zero up to rounding.
    pub fn power_residual(&self) -> f64 {
        self.chemical_power
            - (self.battery_loss
                + self.copper_loss
                + self.friction_loss
                + self.gear_loss
                + self.shaft_power)
    }

    /// Sum of the absolute values of the terms of the power identity [W]: the scale against
    /// which [`Operating::power_residual`] is small.
    pub fn power_scale(&self) -> f64 {
        self.chemical_power.abs()
            + self.battery_loss
            + self.copper_loss
            + self.friction_loss
            + self.gear_loss
            + self.shaft_power.abs()
    }

    /// Total loss (battery + copper + friction + gear) [W].
    pub fn total_loss(&self) -> f64 {
        self.battery_loss + self.copper_loss + self.friction_loss + self.gear_loss
    }
}

/// Like [`operating_point`], but refuses non-finite inputs instead of replacing them.
pub fn try_operating_point(
    p: &DriveParams,
    soc: f64,
    throttle: f64,
    crank_speed: f64,
) -> Result<Operating, DriveError> {
    for (name, v) in [
        ("soc", soc),
        ("throttle", throttle),
        ("crank_speed", crank_speed),
    ] {
        if !v.is_finite() {
            return Err(DriveError::NonFiniteInput {
                input: name,
                value: v,
            });
        }
    }
    Ok(operating_point(p, soc, throttle, crank_speed))
}

/// The drive's state at state of charge `soc`, throttle `throttle` and crank speed
/// `crank_speed` [rad/s]. `p` should have passed [`DriveParams::validate`].
///
/// Inputs are made safe, never rejected (use [`try_operating_point`] to reject):
/// - `soc` is clamped to [0, 1] for the OCV lookup; NaN reads as 0 (empty battery);
/// - `throttle` is clamped to [0, 1]; NaN reads as 0;
/// - a non-finite `crank_speed` (NaN or infinite) is replaced by 0.
///
/// Throttle 0 means duty 0 of a synchronous (complementary) PWM bridge: the motor terminals
/// are shorted, so a turning motor brakes through its own resistance; the battery current
/// is then 0.
pub fn operating_point(p: &DriveParams, soc: f64, throttle: f64, crank_speed: f64) -> Operating {
    let m = &p.motor;
    let n = p.gearbox.ratio;
    let eta = p.gearbox.efficiency;
    let k = m.torque_constant;
    let r_b = p.battery.internal_resistance;

    let d = if throttle.is_nan() {
        0.0
    } else {
        throttle.clamp(THROTTLE_RANGE.0, THROTTLE_RANGE.1)
    };
    let w_c = if crank_speed.is_finite() {
        crank_speed
    } else {
        0.0
    };
    let v_oc = p.open_circuit_voltage(soc);
    let w_m = n * w_c;

    // Loop d V_oc - d^2 R_b i_m - R_m i_m - k w_m = 0 (inductance neglected).
    let i_loop = (d * v_oc - k * w_m) / (m.terminal_resistance + d * d * r_b);
    // Battery protection: open the bridge rather than discharge an empty battery, pull it
    // below its cut-off voltage, or charge a full one.
    let soc_read = if soc.is_nan() { 0.0 } else { soc };
    let i_b_loop = d * i_loop;
    let v_cut = f64::from(p.battery.cells) * p.battery.cutoff_voltage;
    let cut_off = (i_b_loop > 0.0 && (soc_read <= 0.0 || v_oc - r_b * i_b_loop < v_cut))
        || (i_b_loop < 0.0 && soc_read >= 1.0);
    let i_m = if cut_off { 0.0 } else { i_loop };
    let i_b = d * i_m;
    let v_b = v_oc - r_b * i_b;
    let v_m = d * v_b;

    let t_em = k * i_m;
    let t_fr = k * m.no_load_current * libm::tanh(w_m / m.friction_smoothing_speed);
    let tau = t_em - t_fr;
    let p_tau = tau * w_m; // motor shaft power into the gearbox
    let (crank_torque, gear_loss) = if p_tau >= 0.0 {
        (n * eta * tau, (1.0 - eta) * p_tau)
    } else {
        (n * tau / eta, -p_tau * (1.0 / eta - 1.0))
    };

    Operating {
        duty: d,
        crank_torque,
        crank_speed: w_c,
        motor_speed: w_m,
        motor_current: i_m,
        battery_current: i_b,
        motor_voltage: v_m,
        battery_voltage: v_b,
        open_circuit_voltage: v_oc,
        electromagnetic_torque: t_em,
        friction_torque: t_fr,
        motor_shaft_torque: tau,
        chemical_power: v_oc * i_b,
        battery_loss: r_b * i_b * i_b,
        copper_loss: m.terminal_resistance * i_m * i_m,
        friction_loss: t_fr * w_m,
        gear_loss,
        shaft_power: crank_torque * w_c,
        cut_off,
    }
}

/// Rate of change of the state of charge [1/s]: -i_b / (capacity in coulomb). Positive while
/// regenerating.
pub fn soc_rate(p: &DriveParams, op: &Operating) -> f64 {
    -op.battery_current / p.capacity_coulomb()
}

/// The crank torque [N m] of [`operating_point`] alone: one point of the torque-speed curve.
pub fn crank_torque_speed_curve(p: &DriveParams, soc: f64, throttle: f64, crank_speed: f64) -> f64 {
    operating_point(p, soc, throttle, crank_speed).crank_torque
}
