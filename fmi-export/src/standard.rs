//! The standard a call comes through, FMI 2.0 or FMI 3.0: what the instance (its state
//! tables, its messages) and the variable table (the names of its types) both depend on, on
//! neither of them.

/// The standard an instance was created through: the same core serves both ABIs, and the
/// standard decides the allowed calls, the state an error leads to and the names used in
/// messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Standard {
    /// FMI 2.0 (`fmi2*` functions).
    Fmi2,
    /// FMI 3.0 (`fmi3*` functions).
    Fmi3,
}

impl Standard {
    /// The prefix of the standard's function names, `fmi2` or `fmi3`.
    pub fn prefix(self) -> &'static str {
        match self {
            Standard::Fmi2 => "fmi2",
            Standard::Fmi3 => "fmi3",
        }
    }
}
