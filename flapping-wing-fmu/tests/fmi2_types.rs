//! The hand-written C types of `fmi2::types` against the bindgen-generated ones of the
//! standard's headers (`fmi-sys`).

use flapping_wing_fmu::types::*;
use fmi_sys::fmi2 as off;
use std::mem::{align_of, offset_of, size_of};

#[test]
fn scalar_types_match_the_headers() {
    assert_eq!(size_of::<Fmi2Real>(), size_of::<off::fmi2Real>());
    assert_eq!(size_of::<Fmi2Integer>(), size_of::<off::fmi2Integer>());
    assert_eq!(size_of::<Fmi2Boolean>(), size_of::<off::fmi2Boolean>());
    assert_eq!(
        size_of::<Fmi2ValueReference>(),
        size_of::<off::fmi2ValueReference>()
    );
    assert_eq!(size_of::<Fmi2Byte>(), size_of::<off::fmi2Byte>());
    assert_eq!(size_of::<Fmi2String>(), size_of::<off::fmi2String>());
    assert_eq!(size_of::<Fmi2Status>(), size_of::<off::fmi2Status>());
    assert_eq!(FMI2_TRUE, off::fmi2True as Fmi2Boolean);
    assert_eq!(FMI2_FALSE, off::fmi2False as Fmi2Boolean);
    assert_eq!(FMI2_VERSION, off::fmi2Version);
    assert_eq!(FMI2_TYPES_PLATFORM, off::fmi2TypesPlatform);
}

#[test]
fn enum_values_match_the_headers() {
    assert_eq!(Fmi2Status::Ok as u32, off::fmi2Status_fmi2OK);
    assert_eq!(Fmi2Status::Warning as u32, off::fmi2Status_fmi2Warning);
    assert_eq!(Fmi2Status::Discard as u32, off::fmi2Status_fmi2Discard);
    assert_eq!(Fmi2Status::Error as u32, off::fmi2Status_fmi2Error);
    assert_eq!(Fmi2Status::Fatal as u32, off::fmi2Status_fmi2Fatal);
    assert_eq!(Fmi2Status::Pending as u32, off::fmi2Status_fmi2Pending);
    assert_eq!(
        Fmi2Type::ModelExchange as u32,
        off::fmi2Type_fmi2ModelExchange
    );
    assert_eq!(
        Fmi2Type::CoSimulation as u32,
        off::fmi2Type_fmi2CoSimulation
    );
    assert_eq!(
        Fmi2StatusKind::DoStepStatus as u32,
        off::fmi2StatusKind_fmi2DoStepStatus
    );
    assert_eq!(
        Fmi2StatusKind::PendingStatus as u32,
        off::fmi2StatusKind_fmi2PendingStatus
    );
    assert_eq!(
        Fmi2StatusKind::LastSuccessfulTime as u32,
        off::fmi2StatusKind_fmi2LastSuccessfulTime
    );
    assert_eq!(
        Fmi2StatusKind::Terminated as u32,
        off::fmi2StatusKind_fmi2Terminated
    );
}

#[test]
fn structs_have_the_headers_layout() {
    type Cb = Fmi2CallbackFunctions;
    type OffCb = off::fmi2CallbackFunctions;
    assert_eq!(size_of::<Cb>(), size_of::<OffCb>());
    assert_eq!(align_of::<Cb>(), align_of::<OffCb>());
    assert_eq!(offset_of!(Cb, logger), offset_of!(OffCb, logger));
    assert_eq!(
        offset_of!(Cb, allocate_memory),
        offset_of!(OffCb, allocateMemory)
    );
    assert_eq!(offset_of!(Cb, free_memory), offset_of!(OffCb, freeMemory));
    assert_eq!(
        offset_of!(Cb, step_finished),
        offset_of!(OffCb, stepFinished)
    );
    assert_eq!(
        offset_of!(Cb, component_environment),
        offset_of!(OffCb, componentEnvironment)
    );

    type Ev = Fmi2EventInfo;
    type OffEv = off::fmi2EventInfo;
    assert_eq!(size_of::<Ev>(), size_of::<OffEv>());
    assert_eq!(
        offset_of!(Ev, new_discrete_states_needed),
        offset_of!(OffEv, newDiscreteStatesNeeded)
    );
    assert_eq!(
        offset_of!(Ev, terminate_simulation),
        offset_of!(OffEv, terminateSimulation)
    );
    assert_eq!(
        offset_of!(Ev, nominals_of_continuous_states_changed),
        offset_of!(OffEv, nominalsOfContinuousStatesChanged)
    );
    assert_eq!(
        offset_of!(Ev, values_of_continuous_states_changed),
        offset_of!(OffEv, valuesOfContinuousStatesChanged)
    );
    assert_eq!(
        offset_of!(Ev, next_event_time_defined),
        offset_of!(OffEv, nextEventTimeDefined)
    );
    assert_eq!(
        offset_of!(Ev, next_event_time),
        offset_of!(OffEv, nextEventTime)
    );
}

/// fmi2FreeInstance, whose signature has no enum, coerces to the header's type; the other
/// functions differ from the headers only in taking or returning the enums, whose sizes and
/// values are checked above.
#[test]
fn exported_functions_have_the_headers_signatures() {
    mod e {
        fmi_export::export_fmi2!(flapping_wing_fmu::VehicleFmu);
    }
    let _: unsafe extern "C" fn() -> *const std::ffi::c_char = e::fmi2GetVersion;
    let _: unsafe extern "C" fn() -> *const std::ffi::c_char = e::fmi2GetTypesPlatform;
    let _: off::fmi2FreeInstanceTYPE = Some(e::fmi2FreeInstance);
    assert_eq!(
        size_of::<off::fmi2StatusKind>(),
        size_of::<std::ffi::c_int>()
    );
    assert_eq!(size_of::<off::fmi2Type>(), size_of::<std::ffi::c_int>());
}
