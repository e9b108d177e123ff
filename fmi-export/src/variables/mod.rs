//! The types of a model's variable table: the one source of truth for value references,
//! names, units, start values, get/set dispatch and the model structure. modelDescription.xml,
//! the GUID and the serialized FMU state are all generated from a model's table.
//!
//! `S` is the model's settings type (parameters), `O` its outputs type (what
//! [`crate::Model::outputs`] computes).
//!
//! A table is written with the builders of [`build`] (one row per variable) and the units
//! of [`crate::units`].

pub mod build;

/// `causality` of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set by the host before initialisation.
    Parameter,
    /// Set by the host at any communication point (or at any time in model exchange).
    Input,
    /// Computed by the FMU.
    Output,
    /// Computed by the FMU, not meant for connections (the state derivatives).
    Local,
}

/// How a variable is read and written, which also fixes its type and causality.
pub enum Access<S: 'static, O: 'static> {
    /// A Real parameter, stored in the settings.
    RealParameter {
        /// Reads it.
        get: fn(&S) -> f64,
        /// Writes it (any value; checked at fmi2ExitInitializationMode).
        set: fn(&mut S, f64),
    },
    /// An Integer parameter, stored in the settings.
    IntegerParameter {
        /// Reads it.
        get: fn(&S) -> i32,
        /// Writes it; a value the type cannot hold is refused with a message.
        set: fn(&mut S, i32) -> Result<(), String>,
    },
    /// A Boolean parameter, stored in the settings.
    BooleanParameter {
        /// Reads it.
        get: fn(&S) -> bool,
        /// Writes it.
        set: fn(&mut S, bool),
    },
    /// A Real input. Inputs are numbered in table order; the model receives their values in
    /// that order.
    RealInput {
        /// Its start value.
        start: fn() -> f64,
    },
    /// A Real output read from the model's outputs.
    RealOutput {
        /// Reads it.
        get: fn(&O) -> f64,
        /// The continuous states and inputs it depends on (ModelStructure/Outputs), by name.
        depends: &'static [&'static str],
        /// What its initial value depends on (ModelStructure/InitialUnknowns).
        initial: InitialDeps,
    },
    /// The derivative of a continuous state (a local). The table order of these entries is
    /// the order of the model's continuous states.
    RealDerivative {
        /// Name of the state variable (an output) it is the derivative of.
        state: &'static str,
        /// Reads it.
        get: fn(&O) -> f64,
        /// The continuous states and inputs it depends on (ModelStructure/Derivatives).
        depends: &'static [&'static str],
    },
}

impl<S, O> Clone for Access<S, O> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<S, O> Copy for Access<S, O> {}

/// The knowns an unknown's initial value depends on (ModelStructure/InitialUnknowns).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InitialDeps {
    /// Only the named variables.
    Only(&'static [&'static str]),
    /// Every parameter and input.
    AllKnowns,
}

/// The FMI base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaseType {
    /// fmi2Real.
    Real,
    /// fmi2Integer.
    Integer,
    /// fmi2Boolean.
    Boolean,
}

impl BaseType {
    /// The FMI 2.0 XML element name, as in "Real".
    pub fn name(self) -> &'static str {
        match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
        }
    }

    /// The type's name in a standard: FMI 3.0 calls Real Float64 and Integer Int32.
    pub fn name_in(self, standard: crate::standard::Standard) -> &'static str {
        match (self, standard) {
            (BaseType::Real, crate::standard::Standard::Fmi3) => "Float64",
            (BaseType::Integer, crate::standard::Standard::Fmi3) => "Int32",
            _ => self.name(),
        }
    }
}

/// One scalar variable of the FMU.
pub struct Variable<S: 'static, O: 'static> {
    /// Value reference, numbered explicitly so that reordering never renumbers.
    pub vr: u32,
    /// Name.
    pub name: &'static str,
    /// One-line description.
    pub description: &'static str,
    /// Unit, one of the model's units; `None` for dimensionless.
    pub unit: Option<&'static str>,
    /// Display unit, one of the unit's display units.
    pub display_unit: Option<&'static str>,
    /// Read/write dispatch.
    pub access: Access<S, O>,
    /// For a parameter: the settings field it sets, as a dotted path (`params.aero.chord`),
    /// so that a validation error about that field names this variable, the one the host
    /// set ([`Table::parameter_of_field`]).
    pub field: Option<&'static str>,
    /// An Integer parameter that sizes the FMI 3.0 arrays: a UInt64 structural parameter
    /// there (set in Configuration Mode only).
    pub structural: bool,
}

