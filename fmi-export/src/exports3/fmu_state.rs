//! FMI 3.0 FMU states: the same saved states and blobs as FMI 2.0's (the blobs stamped with
//! the instantiation token, so that neither standard's FMU takes the other's).
#![allow(non_snake_case)]

use crate::exports::fmu_state as shared;
use crate::model::Model;
use crate::types3::*;

/// # Safety
/// `c` must be NULL or a live instance; `state` must be writable.
pub unsafe fn fmi3GetFMUState<M: Model>(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
    // SAFETY: the same contract as FMI 2.0's.
    unsafe { shared::get_state::<M>(c, "fmi3GetFMUState", state) }.into()
}

/// # Safety
/// `c` must be NULL or a live instance; `state` from fmi3GetFMUState or
/// fmi3DeserializeFMUState.
pub unsafe fn fmi3SetFMUState<M: Model>(c: Fmi3Instance, state: Fmi3FmuState) -> Fmi3Status {
    // SAFETY: the same contract as FMI 2.0's.
    unsafe { shared::set_state::<M>(c, "fmi3SetFMUState", state) }.into()
}

/// # Safety
/// `c` must be NULL or a live instance; `state` must point to NULL or a saved state.
pub unsafe fn fmi3FreeFMUState<M: Model>(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
    // SAFETY: the same contract as FMI 2.0's.
    unsafe { shared::free_state::<M>(c, "fmi3FreeFMUState", state) }.into()
}

/// # Safety
/// `c` must be NULL or a live instance; `size` must be writable.
pub unsafe fn fmi3SerializedFMUStateSize<M: Model>(
    c: Fmi3Instance,
    state: Fmi3FmuState,
    size: *mut usize,
) -> Fmi3Status {
    // SAFETY: the same contract as FMI 2.0's.
    unsafe { shared::serialized_size::<M>(c, "fmi3SerializedFMUStateSize", state, size) }.into()
}

/// # Safety
/// `c` must be NULL or a live instance; `bytes` must hold `size` bytes.
pub unsafe fn fmi3SerializeFMUState<M: Model>(
    c: Fmi3Instance,
    state: Fmi3FmuState,
    bytes: *mut u8,
    size: usize,
) -> Fmi3Status {
    // SAFETY: the same contract as FMI 2.0's.
    unsafe { shared::serialize_state::<M>(c, "fmi3SerializeFMUState", state, bytes, size) }.into()
}

/// # Safety
/// `c` must be NULL or a live instance; `bytes` must hold `size` bytes; `state` writable.
pub unsafe fn fmi3DeserializeFMUState<M: Model>(
    c: Fmi3Instance,
    bytes: *const u8,
    size: usize,
    state: *mut Fmi3FmuState,
) -> Fmi3Status {
    // SAFETY: the same contract as FMI 2.0's.
    unsafe { shared::deserialize_state::<M>(c, "fmi3DeserializeFMUState", bytes, size, state) }
        .into()
}
