//! No get or set of a scalar allocates, through the C functions of both standards
//! (fmi_check::harness::alloc counts this thread's allocations around each call).

use fmi_check::harness::alloc::{check_scalar_get_set_allocates_nothing, Counting};

#[global_allocator]
static ALLOCATOR: Counting = Counting;

#[test]
fn scalar_get_and_set_allocate_nothing() {
    check_scalar_get_set_allocates_nothing::<flapping_wing_fmu::VehicleFmu>();
}
