//! Parameters of the drive (battery, motor, gearbox), their defaults and their validation.
//!
//! All quantities are SI in code. The datasheet value and unit behind every default is given
//! next to it; `dc-motor-drive/README.md` names the documents.

use serde::{Deserialize, Serialize};

use crate::DriveError;

/// One point of the open-circuit-voltage curve of one cell.
#[derive(Serialize, Deserialize, Clone, Copy, PartialEq, Debug)]
pub struct OcvPoint {
    /// State of charge [-] (0 = empty, 1 = full).
    pub soc: f64,
    /// Open-circuit (resting) voltage of one cell at that state of charge [V].
    pub voltage: f64,
}

/// Battery pack: `cells` identical cells in series.
#[derive(Serialize, Deserialize, Clone, PartialEq, Debug)]
#[serde(deny_unknown_fields)]
pub struct BatteryParams {
    /// Cells in series [-]. Default 1 (1S LiPo).
    pub cells: u32,
    /// Capacity [A h] (datasheet unit mAh: 240 mAh = 0.240 A h). One A h is 3600 C.
    pub capacity_ah: f64,
    /// Internal resistance of the whole pack [Ohm] (datasheet: cell impedance <= 80 mOhm at
    /// 1 kHz, 50 % charge; used as the DC resistance, see README).
    pub internal_resistance: f64,
    /// Open-circuit voltage of ONE cell against state of charge, linearly interpolated.
    /// Strictly increasing in `soc`, covering [0, 1]; pack OCV = `cells` x cell OCV.
    pub ocv_table: Vec<OcvPoint>,
    /// State of charge at the start of a simulation [-], in [0, 1]. Default 1 (fresh).
    pub initial_soc: f64,
    /// Discharge cut-off voltage of ONE cell [V]: the drive disconnects the motor when the
    /// loaded terminal voltage would fall below `cells` x this (default 3.0 V, the usual
    /// LiPo discharge cut-off; see README). 0 disables the voltage cut-off (the drive still
    /// stops at state of charge 0).
    #[serde(default = "default_cutoff_voltage")]
    pub cutoff_voltage: f64,
}

/// Default discharge cut-off voltage of a LiPo cell [V].
pub const LIPO_CUTOFF_VOLTAGE: f64 = 3.0;

fn default_cutoff_voltage() -> f64 {
    LIPO_CUTOFF_VOLTAGE
}

/// Brushed coreless DC motor (FAULHABER 1524 T 003 SR by default).
#[derive(Serialize, Deserialize, Clone, PartialEq, Debug)]
#[serde(deny_unknown_fields)]
pub struct MotorParams {
    /// Torque constant k_t [N m/A], equal to the back-EMF constant k_e [V s/rad]
    /// (datasheet k_M = 2.67 mNm/A; k_E = 0.28 mV/min^-1 = 2.674e-3 V s/rad).
    pub torque_constant: f64,
    /// Terminal resistance R [Ohm] (datasheet 1.1 Ohm).
    pub terminal_resistance: f64,
    /// No-load current I0 [A]; friction torque = k_t * I0 (datasheet I0 = 0.030 A,
    /// friction torque M_R = 0.08 mNm = 2.67 mNm/A x 0.030 A).
    pub no_load_current: f64,
    /// Rotor inertia [kg m^2] (datasheet J = 0.53 g cm^2 = 0.53e-7 kg m^2). Reported only:
    /// the vehicle's `driveInertia` should be set to [`DriveParams::reflected_inertia`].
    pub rotor_inertia: f64,
    /// Nominal voltage [V] (datasheet U_N = 3 V). Reported only; the model uses the battery.
    pub nominal_voltage: f64,
    /// Speed scale w_s [rad/s] of the smooth Coulomb friction k_t I0 tanh(w/w_s)
    /// (assumed: 1 % of the datasheet no-load speed 10 600 min^-1 = 11.1 rad/s).
    pub friction_smoothing_speed: f64,
}

/// Gearbox between motor and crank.
#[derive(Serialize, Deserialize, Clone, PartialEq, Debug)]
#[serde(deny_unknown_fields)]
pub struct GearboxParams {
    /// Ratio N [-]: motor speed = N x crank speed. Default 45 (chosen, see README).
    pub ratio: f64,
    /// Efficiency eta [-], 0 < eta <= 1 (default 0.70: FAULHABER's worked example quotes
    /// 70 % for its 16/7 spur gearhead at 43:1).
    pub efficiency: f64,
}

