//! JSON with every object's keys in sorted order, written straight from a
//! `Serialize` value: the same text as `serde_json::to_string(&to_value(v)?)`
//! (whose `Map` is a `BTreeMap`, so reports, JSONL and their tests have always
//! had sorted keys), without building the `Value` tree. On a 100,000-link chain
//! the tree, its pretty printing and its drop took a third of `check --no-sweep
//! --format json`.
//!
//! Each object's entries are written in field order into the one output buffer,
//! and put in key order when the object ends; leaves (strings, numbers) are
//! written by serde_json itself, so escaping and number formatting are its own.
//! `tests` below hold both paths to the same text.

use serde::Serialize;
use serde::ser::{self, Error as _, SerializeMap as _, Serializer as _};
use serde_json::{Error, Value};
use std::borrow::Cow;

/// Compact JSON with sorted keys, as `serde_json::to_string(&serde_json::to_value(v)?)`.
pub fn to_string<T: Serialize + ?Sized>(value: &T) -> Result<String, Error> {
    let mut w = Writer::default();
    value.serialize(&mut w)?;
    // Only serde_json's own output and `str` keys were written.
    String::from_utf8(w.out).map_err(Error::custom)
}

/// serde_json's pretty layout (two-space indent, `"key": value`, `[]` and `{}`
/// when empty) of compact JSON text.
#[cfg(test)]
pub fn pretty(compact: &str) -> String {
    pretty_with_margin(compact, "")
}

/// [`pretty`] with `margin` before every line: one asset inside the report's
/// `assets` array.
pub fn pretty_with_margin(compact: &str, margin: &str) -> String {
    let bytes = compact.as_bytes();
    let mut out = Vec::with_capacity(bytes.len() * 2);
    out.extend_from_slice(margin.as_bytes());
    let mut depth = 0usize;
    let newline = |out: &mut Vec<u8>, depth: usize| {
        out.push(b'\n');
        out.extend_from_slice(margin.as_bytes());
        out.resize(out.len() + 2 * depth, b' ');
    };
    let mut i = 0;
    while i < bytes.len() {
        let b = bytes[i];
        match b {
            b'"' => {
                // A string, escapes and all, copied as it is.
                let start = i;
                i += 1;
                while i < bytes.len() && bytes[i] != b'"' {
                    i += if bytes[i] == b'\\' { 2 } else { 1 };
                }
                out.extend_from_slice(&bytes[start..(i + 1).min(bytes.len())]);
            }
            b'{' | b'[' => {
                let close = if b == b'{' { b'}' } else { b']' };
                out.push(b);
                if bytes.get(i + 1) == Some(&close) {
                    out.push(close);
                    i += 1;
                } else {
                    depth += 1;
                    newline(&mut out, depth);
                }
            }
            b'}' | b']' => {
                depth = depth.saturating_sub(1);
                newline(&mut out, depth);
                out.push(b);
            }
            b',' => {
                out.push(b',');
                newline(&mut out, depth);
            }
            b':' => out.extend_from_slice(b": "),
            _ => out.push(b),
        }
        i += 1;
    }
    // Bytes were copied whole from a `str`, and only ASCII was added.
    String::from_utf8(out).unwrap_or_default()
}

/// One `"key":value` of an object being written: its key and where it lies in
/// the output (without the comma before it).
struct Entry {
    key: Cow<'static, str>,
    start: usize,
    end: usize,
}

#[derive(Default)]
struct Writer {
    out: Vec<u8>,
    /// Entry lists of finished objects, reused (one list per object open at a time).
    pool: Vec<Vec<Entry>>,
    /// Where an object's entries are copied while they are put in order.
    scratch: Vec<u8>,
}

impl Writer {
    fn leaf<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Error> {
        serde_json::to_writer(&mut self.out, v)
    }

    fn object(&mut self) -> Object<'_> {
        self.out.push(b'{');
        let entries = self.pool.pop().unwrap_or_default();
        Object {
            w: self,
            entries,
            key: None,
            variant: false,
        }
    }

    /// `{"variant":` before the value of an enum variant with data.
    fn open_variant(&mut self, variant: &str) -> Result<(), Error> {
        self.out.push(b'{');
        self.leaf(variant)?;
        self.out.push(b':');
        Ok(())
    }
}

