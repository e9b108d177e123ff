//! Builders that make a variable table read like a table: one row per variable, the kind
//! and value reference first, then what the row needs (unit, display unit, dependencies,
//! description), e.g.
//!
//! ```ignore
//! real_param!(12, "wingChord", params.aero.chord).unit(&M).doc("Wing chord c"),
//! Variable::output(59, "lift", |o| o.snap.lift).unit(&N).depends(DRIVEN).doc("Total lift"),
//! derivative!(80, "crankAngle", 0).unit(&RAD_PER_S).depends(&["crankSpeed"]).doc("…"),
//! ```
//!
//! Every builder is a `const fn`, so a table stays a `static`, and a builder applied to the
//! wrong kind of variable (dependencies of a parameter) does not compile.

use super::{Access, InitialDeps, Unit, Variable};

impl<S, O> Variable<S, O> {
    const fn new(vr: u32, name: &'static str, access: Access<S, O>) -> Self {
        Self {
            vr,
            name,
            description: "",
            unit: None,
            display_unit: None,
            access,
            field: None,
            structural: false,
        }
    }

    /// A Real parameter stored in the settings (see [`real_param!`](crate::real_param) for
    /// one at a field path).
    pub const fn real_parameter(
        vr: u32,
        name: &'static str,
        get: fn(&S) -> f64,
        set: fn(&mut S, f64),
    ) -> Self {
        Self::new(vr, name, Access::RealParameter { get, set })
    }

    /// An Integer parameter stored in the settings; `set` refuses a value the field cannot
    /// hold.
    ///
    /// `set` must leave the settings as they were when it refuses a value: a single
    /// fmiSetInteger / fmi3SetInt32 value is set in place, without a copy to fall back on.
    pub const fn integer_parameter(
        vr: u32,
        name: &'static str,
        get: fn(&S) -> i32,
        set: fn(&mut S, i32) -> Result<(), String>,
    ) -> Self {
        Self::new(vr, name, Access::IntegerParameter { get, set })
    }

    /// A Boolean parameter stored in the settings.
    pub const fn boolean_parameter(
        vr: u32,
        name: &'static str,
        get: fn(&S) -> bool,
        set: fn(&mut S, bool),
    ) -> Self {
        Self::new(vr, name, Access::BooleanParameter { get, set })
    }

    /// A Real input with its start value.
    pub const fn input(vr: u32, name: &'static str, start: fn() -> f64) -> Self {
        Self::new(vr, name, Access::RealInput { start })
    }

    /// A Real output read from the outputs; it depends on nothing and its initial value on
    /// every known until [`depends`](Self::depends) and [`initial_deps`](Self::initial_deps)
    /// say more.
    pub const fn output(vr: u32, name: &'static str, get: fn(&O) -> f64) -> Self {
        Self::new(
            vr,
            name,
            Access::RealOutput {
                get,
                depends: &[],
                initial: InitialDeps::AllKnowns,
            },
        )
    }

    /// The derivative `name` = `der(state)` of a continuous state (see
    /// [`derivative!`](crate::derivative), which writes the name).
    pub const fn derivative(
        vr: u32,
        name: &'static str,
        state: &'static str,
        get: fn(&O) -> f64,
    ) -> Self {
        Self::new(
            vr,
            name,
            Access::RealDerivative {
                state,
                get,
                depends: &[],
            },
        )
    }

    /// Its description.
    pub const fn doc(mut self, description: &'static str) -> Self {
        self.description = description;
        self
    }

    /// Its unit, one of the model's units (from [`crate::units`]).
    pub const fn unit(mut self, unit: &Unit) -> Self {
        self.unit = Some(unit.name);
        self
    }

    /// Its display unit, one of the unit's display units.
    pub const fn display(mut self, display_unit: &'static str) -> Self {
        self.display_unit = Some(display_unit);
        self
    }

    /// The settings field a parameter sets, when its setter is not a plain field path.
    pub const fn field(mut self, path: &'static str) -> Self {
        self.field = Some(path);
        self
    }

    /// An Integer parameter that sizes arrays: in FMI 3.0 a UInt64 structural parameter,
    /// set in Configuration Mode only (FMI 2.0 keeps it an Integer parameter).
    pub const fn structural(mut self) -> Self {
        self.structural = true;
        self
    }

    /// The continuous states and inputs an output or a derivative depends on, by name.
    pub const fn depends(mut self, on: &'static [&'static str]) -> Self {
        self.access = match self.access {
            Access::RealOutput { get, initial, .. } => Access::RealOutput {
                get,
                depends: on,
                initial,
            },
            Access::RealDerivative { state, get, .. } => Access::RealDerivative {
                state,
                get,
                depends: on,
            },
            _ => panic!("only outputs and derivatives have dependencies"),
        };
        self
    }

    /// What an output's initial value depends on.
    pub const fn initial_deps(mut self, initial: InitialDeps) -> Self {
        self.access = match self.access {
            Access::RealOutput { get, depends, .. } => Access::RealOutput {
                get,
                depends,
                initial,
            },
            _ => panic!("only outputs have initial dependencies"),
        };
        self
    }
}

/// A Real parameter read and written at a field path of the settings, which it records as
/// its [`field`](Variable::field): `real_param!(vr, name, path.to.field)`, then the row's
/// unit and description.
///
/// `Variable` is resolved where the macro is used: the table's alias
/// `type Variable = fmi_export::variables::Variable<Settings, Outputs>`, which gives the
/// closures their types.
#[macro_export]
macro_rules! real_param {
    ($vr:expr, $name:expr, $($field:ident).+) => {
        Variable::real_parameter(
            $vr,
            $name,
            |s| s.$($field).+,
            |s, v| s.$($field).+ = v,
        )
        .field(stringify!($($field).+))
    };
}

/// The derivative `der(state)` of a continuous state, read from the outputs' derivative
/// vector at index `i`: `derivative!(vr, state, i)`, then the row's unit, dependencies and
/// description. `Variable` is resolved where the macro is used, as in
/// [`real_param!`](crate::real_param).
#[macro_export]
macro_rules! derivative {
    ($vr:expr, $state:expr, $i:expr) => {
        Variable::derivative($vr, concat!("der(", $state, ")"), $state, |o| {
            o.derivatives[$i]
        })
    };
}
