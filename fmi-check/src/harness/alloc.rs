//! No allocation in a get or set of a scalar: [`Counting`], a global allocator that counts
//! the allocations of each thread (a test binary installs it with `#[global_allocator]`),
//! and [`check_scalar_get_set_allocates_nothing`], which counts them around every get and
//! set of every scalar variable of a model, through the C functions of both standards.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use fmi_export::exports::*;
use fmi_export::exports3::*;
use fmi_export::instance::{table, Instance, Quiet, Standard};
use fmi_export::model::Model;
use fmi_export::types::*;
use fmi_export::types3::*;
use fmi_export::variables::{Access, Variable};

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

/// The system allocator, counting the allocations (and reallocations) of each thread.
pub struct Counting;

fn count() {
    // A thread being torn down has no counter left: nothing to count there.
    let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
}

// SAFETY: every call is passed on to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: the caller's contract, passed on.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: as above.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: as above.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: as above.
        unsafe { System.dealloc(ptr, layout) }
    }
}

/// How many allocations this thread made so far (0 unless [`Counting`] is the global
/// allocator).
pub fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

/// One instance of `M` for `standard` behind a raw pointer, as the instantiate functions
/// make it, with logging off (freed on drop).
struct Raw<M: Model> {
    c: Fmi2Component,
    _m: std::marker::PhantomData<M>,
}

impl<M: Model> Raw<M> {
    fn new(standard: Standard) -> Self {
        let inst = Instance::<M>::with_standard(
            "alloc",
            Fmi2Type::CoSimulation,
            standard,
            Box::new(Quiet),
            false,
        );
        Self {
            c: Box::into_raw(Box::new(inst)) as Fmi2Component,
            _m: std::marker::PhantomData,
        }
    }
}

impl<M: Model> Drop for Raw<M> {
    fn drop(&mut self) {
        // SAFETY: `c` came from Box::into_raw in `new` and is freed only here.
        unsafe { fmi2FreeInstance::<M>(self.c) };
    }
}

/// The call `f` (a get or set of `what`) twice: the first may allocate what a process or an
/// instance makes once; the second must return OK and allocate nothing.
fn twice(what: &str, mut f: impl FnMut() -> Fmi2Status) {
    let s = f();
    assert_eq!(s, Fmi2Status::Ok, "{what}");
    let before = allocations();
    assert_eq!(f(), Fmi2Status::Ok, "{what}");
    let n = allocations() - before;
    assert_eq!(n, 0, "{what} made {n} allocations");
}

fn ok3(s: Fmi3Status) -> Fmi2Status {
    match s {
        Fmi3Status::Ok => Fmi2Status::Ok,
        _ => Fmi2Status::Error,
    }
}

/// The value a variable starts with: (Real, Integer, Boolean) as the one that applies.
fn start<M: Model>(v: &Variable<M::Settings, M::Outputs>) -> Option<(f64, i32, bool)> {
    let s = M::Settings::default();
    match v.access {
        Access::RealParameter { get, .. } => Some((get(&s), 0, false)),
        Access::RealInput { start } => Some((start(), 0, false)),
        Access::IntegerParameter { get, .. } => Some((0.0, get(&s), false)),
        Access::BooleanParameter { get, .. } => Some((0.0, 0, get(&s))),
        _ => None,
    }
}

/// Sets `v` to `(x, n, b)` (the one of its type) in both standards, on `c2` (FMI 2.0) and
/// `c3` (FMI 3.0; a structural parameter in Configuration Mode).
fn set_one<M: Model>(
    c2: Fmi2Component,
    c3: Fmi3Instance,
    v: &Variable<M::Settings, M::Outputs>,
    (x, n, b): (f64, i32, bool),
) {
    let (vr, name) = (v.vr, v.name);
    let (b2, b3) = (Fmi2Boolean::from(b), Fmi3Boolean::from(b));
    let n3 = u64::try_from(n).unwrap_or(0);
    // SAFETY: both instances are live; every array holds the one value passed.
    unsafe {
        match v.access {
            Access::RealParameter { .. } | Access::RealInput { .. } => {
                twice(&format!("fmi2SetReal({name})"), || {
                    fmi2SetReal::<M>(c2, &vr, 1, &x)
                });
                twice(&format!("fmi3SetFloat64({name})"), || {
                    ok3(fmi3SetFloat64::<M>(c3, &vr, 1, &x, 1))
                });
            }
            Access::IntegerParameter { .. } => {
                twice(&format!("fmi2SetInteger({name})"), || {
                    fmi2SetInteger::<M>(c2, &vr, 1, &n)
                });
                if v.structural {
                    assert_eq!(fmi3EnterConfigurationMode::<M>(c3), Fmi3Status::Ok);
                    twice(&format!("fmi3SetUInt64({name})"), || {
                        ok3(fmi3SetUInt64::<M>(c3, &vr, 1, &n3, 1))
                    });
                    assert_eq!(fmi3ExitConfigurationMode::<M>(c3), Fmi3Status::Ok);
                } else {
                    twice(&format!("fmi3SetInt32({name})"), || {
                        ok3(fmi3SetInt32::<M>(c3, &vr, 1, &n, 1))
                    });
                }
            }
            Access::BooleanParameter { .. } => {
                twice(&format!("fmi2SetBoolean({name})"), || {
                    fmi2SetBoolean::<M>(c2, &vr, 1, &b2)
                });
                twice(&format!("fmi3SetBoolean({name})"), || {
                    ok3(fmi3SetBoolean::<M>(c3, &vr, 1, &b3, 1))
                });
            }
            _ => {}
        }
    }
}

