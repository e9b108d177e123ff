//! Typed CSV rows: a row is a struct of `f64` fields deriving `Serialize`; its serde field
//! names (with `#[serde(rename)]` where the unit needs capitals) are the column names, so the
//! header and the values come from one definition.
//!
//! The numbers are written with Rust's `Display` for `f64` (shortest representation that
//! reads back to the same value, no exponent), which the files have always used; the `csv`
//! crate writes floats through `ryu` (`1e-7`, `0.0`), which would change every file's text,
//! so this small serde serializer is used instead.

use serde::ser::{self, Impossible, Serialize};
use std::fmt;

/// Why a value is no CSV row: the row types are flat structs of `f64`.
#[derive(Debug)]
pub struct NotARow(String);

impl fmt::Display for NotARow {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "not a CSV row of numbers: {}", self.0)
    }
}

impl std::error::Error for NotARow {}

impl ser::Error for NotARow {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        NotARow(msg.to_string())
    }
}

/// The column names and values of one row.
pub fn fields<T: Serialize>(row: &T) -> Result<(Vec<&'static str>, Vec<f64>), NotARow> {
    let mut c = Collector::default();
    row.serialize(&mut c)?;
    Ok((c.names, c.values))
}

/// The column names of the row type `T`.
pub fn columns<T: Serialize + Default>() -> Vec<&'static str> {
    fields(&T::default())
        .expect("row types are flat structs of f64")
        .0
}

#[derive(Default)]
struct Collector {
    names: Vec<&'static str>,
    values: Vec<f64>,
}

/// Serialises one field's value: a number.
struct Number;

macro_rules! reject {
    ($($f:ident($($t:ty),*) -> $ok:ty;)*) => {
        $(fn $f(self, $(_: $t),*) -> Result<$ok, NotARow> {
            Err(NotARow(stringify!($f).into()))
        })*
    };
}

macro_rules! number_from {
    ($($f:ident($t:ty);)*) => {
        $(fn $f(self, v: $t) -> Result<f64, NotARow> {
            Ok(v as f64)
        })*
    };
}

impl ser::Serializer for Number {
    type Ok = f64;
    type Error = NotARow;
    type SerializeSeq = Impossible<f64, NotARow>;
    type SerializeTuple = Impossible<f64, NotARow>;
    type SerializeTupleStruct = Impossible<f64, NotARow>;
    type SerializeTupleVariant = Impossible<f64, NotARow>;
    type SerializeMap = Impossible<f64, NotARow>;
    type SerializeStruct = Impossible<f64, NotARow>;
    type SerializeStructVariant = Impossible<f64, NotARow>;

    number_from! {
        serialize_f64(f64); serialize_f32(f32);
        serialize_i8(i8); serialize_i16(i16); serialize_i32(i32); serialize_i64(i64);
        serialize_u8(u8); serialize_u16(u16); serialize_u32(u32); serialize_u64(u64);
    }
    reject! {
        serialize_bool(bool) -> f64;
        serialize_char(char) -> f64;
        serialize_str(&str) -> f64;
        serialize_bytes(&[u8]) -> f64;
        serialize_none() -> f64;
        serialize_unit() -> f64;
        serialize_unit_struct(&'static str) -> f64;
        serialize_unit_variant(&'static str, u32, &'static str) -> f64;
        serialize_seq(Option<usize>) -> Self::SerializeSeq;
        serialize_tuple(usize) -> Self::SerializeTuple;
        serialize_tuple_struct(&'static str, usize) -> Self::SerializeTupleStruct;
        serialize_tuple_variant(&'static str, u32, &'static str, usize) -> Self::SerializeTupleVariant;
        serialize_map(Option<usize>) -> Self::SerializeMap;
        serialize_struct(&'static str, usize) -> Self::SerializeStruct;
        serialize_struct_variant(&'static str, u32, &'static str, usize) -> Self::SerializeStructVariant;
    }
    fn serialize_some<T: ?Sized + Serialize>(self, v: &T) -> Result<f64, NotARow> {
        v.serialize(self)
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<f64, NotARow> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<f64, NotARow> {
        Err(NotARow("serialize_newtype_variant".into()))
    }
}

impl ser::SerializeStruct for &mut Collector {
    type Ok = ();
    type Error = NotARow;
    fn serialize_field<T: ?Sized + Serialize>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), NotARow> {
        self.names.push(key);
        self.values.push(value.serialize(Number)?);
        Ok(())
    }
    fn end(self) -> Result<(), NotARow> {
        Ok(())
    }
}

impl ser::Serializer for &mut Collector {
    type Ok = ();
    type Error = NotARow;
    type SerializeSeq = Impossible<(), NotARow>;
    type SerializeTuple = Impossible<(), NotARow>;
    type SerializeTupleStruct = Impossible<(), NotARow>;
    type SerializeTupleVariant = Impossible<(), NotARow>;
    type SerializeMap = Impossible<(), NotARow>;
    type SerializeStruct = Self;
    type SerializeStructVariant = Impossible<(), NotARow>;

    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, NotARow> {
        Ok(self)
    }
    reject! {
        serialize_bool(bool) -> ();
        serialize_i8(i8) -> (); serialize_i16(i16) -> (); serialize_i32(i32) -> ();
        serialize_i64(i64) -> (); serialize_u8(u8) -> (); serialize_u16(u16) -> ();
        serialize_u32(u32) -> (); serialize_u64(u64) -> ();
        serialize_f32(f32) -> (); serialize_f64(f64) -> ();
        serialize_char(char) -> ();
        serialize_str(&str) -> ();
        serialize_bytes(&[u8]) -> ();
        serialize_none() -> ();
        serialize_unit() -> ();
        serialize_unit_struct(&'static str) -> ();
        serialize_unit_variant(&'static str, u32, &'static str) -> ();
        serialize_seq(Option<usize>) -> Self::SerializeSeq;
        serialize_tuple(usize) -> Self::SerializeTuple;
        serialize_tuple_struct(&'static str, usize) -> Self::SerializeTupleStruct;
        serialize_tuple_variant(&'static str, u32, &'static str, usize) -> Self::SerializeTupleVariant;
        serialize_map(Option<usize>) -> Self::SerializeMap;
        serialize_struct_variant(&'static str, u32, &'static str, usize) -> Self::SerializeStructVariant;
    }
    fn serialize_some<T: ?Sized + Serialize>(self, v: &T) -> Result<(), NotARow> {
        v.serialize(self)
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<(), NotARow> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<(), NotARow> {
        Err(NotARow("serialize_newtype_variant".into()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Serialize;

    #[derive(Serialize, Default)]
    struct R {
        a_s: f64,
        #[serde(rename = "b_Hz")]
        b_hz: f64,
    }

    #[test]
    fn names_and_values_in_field_order() {
        let (n, v) = fields(&R {
            a_s: 1.5,
            b_hz: -2.0,
        })
        .unwrap();
        assert_eq!(n, ["a_s", "b_Hz"]);
        assert_eq!(v, [1.5, -2.0]);
        assert_eq!(columns::<R>(), ["a_s", "b_Hz"]);
    }

    #[test]
    fn rejects_what_is_no_flat_row() {
        assert!(fields(&1.0f64).is_err());
        #[derive(Serialize)]
        struct S {
            name: &'static str,
        }
        assert!(fields(&S { name: "x" }).is_err());
    }
}