/// An FMI 3.0 array output: Float64 values, one per element, its length the current value
/// of a structural parameter of the table (its `Dimension`). FMI 2.0 has no arrays and
/// does not see these.
#[derive(Debug, Clone, Copy)]
pub struct ArrayOutput {
    /// Value reference (distinct from every variable of the table).
    pub vr: u32,
    /// Name.
    pub name: &'static str,
    /// One-line description.
    pub description: &'static str,
    /// Unit, one of the model's units; `None` for dimensionless.
    pub unit: Option<&'static str>,
    /// The structural parameter whose value is the length.
    pub dimension: &'static str,
    /// Which array [`crate::Model::array_output`] fills.
    pub index: usize,
    /// The continuous states and inputs it depends on (ModelStructure), by name.
    pub depends: &'static [&'static str],
}

impl<S, O> Clone for Variable<S, O> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<S, O> Copy for Variable<S, O> {}

impl<S: Default, O> Variable<S, O> {
    /// The FMI base type.
    pub fn base_type(&self) -> BaseType {
        match self.access {
            Access::IntegerParameter { .. } => BaseType::Integer,
            Access::BooleanParameter { .. } => BaseType::Boolean,
            _ => BaseType::Real,
        }
    }

    /// The causality.
    pub fn causality(&self) -> Causality {
        match self.access {
            Access::RealParameter { .. }
            | Access::IntegerParameter { .. }
            | Access::BooleanParameter { .. } => Causality::Parameter,
            Access::RealInput { .. } => Causality::Input,
            Access::RealOutput { .. } => Causality::Output,
            Access::RealDerivative { .. } => Causality::Local,
        }
    }

    /// `causality` attribute value.
    pub fn causality_name(&self) -> &'static str {
        match self.causality() {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }

    /// `variability` attribute value: parameters are fixed (the model is built at
    /// fmi2ExitInitializationMode), everything else continuous.
    pub fn variability(&self) -> &'static str {
        match self.causality() {
            Causality::Parameter => "fixed",
            _ => "continuous",
        }
    }

    /// `initial` attribute value (`None`: not allowed for inputs).
    pub fn initial(&self) -> Option<&'static str> {
        match self.causality() {
            Causality::Parameter => Some("exact"),
            Causality::Input => None,
            Causality::Output | Causality::Local => Some("calculated"),
        }
    }

    /// The start value as XML text, taken from the default settings (`None` for calculated
    /// variables).
    pub fn start_text(&self) -> Option<String> {
        let s = S::default();
        match self.access {
            Access::RealParameter { get, .. } => Some(format_real(get(&s))),
            Access::IntegerParameter { get, .. } => Some(get(&s).to_string()),
            Access::BooleanParameter { get, .. } => Some(get(&s).to_string()),
            Access::RealInput { start } => Some(format_real(start())),
            Access::RealOutput { .. } | Access::RealDerivative { .. } => None,
        }
    }
}

/// The published range of a numeric variable (modelDescription.xml `min` and `max`): the
/// smallest and largest value the model's validation accepts, from the validators' own
/// range table (a model's [`crate::Model::bounds`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Bounds {
    /// Smallest accepted value, if bounded below.
    pub min: Option<f64>,
    /// Largest accepted value, if bounded above.
    pub max: Option<f64>,
}

impl Bounds {
    /// No published range.
    pub const NONE: Bounds = Bounds {
        min: None,
        max: None,
    };

    /// The bounds as XML attributes of a variable of `base` (integers without a fraction).
    pub fn attributes(&self, base: BaseType) -> Vec<(&'static str, String)> {
        let text = |x: f64| match base {
            BaseType::Integer => format!("{}", x as i64),
            _ => format_real(x),
        };
        let mut a = Vec::new();
        if let Some(m) = self.min {
            a.push(("min", text(m)));
        }
        if let Some(m) = self.max {
            a.push(("max", text(m)));
        }
        a
    }
}