/// All parameters of the drive.
#[derive(Serialize, Deserialize, Clone, PartialEq, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct DriveParams {
    /// The battery pack (cells, capacity, resistance, open-circuit voltage).
    pub battery: BatteryParams,
    /// The DC motor.
    pub motor: MotorParams,
    /// The gearbox between motor and crank.
    pub gearbox: GearboxParams,
}

/// rad/s per min^-1.
pub const RPM: f64 = std::f64::consts::PI / 30.0;

impl Default for BatteryParams {
    fn default() -> Self {
        // Resting voltage against charge of a lithium-ion (LiCoO2, the LiPo chemistry) cell,
        // "Lithium Ion Voltage vs. Charge Status" table, wiki.bluecrow.net/wiki/Batteries:
        // 4.2 V 100 %, 4.1 V 87 %, 4.0 V 75 %, 3.9 V 55 %, 3.8 V 30 %, 3.5 V 0 %.
        let table = [
            (0.00, 3.5),
            (0.30, 3.8),
            (0.55, 3.9),
            (0.75, 4.0),
            (0.87, 4.1),
            (1.00, 4.2),
        ];
        BatteryParams {
            cells: 1,
            // Great Power 721235 cell specification: nominal capacity 240 mAh (0.2 C).
            capacity_ah: 0.240,
            // Same specification: cell internal impedance <= 80 mOhm (AC 1 kHz, 50 % charge).
            internal_resistance: 0.080,
            ocv_table: table
                .iter()
                .map(|&(soc, voltage)| OcvPoint { soc, voltage })
                .collect(),
            initial_soc: 1.0,
            cutoff_voltage: LIPO_CUTOFF_VOLTAGE,
        }
    }
}

impl Default for MotorParams {
    fn default() -> Self {
        // FAULHABER DC-Micromotors Series 1524 ... SR, column 1524 T 003 SR, values at 22 degC.
        MotorParams {
            torque_constant: 2.67e-3,                        // k_M 2.67 mNm/A
            terminal_resistance: 1.1,                        // R 1.1 Ohm
            no_load_current: 0.030,                          // I0 0.03 A
            rotor_inertia: 0.53e-7,                          // J 0.53 g cm^2
            nominal_voltage: 3.0,                            // U_N 3 V
            friction_smoothing_speed: 0.01 * 10_600.0 * RPM, // 1 % of n0 = 10 600 min^-1
        }
    }
}

impl Default for GearboxParams {
    fn default() -> Self {
        GearboxParams {
            ratio: 45.0,
            efficiency: 0.70,
        }
    }
}

fn check(ok: bool, field: &str, condition: &str, value: f64) -> Result<(), DriveError> {
    if ok {
        Ok(())
    } else {
        Err(DriveError::InvalidParameter {
            field: field.to_string(),
            condition: condition.to_string(),
            value,
        })
    }
}

/// One scalar parameter's range: finite and `min <= value <= max` (`min_open`: `min <
/// value`, checked as at least the next normal double, see [`Range::lowest`]).
pub struct Range {
    /// Dotted field path, as in [`DriveError::InvalidParameter`].
    pub field: &'static str,
    /// Reads the value.
    pub get: fn(&DriveParams) -> f64,
    /// Lower bound.
    pub min: f64,
    /// Whether the lower bound itself is excluded.
    pub min_open: bool,
    /// Upper bound (inclusive).
    pub max: f64,
    /// Unit of the bounds, for messages (empty: dimensionless).
    pub unit: &'static str,
    /// Why these bounds (may be empty).
    pub reason: &'static str,
}

impl Range {
    /// The smallest accepted value: `min`, or above an open bound the next normal double
    /// (2.2250738585072014e-308 above 0), so that the range is a closed interval of normal
    /// doubles, which a modelDescription.xml `min` states exactly.
    pub fn lowest(&self) -> f64 {
        match (self.min_open, self.min) {
            (false, m) => m,
            (true, 0.0) => f64::MIN_POSITIVE,
            (true, m) => m.next_up(),
        }
    }

    /// The condition as text, e.g. `finite and in (0, 1000] A h`.
    pub fn condition(&self) -> String {
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        let reason = if self.reason.is_empty() {
            String::new()
        } else {
            format!(" ({})", self.reason)
        };
        format!(
            "finite and in {}{}, {}]{unit}{reason}",
            if self.min_open { "(" } else { "[" },
            self.min,
            self.max
        )
    }