/// Reads `v` in both standards, on `c2` (FMI 2.0) and `c3` (FMI 3.0).
fn get_one<M: Model>(c2: Fmi2Component, c3: Fmi3Instance, v: &Variable<M::Settings, M::Outputs>) {
    let (vr, name) = (v.vr, v.name);
    let (mut x, mut n, mut n3, mut b2, mut b3) =
        (0.0, 0i32, 0u64, 0 as Fmi2Boolean, 0 as Fmi3Boolean);
    // SAFETY: both instances are live; every array holds the one value passed.
    unsafe {
        match v.access {
            Access::IntegerParameter { .. } => {
                twice(&format!("fmi2GetInteger({name})"), || {
                    fmi2GetInteger::<M>(c2, &vr, 1, &mut n)
                });
                if v.structural {
                    twice(&format!("fmi3GetUInt64({name})"), || {
                        ok3(fmi3GetUInt64::<M>(c3, &vr, 1, &mut n3, 1))
                    });
                } else {
                    twice(&format!("fmi3GetInt32({name})"), || {
                        ok3(fmi3GetInt32::<M>(c3, &vr, 1, &mut n, 1))
                    });
                }
            }
            Access::BooleanParameter { .. } => {
                twice(&format!("fmi2GetBoolean({name})"), || {
                    fmi2GetBoolean::<M>(c2, &vr, 1, &mut b2)
                });
                twice(&format!("fmi3GetBoolean({name})"), || {
                    ok3(fmi3GetBoolean::<M>(c3, &vr, 1, &mut b3, 1))
                });
            }
            _ => {
                twice(&format!("fmi2GetReal({name})"), || {
                    fmi2GetReal::<M>(c2, &vr, 1, &mut x)
                });
                twice(&format!("fmi3GetFloat64({name})"), || {
                    ok3(fmi3GetFloat64::<M>(c3, &vr, 1, &mut x, 1))
                });
            }
        }
    }
}

/// Every get and set of one scalar, through the C functions of both standards, allocates
/// nothing: each parameter and input set to its start value before initialisation, each
/// variable read and each input set after it. The test binary must install [`Counting`]
/// as its global allocator (the check fails if it counts nothing at all).
pub fn check_scalar_get_set_allocates_nothing<M: Model>() {
    let begin = allocations();
    let two = Raw::<M>::new(Standard::Fmi2);
    let three = Raw::<M>::new(Standard::Fmi3);
    assert!(
        allocations() > begin,
        "the test binary does not count allocations: install fmi_check::harness::alloc::Counting as #[global_allocator]"
    );
    let (c2, c3) = (two.c, three.c as Fmi3Instance);
    let t = table::<M>();
    for v in t.0 {
        if let Some(value) = start::<M>(v) {
            set_one::<M>(c2, c3, v, value);
        }
    }
    // SAFETY: both instances are live.
    unsafe {
        assert_eq!(
            fmi2SetupExperiment::<M>(c2, 0, 0.0, 0.0, 0, 0.0),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2EnterInitializationMode::<M>(c2), Fmi2Status::Ok);
        assert_eq!(fmi2ExitInitializationMode::<M>(c2), Fmi2Status::Ok);
        assert_eq!(
            fmi3EnterInitializationMode::<M>(c3, 0, 0.0, 0.0, 0, 0.0),
            Fmi3Status::Ok
        );
        assert_eq!(fmi3ExitInitializationMode::<M>(c3), Fmi3Status::Ok);
    }
    for v in t.0 {
        get_one::<M>(c2, c3, v);
        if let (Access::RealInput { .. }, Some(value)) = (v.access, start::<M>(v)) {
            set_one::<M>(c2, c3, v, value);
        }
    }
}
