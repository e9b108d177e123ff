//! The FMI 3.0 checks every FMU passes: the checked-in FMI 3.0 modelDescription.xml, the
//! instantiate functions, the same numbers as the FMI 2.0 interface (co-simulation bit for
//! bit, model-exchange derivatives identical), the FMI 3.0 state machine (Configuration
//! Mode, an error ending in Terminated), FMU states and the random call sequences.

use super::hosted::vr;
use super::hosted3::{Hosted3, Interface3};
use super::{workspace_file, Fixture, Hosted};
use fmi_export::instance::table;
use fmi_export::model::{Model, States};
use fmi_export::types::Fmi2Status;
use fmi_export::types3::*;
use fmi_export::variables::{Access, BaseType};
use fmi_export::xml3;

/// Every FMI 3.0 check, in turn.
pub fn check_model3<M: Model>(f: &Fixture) {
    type Check = fn(&Fixture);
    let checks: &[(&str, Check)] = &[
        (
            "FMI 3.0 modelDescription.xml",
            check_model_description3::<M>,
        ),
        ("FMI 3.0 instantiate", check_instantiate3::<M>),
        ("FMI 3.0 same numbers as FMI 2.0", check_same_numbers::<M>),
        ("FMI 3.0 state machine", check_state_machine3::<M>),
        ("FMI 3.0 refusals as FMI 2.0's", check_same_refusals::<M>),
        ("FMI 3.0 FMU states", check_fmu_states3::<M>),
        (
            "FMI 3.0 as the standard reads (issue 25)",
            super::conformance::check_as_the_standard_reads::<M>,
        ),
        ("FMI 3.0 random sequences", check_random_sequences3::<M>),
    ];
    for (name, check) in checks {
        eprintln!("{}: {name}", M::MODEL_IDENTIFIER);
        check(f);
    }
}

