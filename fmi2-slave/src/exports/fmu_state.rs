//! Saved FMU states: fmi2GetFMUstate and its companions, and what an `fmi2FMUstate`
//! points to.
#![allow(non_snake_case)]

use super::ffi::*;
use crate::instance::{Call, CallResult, Core, Failure};
use crate::model::Model;
use crate::serialize;
use crate::types::*;

/// What an `fmi2FMUstate` points to.
struct SavedState<M: Model> {
    magic: u64,
    core: Core<M>,
}

const SAVED_MAGIC: u64 = 0x464c_4150_5354_4154;

fn saved<'a, M: Model>(state: Fmi2FmuState) -> CallResult<&'a SavedState<M>> {
    if state.is_null() {
        return Err(Failure::error("FMUstate is NULL"));
    }
    // SAFETY: a non-NULL FMUstate was created by fmi2GetFMUstate or fmi2DeSerializeFMUstate
    // (Box::into_raw of a SavedState) and not yet freed (standard).
    let s = unsafe { &*(state as *const SavedState<M>) };
    if s.magic != SAVED_MAGIC {
        return Err(Failure::error("FMUstate was not made by this FMU"));
    }
    Ok(s)
}

fn new_state<M: Model>(core: Core<M>) -> Fmi2FmuState {
    Box::into_raw(Box::new(SavedState {
        magic: SAVED_MAGIC,
        core,
    })) as Fmi2FmuState
}

/// # Safety
/// `c` must be NULL or a live instance; `state` must be writable.
pub unsafe fn fmi2GetFMUstate<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetFMUstate", Call::GetFmuState, |inst| {
        let out = out_ptr(state, "FMUstate")?;
        if out.is_null() {
            *out = new_state(inst.core().clone());
        } else {
            // The host passes an earlier state to be overwritten (FMI 2.0, 2.1.8).
            saved::<M>(*out)?;
            // SAFETY: checked above that it is one of ours, and the host gives it to us.
            unsafe { (*(*out as *mut SavedState<M>)).core = inst.core().clone() };
        }
        Ok(())
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `state` from fmi2GetFMUstate or
/// fmi2DeSerializeFMUstate.
pub unsafe fn fmi2SetFMUstate<M: Model>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetFMUstate", Call::SetFmuState, |inst| {
        let s = saved::<M>(state)?;
        inst.restore(&s.core)
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `state` must point to NULL or a saved state.
pub unsafe fn fmi2FreeFMUstate<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    with_instance::<M>(c, "fmi2FreeFMUstate", Call::FreeFmuState, |_| {
        let p = out_ptr(state, "FMUstate")?;
        if p.is_null() {
            return Ok(());
        }
        saved::<M>(*p)?;
        // SAFETY: checked to be one of ours (Box::into_raw in new_state); freed once, then NULLed.
        drop(unsafe { Box::from_raw(*p as *mut SavedState<M>) });
        *p = std::ptr::null_mut();
        Ok(())
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `size` must be writable.
pub unsafe fn fmi2SerializedFMUstateSize<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2SerializedFMUstateSize",
        Call::SerializedFmuStateSize,
        |_| {
            *out_ptr(size, "size")? = serialize::encode::<M>(&saved::<M>(state)?.core).len();
            Ok(())
        },
    )
}

/// # Safety
/// `c` must be NULL or a live instance; `bytes` must hold `size` bytes.
pub unsafe fn fmi2SerializeFMUstate<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SerializeFMUstate", Call::SerializeFmuState, |_| {
        let blob = serialize::encode::<M>(&saved::<M>(state)?.core);
        if size != blob.len() {
            return Err(Failure::error(format!(
                "size is {size}; fmi2SerializedFMUstateSize gave {}",
                blob.len()
            )));
        }
        let out = slice_mut(bytes.cast::<u8>(), size, "serializedState[]")?;
        out.copy_from_slice(&blob);
        Ok(())
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `bytes` must hold `size` bytes; `state` writable.
pub unsafe fn fmi2DeSerializeFMUstate<M: Model>(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2DeSerializeFMUstate",
        Call::DeSerializeFmuState,
        |_| {
            let out = out_ptr(state, "FMUstate")?;
            let core =
                serialize::decode::<M>(slice(bytes.cast::<u8>(), size, "serializedState[]")?)
                    .map_err(Failure::error)?;
            if out.is_null() {
                *out = new_state(core);
            } else {
                saved::<M>(*out)?;
                // SAFETY: checked to be one of ours; the host hands it over to be overwritten.
                unsafe { (*(*out as *mut SavedState<M>)).core = core };
            }
            Ok(())
        },
    )
}
