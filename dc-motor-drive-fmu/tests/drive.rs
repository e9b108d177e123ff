//! The drive through the generic instance, in-process: the power identity and the SOC rate
//! through the FMU's outputs, the stall torque against the motor crate's closed form, the
//! throttle start, and the default experiment against the checked-in reference result.

use dc_motor_drive::DriveParams;
use dc_motor_drive_fmu::variables::{vr, THROTTLE_START};
use dc_motor_drive_fmu::DriveFmu;
use fmi_check::harness::{get_reals, initializing};
use fmi_export::instance::Instance;

fn initialised(reals: &[(&str, f64)]) -> Instance<DriveFmu> {
    let (mut inst, _) = initializing::<DriveFmu>(reals);
    inst.exit_initialization_mode().unwrap();
    inst
}

fn get(inst: &mut Instance<DriveFmu>, names: &[&str]) -> Vec<f64> {
    get_reals(inst, names)
}

const ENERGIES: [&str; 6] = [
    "batteryEnergy",
    "batteryLoss",
    "copperLoss",
    "frictionLoss",
    "gearLoss",
    "shaftWork",
];
const RATES: [&str; 6] = [
    "der(batteryEnergy)",
    "der(batteryLoss)",
    "der(copperLoss)",
    "der(frictionLoss)",
    "der(gearLoss)",
    "der(shaftWork)",
];

/// 5 s in steps of 1 ms with a crank speed that changes every step (a 3.5 Hz ripple around
/// 22 rad/s, held over each step) at throttle 1: batteryEnergy equals the sum of the loss
/// integrals and the shaft work to rounding, d/dt batteryEnergy (a finite difference over
/// each step) equals the sum of the loss and shaft rates (trapezoid over the step), and
/// der(batteryEnergy) is chemicalPower. Measured: balance 2.1e-14 J on 27.4 J, rate identity
/// 4e-16 relative, d/dt against the rates 1.1e-12 relative.
#[test]
fn power_identity_through_the_outputs() {
    let mut inst = initialised(&[("throttle", 1.0)]);
    let h = 1e-3;
    let mut worst_rate: f64 = 0.0;
    let mut worst_fd: f64 = 0.0;
    for k in 0..5000 {
        let t = f64::from(k) * h;
        let w = 22.0 + 5.0 * libm::sin(std::f64::consts::TAU * 3.5 * t);
        inst.set_real(&[vr("crankSpeed")], &[w]).unwrap();
        let e0 = get(&mut inst, &["batteryEnergy"])[0];
        let r0 = get(&mut inst, &RATES);
        let chem = get(&mut inst, &["chemicalPower"])[0];
        assert_eq!(chem, r0[0]);
        let sum: f64 = r0[1..].iter().sum();
        worst_rate = worst_rate.max((r0[0] - sum).abs() / r0[0].abs());
        inst.do_step(t, h).unwrap();
        let e1 = get(&mut inst, &["batteryEnergy"])[0];
        let r1 = get(&mut inst, &RATES);
        let sum1: f64 = r1[1..].iter().sum();
        // Same input over the step: only the state of charge moves, so the trapezoid is exact
        // far below the tolerance.
        let fd = (e1 - e0) / h;
        worst_fd = worst_fd.max((fd - 0.5 * (sum + sum1)).abs() / fd.abs());
    }
    let e = get(&mut inst, &ENERGIES);
    let balance = e[0] - e[1..].iter().sum::<f64>();
    eprintln!(
        "batteryEnergy {} J, balance {balance:e} J, worst rate identity {worst_rate:e}, worst d/dt {worst_fd:e}",
        e[0]
    );
    assert!(e[0] > 10.0, "{e:?}");
    assert!(balance.abs() < 1e-12 * e[0], "balance {balance:e} J");
    assert!(worst_rate < 1e-14, "{worst_rate:e}");
    assert!(worst_fd < 1e-9, "{worst_fd:e}");
}