type Result<T, E = Error> = std::result::Result<T, E>;

impl<'a> ser::Serializer for &'a mut Writer {
    type Ok = ();
    type Error = Error;
    type SerializeSeq = Array<'a>;
    type SerializeTuple = Array<'a>;
    type SerializeTupleStruct = Array<'a>;
    type SerializeTupleVariant = Array<'a>;
    type SerializeMap = Object<'a>;
    type SerializeStruct = Object<'a>;
    type SerializeStructVariant = Object<'a>;

    fn serialize_bool(self, v: bool) -> Result<()> {
        self.leaf(&v)
    }
    fn serialize_i8(self, v: i8) -> Result<()> {
        self.leaf(&v)
    }
    fn serialize_i16(self, v: i16) -> Result<()> {
        self.leaf(&v)
    }
    fn serialize_i32(self, v: i32) -> Result<()> {
        self.leaf(&v)
    }
    fn serialize_i64(self, v: i64) -> Result<()> {
        self.leaf(&v)
    }
    /// `Value` holds 64-bit integers only (no `arbitrary_precision` here).
    fn serialize_i128(self, v: i128) -> Result<()> {
        match (i64::try_from(v), u64::try_from(v)) {
            (Ok(i), _) => self.leaf(&i),
            (_, Ok(u)) => self.leaf(&u),
            _ => Err(Error::custom("number out of range")),
        }
    }
    fn serialize_u8(self, v: u8) -> Result<()> {
        self.leaf(&v)
    }
    fn serialize_u16(self, v: u16) -> Result<()> {
        self.leaf(&v)
    }
    fn serialize_u32(self, v: u32) -> Result<()> {
        self.leaf(&v)
    }
    fn serialize_u64(self, v: u64) -> Result<()> {
        self.leaf(&v)
    }
    fn serialize_u128(self, v: u128) -> Result<()> {
        let v = u64::try_from(v).map_err(|_| Error::custom("number out of range"))?;
        self.leaf(&v)
    }
    /// `Value` widens an f32 to f64 (0.1f32 is written 0.10000000149011612).
    fn serialize_f32(self, v: f32) -> Result<()> {
        self.leaf(&(v as f64))
    }
    fn serialize_f64(self, v: f64) -> Result<()> {
        self.leaf(&v)
    }
    fn serialize_char(self, v: char) -> Result<()> {
        self.leaf(&v)
    }
    fn serialize_str(self, v: &str) -> Result<()> {
        self.leaf(v)
    }
    /// `Value` has no bytes: an array of numbers.
    fn serialize_bytes(self, v: &[u8]) -> Result<()> {
        self.leaf(v)
    }
    fn serialize_none(self) -> Result<()> {
        self.leaf(&())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Result<()> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<()> {
        self.leaf(&())
    }
    fn serialize_unit_struct(self, _name: &'static str) -> Result<()> {
        self.leaf(&())
    }
    fn serialize_unit_variant(
        self,
        _name: &'static str,
        _i: u32,
        variant: &'static str,
    ) -> Result<()> {
        self.leaf(variant)
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _name: &'static str,
        v: &T,
    ) -> Result<()> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _name: &'static str,
        _i: u32,
        variant: &'static str,
        v: &T,
    ) -> Result<()> {
        self.open_variant(variant)?;
        v.serialize(&mut *self)?;
        self.out.push(b'}');
        Ok(())
    }
    fn serialize_seq(self, _len: Option<usize>) -> Result<Array<'a>> {
        self.out.push(b'[');
        Ok(Array {
            w: self,
            first: true,
            variant: false,
        })
    }
    fn serialize_tuple(self, len: usize) -> Result<Array<'a>> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_struct(self, _name: &'static str, len: usize) -> Result<Array<'a>> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_variant(
        self,
        _name: &'static str,
        _i: u32,
        variant: &'static str,
        _len: usize,
    ) -> Result<Array<'a>> {
        self.open_variant(variant)?;
        self.out.push(b'[');
        Ok(Array {
            w: self,
            first: true,
            variant: true,
        })
    }
    fn serialize_map(self, _len: Option<usize>) -> Result<Object<'a>> {
        Ok(self.object())
    }
    fn serialize_struct(self, _name: &'static str, _len: usize) -> Result<Object<'a>> {
        Ok(self.object())
    }
    fn serialize_struct_variant(
        self,
        _name: &'static str,
        _i: u32,
        variant: &'static str,
        _len: usize,
    ) -> Result<Object<'a>> {
        self.open_variant(variant)?;
        let mut object = self.object();
        object.variant = true;
        Ok(object)
    }
}

