use super::ffi::with_instance;
use crate::instance::{Call, Captured, Instance};
use crate::types::{Fmi2Component, Fmi2Status};

use super::*;
use crate::toy::Decay;

#[test]
fn a_panic_becomes_fatal_with_its_message_and_only_free_is_left() {
    let log = Captured::default();
    let inst = Instance::<Decay>::new("p", Box::new(log.clone()), false);
    let c = Box::into_raw(Box::new(inst)) as Fmi2Component;
    let s = with_instance::<Decay>(c, "fmi2Reset", Call::Reset, |_| panic!("boom {}", 42));
    assert_eq!(s, Fmi2Status::Fatal);
    assert!(
        log.entries()[0]
            .message
            .contains("fmi2Reset: internal error (panic): boom 42"),
        "{:?}",
        log.entries()
    );
    assert_eq!(
        with_instance::<Decay>(c, "fmi2Reset", Call::Reset, |_| Ok(())),
        Fmi2Status::Fatal
    );
    // SAFETY: `c` came from Box::into_raw above.
    unsafe { fmi2FreeInstance::<Decay>(c) };
}