    fn contains(&self, v: f64) -> bool {
        v >= self.lowest() && v <= self.max
    }
}

macro_rules! range {
    ($field:literal, $($path:ident).+, $min:expr, $open:expr, $max:expr, $unit:expr, $reason:expr) => {
        Range { field: $field, get: |p| p.$($path).+, min: $min, min_open: $open, max: $max, unit: $unit, reason: $reason }
    };
}

/// Most cells in series: a 420 V pack.
pub const MAX_CELLS: u32 = 100;

/// Every scalar Real parameter's range, checked by [`DriveParams::validate`] and published
/// as the FMU's `min` and `max` (dc-motor-drive/README.md, "Parameter ranges", gives the
/// same table). The open-circuit-voltage table and the cell count are checked on their own.
#[rustfmt::skip]
pub static RANGES: &[Range] = &[
    range!("battery.capacity_ah", battery.capacity_ah, 0.0, true, 1000.0, "A h", ""),
    range!("battery.internal_resistance", battery.internal_resistance, 0.0, true, 100.0, "Ohm", ""),
    range!("battery.initial_soc", battery.initial_soc, 0.0, false, 1.0, "", ""),
    range!("battery.cutoff_voltage", battery.cutoff_voltage, 0.0, false, 5.0, "V per cell", "0 disables the voltage limit"),
    range!("motor.torque_constant", motor.torque_constant, 0.0, true, 10.0, "N m/A", ""),
    range!("motor.terminal_resistance", motor.terminal_resistance, 0.0, true, 1000.0, "Ohm", ""),
    range!("motor.no_load_current", motor.no_load_current, 0.0, false, 100.0, "A", ""),
    range!("motor.rotor_inertia", motor.rotor_inertia, 0.0, false, 1.0, "kg m^2", "N^2 J stays finite"),
    range!("motor.nominal_voltage", motor.nominal_voltage, 0.0, true, 1000.0, "V", "reported only"),
    range!("motor.friction_smoothing_speed", motor.friction_smoothing_speed, 0.0, true, 1e5, "rad/s", ""),
    range!("gearbox.ratio", gearbox.ratio, 0.0, true, 1e4, "", "multi-stage gearheads reach a few thousand"),
    range!("gearbox.efficiency", gearbox.efficiency, 0.0, true, 1.0, "", ""),
];

/// The range a field is checked against as (smallest, largest) accepted value, for
/// publishing: [`RANGES`] and `battery.cells` in [1, [`MAX_CELLS`]]; `None` for a field
/// without one.
pub fn bounds_of(field: &str) -> Option<(Option<f64>, Option<f64>)> {
    match field {
        "battery.cells" => Some((Some(1.0), Some(f64::from(MAX_CELLS)))),
        f => RANGES
            .iter()
            .find(|r| r.field == f)
            .map(|r| (Some(r.lowest()), Some(r.max))),
    }
}

impl DriveParams {
    /// Checks every parameter; the first violation is returned with the field's dotted name
    /// (e.g. `battery.ocv_table[2].soc`) and the condition it breaks.
    pub fn validate(&self) -> Result<(), DriveError> {
        let b = &self.battery;
        check(
            (1..=MAX_CELLS).contains(&b.cells),
            "battery.cells",
            &format!("in [1, {MAX_CELLS}] (a 420 V pack)"),
            f64::from(b.cells),
        )?;
        for r in RANGES {
            let v = (r.get)(self);
            check(r.contains(v), r.field, &r.condition(), v)?;
        }
        check(
            b.ocv_table.len() >= 2,
            "battery.ocv_table",
            "at least 2 points",
            b.ocv_table.len() as f64,
        )?;
        for (i, pt) in b.ocv_table.iter().enumerate() {
            check(
                pt.soc.is_finite(),
                &format!("battery.ocv_table[{i}].soc"),
                "finite",
                pt.soc,
            )?;
            check(
                pt.voltage.is_finite() && pt.voltage > 0.0 && pt.voltage <= 5.0,
                &format!("battery.ocv_table[{i}].voltage"),
                "finite and in (0, 5] V (one lithium cell)",
                pt.voltage,
            )?;
            if i > 0 {
                check(
                    pt.soc > b.ocv_table[i - 1].soc,
                    &format!("battery.ocv_table[{i}].soc"),
                    "strictly greater than the previous point's soc",
                    pt.soc,
                )?;
            }
        }
        let first = b.ocv_table[0].soc;
        let last = b.ocv_table[b.ocv_table.len() - 1].soc;
        check(
            first <= 0.0,
            "battery.ocv_table[0].soc",
            "<= 0 (the table must cover [0, 1])",
            first,
        )?;
        check(
            last >= 1.0,
            &format!("battery.ocv_table[{}].soc", b.ocv_table.len() - 1),
            ">= 1 (the table must cover [0, 1])",
            last,
        )
    }