/// Formats a Real so that it reads back bit-identically (Rust's shortest round-trip form).
pub fn format_real(v: f64) -> String {
    let s = format!("{v:?}");
    s.strip_suffix(".0").map(str::to_owned).unwrap_or(s)
}

/// A unit definition: SI base-unit exponents and display units.
#[derive(Debug, Clone, Copy)]
pub struct Unit {
    /// Name as used in `unit` attributes.
    pub name: &'static str,
    /// The physical quantity (`Angle`, `Torque`): FMI 3.0's `Float64Type` of the unit
    /// carries it, and names the type after it (FMI 2.0 does not use it).
    pub quantity: &'static str,
    /// Exponent of kg.
    pub kg: i32,
    /// Exponent of m.
    pub m: i32,
    /// Exponent of s.
    pub s: i32,
    /// Exponent of A.
    pub a: i32,
    /// Exponent of rad.
    pub rad: i32,
    /// Factor to the SI base units: value in base units = factor * value (1 for SI units;
    /// 3600 for A.h).
    pub factor: f64,
    /// Display units: (name, factor) with display = factor * value.
    pub display: &'static [(&'static str, f64)],
}

impl Unit {
    /// An SI unit of a quantity (factor 1, no display units) with its base-unit exponents.
    pub const fn si(
        name: &'static str,
        quantity: &'static str,
        [kg, m, s, a, rad]: [i32; 5],
    ) -> Self {
        Self {
            name,
            quantity,
            kg,
            m,
            s,
            a,
            rad,
            factor: 1.0,
            display: &[],
        }
    }
}

