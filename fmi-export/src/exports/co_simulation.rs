//! The co-simulation functions: input derivatives, fmi2DoStep and the status queries.
#![allow(non_snake_case)]

use std::ffi::c_int;

use super::ffi::*;
use crate::instance::{Call, Failure};
use crate::model::Model;
use crate::types::*;

/// # Safety
/// `c` must be NULL or a live instance; the arrays must hold `nvr` elements.
pub unsafe fn fmi2SetRealInputDerivatives<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    order: *const Fmi2Integer,
    value: *const Fmi2Real,
) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2SetRealInputDerivatives",
        Call::SetRealInputDerivatives,
        |inst| {
            inst.set_real_input_derivatives(
                slice(vr, nvr, "vr[]")?,
                slice(order, nvr, "order[]")?,
                slice(value, nvr, "value[]")?,
            )
        },
    )
}

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi2GetRealOutputDerivatives<M: Model>(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const Fmi2Integer,
    _value: *mut Fmi2Real,
) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2GetRealOutputDerivatives",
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
pub unsafe fn fmi2DoStep<M: Model>(
    c: Fmi2Component,
    current: Fmi2Real,
    step: Fmi2Real,
    _no_set_prior: Fmi2Boolean,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2DoStep", Call::DoStep, |inst| {
        inst.do_step(current, step)
    })
}

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi2CancelStep<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2CancelStep", Call::CancelStep, |_| Ok(()))
}

/// # Safety
/// `c` must be NULL or a live instance; `value` writable.
pub unsafe fn fmi2GetStatus<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Status,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetStatus", Call::GetStatus, |inst| {
        *out_ptr(value, "value")? = inst.status(status_kind(kind)?)?;
        Ok(())
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `value` writable.
pub unsafe fn fmi2GetRealStatus<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetRealStatus", Call::GetStatus, |inst| {
        *out_ptr(value, "value")? = inst.real_status(status_kind(kind)?)?;
        Ok(())
    })
}

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi2GetIntegerStatus<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    _value: *mut Fmi2Integer,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetIntegerStatus", Call::GetStatus, |_| {
        status_kind(kind)?;
        Err(Failure::discard(format!(
            "no Integer status is defined in FMI 2.0, asked for kind {kind}"
        )))
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `value` writable.
pub unsafe fn fmi2GetBooleanStatus<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetBooleanStatus", Call::GetStatus, |inst| {
        *out_ptr(value, "value")? = if inst.boolean_status(status_kind(kind)?)? {
            FMI2_TRUE
        } else {
            FMI2_FALSE
        };
        Ok(())
    })
}

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi2GetStringStatus<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetStringStatus", Call::GetStatus, |_| {
        status_kind(kind)?;
        Err(Failure::discard(format!("fmi2GetStringStatus: no step is ever pending (steps are synchronous), asked for kind {kind}")))
    })
}