    /// Open-circuit voltage of the pack [V] at state of charge `soc`: `cells` x the linear
    /// interpolation of the cell table. `soc` is clamped to [0, 1] first (so an over- or
    /// under-charged state reads the full or empty voltage); NaN reads as 0 (empty).
    pub fn open_circuit_voltage(&self, soc: f64) -> f64 {
        let s = if soc.is_nan() {
            0.0
        } else {
            soc.clamp(0.0, 1.0)
        };
        f64::from(self.battery.cells) * interpolate(&self.battery.ocv_table, s)
    }

    /// Motor rotor inertia reflected to the crank [kg m^2]: N^2 J_rotor. Set the vehicle
    /// FMU's `driveInertia` parameter to this value.
    pub fn reflected_inertia(&self) -> f64 {
        self.gearbox.ratio * self.gearbox.ratio * self.motor.rotor_inertia
    }

    /// Capacity in coulomb [C] (= A s).
    pub fn capacity_coulomb(&self) -> f64 {
        self.battery.capacity_ah * 3600.0
    }

    /// Datasheet-style stall torque of the bare motor at terminal voltage `u` [N m]:
    /// k_t (u / R - I0) (FAULHABER's convention, friction at its full value).
    pub fn motor_stall_torque(&self, u: f64) -> f64 {
        let m = &self.motor;
        m.torque_constant * (u / m.terminal_resistance - m.no_load_current)
    }

    /// Datasheet-style no-load speed of the bare motor at terminal voltage `u` [rad/s]:
    /// (u - R I0) / k_e.
    pub fn motor_no_load_speed(&self, u: f64) -> f64 {
        let m = &self.motor;
        (u - m.terminal_resistance * m.no_load_current) / m.torque_constant
    }

    /// Crank torque at zero crank speed, full throttle, state of charge `soc` [N m]:
    /// N eta k_t V_oc / (R_m + R_b). The smooth friction vanishes at zero speed.
    pub fn stall_torque(&self, soc: f64) -> f64 {
        crate::operating_point(self, soc, 1.0, 0.0).crank_torque
    }

    /// Crank speed at which the crank torque is zero, full throttle, state of charge `soc`
    /// [rad/s]. Solved by bisection on the (strictly decreasing) torque; for w_s much smaller
    /// than the result it equals (V_oc - (R_m + R_b) I0) / (k N).
    pub fn no_load_crank_speed(&self, soc: f64) -> f64 {
        self.steady_crank_speed(soc, 1.0, 0.0)
    }

    /// Steady crank speed [rad/s] at which the drive's crank torque equals `load_torque`
    /// (throttle clamped to [0, 1]), for `load_torque >= 0`. Bisection on [0, V_oc / (k N)];
    /// returns 0 if even the stall torque is below the load (the crank would stall or turn
    /// backwards).
    pub fn steady_crank_speed(&self, soc: f64, throttle: f64, load_torque: f64) -> f64 {
        let f = |w: f64| crate::operating_point(self, soc, throttle, w).crank_torque - load_torque;
        let mut lo = 0.0;
        if f(lo) <= 0.0 {
            return 0.0;
        }
        let mut hi =
            self.open_circuit_voltage(soc) / (self.motor.torque_constant * self.gearbox.ratio);
        // f(hi) < 0: at that speed the back-EMF reaches the open-circuit voltage.
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if f(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }
}

/// Linear interpolation in a table validated by [`DriveParams::validate`]; `s` outside the
/// table's range takes the end value. Never panics on an empty table (returns NaN then; a
/// validated table has >= 2 points).
pub(crate) fn interpolate(table: &[OcvPoint], s: f64) -> f64 {
    let (Some(first), Some(last)) = (table.first(), table.last()) else {
        return f64::NAN;
    };
    if s <= first.soc {
        return first.voltage;
    }
    if s >= last.soc {
        return last.voltage;
    }
    for w in table.windows(2) {
        let (a, b) = (w[0], w[1]);
        if s <= b.soc {
            let t = (s - a.soc) / (b.soc - a.soc);
            return a.voltage + t * (b.voltage - a.voltage);
        }
    }
    last.voltage
}
