//! The exported C functions called in-process, as a host calls them, and the symbols the
//! cdylib exports.

use std::ffi::{c_char, c_int, CStr, CString};
use std::ptr::null;
use std::sync::Mutex;

use exports::*;

/// The 44 C functions, emitted into this test executable as the cdylib emits them.
mod exports {
    pub use fmi2_slave::exports::EXPORTED;
    fmi2_slave::export_fmi2!(dc_motor_drive_fmu::DriveFmu);
}
use dc_motor_drive_fmu::types::*;
use dc_motor_drive_fmu::variables::{guid, vr};

type Log = Mutex<Vec<(Fmi2Status, String)>>;

/// Receives the FMU's messages. The FMU always calls the logger as `(…, "%s", message)`, so
/// a six-argument function reads exactly what was passed.
extern "C" fn logger(
    env: *mut std::ffi::c_void,
    _name: Fmi2String,
    status: Fmi2Status,
    _cat: Fmi2String,
    _fmt: Fmi2String,
    msg: *const c_char,
) {
    // SAFETY: env is the &Log given to fmi2Instantiate below; msg is NUL-terminated.
    unsafe {
        let log = &*(env as *const Log);
        log.lock()
            .unwrap()
            .push((status, CStr::from_ptr(msg).to_string_lossy().into()));
    }
}

fn callbacks(log: &Log) -> Fmi2CallbackFunctions {
    type Six = extern "C" fn(
        *mut std::ffi::c_void,
        Fmi2String,
        Fmi2Status,
        Fmi2String,
        Fmi2String,
        *const c_char,
    );
    // SAFETY: on x86-64 and aarch64 System V a variadic call with these integer/pointer
    // arguments passes them exactly as a call to the six-argument function.
    let variadic = unsafe {
        std::mem::transmute::<
            Six,
            unsafe extern "C" fn(
                Fmi2ComponentEnvironment,
                Fmi2String,
                Fmi2Status,
                Fmi2String,
                Fmi2String,
                ...
            ),
        >(logger as Six)
    };
    Fmi2CallbackFunctions {
        logger: Some(variadic),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: log as *const Log as *mut _,
    }
}

fn instantiate(
    kind: c_int,
    guid_text: &str,
    log: &Log,
    cb: &mut Option<Box<Fmi2CallbackFunctions>>,
) -> Fmi2Component {
    let b = cb.insert(Box::new(callbacks(log)));
    let name = CString::new("drive").unwrap();
    let g = CString::new(guid_text).unwrap();
    // SAFETY: valid strings and callbacks that outlive the instance.
    unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            kind,
            g.as_ptr(),
            null(),
            &**b,
            FMI2_FALSE,
            FMI2_FALSE,
        )
    }
}

fn messages(log: &Log) -> String {
    log.lock()
        .unwrap()
        .iter()
        .map(|(_, m)| m.clone())
        .collect::<Vec<_>>()
        .join("\n")
}

/// Instantiate, initialise with a parameter, step at a constant crank speed, read outputs.
#[test]
fn co_simulation_through_the_c_functions() {
    let log = Log::default();
    let mut cb = None;
    let c = instantiate(1, &guid(), &log, &mut cb);
    assert!(!c.is_null(), "{}", messages(&log));
    // SAFETY: live instance; arrays of matching length.
    unsafe {
        assert_eq!(
            fmi2SetupExperiment(c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0),
            Fmi2Status::Ok
        );
        let cells = [1];
        assert_eq!(
            fmi2SetInteger(c, &vr("batteryCells"), 1, cells.as_ptr()),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::Ok);
        assert_eq!(
            fmi2ExitInitializationMode(c),
            Fmi2Status::Ok,
            "{}",
            messages(&log)
        );
        let (w, h) = (22.0, 1e-3);
        assert_eq!(fmi2SetReal(c, &vr("crankSpeed"), 1, &w), Fmi2Status::Ok);
        for k in 0..100 {
            assert_eq!(
                fmi2DoStep(c, f64::from(k) * h, h, FMI2_TRUE),
                Fmi2Status::Ok
            );
        }
        let names = [
            "crankTorque",
            "motorSpeed",
            "stateOfCharge",
            "shaftWork",
            "reflectedInertia",
        ];
        let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
        let mut v = [0.0; 5];
        assert_eq!(
            fmi2GetReal(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()),
            Fmi2Status::Ok
        );
        let [torque, speed, soc, work, inertia] = v;
        assert!(torque > 0.05 && torque < 0.08, "{torque}");
        assert_eq!(speed, 45.0 * 22.0);
        assert!(soc < 1.0 && soc > 0.9999, "{soc}");
        // The torque falls by 6e-5 relative over the 0.1 s as the open-circuit voltage sags.
        assert!((work - torque * w * 0.1).abs() < 1e-4 * work, "{work}");
        assert!((inertia - 45.0 * 45.0 * 0.53e-7).abs() < 1e-18);
        let mut t = 0.0;
        assert_eq!(
            fmi2GetRealStatus(c, Fmi2StatusKind::LastSuccessfulTime as c_int, &mut t),
            Fmi2Status::Ok
        );
        assert!((t - 0.1).abs() < 1e-15);
        // An output cannot be set; a wrong value reference is named.
        assert_eq!(fmi2SetReal(c, &vr("crankTorque"), 1, &w), Fmi2Status::Error);
        let bad = 999;
        assert_eq!(fmi2GetReal(c, &bad, 1, v.as_mut_ptr()), Fmi2Status::Error);
        assert!(messages(&log).contains("value reference 999 is not a Real variable; valid references are 0..=10, 20..=21, 30..=42, 50..=56, 80..=86"), "{}", messages(&log));
        // Each refused call put the instance in the error state (FMI 2.0.4, 2.1.3), where
        // fmi2Terminate is not allowed; fmi2Reset leaves it.
        assert_eq!(fmi2Terminate(c), Fmi2Status::Error);
        assert_eq!(fmi2Reset(c), Fmi2Status::Ok);
        fmi2FreeInstance(c);
    }
}