/// The checked-in FMI 3.0 modelDescription.xml is what the table generates; the `fmi`
/// crate's strict FMI 3.0 schema reads it with the token, the outputs, the state
/// derivatives and a value reference for every variable of the table.
pub fn check_model_description3<M: Model>(f: &Fixture) {
    let path = workspace_file(f.model_description3);
    let checked_in =
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let x = xml3::model_description::<M>();
    assert!(
        checked_in == x,
        "{} differs from what the variable table generates; run `{}`",
        f.model_description3,
        f.regenerate3
    );
    let t = table::<M>();
    assert!(
        t.0.iter().all(|v| v.vr != M::TIME_VR),
        "TIME_VR {} is a reference of the table",
        M::TIME_VR
    );
    // The units are declared as the Reference FMUs declare them (TypeDefinitions, each
    // variable's declaredType), which rust-fmi 0.8's strict FMI 3.0 schema reads; it still
    // refuses a BaseUnit with `A` (the drive's, flapping-wing-fmu/tests/fmi3_import.rs and
    // dc-motor-drive-fmu/tests/import.rs). The standard's XSD is checked by `fmpy validate`
    // (tests/test_fmi3.py); here quick-xml reads the structure, and every declaredType is
    // a Float64Type with the variable's unit and display unit.
    let (mut elements, mut outputs_read, mut derivatives_read) = (Vec::new(), 0, 0);
    let mut reader = quick_xml::Reader::from_str(&x);
    loop {
        match reader.read_event().expect("well-formed XML") {
            quick_xml::events::Event::Eof => break,
            quick_xml::events::Event::Start(e) | quick_xml::events::Event::Empty(e) => {
                let name = e.name().as_ref().to_owned();
                outputs_read += usize::from(name == "Output");
                derivatives_read += usize::from(name == "ContinuousStateDerivative");
                elements.push(name);
            }
            _ => {}
        }
    }
    let order = [
        "fmiModelDescription",
        "ModelExchange",
        "CoSimulation",
        "UnitDefinitions",
        "TypeDefinitions",
        "LogCategories",
        "DefaultExperiment",
        "ModelVariables",
        "ModelStructure",
    ];
    let pos: Vec<usize> = order
        .iter()
        .map(|o| {
            elements
                .iter()
                .position(|e| e == o)
                .unwrap_or_else(|| panic!("{o} missing"))
        })
        .collect();
    assert!(pos.windows(2).all(|w| w[0] < w[1]), "schema order: {pos:?}");
    assert!(x.contains("fmiVersion=\"3.0\""));
    assert!(x.contains(&format!(
        "instantiationToken=\"{}\"",
        fmi_export::token::<M>()
    )));
    assert_ne!(fmi_export::token::<M>(), fmi_export::guid::<M>());
    let outputs =
        t.0.iter()
            .filter(|v| matches!(v.access, Access::RealOutput { .. }))
            .count();
    assert_eq!(outputs_read, outputs + M::arrays().len());
    assert_eq!(derivatives_read, M::States::LEN);
    let types = xml3::declared_types::<M>();
    for v in t.0 {
        let needle = format!("name=\"{}\" valueReference=\"{}\"", v.name, v.vr);
        assert!(x.contains(&needle), "{} missing", v.name);
        let element = &x[x.find(&needle).unwrap()..];
        let element = &element[..element.find("/>").unwrap()];
        assert!(
            !element.contains(" unit=") && !element.contains(" displayUnit="),
            "{}: units through declaredType only",
            v.name
        );
        let declared = types
            .iter()
            .find(|(_, u, d)| Some(*u) == v.unit && *d == v.display_unit);
        match (v.unit, declared) {
            (None, _) => assert!(!element.contains("declaredType="), "{}", v.name),
            (Some(u), Some((name, _, _))) => {
                assert!(
                    element.contains(&format!("declaredType=\"{name}\"")),
                    "{}: declaredType {name} missing",
                    v.name
                );
                let q = M::units().iter().find(|x| x.name == u).unwrap().quantity;
                let display = v
                    .display_unit
                    .map(|d| format!(" displayUnit=\"{d}\""))
                    .unwrap_or_default();
                let ty = format!(
                    "<Float64Type name=\"{name}\" quantity=\"{q}\" unit=\"{u}\"{display}/>"
                );
                assert!(x.contains(&ty), "{}: {ty} missing", v.name);
            }
            (Some(u), None) => panic!("{}: no Float64Type for {u}", v.name),
        }
    }
    assert!(x.contains("causality=\"independent\""));
    for a in M::arrays() {
        let dim = t
            .by_name(a.dimension)
            .unwrap_or_else(|| panic!("{}: dimension {} is not a variable", a.name, a.dimension));
        assert!(
            dim.structural,
            "{}: dimension {} is not structural",
            a.name, a.dimension
        );
        assert!(
            t.0.iter().all(|v| v.vr != a.vr) && a.vr != M::TIME_VR,
            "{}: value reference {} is taken",
            a.name,
            a.vr
        );
        assert!(
            x.contains(&format!("name=\"{}\" valueReference=\"{}\"", a.name, a.vr)),
            "{} missing",
            a.name
        );
        assert!(x.contains(&format!("<Dimension valueReference=\"{}\"/>", dim.vr)));
    }
}

/// NULL with a logged reason for a wrong token, a blank name, event mode asked for and
/// scheduled execution; an instance without a logger works (and logs nothing).
pub fn check_instantiate3<M: Model>(_: &Fixture) {
    let bad = Hosted3::<M>::instantiate(Interface3::CoSimulation, "{not-our-token}")
        .err()
        .expect("a wrong token is refused");
    assert!(
        bad.messages().contains("does not match"),
        "{}",
        bad.messages()
    );
    let log = Box::new(super::Log::default());
    let env = &*log as *const super::Log as *mut std::ffi::c_void;
    let token = std::ffi::CString::new(fmi_export::token::<M>()).unwrap();
    // SAFETY: valid strings and callbacks; every instance made is freed below.
    unsafe {
        let blank = c"  ";
        let none = fmi_export::exports3::fmi3InstantiateModelExchange::<M>(
            blank.as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            0,
            1,
            env,
            None,
        );
        assert!(none.is_null(), "a blank instance name is refused");
        let events = fmi_export::exports3::fmi3InstantiateCoSimulation::<M>(
            c"e".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            0,
            0,
            FMI3_TRUE,
            0,
            std::ptr::null(),
            0,
            env,
            None,
            None,
        );
        assert!(events.is_null(), "eventModeUsed is refused");
        let quiet = fmi_export::exports3::fmi3InstantiateCoSimulation::<M>(
            c"q".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            0,
            0,
            0,
            0,
            std::ptr::null(),
            0,
            env,
            None,
            None,
        );
        assert!(!quiet.is_null(), "no logger is allowed");
        let mut v = 0.0;
        assert_eq!(
            fmi_export::exports3::fmi3GetFloat64::<M>(quiet, &u32::MAX, 1, &mut v, 1),
            Fmi3Status::Error
        );
        fmi_export::exports3::fmi3FreeInstance::<M>(quiet);
    }
    let s = Hosted3::<M>::co_simulation();
    // SAFETY: a NULL logger is allowed; the call logs through `s`'s logger only if given.
    let se = unsafe {
        fmi_export::exports3::fmi3InstantiateScheduledExecution::<M>(
            c"s".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            0,
            1,
            env,
            None,
            None,
            None,
            None,
        )
    };
    assert!(se.is_null(), "scheduled execution is not offered");
    drop(s);
}