/// der(stateOfCharge) = -batteryCurrent/(3600 batteryCapacity) at every output, and the SOC
/// drop over 5 s at 22 rad/s matches the trapezoid of the battery current. Measured:
/// drop 3.02e-3 (capacity 0.3 A h), trapezoid agreement 1.6e-12 relative.
#[test]
fn state_of_charge_falls_at_minus_battery_current_over_capacity() {
    let capacity = 0.3;
    let mut inst = initialised(&[("crankSpeed", 22.0), ("batteryCapacity", capacity)]);
    let q = 3600.0 * capacity;
    let h = 1e-2;
    let mut charge = 0.0;
    let mut i0 = get(&mut inst, &["batteryCurrent"])[0];
    let soc0 = get(&mut inst, &["stateOfCharge"])[0];
    assert_eq!(soc0, 1.0);
    for k in 0..500 {
        inst.do_step(f64::from(k) * h, h).unwrap();
        let v = get(&mut inst, &["batteryCurrent", "der(stateOfCharge)"]);
        assert!((v[1] + v[0] / q).abs() <= 1e-15 * v[1].abs(), "{v:?}");
        charge += 0.5 * (i0 + v[0]) * h;
        i0 = v[0];
    }
    let drop = soc0 - get(&mut inst, &["stateOfCharge"])[0];
    eprintln!("SOC drop {drop:e}, charge/Q {:e}", charge / q);
    assert!(drop > 1e-3);
    assert!(
        (drop - charge / q).abs() < 1e-9 * drop,
        "{drop} vs {}",
        charge / q
    );
}

/// crankSpeed 0, throttle 1, fresh battery: N eta k_t V_oc / (R_m + R_b) = 0.2994 N m
/// (dc-motor-drive/README.md), exactly the crate's stall torque.
#[test]
fn stall_torque_is_the_closed_form() {
    let mut inst = initialised(&[("throttle", 1.0)]);
    let p = DriveParams::default();
    let closed = p.gearbox.ratio * p.gearbox.efficiency * p.motor.torque_constant * 4.2
        / (p.motor.terminal_resistance + p.battery.internal_resistance);
    let torque = get(&mut inst, &["crankTorque"])[0];
    eprintln!("stall torque {torque} N m, closed form {closed} N m");
    assert!((torque - closed).abs() <= 1e-15 * closed);
    assert_eq!(torque, p.stall_torque(1.0));
    assert!((torque - 0.29935).abs() < 1e-4);
    // After 1 s stalled only the copper and battery losses have grown.
    inst.do_step(0.0, 1.0).unwrap();
    let e = get(&mut inst, &ENERGIES);
    assert_eq!(
        (e[3], e[5]),
        (0.0, 0.0),
        "no friction and no shaft work at rest"
    );
    assert!(e[4] == 0.0 && e[2] > 0.0 && e[1] > 0.0);
}

/// The start value of throttle gives 22 rad/s (3.5 Hz) against the vehicle's mean load of
/// 0.0627 N m on a fresh battery (dc-motor-drive/README.md). Measured 22.0014 rad/s.
#[test]
fn throttle_start_gives_three_and_a_half_hertz_at_the_mean_load() {
    let w = DriveParams::default().steady_crank_speed(1.0, THROTTLE_START, 0.0627);
    eprintln!("steady crank speed at throttle {THROTTLE_START}: {w} rad/s");
    assert!((w - 22.0).abs() < 0.1, "{w}");
}

/// Same code, same steps: the default experiment reproduces the checked-in reference result
/// (regenerate with `cargo run --release -p packaging -- --model DcMotorDrive --write-reference tests/reference/DcMotorDrive_ref.csv`).
#[test]
fn default_experiment_matches_the_reference() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/reference/DcMotorDrive_ref.csv"
    );
    let checked_in = std::fs::read_to_string(path).unwrap();
    let generated = fmi_export::reference::default_experiment_csv::<DriveFmu>().unwrap();
    let (a, b): (Vec<_>, Vec<_>) = (checked_in.lines().collect(), generated.lines().collect());
    assert_eq!(a.len(), b.len());
    assert_eq!(a[0], b[0], "columns");
    for (ra, rb) in a[1..].iter().zip(&b[1..]) {
        for (x, y) in ra.split(',').zip(rb.split(',')) {
            let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
            assert!((x - y).abs() <= 1e-12 * x.abs().max(1e-12), "{ra}\n{rb}");
        }
    }
}

