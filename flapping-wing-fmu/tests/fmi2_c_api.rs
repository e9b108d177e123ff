//! FlappingWing's own results through the exported C functions, called in-process as a
//! host calls them (fmi_check::harness::Hosted). The checks every FMU passes are in
//! tests/shared_checks.rs.

use exports::*;

/// The 44 C functions, emitted into this test executable as the cdylib emits them.
mod exports {
    fmi_export::export_fmi2!(flapping_wing_fmu::VehicleFmu);
}
use flapping_wing_fmu::types::*;
use flapping_wing_fmu::VehicleFmu;
use fmi_check::harness::{vr, Hosted};

type Fmu = Hosted<VehicleFmu>;

/// The vehicle's runs: the drive mode, and the crank torque as the input.
trait Vehicle {
    /// Sets prescribedSpeed and these Real parameters, then initialises.
    fn start(&self, reals: &[(&str, f64)], prescribed: bool);
    /// Runs `n` steps of `h` from `t0` with torque `u(t)` and records the outputs.
    fn drive(&self, t0: f64, n: usize, h: f64, u: impl Fn(f64) -> f64) -> Vec<Vec<f64>>;
}

impl Vehicle for Fmu {
    fn start(&self, reals: &[(&str, f64)], prescribed: bool) {
        assert_eq!(
            self.set_boolean("prescribedSpeed", prescribed),
            Fmi2Status::Ok
        );
        self.init(reals);
    }

    fn drive(&self, t0: f64, n: usize, h: f64, u: impl Fn(f64) -> f64) -> Vec<Vec<f64>> {
        Hosted::run(
            self,
            t0,
            n,
            h,
            |t| vec![u(t)],
            &["crankAngle", "crankSpeed", "lift", "thrust", "loadTorque"],
        )
    }
}

fn vr_of(name: &str) -> u32 {
    vr::<VehicleFmu>(name)
}

fn torque(t: f64) -> f64 {
    0.06 + 0.02 * libm::sin(7.0 * t)
}

#[test]
fn invalid_parameter_is_refused_at_exit_initialization_mode() {
    let f = Fmu::co_simulation();
    // SAFETY: live instance.
    unsafe {
        assert_eq!(
            fmi2SetReal(f.c, &vr_of("crankLength"), 1, &0.05),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2EnterInitializationMode(f.c), Fmi2Status::Ok);
        assert_eq!(fmi2ExitInitializationMode(f.c), Fmi2Status::Error);
    }
    assert!(
        f.messages()
            .contains("fmi2ExitInitializationMode: invalid linkage (crankLength, couplerLength, rockerLength, pivotX, pivotY): the loop cannot close"),
        "{}",
        f.messages()
    );
}

#[test]
fn prescribed_speed_turns_the_crank_at_two_pi_f() {
    let f = Fmu::co_simulation();
    f.start(&[("crankAngleStart", 0.3)], true);
    for k in 0..100 {
        assert_eq!(f.step(k as f64 * 1e-3, 1e-3), Fmi2Status::Ok);
    }
    let w = std::f64::consts::TAU * 3.5;
    let v = f.get(&["crankAngle", "crankSpeed", "crankAcceleration"]);
    assert!((v[0] - (0.3 + w * 0.1)).abs() < 1e-12);
    assert_eq!(v[1], w);
    assert_eq!(v[2], 0.0);
}

#[test]
fn torque_driven_load_torque_equals_the_input() {
    let f = Fmu::co_simulation();
    f.start(&[], false);
    let rows = f.drive(0.0, 200, 1e-3, torque);
    // The outputs use the input set at the step's start. Where a stall jump leaves no
    // consistent crank acceleration the model returns the jump point, so allow a few misses.
    let exact = rows
        .iter()
        .enumerate()
        .filter(|(k, r)| (r[4] - torque(*k as f64 * 1e-3)).abs() < 1e-9)
        .count();
    assert!(exact * 10 > rows.len() * 9, "{exact} of {}", rows.len());
    assert!(rows.last().unwrap()[0] > 0.5, "the crank turns");
}

