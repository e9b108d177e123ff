//! Saved FMU states: fmi2GetFMUstate and its companions, and what an `fmi2FMUstate` (or an
//! `fmi3FMUState`) points to. The FMI 3.0 functions call the same helpers.
#![allow(non_snake_case)]

use super::ffi::*;
use crate::instance::{Call, CallResult, Core, Failure, Standard};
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

/// fmi2GetFMUstate and fmi3GetFMUState: `name` is the function's name in messages.
///
/// # Safety
/// `c` must be NULL or a live instance; `state` must be writable.
pub(crate) unsafe fn get_state<M: Model>(
    c: Fmi2Component,
    name: &str,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    with_instance::<M>(c, name, Call::GetFmuState, |inst| {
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

/// fmi2SetFMUstate and fmi3SetFMUState.
///
/// # Safety
/// `c` must be NULL or a live instance; `state` from a get or deserialize function.
pub(crate) unsafe fn set_state<M: Model>(
    c: Fmi2Component,
    name: &str,
    state: Fmi2FmuState,
) -> Fmi2Status {
    with_instance::<M>(c, name, Call::SetFmuState, |inst| {
        let s = saved::<M>(state)?;
        inst.restore(&s.core)
    })
}

/// fmi2FreeFMUstate and fmi3FreeFMUState.
///
/// # Safety
/// `c` must be NULL or a live instance; `state` must point to NULL or a saved state.
pub(crate) unsafe fn free_state<M: Model>(
    c: Fmi2Component,
    name: &str,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    with_instance::<M>(c, name, Call::FreeFmuState, |_| {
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

/// fmi2SerializedFMUstateSize and fmi3SerializedFMUStateSize.
///
/// # Safety
/// `c` must be NULL or a live instance; `size` must be writable.
pub(crate) unsafe fn serialized_size<M: Model>(
    c: Fmi2Component,
    name: &str,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    with_instance::<M>(c, name, Call::SerializedFmuStateSize, |inst| {
        let blob = serialize::encode_for::<M>(&saved::<M>(state)?.core, inst.standard());
        *out_ptr(size, "size")? = blob.len();
        Ok(())
    })
}

/// fmi2SerializeFMUstate and fmi3SerializeFMUState; `size_fn` names the size function.
///
/// # Safety
/// `c` must be NULL or a live instance; `bytes` must hold `size` bytes.
pub(crate) unsafe fn serialize_state<M: Model>(
    c: Fmi2Component,
    name: &str,
    state: Fmi2FmuState,
    bytes: *mut u8,
    size: usize,
) -> Fmi2Status {
    with_instance::<M>(c, name, Call::SerializeFmuState, |inst| {
        let blob = serialize::encode_for::<M>(&saved::<M>(state)?.core, inst.standard());
        if size != blob.len() {
            return Err(Failure::error(format!(
                "size is {size}; {} gave {}",
                match inst.standard() {
                    Standard::Fmi2 => "fmi2SerializedFMUstateSize",
                    Standard::Fmi3 => "fmi3SerializedFMUStateSize",
                },
                blob.len()
            )));
        }
        let out = slice_mut(bytes, size, "serializedState[]")?;
        out.copy_from_slice(&blob);
        Ok(())
    })
}

/// fmi2DeSerializeFMUstate and fmi3DeserializeFMUState.
///
/// # Safety
/// `c` must be NULL or a live instance; `bytes` must hold `size` bytes; `state` writable.
pub(crate) unsafe fn deserialize_state<M: Model>(
    c: Fmi2Component,
    name: &str,
    bytes: *const u8,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    with_instance::<M>(c, name, Call::DeSerializeFmuState, |inst| {
        let out = out_ptr(state, "FMUstate")?;
        let core =
            serialize::decode_for::<M>(slice(bytes, size, "serializedState[]")?, inst.standard())
                .map_err(Failure::error)?;
        if out.is_null() {
            *out = new_state(core);
        } else {
            saved::<M>(*out)?;
            // SAFETY: checked to be one of ours; the host hands it over to be overwritten.
            unsafe { (*(*out as *mut SavedState<M>)).core = core };
        }
        Ok(())
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `state` must be writable.
pub unsafe fn fmi2GetFMUstate<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    // SAFETY: the same contract.
    unsafe { get_state::<M>(c, "fmi2GetFMUstate", state) }
}

/// # Safety
/// `c` must be NULL or a live instance; `state` from fmi2GetFMUstate or
/// fmi2DeSerializeFMUstate.
pub unsafe fn fmi2SetFMUstate<M: Model>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    // SAFETY: the same contract.
    unsafe { set_state::<M>(c, "fmi2SetFMUstate", state) }
}

/// # Safety
/// `c` must be NULL or a live instance; `state` must point to NULL or a saved state.
pub unsafe fn fmi2FreeFMUstate<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    // SAFETY: the same contract.
    unsafe { free_state::<M>(c, "fmi2FreeFMUstate", state) }
}

/// # Safety
/// `c` must be NULL or a live instance; `size` must be writable.
pub unsafe fn fmi2SerializedFMUstateSize<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    // SAFETY: the same contract.
    unsafe { serialized_size::<M>(c, "fmi2SerializedFMUstateSize", state, size) }
}

/// # Safety
/// `c` must be NULL or a live instance; `bytes` must hold `size` bytes.
pub unsafe fn fmi2SerializeFMUstate<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    // SAFETY: the same contract.
    unsafe { serialize_state::<M>(c, "fmi2SerializeFMUstate", state, bytes.cast::<u8>(), size) }
}

/// # Safety
/// `c` must be NULL or a live instance; `bytes` must hold `size` bytes; `state` writable.
pub unsafe fn fmi2DeSerializeFMUstate<M: Model>(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    // SAFETY: the same contract.
    unsafe {
        deserialize_state::<M>(
            c,
            "fmi2DeSerializeFMUstate",
            bytes.cast::<u8>(),
            size,
            state,
        )
    }
}