struct Array<'a> {
    w: &'a mut Writer,
    first: bool,
    /// Closes a `{"variant":` too.
    variant: bool,
}

impl Array<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<()> {
        if !self.first {
            self.w.out.push(b',');
        }
        self.first = false;
        v.serialize(&mut *self.w)
    }

    fn close(self) -> Result<()> {
        self.w.out.push(b']');
        if self.variant {
            self.w.out.push(b'}');
        }
        Ok(())
    }
}

/// serde has one trait per kind of sequence; all are JSON arrays here.
macro_rules! array_impl {
    ($trait:ident, $method:ident) => {
        impl ser::$trait for Array<'_> {
            type Ok = ();
            type Error = Error;
            fn $method<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<()> {
                self.element(v)
            }
            fn end(self) -> Result<()> {
                self.close()
            }
        }
    };
}

array_impl!(SerializeSeq, serialize_element);
array_impl!(SerializeTuple, serialize_element);
array_impl!(SerializeTupleStruct, serialize_field);
array_impl!(SerializeTupleVariant, serialize_field);

struct Object<'a> {
    w: &'a mut Writer,
    entries: Vec<Entry>,
    /// A map key given before its value.
    key: Option<String>,
    /// Closes a `{"variant":` too.
    variant: bool,
}

impl Object<'_> {
    fn entry<T: Serialize + ?Sized>(&mut self, key: Cow<'static, str>, v: &T) -> Result<()> {
        if !self.entries.is_empty() {
            self.w.out.push(b',');
        }
        let start = self.w.out.len();
        self.w.leaf(key.as_ref())?;
        self.w.out.push(b':');
        v.serialize(&mut *self.w)?;
        self.entries.push(Entry {
            key,
            start,
            end: self.w.out.len(),
        });
        Ok(())
    }

    /// Puts the entries in key order, the last of equal keys winning (as a
    /// `BTreeMap` insert does), and closes the object.
    fn close(mut self) -> Result<()> {
        let in_order = self.entries.windows(2).all(|p| p[0].key < p[1].key);
        if !in_order {
            let w = &mut *self.w;
            let base = self.entries[0].start;
            w.scratch.clear();
            w.scratch.extend_from_slice(&w.out[base..]);
            w.out.truncate(base);
            // Stable, so equal keys keep their order and the last is kept below.
            self.entries.sort_by(|a, b| a.key.cmp(&b.key));
            let n = self.entries.len();
            for (k, e) in self.entries.iter().enumerate() {
                if k + 1 < n && self.entries[k + 1].key == e.key {
                    continue;
                }
                if w.out.len() > base {
                    w.out.push(b',');
                }
                w.out
                    .extend_from_slice(&w.scratch[e.start - base..e.end - base]);
            }
        }
        self.w.out.push(b'}');
        if self.variant {
            self.w.out.push(b'}');
        }
        self.entries.clear();
        self.w.pool.push(std::mem::take(&mut self.entries));
        Ok(())
    }
}

/// A map key as `Value` has it: serde_json's own rules (strings, numbers,
/// booleans and unit variants become strings; anything else is an error).
fn key_string<T: Serialize + ?Sized>(key: &T) -> Result<String> {
    let mut map = serde_json::value::Serializer.serialize_map(Some(1))?;
    map.serialize_key(key)?;
    map.serialize_value(&())?;
    match ser::SerializeMap::end(map)? {
        Value::Object(m) => m
            .into_iter()
            .next()
            .map(|(k, _)| k)
            .ok_or_else(|| Error::custom("map key vanished")),
        _ => Err(Error::custom("a map serialised as something else")),
    }
}

