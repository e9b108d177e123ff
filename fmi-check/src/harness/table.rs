//! The checks of a variable table and of the modelDescription.xml generated from it.

use std::str::FromStr;

use super::{workspace_file, Fixture};
use fmi_export::instance::table;
use fmi_export::model::{Model, States};
use fmi_export::variables::{Access, BaseType};
use fmi_export::xml;

/// The table is consistent (unique names and value references, defined and used units,
/// dependencies on states and inputs), its states and value-reference ranges are the
/// fixture's, and every variable has a causality/variability/initial combination that FMI
/// 2.0 (section 2.2.7, tables of the combinations and of `initial`) allows, with a start
/// value exactly where the standard asks for one. Every parameter names the settings field it
/// sets, so that a validation error about the field can name the variable the host set.
pub fn check_table<M: Model>(f: &Fixture) {
    let t = table::<M>();
    t.check(M::units()).unwrap();
    assert_eq!(t.state_names(), f.states);
    assert_eq!(M::States::LEN, f.states.len(), "States::LEN");
    for u in M::units() {
        assert!(
            t.0.iter().any(|v| v.unit == Some(u.name)),
            "unit {} is unused",
            u.name
        );
    }
    for v in t.0 {
        let (c, var, init) = (v.causality_name(), v.variability(), v.initial());
        let allowed: &[Option<&str>] = match (c, var) {
            ("parameter", "fixed" | "tunable") => &[Some("exact")],
            ("input", "discrete" | "continuous") => &[None],
            ("output" | "local", "discrete" | "continuous") => {
                &[Some("calculated"), Some("exact"), Some("approx")]
            }
            _ => panic!(
                "{}: causality {c} with variability {var} is not allowed",
                v.name
            ),
        };
        assert!(
            allowed.contains(&init),
            "{}: initial {init:?} with {c}/{var}",
            v.name
        );
        let needs_start = c == "input" || matches!(init, Some("exact" | "approx"));
        assert_eq!(v.start_text().is_some(), needs_start, "{}: start", v.name);
    }
    let mut fields = std::collections::HashSet::new();
    for v in t.0.iter().filter(|v| v.causality_name() == "parameter") {
        let field = v
            .field
            .unwrap_or_else(|| panic!("{}: a parameter names the settings field it sets", v.name));
        assert!(fields.insert(field), "{}: field {field} set twice", v.name);
        assert_eq!(t.parameter_of_field(field).map(|p| p.name), Some(v.name));
    }
    let [integer, real, boolean] = f.ranges;
    assert_eq!(t.vr_ranges(BaseType::Integer), integer);
    assert_eq!(t.vr_ranges(BaseType::Real), real);
    assert_eq!(t.vr_ranges(BaseType::Boolean), boolean);
}

/// Every parameter's setter and getter address the same field: a value set reads back, and
/// an Integer parameter refuses -1.
pub fn check_setters_and_getters<M: Model>(_: &Fixture) {
    let mut s = M::Settings::default();
    for (i, v) in M::variables().iter().enumerate() {
        match v.access {
            Access::RealParameter { get, set } => {
                let x = 0.5 + i as f64;
                set(&mut s, x);
                assert_eq!(get(&s), x, "{}", v.name);
            }
            Access::IntegerParameter { get, set } => {
                set(&mut s, 7).unwrap();
                assert_eq!(get(&s), 7, "{}", v.name);
                assert!(set(&mut s, -1).is_err(), "{}", v.name);
            }
            Access::BooleanParameter { get, set } => {
                set(&mut s, true);
                assert!(get(&s), "{}", v.name);
                set(&mut s, false);
                assert!(!get(&s), "{}", v.name);
            }
            _ => {}
        }
    }
}

/// The GUID is `{8-4-4-4-12}` hex, stable, and the hash of the table's canonical text.
pub fn check_guid<M: Model>(_: &Fixture) {
    let g = fmi_export::guid::<M>();
    assert_eq!(g.len(), 38);
    assert!(g.starts_with('{') && g.ends_with('}'));
    let hex: String = g[1..37].chars().filter(|c| *c != '-').collect();
    assert_eq!(hex.len(), 32, "{g}");
    assert!(hex.chars().all(|c| c.is_ascii_hexdigit()), "{g}");
    assert_eq!(g, fmi_export::guid::<M>());
    assert_eq!(g, fmi_export::variables::guid_of(&M::guid_text()));
}

