//! Named parameters: dotted paths into [`Params`] such as `flight.speed` or
//! `spring.stiffness`, resolved through the serde representation so that every numeric field
//! is addressable without a hand-kept list.

use anyhow::{anyhow, bail, Context, Result};
use flapping_wing::model::Params;
use serde_json::Value;

/// Every dotted path whose value is a number (or an unset optional number) in `params`.
pub fn numeric_paths(params: &Params) -> Vec<String> {
    fn walk(prefix: &str, v: &Value, out: &mut Vec<String>) {
        match v {
            Value::Object(map) => {
                for (k, child) in map {
                    let p = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(&p, child, out);
                }
            }
            Value::Number(_) | Value::Null => out.push(prefix.to_string()),
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(
        "",
        &serde_json::to_value(params).expect("Params serialise"),
        &mut out,
    );
    out
}

fn unknown(params: &Params, path: &str) -> anyhow::Error {
    anyhow!(
        "unknown parameter `{path}`; valid numeric parameters are: {}",
        numeric_paths(params).join(", ")
    )
}

/// The value of the numeric parameter at `path` (SI units). An unset optional is NaN.
pub fn get(params: &Params, path: &str) -> Result<f64> {
    let root = serde_json::to_value(params).expect("Params serialise");
    let mut v = &root;
    for key in path.split('.') {
        v = v.get(key).ok_or_else(|| unknown(params, path))?;
    }
    match v {
        Value::Number(n) => Ok(n.as_f64().unwrap_or(f64::NAN)),
        Value::Null => Ok(f64::NAN),
        _ => Err(unknown(params, path)),
    }
}

/// A copy of `params` with the numeric parameter at `path` set to `value` (SI units),
/// deserialised and validated again: an invalid result is an error naming the violated
/// condition. Integer fields (the strip count) need an integral value.
pub fn set(params: &Params, path: &str, value: f64) -> Result<Params> {
    let mut root = serde_json::to_value(params).expect("Params serialise");
    let mut v = &mut root;
    for key in path.split('.') {
        v = match v.get_mut(key) {
            Some(child) => child,
            None => return Err(unknown(params, path)),
        };
    }
    let new = match v {
        Value::Number(n) if n.is_u64() || n.is_i64() => {
            if value.fract() != 0.0 || value < 0.0 {
                bail!("parameter `{path}` is an integer; got {value}");
            }
            Value::from(value as u64)
        }
        Value::Number(_) | Value::Null => serde_json::Number::from_f64(value)
            .map(Value::Number)
            .ok_or_else(|| anyhow!("parameter `{path}`: value {value} is not finite"))?,
        _ => return Err(unknown(params, path)),
    };
    *v = new;
    let p: Params =
        serde_json::from_value(root).with_context(|| format!("setting `{path}` = {value}"))?;
    p.validate()
        .with_context(|| format!("setting `{path}` = {value}"))?;
    Ok(p)
}

/// Reads a parameter file, or the defaults when `path` is `None`.
pub fn load(path: Option<&std::path::Path>) -> Result<Params> {
    match path {
        Some(p) => Params::load(p).map_err(|e| anyhow!("{e}")),
        None => Ok(Params::default()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_errors() {
        let p = Params::default();
        assert_eq!(get(&p, "flight.speed").unwrap(), 5.0);
        let q = set(&p, "flight.speed", 7.5).unwrap();
        assert_eq!(q.flight.speed, 7.5);
        let q = set(&p, "aero.strips", 10.0).unwrap();
        assert_eq!(q.aero.strips, 10);
        assert!(set(&p, "aero.strips", 10.5).is_err());
        let e = set(&p, "flight.sped", 1.0).unwrap_err().to_string();
        assert!(e.contains("flight.speed"), "{e}");
        assert!(set(&p, "geometry.crank_length", -1.0).is_err());
        let q = set(&p, "aero.friction_coefficient", 0.01).unwrap();
        assert_eq!(q.aero.friction_coefficient, Some(0.01));
        assert!(numeric_paths(&p).contains(&"spring.stiffness".to_string()));
    }
}