impl ser::SerializeMap for Object<'_> {
    type Ok = ();
    type Error = Error;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<()> {
        self.key = Some(key_string(key)?);
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<()> {
        let key = self
            .key
            .take()
            .ok_or_else(|| Error::custom("serialize_value before serialize_key"))?;
        self.entry(Cow::Owned(key), v)
    }
    fn end(self) -> Result<()> {
        self.close()
    }
}

/// Structs and struct variants: JSON objects keyed by field name.
macro_rules! struct_impl {
    ($trait:ident) => {
        impl ser::$trait for Object<'_> {
            type Ok = ();
            type Error = Error;
            fn serialize_field<T: Serialize + ?Sized>(
                &mut self,
                key: &'static str,
                v: &T,
            ) -> Result<()> {
                self.entry(Cow::Borrowed(key), v)
            }
            fn end(self) -> Result<()> {
                self.close()
            }
        }
    };
}

struct_impl!(SerializeStruct);
struct_impl!(SerializeStructVariant);

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    #[derive(Serialize)]
    #[serde(rename_all = "lowercase")]
    enum Shape {
        Dot,
        Wrapped(f32),
        Pair(u8, i64),
        Named { z: bool, a: Option<char> },
    }

    #[derive(Serialize)]
    struct Inner {
        zeta: f64,
        alpha: Vec<Shape>,
        #[serde(skip_serializing_if = "Option::is_none")]
        skipped: Option<u8>,
        empty: Vec<u8>,
        nothing: HashMap<String, u8>,
    }

    #[derive(Serialize)]
    #[serde(tag = "kind", rename_all = "lowercase")]
    enum Tagged {
        Joint { name: String },
    }

    #[derive(Serialize)]
    struct Outer {
        name: &'static str,
        #[serde(flatten)]
        inner: Inner,
        tagged: Tagged,
        counts: HashMap<u32, String>,
        bytes: serde_bytes_like::Bytes,
        big: i128,
        tuple: (u8, &'static str),
        weird: &'static str,
    }

    /// `serialize_bytes` without a dependency for it.
    mod serde_bytes_like {
        pub struct Bytes(pub Vec<u8>);
        impl serde::Serialize for Bytes {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_bytes(&self.0)
            }
        }
    }

    fn sample() -> Outer {
        Outer {
            name: "n",
            inner: Inner {
                zeta: f64::NAN,
                alpha: vec![
                    Shape::Dot,
                    Shape::Wrapped(0.1),
                    Shape::Pair(7, -3),
                    Shape::Named {
                        z: true,
                        a: Some('"'),
                    },
                ],
                skipped: None,
                empty: Vec::new(),
                nothing: HashMap::new(),
            },
            tagged: Tagged::Joint {
                name: "j\u{1}\\é".into(),
            },
            counts: [(10, "ten".to_string()), (9, "nine".to_string())]
                .into_iter()
                .collect(),
            bytes: serde_bytes_like::Bytes(vec![0, 255]),
            big: -(1 << 40),
            tuple: (1, "x"),
            weird: "line\nbreak, {\"not\": [json]}",
        }
    }

    #[test]
    fn same_text_as_through_a_value() {
        let value = serde_json::to_value(sample()).unwrap();
        let compact = to_string(&sample()).unwrap();
        assert_eq!(compact, serde_json::to_string(&value).unwrap());
        let pretty_value = serde_json::to_string_pretty(&value).unwrap();
        assert_eq!(pretty(&compact), pretty_value);
        assert_eq!(
            pretty_with_margin(&compact, "    "),
            format!("    {}", pretty_value.replace('\n', "\n    "))
        );
        for leaf in ["[]", "{}", "1.5", "\"s\"", "null"] {
            let v: Value = serde_json::from_str(leaf).unwrap();
            assert_eq!(pretty(leaf), serde_json::to_string_pretty(&v).unwrap());
        }
    }

    #[test]
    fn out_of_range_integers_fail_as_through_a_value() {
        assert!(to_string(&u128::MAX).is_err());
        assert!(serde_json::to_value(u128::MAX).is_err());
        assert_eq!(
            to_string(&(u64::MAX as i128)).unwrap(),
            u64::MAX.to_string()
        );
    }
}