/// The checked-in modelDescription.xml is what the table generates; it carries the GUID,
/// every variable in table order, each derivative's state index and the elements in schema
/// order; the `fmi` crate's FMI 2.0 schema reads it back with the same GUID, variables and
/// states.
pub fn check_model_description<M: Model>(f: &Fixture) {
    let path = workspace_file(f.model_description);
    let checked_in =
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let x = xml::model_description::<M>();
    assert!(
        checked_in == x,
        "{} differs from what the variable table generates; run `{}`",
        f.model_description,
        f.regenerate
    );
    let t = table::<M>();
    let id = M::MODEL_IDENTIFIER;
    assert!(x.contains(&format!("guid=\"{}\"", fmi_export::guid::<M>())));
    assert!(x.contains(&format!("<ModelExchange modelIdentifier=\"{id}\"")));
    assert!(x.contains(&format!("<CoSimulation modelIdentifier=\"{id}\"")));
    let mut at = 0;
    for v in t.0 {
        let needle = format!("name=\"{}\" valueReference=\"{}\"", v.name, v.vr);
        at += x[at..]
            .find(&needle)
            .unwrap_or_else(|| panic!("{} missing or out of order", v.name));
    }
    for s in t.state_names() {
        let i = t.index_of(s).unwrap();
        assert!(
            x.contains(&format!("derivative=\"{i}\"")),
            "der({s}) declares its state"
        );
    }
    let (start, stop, step) = M::DEFAULT_EXPERIMENT;
    let experiment = format!(
        "<DefaultExperiment startTime=\"{}\" stopTime=\"{}\" stepSize=\"{}\"/>",
        fmi_export::variables::format_real(start),
        fmi_export::variables::format_real(stop),
        fmi_export::variables::format_real(step)
    );
    assert!(x.contains(&experiment), "{experiment}");
    let order = [
        "<ModelExchange",
        "<CoSimulation",
        "<UnitDefinitions>",
        "<LogCategories>",
        "<DefaultExperiment",
        "<ModelVariables>",
        "<ModelStructure>",
        "<Outputs>",
        "<Derivatives>",
        "<InitialUnknowns>",
    ];
    let pos: Vec<usize> = order
        .iter()
        .map(|e| x.find(e).unwrap_or_else(|| panic!("{e} missing")))
        .collect();
    assert!(pos.windows(2).all(|w| w[0] < w[1]), "{pos:?}");

    let md = fmi::schema::fmi2::Fmi2ModelDescription::from_str(&x)
        .unwrap_or_else(|e| panic!("the fmi crate's schema refuses it: {e}"));
    assert_eq!(md.guid, fmi_export::guid::<M>());
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.num_variables(), t.0.len());
    assert_eq!(md.num_states(), f.states.len());
    assert_eq!(md.num_event_indicators(), 0);
    for v in t.0 {
        let read = md
            .model_variable_by_name(v.name)
            .unwrap_or_else(|e| panic!("{}: {e}", v.name));
        assert_eq!(read.value_reference, v.vr, "{}", v.name);
    }
}

/// The variable table of this FMU in docs/fmi.md is what the table generates.
pub fn check_docs_table<M: Model>(f: &Fixture) {
    let doc = std::fs::read_to_string(workspace_file("docs/fmi.md")).expect("docs/fmi.md exists");
    assert!(
        doc.contains(&xml::variables_markdown::<M>()),
        "docs/fmi.md's {} variable table differs from the table; paste `{}`",
        M::MODEL_IDENTIFIER,
        f.print_variables
    );
}

