//! The field paths of a struct (`inertia_b_kg_m2`, `orbit.a_m`), read through its `Serialize`
//! implementation: what [`crate::table::check_table`] compares with the fields a variable table
//! fills. Structs nest; anything else (numbers, enums, arrays, matrices) is one field.

use serde::ser::{self, Impossible, Serialize, SerializeStruct, Serializer};
use std::fmt;

/// Every leaf field of `value`, in declaration order, joined with `.`.
pub fn field_paths<T: Serialize>(value: &T) -> Vec<String> {
    let mut out = Vec::new();
    match value.serialize(Paths { path: String::new(), out: &mut out }) {
        Ok(()) | Err(Stop::Leaf) => out,
        Err(Stop::Custom(why)) => panic!("cannot list the fields: {why}"),
    }
}

/// `Leaf` ends the serialisation of a sequence, tuple or map, which counts as one field.
#[derive(Debug)]
enum Stop {
    Leaf,
    Custom(String),
}

impl fmt::Display for Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Stop::Leaf => f.write_str("a field that is not a struct"),
            Stop::Custom(why) => f.write_str(why),
        }
    }
}

impl std::error::Error for Stop {}

impl ser::Error for Stop {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Stop::Custom(msg.to_string())
    }
}

/// Serialises one value at `path`.
struct Paths<'a> {
    path: String,
    out: &'a mut Vec<String>,
}

impl Paths<'_> {
    fn leaf(self) -> Result<(), Stop> {
        self.out.push(self.path);
        Ok(())
    }
    fn compound_leaf<T>(self) -> Result<T, Stop> {
        self.out.push(self.path);
        Err(Stop::Leaf)
    }
}

macro_rules! leaves {
    ($($method:ident: $t:ty),*) => {
        $(fn $method(self, _: $t) -> Result<(), Stop> {
            self.leaf()
        })*
    };
}

impl<'a> Serializer for Paths<'a> {
    type Ok = ();
    type Error = Stop;
    type SerializeSeq = Impossible<(), Stop>;
    type SerializeTuple = Impossible<(), Stop>;
    type SerializeTupleStruct = Impossible<(), Stop>;
    type SerializeTupleVariant = Impossible<(), Stop>;
    type SerializeMap = Impossible<(), Stop>;
    type SerializeStruct = Fields<'a>;
    type SerializeStructVariant = Impossible<(), Stop>;

    leaves!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64,
        serialize_u8: u8, serialize_u16: u16, serialize_u32: u32, serialize_u64: u64, serialize_f32: f32,
        serialize_f64: f64, serialize_char: char, serialize_str: &str, serialize_bytes: &[u8],
        serialize_unit_struct: &'static str);

    fn serialize_none(self) -> Result<(), Stop> {
        self.leaf()
    }
    fn serialize_some<T: ?Sized + Serialize>(self, _: &T) -> Result<(), Stop> {
        self.leaf()
    }
    fn serialize_unit(self) -> Result<(), Stop> {
        self.leaf()
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Stop> {
        self.leaf()
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(self, _: &'static str, _: &T) -> Result<(), Stop> {
        self.leaf()
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<(), Stop> {
        self.leaf()
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, Stop> {
        self.compound_leaf()
    }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, Stop> {
        self.compound_leaf()
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeTupleStruct, Stop> {
        self.compound_leaf()
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, Stop> {
        self.compound_leaf()
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, Stop> {
        self.compound_leaf()
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Fields<'a>, Stop> {
        Ok(Fields { prefix: self.path, out: self.out })
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, Stop> {
        self.compound_leaf()
    }
}

/// The fields of a struct at `prefix`.
struct Fields<'a> {
    prefix: String,
    out: &'a mut Vec<String>,
}

impl SerializeStruct for Fields<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_field<T: ?Sized + Serialize>(&mut self, key: &'static str, value: &T) -> Result<(), Stop> {
        let path = if self.prefix.is_empty() { key.to_string() } else { format!("{}.{key}", self.prefix) };
        match value.serialize(Paths { path, out: self.out }) {
            Err(Stop::Leaf) => Ok(()),
            other => other,
        }
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Serialize;

    #[derive(Serialize)]
    struct Inner {
        a: f64,
        b: [f64; 2],
    }
    #[derive(Serialize)]
    struct Outer {
        x: nalgebra::Vector3<f64>,
        inner: Inner,
        flag: bool,
    }

    #[test]
    fn nested_structs_give_dotted_paths_and_arrays_one_field() {
        let v = Outer { x: nalgebra::Vector3::zeros(), inner: Inner { a: 1.0, b: [0.0; 2] }, flag: true };
        assert_eq!(field_paths(&v), ["x", "inner.a", "inner.b", "flag"]);
    }
}