/// The first Real parameter of the table.
pub(super) fn first_real_parameter<M: Model>(
) -> &'static fmi_export::variables::Variable<M::Settings, M::Outputs> {
    table::<M>()
        .0
        .iter()
        .find(|v| matches!(v.access, Access::RealParameter { .. }))
        .expect("a Real parameter")
}

/// The Real outputs of the table (every one, in table order).
pub(super) fn real_outputs<M: Model>() -> Vec<&'static str> {
    table::<M>()
        .0
        .iter()
        .filter(|v| {
            matches!(
                v.access,
                Access::RealOutput { .. } | Access::RealDerivative { .. }
            )
        })
        .map(|v| v.name)
        .collect()
}

/// Co-simulation: the same parameters and inputs give every Real output of every step bit
/// for bit as the FMI 2.0 interface; model exchange: the same derivatives at the same time
/// and states.
pub fn check_same_numbers<M: Model>(f: &Fixture) {
    let names = real_outputs::<M>();
    let two = Hosted::<M>::co_simulation();
    two.init(f.parameters);
    let three = Hosted3::<M>::co_simulation();
    three.init(f.parameters);
    let h = 1e-3;
    for k in 0..300 {
        let t = k as f64 * h;
        let u = (f.inputs)(t);
        assert_eq!(two.set_inputs(&u), Fmi2Status::Ok);
        assert_eq!(three.set_inputs(&u), Fmi3Status::Ok);
        assert_eq!(two.step(t, h), Fmi2Status::Ok, "{}", two.messages());
        let (s, last) = three.step(t, h);
        assert_eq!(s, Fmi3Status::Ok, "{}", three.messages());
        assert!(
            (last - (t + h)).abs() <= 1e-12,
            "lastSuccessfulTime {last} after a step to {}",
            t + h
        );
        let (a, b) = (two.get(&names), three.get(&names));
        for ((n, x), y) in names.iter().zip(&a).zip(&b) {
            assert_eq!(x.to_bits(), y.to_bits(), "{n} after step {k}: {x} vs {y}");
        }
    }

    let me2 = Hosted::<M>::model_exchange();
    me2.init(f.parameters);
    let me3 = Hosted3::<M>::model_exchange();
    me3.init(f.parameters);
    let nx = M::States::LEN;
    // SAFETY: live instances; arrays of nx elements.
    unsafe {
        // In Event Mode (after fmi3ExitInitializationMode): the number of states (FMI 3.0
        // section 2.3.5).
        let mut n = 0;
        assert_eq!(
            fmi_export::exports3::fmi3GetNumberOfContinuousStates::<M>(me3.c, &mut n),
            Fmi3Status::Ok
        );
        assert_eq!(n, nx);
        assert_eq!(
            fmi_export::exports::fmi2EnterContinuousTimeMode::<M>(me2.c),
            Fmi2Status::Ok
        );
        assert_eq!(
            fmi_export::exports3::fmi3EnterContinuousTimeMode::<M>(me3.c),
            Fmi3Status::Ok
        );
        let mut x = vec![0.0; nx];
        assert_eq!(
            fmi_export::exports::fmi2GetContinuousStates::<M>(me2.c, x.as_mut_ptr(), nx),
            Fmi2Status::Ok
        );
        for k in 0..20 {
            let t = 0.01 * k as f64;
            let xk: Vec<f64> = x.iter().map(|v| v + 0.013 * k as f64).collect();
            let u = (f.inputs)(t);
            assert_eq!(me2.set_inputs(&u), Fmi2Status::Ok);
            assert_eq!(me3.set_inputs(&u), Fmi3Status::Ok);
            fmi_export::exports::fmi2SetTime::<M>(me2.c, t);
            fmi_export::exports3::fmi3SetTime::<M>(me3.c, t);
            fmi_export::exports::fmi2SetContinuousStates::<M>(me2.c, xk.as_ptr(), nx);
            fmi_export::exports3::fmi3SetContinuousStates::<M>(me3.c, xk.as_ptr(), nx);
            let (mut d2, mut d3) = (vec![0.0; nx], vec![1.0; nx]);
            assert_eq!(
                fmi_export::exports::fmi2GetDerivatives::<M>(me2.c, d2.as_mut_ptr(), nx),
                Fmi2Status::Ok
            );
            assert_eq!(
                fmi_export::exports3::fmi3GetContinuousStateDerivatives::<M>(
                    me3.c,
                    d3.as_mut_ptr(),
                    nx
                ),
                Fmi3Status::Ok,
                "{}",
                me3.messages()
            );
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&d2), bits(&d3), "derivatives at t = {t}");
        }
    }
}

