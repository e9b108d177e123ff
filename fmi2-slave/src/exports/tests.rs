use super::ffi::with_instance;
use crate::instance::{Call, Instance, Logger};
use crate::types::{Fmi2Component, Fmi2Status};

use super::*;
use crate::toy::Decay;
use std::cell::RefCell;
use std::rc::Rc;

struct Captured(Rc<RefCell<Vec<(Fmi2Status, String)>>>);

impl Logger for Captured {
    fn log(&self, status: Fmi2Status, _category: &str, message: &str) {
        self.0.borrow_mut().push((status, message.to_owned()));
    }
}

#[test]
fn a_panic_becomes_fatal_with_its_message_and_only_free_is_left() {
    let log = Rc::new(RefCell::new(Vec::new()));
    let inst = Instance::<Decay>::new("p", Box::new(Captured(log.clone())), false);
    let c = Box::into_raw(Box::new(inst)) as Fmi2Component;
    let s = with_instance::<Decay>(c, "fmi2Reset", Call::Reset, |_| panic!("boom {}", 42));
    assert_eq!(s, Fmi2Status::Fatal);
    assert!(
        log.borrow()[0]
            .1
            .contains("fmi2Reset: internal error (panic): boom 42"),
        "{:?}",
        log.borrow()
    );
    assert_eq!(
        with_instance::<Decay>(c, "fmi2Reset", Call::Reset, |_| Ok(())),
        Fmi2Status::Fatal
    );
    // SAFETY: `c` came from Box::into_raw above.
    unsafe { fmi2FreeInstance::<Decay>(c) };
}