#[test]
fn last_successful_time_after_a_failed_step() {
    let f = Fmu::co_simulation();
    f.start(&[], false);
    // A huge torque on a light crank: the step size controller gives up (max steps).
    let x = 1e12;
    // SAFETY: live instance.
    unsafe {
        assert_eq!(
            fmi2SetReal(f.c, &vr_of("crankTorque"), 1, &x),
            Fmi2Status::Ok
        );
        let s = fmi2DoStep(f.c, 0.0, 10.0, FMI2_TRUE);
        assert_eq!(s, Fmi2Status::Discard, "{}", f.messages());
        let mut t = -1.0;
        assert_eq!(fmi2GetRealStatus(f.c, 2, &mut t), Fmi2Status::Ok);
        assert!(t > 0.0 && t < 10.0, "{t}");
        assert!(
            f.messages()
                .contains("fmi2DoStep: integration from t = 0 s to 10 s failed"),
            "{}",
            f.messages()
        );
        assert_eq!(
            fmi2Terminate(f.c),
            Fmi2Status::Ok,
            "StepFailed allows fmi2Terminate"
        );
        assert_eq!(fmi2Reset(f.c), Fmi2Status::Ok);
        f.start(&[], false);
        assert_eq!(
            fmi2SetReal(f.c, &vr_of("crankTorque"), 1, &x),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2DoStep(f.c, 0.0, 10.0, FMI2_TRUE), Fmi2Status::Discard);
        assert_eq!(
            fmi2DoStep(f.c, t, 1e-3, FMI2_TRUE),
            Fmi2Status::Error,
            "no step after a discard"
        );
        assert_eq!(
            fmi2Terminate(f.c),
            Fmi2Status::Error,
            "the refused step put the instance in the error state"
        );
        assert_eq!(fmi2Reset(f.c), Fmi2Status::Ok);
    }
}

/// Model exchange: the host integrates the four continuous states itself (here explicit
/// Euler with a small step against the FMU's own co-simulation, which is not the point);
/// the derivatives are the crank speed, the crank acceleration, the crank power and the
/// aerodynamic power. (The state machine of the model-exchange calls is a shared check.)
#[test]
fn model_exchange_integrates_the_crank_and_the_works() {
    let f = Fmu::model_exchange();
    let mut x = [0.0; 4];
    let mut dx = [0.0; 4];
    // SAFETY: live instance; arrays of the lengths passed.
    unsafe {
        let mut nominal = [0.0; 4];
        assert_eq!(
            fmi2GetNominalsOfContinuousStates(f.c, nominal.as_mut_ptr(), 4),
            Fmi2Status::Ok
        );
        assert_eq!(nominal, [1.0, 10.0, 1.0, 1.0]);
        assert_eq!(f.setup(), Fmi2Status::Ok);
        assert_eq!(f.enter_initialization_mode(), Fmi2Status::Ok);
        assert_eq!(
            fmi2GetContinuousStates(f.c, x.as_mut_ptr(), 4),
            Fmi2Status::Ok
        );
        assert_eq!(x, [0.0, std::f64::consts::TAU * 3.5, 0.0, 0.0]);
        assert_eq!(f.exit_initialization_mode(), Fmi2Status::Ok);
        let mut info = std::mem::zeroed::<Fmi2EventInfo>();
        assert_eq!(fmi2NewDiscreteStates(f.c, &mut info), Fmi2Status::Ok);
        assert_eq!(fmi2EnterContinuousTimeMode(f.c), Fmi2Status::Ok);

        // Explicit Euler from the initial state; the derivative variables read the same.
        let h = 1e-5;
        let (mut enter, mut stop) = (FMI2_TRUE, FMI2_TRUE);
        for k in 0..1000 {
            assert_eq!(fmi2SetTime(f.c, k as f64 * h), Fmi2Status::Ok);
            assert_eq!(fmi2SetContinuousStates(f.c, x.as_ptr(), 4), Fmi2Status::Ok);
            assert_eq!(fmi2GetDerivatives(f.c, dx.as_mut_ptr(), 4), Fmi2Status::Ok);
            if k == 0 {
                let der = f.get(&[
                    "der(crankAngle)",
                    "der(crankSpeed)",
                    "der(crankWork)",
                    "der(aeroWork)",
                ]);
                assert_eq!(der, dx);
                let p = f.get(&[
                    "crankTorque",
                    "crankSpeed",
                    "aeroPower",
                    "crankAcceleration",
                ]);
                assert_eq!(dx, [x[1], p[3], p[0] * p[1], p[2]]);
            }
            for i in 0..4 {
                x[i] += h * dx[i];
            }
            assert_eq!(
                fmi2CompletedIntegratorStep(f.c, FMI2_TRUE, &mut enter, &mut stop),
                Fmi2Status::Ok
            );
            assert_eq!((enter, stop), (FMI2_FALSE, FMI2_FALSE));
        }
        assert_eq!(fmi2SetContinuousStates(f.c, x.as_ptr(), 4), Fmi2Status::Ok);
        let v = f.get(&["crankAngle", "crankSpeed", "crankWork", "aeroWork"]);
        assert_eq!(v, x);
        assert!(x[0] > 0.1 && x[1] > 0.0, "the crank turns: {x:?}");
        assert!(x[2] > 0.0 && x[3] > 0.0, "{x:?}");
    }
}