/// The FMI 3.0 state machine: a call in a wrong state is refused with the allowed states in
/// FMI 3.0's names and ends in Terminated, where the getters, the FMU-state functions and
/// fmi3Reset remain; Configuration Mode refuses every non-structural variable; a wrong
/// nValues is refused; a refused parameter gives the FMI 2.0 message.
pub fn check_state_machine3<M: Model>(f: &Fixture) {
    let s = Hosted3::<M>::co_simulation();
    let (st, _) = s.step(0.0, 1e-3);
    assert_eq!(st, Fmi3Status::Error);
    let m = s.last_message();
    assert!(
        m.contains("fmi3DoStep: not allowed in state Instantiated; allowed in: StepMode"),
        "{m}"
    );
    // In Terminated: the getters of parameters work, a step does not, reset leaves.
    let param = first_real_parameter::<M>();
    assert_eq!(s.get_vrs(&[param.vr]).0, Fmi3Status::Ok, "{}", s.messages());
    assert_eq!(s.enter_initialization_mode(), Fmi3Status::Error);
    assert!(
        s.last_message().contains("not allowed in state Terminated"),
        "{}",
        s.messages()
    );
    assert_eq!(s.reset(), Fmi3Status::Ok);

    // Configuration Mode: only structural parameters can be set, and only there; an FMU
    // without structural parameters refuses to enter it.
    let structural = table::<M>().0.iter().find(|v| v.structural);
    // SAFETY: live instance.
    let entered = unsafe { fmi_export::exports3::fmi3EnterConfigurationMode::<M>(s.c) };
    match structural {
        None => {
            assert_eq!(entered, Fmi3Status::Error);
            assert!(
                s.last_message().contains("no structural parameters"),
                "{}",
                s.messages()
            );
            assert_eq!(s.reset(), Fmi3Status::Ok);
        }
        Some(sp) => {
            assert_eq!(entered, Fmi3Status::Ok, "{}", s.messages());
            assert_eq!(s.set_real(param.name, 1.0), Fmi3Status::Error);
            assert!(
                s.last_message()
                    .contains("in state ConfigurationMode only structural parameters can be set"),
                "{}",
                s.messages()
            );
            assert_eq!(s.reset(), Fmi3Status::Ok);
            let start: u64 = sp.start_text().unwrap().parse().unwrap();
            let mut n = 0u64;
            // SAFETY: live instance; one reference and one value each.
            unsafe {
                // Outside Configuration Mode a structural parameter is refused...
                assert_eq!(
                    fmi_export::exports3::fmi3SetUInt64::<M>(s.c, &sp.vr, 1, &(start + 1), 1),
                    Fmi3Status::Error
                );
                assert!(
                    s.last_message().contains("ConfigurationMode only"),
                    "{}",
                    s.messages()
                );
                assert_eq!(s.reset(), Fmi3Status::Ok);
                // ...through Int32 too...
                let mut i = 0i32;
                assert_eq!(
                    fmi_export::exports3::fmi3GetInt32::<M>(s.c, &sp.vr, 1, &mut i, 1),
                    Fmi3Status::Error
                );
                assert!(
                    s.last_message().contains("UInt64 structural parameter"),
                    "{}",
                    s.messages()
                );
                assert_eq!(s.reset(), Fmi3Status::Ok);
                // ...and set in it.
                assert_eq!(
                    fmi_export::exports3::fmi3EnterConfigurationMode::<M>(s.c),
                    Fmi3Status::Ok
                );
                assert_eq!(
                    fmi_export::exports3::fmi3SetUInt64::<M>(s.c, &sp.vr, 1, &(start + 1), 1),
                    Fmi3Status::Ok,
                    "{}",
                    s.messages()
                );
                assert_eq!(
                    fmi_export::exports3::fmi3ExitConfigurationMode::<M>(s.c),
                    Fmi3Status::Ok
                );
                assert_eq!(
                    fmi_export::exports3::fmi3GetUInt64::<M>(s.c, &sp.vr, 1, &mut n, 1),
                    Fmi3Status::Ok
                );
            }
            assert_eq!(n, start + 1);
            assert_eq!(s.reset(), Fmi3Status::Ok);
        }
    }
    // A wrong nValues.
    let mut v = [0.0; 2];
    // SAFETY: live instance; `v` has 2 elements, nValues says 2 for one reference.
    let st =
        unsafe { fmi_export::exports3::fmi3GetFloat64::<M>(s.c, &param.vr, 1, v.as_mut_ptr(), 2) };
    assert_eq!(st, Fmi3Status::Error);
    assert!(
        s.last_message()
            .contains("nValues is 2; the 1 value references hold 1 values"),
        "{}",
        s.messages()
    );
    assert_eq!(s.reset(), Fmi3Status::Ok);
    // Outputs before initialisation have no value.
    let out = real_outputs::<M>()[0];
    assert_eq!(s.get_vrs(&[vr::<M>(out)]).0, Fmi3Status::Error);
    assert_eq!(s.reset(), Fmi3Status::Ok);
    // A parameter refused at fmi3ExitInitializationMode: the message of FMI 2.0.
    let two = Hosted::<M>::co_simulation();
    assert_eq!(two.setup(), Fmi2Status::Ok);
    assert_eq!(two.set_real(param.name, f64::NAN), Fmi2Status::Ok);
    assert_eq!(two.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(two.exit_initialization_mode(), Fmi2Status::Error);
    assert_eq!(s.set_real(param.name, f64::NAN), Fmi3Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi3Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi3Status::Error);
    let m2 = two.log().entries().last().unwrap().message.clone();
    let m3 = s.last_message();
    assert_eq!(
        m2.replace("fmi2", "fmi3").replace("`test`", "`test3`"),
        m3,
        "the same refusal"
    );
    // A state derivative is not settable; time is not settable.
    assert_eq!(s.reset(), Fmi3Status::Ok);
    assert_eq!(
        // SAFETY: live instance; one reference and one value.
        unsafe { fmi_export::exports3::fmi3SetFloat64::<M>(s.c, &M::TIME_VR, 1, &1.0, 1) },
        Fmi3Status::Error
    );
    assert!(
        s.last_message().contains("independent variable"),
        "{}",
        s.messages()
    );
    let _ = f;
    // Integers and Booleans read back their start values in Instantiated.
    assert_eq!(s.reset(), Fmi3Status::Ok);
    for v in table::<M>().0 {
        if v.structural {
            continue; // read as UInt64 above
        }
        let mut one = [0i32; 1];
        let mut b = [7u8; 1];
        // SAFETY: live instance; one reference and one value each.
        let st = unsafe {
            match v.base_type() {
                BaseType::Integer => {
                    fmi_export::exports3::fmi3GetInt32::<M>(s.c, &v.vr, 1, one.as_mut_ptr(), 1)
                }
                BaseType::Boolean => {
                    fmi_export::exports3::fmi3GetBoolean::<M>(s.c, &v.vr, 1, b.as_mut_ptr(), 1)
                }
                BaseType::Real => continue,
            }
        };
        assert_eq!(st, Fmi3Status::Ok, "{}: {}", v.name, s.messages());
        if v.base_type() == BaseType::Boolean {
            assert!(b[0] <= 1, "{} is a C bool", v.name);
        }
        assert_eq!(
            if v.base_type() == BaseType::Integer {
                one[0].to_string()
            } else {
                (b[0] == 1).to_string()
            },
            v.start_text().unwrap(),
            "{}",
            v.name
        );
    }
}

/// The last message of an FMI 2.0 instance in FMI 3.0's words: the function, type and state
/// names and the test instance's name.
fn in_fmi3_words(m: &str) -> String {
    [
        ("fmi2GetReal", "fmi3GetFloat64"),
        ("fmi2SetReal", "fmi3SetFloat64"),
        ("fmi2DeSerializeFMUstate", "fmi3DeserializeFMUState"),
        ("fmi2", "fmi3"),
        (" Real variable", " Float64 variable"),
        ("StepComplete", "StepMode"),
        ("`test`", "`test3`"),
    ]
    .iter()
    .fold(m.to_owned(), |m, (a, b)| m.replace(a, b))
}

/// What the FMI 2.0 FMU refuses, the FMI 3.0 FMU refuses with the same message (in FMI
/// 3.0's function and type names): an unknown value reference, a non-finite input, a fixed
/// parameter after initialisation, a bad step size, a communication point that is not the
/// instance's time, a corrupted FMU state.
pub fn check_same_refusals<M: Model>(f: &Fixture) {
    use fmi_export::exports::*;
    use fmi_export::exports3::*;
    type Two<M> = fn(&Hosted<M>) -> Fmi2Status;
    type Three<M> = fn(&Hosted3<M>) -> Fmi3Status;
    let cases: [(&str, Two<M>, Three<M>); 6] = [
        (
            "unknown value reference",
            |s| {
                let mut v = 0.0;
                // SAFETY: live instance; one reference and one value.
                unsafe { fmi2GetReal::<M>(s.c, &(u32::MAX - 1), 1, &mut v) }
            },
            |s| {
                let mut v = 0.0;
                // SAFETY: live instance; one reference and one value.
                unsafe { fmi3GetFloat64::<M>(s.c, &(u32::MAX - 1), 1, &mut v, 1) }
            },
        ),
        (
            "NaN input",
            |s| s.set_inputs(&vec![f64::NAN; table::<M>().inputs().len()]),
            |s| s.set_inputs(&vec![f64::NAN; table::<M>().inputs().len()]),
        ),
        (
            "step size -1",
            |s| s.step(0.0, -1.0),
            |s| s.step(0.0, -1.0).0,
        ),
        (
            "communication point 1 s ahead",
            |s| s.step(1.0, 1e-3),
            |s| s.step(1.0, 1e-3).0,
        ),
        (
            "fixed parameter after initialisation",
            |s| s.set_real(first_real_parameter::<M>().name, 1.0),
            |s| s.set_real(first_real_parameter::<M>().name, 1.0),
        ),
        (
            "corrupted FMU state",
            |s| {
                let saved = s.save();
                let mut size = 0;
                let mut p: fmi_export::types::Fmi2FmuState = std::ptr::null_mut();
                // SAFETY: live instance and state; the buffer has `size` bytes.
                unsafe {
                    fmi2SerializedFMUstateSize::<M>(s.c, saved.ptr(), &mut size);
                    let mut b = vec![0 as fmi_export::types::Fmi2Byte; size];
                    fmi2SerializeFMUstate::<M>(s.c, saved.ptr(), b.as_mut_ptr(), size);
                    b[size / 2] ^= 1;
                    let st = fmi2DeSerializeFMUstate::<M>(s.c, b.as_ptr(), size, &mut p);
                    s.free_state(saved);
                    st
                }
            },
            |s| {
                let saved = s.save();
                let mut b = s.serialize(&saved);
                let n = b.len();
                b[n / 2] ^= 1;
                let st = s.deserialize(&b).0;
                s.free_state(saved);
                st
            },
        ),
    ];
    for (what, two, three) in cases {
        let s2 = Hosted::<M>::co_simulation();
        s2.init(f.parameters);
        let s3 = Hosted3::<M>::co_simulation();
        s3.init(f.parameters);
        assert_eq!(two(&s2), Fmi2Status::Error, "{what}: FMI 2.0");
        assert_eq!(three(&s3), Fmi3Status::Error, "{what}: FMI 3.0");
        let m2 = s2
            .log()
            .entries()
            .last()
            .map(|e| e.message.clone())
            .unwrap_or_default();
        assert_eq!(in_fmi3_words(&m2), s3.last_message(), "{what}");
    }
}

/// Saved, serialized and restored FMU states replay bit for bit; an FMI 2.0 blob is
/// refused by an FMI 3.0 instance and an FMI 3.0 blob by an FMI 2.0 instance.
pub fn check_fmu_states3<M: Model>(f: &Fixture) {
    let names = real_outputs::<M>();
    let s = Hosted3::<M>::co_simulation();
    s.init(f.parameters);
    let h = 1e-3;
    for k in 0..20 {
        assert_eq!(s.set_inputs(&(f.inputs)(k as f64 * h)), Fmi3Status::Ok);
        assert_eq!(s.step(k as f64 * h, h).0, Fmi3Status::Ok);
    }
    let saved = s.save();
    let blob = s.serialize(&saved);
    let run = |s: &Hosted3<M>| {
        let mut rows = Vec::new();
        for k in 20..60 {
            assert_eq!(s.set_inputs(&(f.inputs)(k as f64 * h)), Fmi3Status::Ok);
            assert_eq!(
                s.step(k as f64 * h, h).0,
                Fmi3Status::Ok,
                "{}",
                s.messages()
            );
            rows.push(
                s.get(&names)
                    .iter()
                    .map(|x| x.to_bits())
                    .collect::<Vec<_>>(),
            );
        }
        rows
    };
    let first = run(&s);
    assert_eq!(s.restore(&saved), Fmi3Status::Ok);
    assert_eq!(run(&s), first, "restored");
    let other = Hosted3::<M>::co_simulation();
    let (st, p) = other.deserialize(&blob);
    assert_eq!(st, Fmi3Status::Ok, "{}", other.messages());
    let p = p.expect("a state");
    assert_eq!(other.restore(&p), Fmi3Status::Ok, "{}", other.messages());
    assert_eq!(run(&other), first, "deserialized in another instance");
    other.free_state(p);
    s.free_state(saved);

    // Blobs of the other standard.
    let two = Hosted::<M>::co_simulation();
    let two_blob = fmi_export::serialize::encode::<M>(&fmi_export::instance::Core::default());
    let (st, _) = other.deserialize(&two_blob);
    assert_eq!(st, Fmi3Status::Error);
    assert!(
        other.last_message().contains("instantiation token"),
        "{}",
        other.messages()
    );
    let mut p: Fmi3FmuState = std::ptr::null_mut();
    // SAFETY: live instance; the buffer has the length passed.
    let st = unsafe {
        fmi_export::exports::fmi2DeSerializeFMUstate::<M>(
            two.c,
            blob.as_ptr().cast(),
            blob.len(),
            &mut p,
        )
    };
    assert_eq!(st, Fmi2Status::Error);
    assert!(two.messages().contains("GUID"), "{}", two.messages());
}

/// Random FMI 3.0 call sequences, both interfaces, against the FMI 3.0 state tables (of any
/// calls, and guided: mostly of calls the table allows); the rules issue 25 added to the
/// oracle must each have been exercised (gets in Configuration Mode only by an FMU with
/// structural parameters).
pub fn check_random_sequences3<M: Model>(f: &Fixture) {
    use crate::hostile::{sequence, Session, EVENTS};
    use fmi_export::instance::Standard;
    use fmi_export::types::Fmi2Type;
    let mut events = [0u64; EVENTS.len()];
    for kind in [Fmi2Type::CoSimulation, Fmi2Type::ModelExchange] {
        // Sequences of any calls, and four times as many mostly of calls the table allows
        // (those reach the states after initialisation and stay there).
        for seed in 0..u64::from(f.sequences) * 5 {
            let (what, ops, r) = if seed < u64::from(f.sequences) {
                let ops = sequence(seed ^ 0x3000, 120);
                let r = Session::<M>::with_standard(kind, Standard::Fmi3).run(&ops);
                ("", ops, r)
            } else {
                let (ops, r) = Session::<M>::with_standard(kind, Standard::Fmi3)
                    .run_guided(seed ^ 0x3300, 120);
                (" guided", ops, r)
            };
            match r {
                Ok(r) => events.iter_mut().zip(r.events).for_each(|(a, b)| *a += b),
                Err(v) => panic!(
                    "{kind:?}{what} seed {seed}: {v:?}\nsequence: {:?}",
                    &ops[..=v.index]
                ),
            }
        }
    }
    let structural = table::<M>().0.iter().any(|v| v.structural);
    let seen: Vec<String> = EVENTS
        .iter()
        .zip(events)
        .map(|(e, n)| format!("{e}: {n}"))
        .collect();
    eprintln!("{}: {}", M::MODEL_IDENTIFIER, seen.join(", "));
    for (i, (e, n)) in EVENTS.iter().zip(events).enumerate() {
        let needed = structural || i != 9;
        assert!(
            n > 0 || !needed,
            "{} random sequences per interface never exercised: {e} ({})",
            f.sequences * 5,
            seen.join(", ")
        );
    }
}
