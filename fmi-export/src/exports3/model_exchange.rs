//! The FMI 3.0 model-exchange functions: event and continuous-time modes, states and
//! derivatives (the model has no events and no event indicators).
#![allow(non_snake_case)]

use super::with_instance3;
use crate::exports::ffi::{out_ptr, slice, slice_mut};
use crate::instance::{Call, Failure, Instance};
use crate::model::{Model, States};
use crate::types3::*;

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi3EnterContinuousTimeMode<M: Model>(c: Fmi3Instance) -> Fmi3Status {
    with_instance3::<M>(
        c,
        "fmi3EnterContinuousTimeMode",
        Call::EnterContinuousTimeMode,
        Instance::<M>::enter_continuous_time_mode,
    )
}

/// # Safety
/// `c` must be NULL or a live instance; the out-pointers writable.
pub unsafe fn fmi3CompletedIntegratorStep<M: Model>(
    c: Fmi3Instance,
    _no_set_prior: Fmi3Boolean,
    enter_event_mode: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
) -> Fmi3Status {
    with_instance3::<M>(
        c,
        "fmi3CompletedIntegratorStep",
        Call::CompletedIntegratorStep,
        |inst| {
            let event = out_ptr(enter_event_mode, "enterEventMode")?;
            let stop = out_ptr(terminate_simulation, "terminateSimulation")?;
            let (e, t) = inst.completed_integrator_step()?;
            *event = u8::from(e);
            *stop = u8::from(t);
            Ok(())
        },
    )
}

/// fmi3UpdateDiscreteStates: nothing changes, no further iteration and no time event.
///
/// # Safety
/// `c` must be NULL or a live instance; the out-pointers writable.
pub unsafe fn fmi3UpdateDiscreteStates<M: Model>(
    c: Fmi3Instance,
    discrete_states_need_update: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    nominals_changed: *mut Fmi3Boolean,
    values_changed: *mut Fmi3Boolean,
    next_event_time_defined: *mut Fmi3Boolean,
    next_event_time: *mut f64,
) -> Fmi3Status {
    with_instance3::<M>(
        c,
        "fmi3UpdateDiscreteStates",
        Call::NewDiscreteStates,
        |_| {
            for (p, what) in [
                (discrete_states_need_update, "discreteStatesNeedUpdate"),
                (terminate_simulation, "terminateSimulation"),
                (nominals_changed, "nominalsOfContinuousStatesChanged"),
                (values_changed, "valuesOfContinuousStatesChanged"),
                (next_event_time_defined, "nextEventTimeDefined"),
            ] {
                *out_ptr(p, what)? = FMI3_FALSE;
            }
            *out_ptr(next_event_time, "nextEventTime")? = 0.0;
            Ok(())
        },
    )
}

/// fmi3EvaluateDiscreteStates: for clocked partitions; the model has none.
///
/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi3EvaluateDiscreteStates<M: Model>(c: Fmi3Instance) -> Fmi3Status {
    with_instance3::<M>(c, "fmi3EvaluateDiscreteStates", Call::NotProvided, |_| {
        Err(Failure::error(
            "there are no discrete states or clocks to evaluate",
        ))
    })
}

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi3SetTime<M: Model>(c: Fmi3Instance, time: f64) -> Fmi3Status {
    with_instance3::<M>(c, "fmi3SetTime", Call::SetTime, |inst| inst.set_time(time))
}

/// # Safety
/// `c` must be NULL or a live instance; `x` must hold `nx` elements.
pub unsafe fn fmi3SetContinuousStates<M: Model>(
    c: Fmi3Instance,
    x: *const f64,
    nx: usize,
) -> Fmi3Status {
    with_instance3::<M>(
        c,
        "fmi3SetContinuousStates",
        Call::SetContinuousStates,
        |inst| inst.set_continuous_states(slice(x, nx, "continuousStates[]")?),
    )
}

/// # Safety
/// `c` must be NULL or a live instance; `dx` must hold `nx` elements.
pub unsafe fn fmi3GetContinuousStateDerivatives<M: Model>(
    c: Fmi3Instance,
    dx: *mut f64,
    nx: usize,
) -> Fmi3Status {
    with_instance3::<M>(
        c,
        "fmi3GetContinuousStateDerivatives",
        Call::GetDerivatives,
        |inst| inst.get_derivatives(slice_mut(dx, nx, "derivatives[]")?),
    )
}

/// # Safety
/// `c` must be NULL or a live instance; `z` must hold `nz` elements.
pub unsafe fn fmi3GetEventIndicators<M: Model>(
    c: Fmi3Instance,
    z: *mut f64,
    nz: usize,
) -> Fmi3Status {
    with_instance3::<M>(
        c,
        "fmi3GetEventIndicators",
        Call::GetEventIndicators,
        |inst| inst.get_event_indicators(slice_mut(z, nz, "eventIndicators[]")?),
    )
}

/// # Safety
/// `c` must be NULL or a live instance; `x` must hold `nx` elements.
pub unsafe fn fmi3GetContinuousStates<M: Model>(
    c: Fmi3Instance,
    x: *mut f64,
    nx: usize,
) -> Fmi3Status {
    with_instance3::<M>(
        c,
        "fmi3GetContinuousStates",
        Call::GetContinuousStates,
        |inst| inst.get_continuous_states(slice_mut(x, nx, "continuousStates[]")?),
    )
}

/// # Safety
/// `c` must be NULL or a live instance; `x` must hold `nx` elements.
pub unsafe fn fmi3GetNominalsOfContinuousStates<M: Model>(
    c: Fmi3Instance,
    x: *mut f64,
    nx: usize,
) -> Fmi3Status {
    with_instance3::<M>(
        c,
        "fmi3GetNominalsOfContinuousStates",
        Call::GetNominalsOfContinuousStates,
        |inst| inst.get_nominals(slice_mut(x, nx, "nominals[]")?),
    )
}

/// # Safety
/// `c` must be NULL or a live instance; `n` writable.
pub unsafe fn fmi3GetNumberOfEventIndicators<M: Model>(
    c: Fmi3Instance,
    n: *mut usize,
) -> Fmi3Status {
    with_instance3::<M>(
        c,
        "fmi3GetNumberOfEventIndicators",
        Call::GetNumberOf,
        |_| {
            *out_ptr(n, "nEventIndicators")? = 0;
            Ok(())
        },
    )
}

/// # Safety
/// `c` must be NULL or a live instance; `n` writable.
pub unsafe fn fmi3GetNumberOfContinuousStates<M: Model>(
    c: Fmi3Instance,
    n: *mut usize,
) -> Fmi3Status {
    with_instance3::<M>(
        c,
        "fmi3GetNumberOfContinuousStates",
        Call::GetNumberOf,
        |_| {
            *out_ptr(n, "nContinuousStates")? = M::States::LEN;
            Ok(())
        },
    )
}
