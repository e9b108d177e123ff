//! The model-exchange functions: event and continuous-time modes, states, derivatives.
#![allow(non_snake_case)]

use super::ffi::*;
use crate::instance::{Call, Instance};
use crate::model::Model;
use crate::types::*;

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi2EnterEventMode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2EnterEventMode",
        Call::EnterEventMode,
        Instance::<M>::enter_event_mode,
    )
}

/// # Safety
/// `c` must be NULL or a live instance; `event_info` writable.
pub unsafe fn fmi2NewDiscreteStates<M: Model>(
    c: Fmi2Component,
    event_info: *mut Fmi2EventInfo,
) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2NewDiscreteStates",
        Call::NewDiscreteStates,
        |inst| inst.new_discrete_states(out_ptr(event_info, "fmi2EventInfo")?),
    )
}

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi2EnterContinuousTimeMode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2EnterContinuousTimeMode",
        Call::EnterContinuousTimeMode,
        Instance::<M>::enter_continuous_time_mode,
    )
}

/// # Safety
/// `c` must be NULL or a live instance; the out-pointers writable.
pub unsafe fn fmi2CompletedIntegratorStep<M: Model>(
    c: Fmi2Component,
    _no_set_prior: Fmi2Boolean,
    enter_event_mode: *mut Fmi2Boolean,
    terminate: *mut Fmi2Boolean,
) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2CompletedIntegratorStep",
        Call::CompletedIntegratorStep,
        |inst| {
            let event = out_ptr(enter_event_mode, "enterEventMode")?;
            let stop = out_ptr(terminate, "terminateSimulation")?;
            let (e, t) = inst.completed_integrator_step()?;
            *event = if e { FMI2_TRUE } else { FMI2_FALSE };
            *stop = if t { FMI2_TRUE } else { FMI2_FALSE };
            Ok(())
        },
    )
}

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi2SetTime<M: Model>(c: Fmi2Component, time: Fmi2Real) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetTime", Call::SetTime, |inst| inst.set_time(time))
}

/// # Safety
/// `c` must be NULL or a live instance; `x` must hold `nx` elements.
pub unsafe fn fmi2SetContinuousStates<M: Model>(
    c: Fmi2Component,
    x: *const Fmi2Real,
    nx: usize,
) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2SetContinuousStates",
        Call::SetContinuousStates,
        |inst| inst.set_continuous_states(slice(x, nx, "x[]")?),
    )
}

/// # Safety
/// `c` must be NULL or a live instance; `dx` must hold `nx` elements.
pub unsafe fn fmi2GetDerivatives<M: Model>(
    c: Fmi2Component,
    dx: *mut Fmi2Real,
    nx: usize,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetDerivatives", Call::GetDerivatives, |inst| {
        inst.get_derivatives(slice_mut(dx, nx, "derivatives[]")?)
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `z` must hold `ni` elements.
pub unsafe fn fmi2GetEventIndicators<M: Model>(
    c: Fmi2Component,
    z: *mut Fmi2Real,
    ni: usize,
) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2GetEventIndicators",
        Call::GetEventIndicators,
        |inst| inst.get_event_indicators(slice_mut(z, ni, "eventIndicators[]")?),
    )
}

/// # Safety
/// `c` must be NULL or a live instance; `x` must hold `nx` elements.
pub unsafe fn fmi2GetContinuousStates<M: Model>(
    c: Fmi2Component,
    x: *mut Fmi2Real,
    nx: usize,
) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2GetContinuousStates",
        Call::GetContinuousStates,
        |inst| inst.get_continuous_states(slice_mut(x, nx, "x[]")?),
    )
}

/// # Safety
/// `c` must be NULL or a live instance; `x` must hold `nx` elements.
pub unsafe fn fmi2GetNominalsOfContinuousStates<M: Model>(
    c: Fmi2Component,
    x: *mut Fmi2Real,
    nx: usize,
) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2GetNominalsOfContinuousStates",
        Call::GetNominalsOfContinuousStates,
        |inst| inst.get_nominals(slice_mut(x, nx, "x_nominal[]")?),
    )
}