/// A variable table with its lookups.
pub struct Table<S: 'static, O: 'static>(pub &'static [Variable<S, O>]);

impl<S: Default, O> Table<S, O> {
    /// The variable with this base type and value reference.
    pub fn find(&self, base: BaseType, vr: u32) -> Option<&'static Variable<S, O>> {
        self.0.iter().find(|v| v.vr == vr && v.base_type() == base)
    }

    /// The variable with this name.
    pub fn by_name(&self, name: &str) -> Option<&'static Variable<S, O>> {
        self.0.iter().find(|v| v.name == name)
    }

    /// The parameter that sets this settings field (a dotted path, see [`Variable::field`]).
    pub fn parameter_of_field(&self, field: &str) -> Option<&'static Variable<S, O>> {
        self.0.iter().find(|v| v.field == Some(field))
    }

    /// The 1-based index of a variable in ModelVariables.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.0.iter().position(|v| v.name == name).map(|i| i + 1)
    }

    /// The Real inputs in table order (the order the model receives them in).
    pub fn inputs(&self) -> Vec<&'static Variable<S, O>> {
        self.0
            .iter()
            .filter(|v| matches!(v.access, Access::RealInput { .. }))
            .collect()
    }

    /// The position of the input with this value reference among the inputs.
    pub fn input_position(&self, vr: u32) -> Option<usize> {
        self.inputs().iter().position(|v| v.vr == vr)
    }

    /// The state derivatives in table order (the order of the continuous states).
    pub fn derivatives(&self) -> Vec<&'static Variable<S, O>> {
        self.0
            .iter()
            .filter(|v| matches!(v.access, Access::RealDerivative { .. }))
            .collect()
    }

    /// The names of the continuous states, in state order.
    pub fn state_names(&self) -> Vec<&'static str> {
        self.derivatives()
            .iter()
            .filter_map(|v| match v.access {
                Access::RealDerivative { state, .. } => Some(state),
                _ => None,
            })
            .collect()
    }

    /// The value references of a base type as compact ranges, e.g. "0..=31, 40, 50..=73".
    pub fn vr_ranges(&self, base: BaseType) -> String {
        let mut vrs: Vec<u32> = self
            .0
            .iter()
            .filter(|v| v.base_type() == base)
            .map(|v| v.vr)
            .collect();
        vrs.sort_unstable();
        let mut parts = Vec::new();
        let mut i = 0;
        while i < vrs.len() {
            let mut j = i;
            while j + 1 < vrs.len() && vrs[j + 1] == vrs[j] + 1 {
                j += 1;
            }
            parts.push(if j == i {
                vrs[i].to_string()
            } else {
                format!("{}..={}", vrs[i], vrs[j])
            });
            i = j + 1;
        }
        if parts.is_empty() {
            "none".to_owned()
        } else {
            parts.join(", ")
        }
    }

    /// Canonical text of the table (everything that defines the FMU's interface), hashed
    /// into the GUID, under a header naming the model.
    pub fn canonical_text(&self, header: &str) -> String {
        let mut t = format!("{header}\n");
        for v in self.0 {
            let derivative_of = match v.access {
                Access::RealDerivative { state, .. } => state,
                _ => "-",
            };
            t.push_str(&format!(
                "{}|{}|{}|{}|{}|{}|{}|{}|{}|{}\n",
                v.vr,
                v.name,
                v.base_type().name(),
                v.causality_name(),
                v.variability(),
                v.initial().unwrap_or("-"),
                v.unit.unwrap_or("-"),
                v.display_unit.unwrap_or("-"),
                v.start_text().unwrap_or_else(|| "-".into()),
                derivative_of,
            ));
        }
        t
    }

    /// Checks the table's consistency: unique names and value references, defined units,
    /// dependencies that name states, inputs or parameters, derivatives of output states.
    pub fn check(&self, units: &[Unit]) -> Result<(), String> {
        let mut names = std::collections::HashSet::new();
        let mut vrs = std::collections::HashSet::new();
        let states = self.state_names();
        for v in self.0 {
            if !names.insert(v.name) {
                return Err(format!("duplicate name {}", v.name));
            }
            if !vrs.insert(v.vr) {
                return Err(format!("duplicate value reference {} ({})", v.vr, v.name));
            }
            match (v.unit, v.display_unit) {
                (Some(u), d) => {
                    let unit = units
                        .iter()
                        .find(|x| x.name == u)
                        .ok_or_else(|| format!("{}: undefined unit {u}", v.name))?;
                    if let Some(d) = d {
                        if !unit.display.iter().any(|(n, _)| *n == d) {
                            return Err(format!("{}: undefined display unit {d}", v.name));
                        }
                    }
                }
                (None, Some(d)) => {
                    return Err(format!("{}: display unit {d} without unit", v.name))
                }
                (None, None) => {}
            }
            let (depends, initial): (&[&str], _) = match v.access {
                Access::RealOutput {
                    depends, initial, ..
                } => (depends, Some(initial)),
                Access::RealDerivative { depends, state, .. } => {
                    let s = self
                        .by_name(state)
                        .ok_or_else(|| format!("{}: unknown state {state}", v.name))?;
                    if s.causality() != Causality::Output {
                        return Err(format!("{}: state {state} is not an output", v.name));
                    }
                    (depends, None)
                }
                _ => (&[], None),
            };
            for d in depends {
                let known = self
                    .by_name(d)
                    .ok_or_else(|| format!("{}: unknown dependency {d}", v.name))?;
                if !(states.contains(d) || known.causality() == Causality::Input) {
                    return Err(format!(
                        "{}: dependency {d} is neither a continuous state nor an input",
                        v.name
                    ));
                }
            }
            if let Some(InitialDeps::Only(names)) = initial {
                for d in names {
                    let known = self
                        .by_name(d)
                        .ok_or_else(|| format!("{}: unknown initial dependency {d}", v.name))?;
                    if !matches!(known.causality(), Causality::Parameter | Causality::Input) {
                        return Err(format!(
                            "{}: initial dependency {d} is neither a parameter nor an input",
                            v.name
                        ));
                    }
                }
            }
        }
        Ok(())
    }
}

/// FNV-1a, 128 bits.
pub fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013B;
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ u128::from(b)).wrapping_mul(PRIME))
}

/// A GUID, `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`, the FNV-1a 128 hash of a text.
pub fn guid_of(text: &str) -> String {
    let h = format!("{:032x}", fnv1a_128(text.as_bytes()));
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}
