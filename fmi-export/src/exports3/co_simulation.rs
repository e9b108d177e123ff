//! The FMI 3.0 co-simulation functions: fmi3DoStep and what co-simulation with event mode,
//! output derivatives and model partitions would need (not offered).
#![allow(non_snake_case)]

use super::with_instance3;
use crate::exports::ffi::out_ptr;
use crate::instance::{Call, Failure};
use crate::model::Model;
use crate::types3::*;

/// fmi3DoStep: the same step as fmi2DoStep; never asks for event handling or termination
/// and never returns early. `lastSuccessfulTime` is the end of the step; after a discarded
/// or refused step it is the instance's time (a discarded step leaves the FMU in Step Mode
/// at the time before the call, FMI 3.0 section 2.2.3).
///
/// # Safety
/// `c` must be NULL or a live instance; the out-pointers writable.
#[allow(clippy::too_many_arguments)] // the standard's signature
pub unsafe fn fmi3DoStep<M: Model>(
    c: Fmi3Instance,
    current: f64,
    step: f64,
    _no_set_prior: Fmi3Boolean,
    event_handling_needed: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    early_return: *mut Fmi3Boolean,
    last_successful_time: *mut f64,
) -> Fmi3Status {
    with_instance3::<M>(c, "fmi3DoStep", Call::DoStep, |inst| {
        let event = out_ptr(event_handling_needed, "eventHandlingNeeded")?;
        let stop = out_ptr(terminate_simulation, "terminateSimulation")?;
        let early = out_ptr(early_return, "earlyReturn")?;
        let last = out_ptr(last_successful_time, "lastSuccessfulTime")?;
        let r = inst.do_step(current, step);
        *event = FMI3_FALSE;
        *stop = FMI3_FALSE;
        *early = FMI3_FALSE;
        *last = if r.is_ok() {
            inst.core().last_successful_time
        } else {
            inst.time()
        };
        r
    })
}

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi3EnterStepMode<M: Model>(c: Fmi3Instance) -> Fmi3Status {
    with_instance3::<M>(c, "fmi3EnterStepMode", Call::EnterStepMode, |_| Ok(()))
}

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi3GetOutputDerivatives<M: Model>(
    c: Fmi3Instance,
    _vr: *const u32,
    _nvr: usize,
    _orders: *const i32,
    _values: *mut f64,
    _n_values: usize,
) -> Fmi3Status {
    with_instance3::<M>(
        c,
        "fmi3GetOutputDerivatives",
        Call::GetRealOutputDerivatives,
        |_| {
            Err(Failure::error(
                "output derivatives are not provided (maxOutputDerivativeOrder=\"0\")",
            ))
        },
    )
}

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi3ActivateModelPartition<M: Model>(
    c: Fmi3Instance,
    _clock: u32,
    _activation_time: f64,
) -> Fmi3Status {
    with_instance3::<M>(c, "fmi3ActivateModelPartition", Call::NotProvided, |_| {
        Err(Failure::error(
            "scheduled execution is not offered: there are no model partitions",
        ))
    })
}