/// The published ranges: every numeric (Real or Integer) parameter has [`Model::bounds`]
/// with both a `min` and a `max` (a parameter without them fails here), carries them in both
/// modelDescription.xml files, and in both standards each bound is accepted by the range
/// check (fmiExitInitializationMode succeeds, or refuses for another reason than this
/// variable's range) while the next value beyond it is refused with the message that names
/// the variable. An input with bounds carries them in both files too; they tell the master
/// the range the model works in, and a value beyond is accepted when set (what the model
/// does with it, e.g. the drive's clamped throttle, is the model's own test).
pub fn check_published_ranges<M: Model>(_: &Fixture) {
    use fmi_export::instance::{Instance, Quiet, Standard};
    use fmi_export::types::Fmi2Type;
    use fmi_export::variables::{Access, BaseType, Bounds};
    let (x2, x3) = (
        xml::model_description::<M>(),
        fmi_export::xml3::model_description::<M>(),
    );
    let element = |x: &str, name: &str, end: &str| -> String {
        let at = x
            .find(&format!("name=\"{name}\""))
            .unwrap_or_else(|| panic!("{name} missing"));
        let rest = &x[at..];
        rest[..rest.find(end).expect("element end")].to_owned()
    };
    let instance = |standard: Standard| {
        Instance::<M>::with_standard(
            "ranges",
            Fmi2Type::CoSimulation,
            standard,
            Box::new(Quiet),
            false,
        )
    };
    let exit_with = |standard: Standard,
                     v: &fmi_export::variables::Variable<M::Settings, M::Outputs>,
                     x: f64| {
        let mut inst = instance(standard);
        match (v.base_type(), v.access) {
            (BaseType::Integer, _) => inst.set_integer(&[v.vr], &[x as i32]),
            (BaseType::Real, Access::RealParameter { .. }) => inst.set_real(&[v.vr], &[x]),
            _ => panic!(
                "{}: bounds on a variable that is not a numeric parameter",
                v.name
            ),
        }
        .map_err(|f| f.message)?;
        inst.enter_initialization_mode().map_err(|f| f.message)?;
        inst.exit_initialization_mode().map_err(|f| f.message)
    };
    let mut checked = 0;
    for v in table::<M>().0 {
        let b = M::bounds(v);
        let numeric_parameter = matches!(
            v.access,
            Access::RealParameter { .. } | Access::IntegerParameter { .. }
        );
        assert!(
            !numeric_parameter || (b.min.is_some() && b.max.is_some()),
            "{}: a numeric parameter without a published min and max ({b:?}); give it a range in the validators' table",
            v.name
        );
        if b == Bounds::NONE {
            continue;
        }
        let (e2, e3) = (
            element(&x2, v.name, "</ScalarVariable>"),
            element(&x3, v.name, "/>"),
        );
        for (attr, value) in b.attributes(v.base_type()) {
            let a = format!("{attr}=\"{value}\"");
            assert!(e2.contains(&a), "FMI 2.0 {}: {a} missing in {e2}", v.name);
            assert!(e3.contains(&a), "FMI 3.0 {}: {a} missing in {e3}", v.name);
        }
        if let Access::RealInput { .. } = v.access {
            for standard in [Standard::Fmi2, Standard::Fmi3] {
                let mut inst = instance(standard);
                for beyond in [b.min.map(f64::next_down), b.max.map(f64::next_up)]
                    .into_iter()
                    .flatten()
                {
                    inst.set_real(&[v.vr], &[beyond]).unwrap_or_else(|f| {
                        panic!(
                            "{standard:?}: input {} = {beyond} is refused: {}",
                            v.name, f.message
                        )
                    });
                }
            }
            checked += 1;
            continue;
        }
        let integer = v.base_type() == BaseType::Integer;
        let pairs = [
            b.min
                .map(|m| (m, if integer { m - 1.0 } else { m.next_down() })),
            b.max
                .map(|m| (m, if integer { m + 1.0 } else { m.next_up() })),
        ];
        // The range refusal names the variable and its interval ("must be in [a, b]", the
        // drive's "must be finite and in (a, b]"); a relation to another parameter that a
        // bound breaks (stallAngleMin = 1000 above stallAngleMax) is another refusal.
        let ours = format!("invalid parameter `{}`", v.name);
        let for_range = |m: &str| {
            m.contains(&ours) && (m.contains("must be in ") || m.contains("finite and in "))
        };
        for (bound, beyond) in pairs.into_iter().flatten() {
            for standard in [Standard::Fmi2, Standard::Fmi3] {
                if let Err(m) = exit_with(standard, v, bound) {
                    assert!(
                        !for_range(&m),
                        "{standard:?}: the bound {bound} of {} is refused: {m}",
                        v.name
                    );
                }
                let m = exit_with(standard, v, beyond).err().unwrap_or_else(|| {
                    panic!(
                        "{standard:?}: {beyond} beyond the bound {bound} of {} is accepted",
                        v.name
                    )
                });
                assert!(
                    for_range(&m),
                    "{standard:?}: {beyond} for {} refused with {m}",
                    v.name
                );
            }
        }
        checked += 1;
    }
    assert!(checked > 0, "no published range");
    eprintln!(
        "{}: {checked} published ranges, bounds accepted and beyond refused in both standards",
        M::MODEL_IDENTIFIER
    );
}
