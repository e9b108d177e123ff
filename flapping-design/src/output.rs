//! CSV and JSON writers.

use anyhow::{Context, Result};
use serde::Serialize;
use std::io::Write;
use std::path::Path;

use crate::rows::{columns, fields};

/// Writes typed rows (see [`crate::rows`]): the header is the row type's field names.
pub fn write_rows<T: Serialize + Default>(path: &Path, rows: &[T]) -> Result<()> {
    write_keyed_rows(path, &[], rows.iter().map(|r| (Vec::new(), r)))
}

/// Writes rows of leading columns named at run time (`keys`, e.g. swept parameters) followed
/// by the typed columns of `T`.
pub fn write_keyed_rows<'a, T: Serialize + Default + 'a>(
    path: &Path,
    keys: &[String],
    rows: impl IntoIterator<Item = (Vec<f64>, &'a T)>,
) -> Result<()> {
    let mut header: Vec<&str> = keys.iter().map(String::as_str).collect();
    header.extend(columns::<T>());
    let values = rows
        .into_iter()
        .map(|(mut lead, r)| {
            lead.extend(fields(r)?.1);
            Ok(lead)
        })
        .collect::<Result<Vec<_>, crate::rows::NotARow>>()?;
    write_csv(path, &header, &values)
}

/// Writes a CSV file with a header line and one row of numbers per line (full precision).
pub fn write_csv(path: &Path, header: &[&str], rows: &[Vec<f64>]) -> Result<()> {
    let mut out = String::with_capacity(rows.len() * header.len() * 16);
    out.push_str(&header.join(","));
    out.push('\n');
    for r in rows {
        debug_assert_eq!(r.len(), header.len());
        let line: Vec<String> = r.iter().map(|v| format!("{v}")).collect();
        out.push_str(&line.join(","));
        out.push('\n');
    }
    let mut f =
        std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))?;
    f.write_all(out.as_bytes())
        .with_context(|| format!("writing {}", path.display()))
}

/// Writes a value as pretty JSON.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<()> {
    let text = serde_json::to_string_pretty(value).expect("JSON serialises");
    std::fs::write(path, text + "\n").with_context(|| format!("writing {}", path.display()))
}

/// A CSV table read back: header and numeric rows.
pub struct Table {
    /// Column names.
    pub header: Vec<String>,
    /// Rows of numbers.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// Index of the named column.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }
}

/// Reads a numeric CSV with a header line; `#` lines and blank lines are skipped.
pub fn read_csv(path: &Path) -> Result<Table> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let mut lines = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'));
    let header: Vec<String> = lines
        .next()
        .with_context(|| format!("{}: empty file", path.display()))?
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let mut rows = Vec::new();
    for (i, l) in lines.enumerate() {
        let row: Result<Vec<f64>, _> = l.split(',').map(|s| s.trim().parse::<f64>()).collect();
        let row = row.with_context(|| {
            format!("{}: data line {}: not numbers: {l}", path.display(), i + 1)
        })?;
        if row.len() != header.len() {
            anyhow::bail!(
                "{}: data line {} has {} fields, expected {}",
                path.display(),
                i + 1,
                row.len(),
                header.len()
            );
        }
        rows.push(row);
    }
    Ok(Table { header, rows })
}
