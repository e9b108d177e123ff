//! The test harness every FMU crate runs (from its tests only: fmi-check is a dev-dependency):
//! an in-process host, a safe wrapper over the exported C functions of one
//! instance, and [`check_model`], the checks the FMI 2.0 standard asks of every FMU (the
//! variable table, the generated and checked-in modelDescription.xml, the GUID, the exported
//! symbols, the C-API state machine, FMU states and random call sequences). An FMU's own tests
//! then hold only what is specific to its model.
//!
//! - [`host`]: the host's callbacks with a capturing C logger, and a capturing [`Logger`] for
//!   tests of the safe [`Instance`](fmi_export::instance::Instance).
//! - [`hosted`]: [`Hosted`], one instance created by `fmi2Instantiate` and driven through the
//!   exported functions; [`hosted3`]: [`Hosted3`](hosted3::Hosted3), the same for FMI 3.0.
//! - [`fmi3`]: [`check_model3`], the FMI 3.0 checks.
//! - [`table`]: the variable table and the modelDescription.xml checks.
//! - [`c_api`]: the common C-API checks.
//! - [`conformance`]: issue 25's reproducers, the FMI 3.0 state machine as the standard
//!   reads and the stop time of both standards.
//! - [`import`]: the packaged FMU through the `fmi` crate's importer, and the symbol list.
//! - [`in_process`]: the safe instance set up in-process, for tests of bad inputs.
//! - [`alloc`]: a counting global allocator and the check that no get or set of a scalar
//!   allocates.
//!
//! [`Logger`]: fmi_export::instance::Logger

pub mod alloc;
pub mod c_api;
pub mod conformance;
pub mod fmi3;
pub mod host;
pub mod hosted;
pub mod hosted3;
pub mod import;
pub mod in_process;
pub mod table;

pub use fmi3::check_model3;
pub use host::{Captured, Log};
pub use hosted::{vr, Hosted, Saved};
pub use import::{exported_symbols_are_the_fmi_functions, packaged_fmu3, with_packaged_fmu};
pub use in_process::{get_reals, initializing};

use fmi_export::model::Model;

/// What the shared checks need to know of one FMU beyond its [`Model`].
pub struct Fixture {
    /// The checked-in modelDescription.xml, relative to the workspace root.
    pub model_description: &'static str,
    /// The command that regenerates it (printed when it is out of date).
    pub regenerate: &'static str,
    /// The checked-in FMI 3.0 modelDescription.xml, relative to the workspace root.
    pub model_description3: &'static str,
    /// The command that regenerates it.
    pub regenerate3: &'static str,
    /// The command that prints the variable table of this FMU (its copy in docs/fmi.md).
    pub print_variables: &'static str,
    /// The cdylib crate's library name (`libNAME.so` under target/{release,debug}).
    pub cdylib: &'static str,
    /// The continuous states, in state order.
    pub states: &'static [&'static str],
    /// The value references of the Integer, Real and Boolean variables as compact ranges.
    pub ranges: [&'static str; 3],
    /// Parameters of a run that is not the default one (state, reset and thread checks).
    pub parameters: &'static [(&'static str, f64)],
    /// The Real inputs at time t, in table order, for those runs.
    pub inputs: fn(f64) -> Vec<f64>,
    /// A parameter and three values of it that give three different runs.
    pub vary: (&'static str, [f64; 3]),
    /// Random call sequences to check against the state tables.
    pub sequences: u32,
}

/// The path of a file of the workspace.
pub fn workspace_file(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(name)
}

/// Every shared check, in turn; the one that fails says which it is.
pub fn check_model<M: Model>(f: &Fixture) {
    type Check = fn(&Fixture);
    let checks: &[(&str, Check)] = &[
        ("variable table", table::check_table::<M>),
        ("setters and getters", table::check_setters_and_getters::<M>),
        ("GUID", table::check_guid::<M>),
        ("modelDescription.xml", table::check_model_description::<M>),
        ("published ranges", table::check_published_ranges::<M>),
        ("docs/fmi.md variable table", table::check_docs_table::<M>),
        ("exported symbols", |f| {
            exported_symbols_are_the_fmi_functions(f.cdylib)
        }),
        ("fmi2Instantiate", c_api::check_instantiate::<M>),
        ("wrong calls", c_api::check_wrong_calls::<M>),
        ("model exchange", c_api::check_model_exchange::<M>),
        ("FMU states", c_api::check_fmu_states::<M>),
        ("reset", c_api::check_reset_reruns::<M>),
        ("threads", c_api::check_threads::<M>),
        ("bad blobs", c_api::check_bad_blobs::<M>),
        ("random sequences", c_api::check_random_sequences::<M>),
    ];
    for (name, check) in checks {
        eprintln!("{}: {name}", M::MODEL_IDENTIFIER);
        check(f);
    }
}
