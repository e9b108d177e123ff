//! The FMU variable behind each model parameter, so that a refused parameter set names the
//! variable the host set (`wingChord`), not the model's field (`aero.chord`).

use flapping_wing::model::ParamError;

/// The FMU variable of a model field, if it has one: the parameter whose
/// [`field`](fmi_export::variables::Variable::field) is `params.<field>` in the table.
pub fn variable_of(field: &str) -> Option<&'static str> {
    crate::variables::table()
        .parameter_of_field(&format!("params.{field}"))
        .map(|v| v.name)
}

/// A parameter error as the host should read it: the FMU variable first, the model field
/// in parentheses (`geometry` for the linkage as a whole names its length variables).
pub fn explain(e: &ParamError) -> String {
    match e {
        ParamError::Invalid { field, condition } => match variable_of(field) {
            Some(v) => format!("invalid parameter `{v}` (model field {field}): {condition}"),
            None if field == "geometry" => format!("invalid linkage (crankLength, couplerLength, rockerLength, pivotX, pivotY): {condition}"),
            None => e.to_string(),
        },
        _ => e.to_string(),
    }
}