#[test]
fn invalid_parameter_is_refused_at_exit_with_its_fmu_name() {
    let log = Log::default();
    let mut cb = None;
    let c = instantiate(1, &guid(), &log, &mut cb);
    // SAFETY: live instance.
    unsafe {
        let eta = 1.5;
        assert_eq!(
            fmi2SetReal(c, &vr("gearEfficiency"), 1, &eta),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::Ok);
        assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::Error);
        assert!(
            messages(&log).contains("invalid parameter `gearEfficiency` (gearbox.efficiency): must be finite and in (0, 1], got 1.5"),
            "{}",
            messages(&log)
        );
        fmi2FreeInstance(c);
    }
}

#[test]
fn wrong_guid_is_refused() {
    let log = Log::default();
    let mut cb = None;
    let c = instantiate(1, "{00000000-0000-0000-0000-000000000000}", &log, &mut cb);
    assert!(c.is_null());
    assert!(messages(&log).contains(&guid()), "{}", messages(&log));
}

/// Model exchange: the host sets the states and reads the derivatives.
#[test]
fn model_exchange_derivatives_through_the_c_functions() {
    let log = Log::default();
    let mut cb = None;
    let c = instantiate(0, &guid(), &log, &mut cb);
    assert!(!c.is_null(), "{}", messages(&log));
    // SAFETY: live instance; arrays of the lengths passed.
    unsafe {
        assert_eq!(
            fmi2SetupExperiment(c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::Ok);
        assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::Ok);
        let mut info = std::mem::zeroed::<Fmi2EventInfo>();
        assert_eq!(fmi2NewDiscreteStates(c, &mut info), Fmi2Status::Ok);
        assert_eq!(fmi2EnterContinuousTimeMode(c), Fmi2Status::Ok);
        let mut x = [0.0; 7];
        assert_eq!(
            fmi2GetContinuousStates(c, x.as_mut_ptr(), 7),
            Fmi2Status::Ok
        );
        assert_eq!(x, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        x[0] = 0.5;
        assert_eq!(fmi2SetContinuousStates(c, x.as_ptr(), 7), Fmi2Status::Ok);
        let w = 22.0;
        assert_eq!(fmi2SetReal(c, &vr("crankSpeed"), 1, &w), Fmi2Status::Ok);
        let mut dx = [0.0; 7];
        assert_eq!(fmi2GetDerivatives(c, dx.as_mut_ptr(), 7), Fmi2Status::Ok);
        let p = dc_motor_drive::DriveParams::default();
        let op = dc_motor_drive::operating_point(&p, 0.5, 0.843, 22.0);
        assert_eq!(dx[0], dc_motor_drive::soc_rate(&p, &op));
        assert_eq!(dx[1], op.chemical_power);
        assert_eq!(dx[6], op.shaft_power);
        let losses: f64 = dx[2..6].iter().sum();
        assert!((dx[1] - losses - dx[6]).abs() < 1e-14 * dx[1]);
        fmi2FreeInstance(c);
    }
}

#[test]
fn exported_symbols_are_exactly_the_fmi2_functions() {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target"));
    let candidates = [
        target.join("release/libdc_motor_drive_cdylib.so"),
        target.join("debug/libdc_motor_drive_cdylib.so"),
    ];
    let Some(so) = candidates.iter().find(|p| p.is_file()) else {
        assert!(
            std::env::var("FMU_REQUIRED").as_deref() != Ok("1"),
            "no libdc_motor_drive_cdylib.so under {}; run `cargo run --release -p packaging`",
            target.display()
        );
        eprintln!("no cdylib found under target/; skipped");
        return;
    };
    let out = std::process::Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(so)
        .output()
        .expect("nm runs");
    let mut syms: Vec<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().nth(2).map(str::to_owned))
        .collect();
    syms.sort();
    let mut expected: Vec<String> = EXPORTED.iter().map(|s| s.to_string()).collect();
    expected.sort();
    assert_eq!(expected.len(), 44);
    assert_eq!(syms, expected, "{}", so.display());
    eprintln!("{}: {} symbols, all fmi2*", so.display(), syms.len());
}