/// fmi2SetRealInputDerivatives: one step of 1 s with crankSpeed ramping from 10 rad/s at
/// 8 rad/s^2 equals 2000 held steps at the midpoint speeds (midpoint rule, O(h^2)); without
/// the derivative the held input gives a clearly different shaftWork. Measured: 6.5e-9
/// relative against 7.4e-2 relative held.
#[test]
fn input_derivatives_extrapolate_the_crank_speed() {
    let (w0, a, t_end) = (10.0, 8.0, 1.0);
    let mut ramp = initialised(&[("crankSpeed", w0)]);
    ramp.set_real_input_derivatives(&[vr("crankSpeed")], &[1], &[a])
        .unwrap();
    ramp.do_step(0.0, t_end).unwrap();
    let mut fine = initialised(&[]);
    let n = 2000;
    let h = t_end / f64::from(n);
    for k in 0..n {
        let t = f64::from(k) * h;
        fine.set_real(&[vr("crankSpeed")], &[w0 + a * (t + 0.5 * h)])
            .unwrap();
        fine.do_step(t, h).unwrap();
    }
    let mut held = initialised(&[("crankSpeed", w0)]);
    held.do_step(0.0, t_end).unwrap();
    let (r, f, c) = (
        get(&mut ramp, &["shaftWork"])[0],
        get(&mut fine, &["shaftWork"])[0],
        get(&mut held, &["shaftWork"])[0],
    );
    eprintln!(
        "shaftWork ramp {r} J, midpoint steps {f} J ({:e} relative), held {c} J ({:e} relative)",
        (r - f).abs() / f,
        (c - f).abs() / f
    );
    assert!((r - f).abs() < 1e-7 * f);
    assert!((c - f).abs() > 1e-2 * f);
}

/// FMU state blobs of this FMU round-trip exactly and carry its name.
#[test]
fn serialized_state_round_trips() {
    use fmi_export::serialize::{decode, encode};
    let mut inst = initialised(&[("crankSpeed", 22.0), ("gearRatio", 40.0)]);
    for k in 0..10 {
        inst.do_step(f64::from(k) * 1e-2, 1e-2).unwrap();
    }
    let blob = encode(inst.core());
    assert_eq!(&decode::<DriveFmu>(&blob).unwrap(), inst.core());
    let e = decode::<DriveFmu>(b"hello world, not a state").unwrap_err();
    assert!(e.contains("not a serialized DcMotorDrive FMU state"), "{e}");
}

/// The input `throttle` publishes the duty cycle's [0, 1] (min and max in both
/// descriptions) and clamps beyond it: a master may overshoot (a controller's output, an
/// extrapolated or iterated coupling value), and a PWM duty saturates, so a value outside is
/// accepted and gives bit for bit what the nearer bound gives, a doStep included
/// (docs/coupling.md, "The throttle's range").
#[test]
fn a_throttle_outside_its_published_range_is_clamped_to_it() {
    let element = |x: &str| {
        let at = x.find("name=\"throttle\"").expect("throttle");
        x[at..].split_once("/>").unwrap().0.to_owned()
    };
    for x in [
        fmi_export::xml::model_description::<DriveFmu>(),
        fmi_export::xml3::model_description::<DriveFmu>(),
    ] {
        let e = element(&x);
        assert!(e.contains("min=\"0\" max=\"1\""), "{e}");
    }
    assert_eq!(dc_motor_drive::THROTTLE_RANGE, (0.0, 1.0));
    let names = [
        "duty",
        "crankTorque",
        "motorCurrent",
        "batteryCurrent",
        "motorVoltage",
        "stateOfCharge",
        "batteryEnergy",
        "shaftWork",
    ];
    let run = |throttle: f64| {
        let mut inst = initialised(&[]);
        inst.set_real(&[vr("crankSpeed"), vr("throttle")], &[22.0, throttle])
            .unwrap_or_else(|f| panic!("throttle {throttle} refused: {}", f.message));
        let before = get(&mut inst, &names);
        inst.do_step(0.0, 0.1).unwrap();
        let after = get(&mut inst, &names);
        [before, after]
            .concat()
            .iter()
            .map(|v| v.to_bits())
            .collect::<Vec<_>>()
    };
    for (bound, beyond) in [
        (1.0, [1.0f64.next_up(), 1.5, 1e6, f64::MAX]),
        (0.0, [-f64::MIN_POSITIVE, -0.5, -1e6, f64::MIN]),
    ] {
        let at = run(bound);
        assert_eq!(f64::from_bits(at[0]), bound, "duty at the bound");
        for b in beyond {
            assert_eq!(run(b), at, "throttle {b} against {bound}");
        }
    }
}