/// Model exchange in prescribed-speed mode: the states still integrate, with the angle's
/// derivative 2 pi f and the speed's 0; the crank-work rate is the required power.
#[test]
fn model_exchange_with_prescribed_speed() {
    let f = Fmu::model_exchange();
    f.start(&[("crankAngleStart", 0.3)], true);
    let w = std::f64::consts::TAU * 3.5;
    let mut x = [0.0; 4];
    let mut dx = [0.0; 4];
    // SAFETY: live instance; arrays of the lengths passed.
    unsafe {
        assert_eq!(fmi2EnterContinuousTimeMode(f.c), Fmi2Status::Ok);
        assert_eq!(
            fmi2GetContinuousStates(f.c, x.as_mut_ptr(), 4),
            Fmi2Status::Ok
        );
        assert_eq!(x, [0.3, w, 0.0, 0.0]);
        assert_eq!(fmi2GetDerivatives(f.c, dx.as_mut_ptr(), 4), Fmi2Status::Ok);
    }
    let p = f.get(&["crankPower", "aeroPower", "loadTorque"]);
    assert_eq!(dx, [w, 0.0, p[0], p[1]]);
    assert_eq!(p[0], p[2] * w);
}

/// Torsion springs through the C API: crankWork - aeroWork = change of kineticEnergy +
/// potentialEnergy over 1 s torque-driven (stall off, so the right-hand side is smooth), and
/// potentialEnergy holds the torsion energy kt/2 (phi - phi0)^2 of both wings: without it
/// the balance is off by the change of that energy.
#[test]
fn torsion_spring_energy_is_in_potential_energy_and_the_work_balance() {
    let f = Fmu::co_simulation();
    let (kt, p0r, p0l) = (0.05, 0.2, -0.1);
    f.start(
        &[
            ("torsionStiffness", kt),
            ("torsionNeutralRight", p0r),
            ("torsionNeutralLeft", p0l),
            ("springStiffness", 100.0),
            ("stallAngleMin", -20.0),
            ("stallAngleMax", 20.0),
        ],
        false,
    );
    let names = [
        "crankWork",
        "aeroWork",
        "kineticEnergy",
        "potentialEnergy",
        "flapAngleRight",
        "flapAngleLeft",
    ];
    let torsion = |v: &[f64]| 0.5 * kt * (libm::pow(v[4] - p0r, 2.0) + libm::pow(v[5] - p0l, 2.0));
    let v0 = f.get(&names);
    f.drive(0.0, 1000, 1e-3, torque);
    let v1 = f.get(&names);
    let work = (v1[0] - v0[0]) - (v1[1] - v0[1]);
    let d_energy = (v1[2] + v1[3]) - (v0[2] + v0[3]);
    assert!(v1[0] > 0.5, "crank work {}", v1[0]);
    assert!(
        (work - d_energy).abs() < 1e-6,
        "W - dE = {:e} J",
        work - d_energy
    );
    let d_torsion = torsion(&v1) - torsion(&v0);
    assert!(d_torsion.abs() > 1e-3, "torsion energy change {d_torsion}");
}
