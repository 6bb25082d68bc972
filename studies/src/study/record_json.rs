//! Case records as JSON that keep non-finite numbers. serde_json writes an f64 NaN or
//! infinity as `null` and refuses to read `null` back as an f64 (serde-rs/json#202, open
//! since 2017), so a record with a NaN in it (a stopped run's missing numbers) did not read
//! back. Here [`to_string`] writes a non-finite float as the string `"NaN"`, `"Infinity"` or
//! `"-Infinity"` (what Python's `float()` and JavaScript read), every other value exactly as
//! serde_json does; [`from_str`] reads those strings as the floats where a float is asked for,
//! also inside flattened structs and internally tagged enums (which serde buffers untyped), and
//! reads an older record's `null` as NaN where an f64 is asked for (`None` for an `Option`).
//! Hand-written: no maintained crate does either (serde_with's per-field adapters would touch
//! every study's types). The one ambiguity: a string field holding exactly "NaN", "Infinity"
//! or "-Infinity" inside a flattened struct or a tagged enum does not read back.

use serde::de::value::StringDeserializer;
use serde::de::{self, DeserializeOwned, DeserializeSeed, IntoDeserializer, Visitor};
use serde::ser::{self, Serialize, Serializer};
use serde_json::{Error, Value};

const NAN: &str = "NaN";
const INFINITY: &str = "Infinity";
const NEG_INFINITY: &str = "-Infinity";

/// `value` as JSON text, with non-finite floats as strings.
pub fn to_string<T: Serialize + ?Sized>(value: &T) -> Result<String, Error> {
    let mut out = Vec::new();
    value.serialize(Finite(&mut serde_json::Serializer::new(&mut out)))?;
    Ok(String::from_utf8(out).expect("serde_json writes UTF-8"))
}

/// A value of type `T` from JSON text written by [`to_string`] (or by serde_json).
pub fn from_str<T: DeserializeOwned>(text: &str) -> Result<T, Error> {
    let value: Value = serde_json::from_str(text)?;
    T::deserialize(Lenient(value))
}

/// The string standing for a non-finite float.
fn non_finite(v: f64) -> Option<&'static str> {
    match v {
        _ if v.is_nan() => Some(NAN),
        f64::INFINITY => Some(INFINITY),
        f64::NEG_INFINITY => Some(NEG_INFINITY),
        _ => None,
    }
}

/// The float a string stands for.
fn float_of(s: &str) -> Option<f64> {
    match s {
        NAN => Some(f64::NAN),
        INFINITY => Some(f64::INFINITY),
        NEG_INFINITY => Some(f64::NEG_INFINITY),
        _ => None,
    }
}

/// A serializer (or one of its compound parts) that writes non-finite floats as strings.
struct Finite<S>(S);

/// A value serialized through [`Finite`].
struct Nested<'a, T: ?Sized>(&'a T);

impl<T: Serialize + ?Sized> Serialize for Nested<'_, T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.0.serialize(Finite(s))
    }
}

macro_rules! forward {
    ($($method:ident($($arg:ident: $ty:ty),*);)*) => {
        $(fn $method(self, $($arg: $ty),*) -> Result<S::Ok, S::Error> {
            self.0.$method($($arg),*)
        })*
    };
}

impl<S: Serializer> Serializer for Finite<S> {
    type Ok = S::Ok;
    type Error = S::Error;
    type SerializeSeq = Finite<S::SerializeSeq>;
    type SerializeTuple = Finite<S::SerializeTuple>;
    type SerializeTupleStruct = Finite<S::SerializeTupleStruct>;
    type SerializeTupleVariant = Finite<S::SerializeTupleVariant>;
    type SerializeMap = Finite<S::SerializeMap>;
    type SerializeStruct = Finite<S::SerializeStruct>;
    type SerializeStructVariant = Finite<S::SerializeStructVariant>;

    fn serialize_f64(self, v: f64) -> Result<S::Ok, S::Error> {
        match non_finite(v) {
            Some(s) => self.0.serialize_str(s),
            None => self.0.serialize_f64(v),
        }
    }

    fn serialize_f32(self, v: f32) -> Result<S::Ok, S::Error> {
        match non_finite(v.into()) {
            Some(s) => self.0.serialize_str(s),
            None => self.0.serialize_f32(v),
        }
    }

    forward! {
        serialize_bool(v: bool); serialize_i8(v: i8); serialize_i16(v: i16); serialize_i32(v: i32);
        serialize_i64(v: i64); serialize_i128(v: i128); serialize_u8(v: u8); serialize_u16(v: u16);
        serialize_u32(v: u32); serialize_u64(v: u64); serialize_u128(v: u128); serialize_char(v: char);
        serialize_str(v: &str); serialize_bytes(v: &[u8]); serialize_none(); serialize_unit();
        serialize_unit_struct(name: &'static str);
        serialize_unit_variant(name: &'static str, index: u32, variant: &'static str);
    }

    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Result<S::Ok, S::Error> {
        self.0.serialize_some(&Nested(v))
    }

    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, name: &'static str, v: &T) -> Result<S::Ok, S::Error> {
        self.0.serialize_newtype_struct(name, &Nested(v))
    }

    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        name: &'static str,
        index: u32,
        variant: &'static str,
        v: &T,
    ) -> Result<S::Ok, S::Error> {
        self.0.serialize_newtype_variant(name, index, variant, &Nested(v))
    }

    fn serialize_seq(self, len: Option<usize>) -> Result<Self::SerializeSeq, S::Error> {
        self.0.serialize_seq(len).map(Finite)
    }

    fn serialize_tuple(self, len: usize) -> Result<Self::SerializeTuple, S::Error> {
        self.0.serialize_tuple(len).map(Finite)
    }

    fn serialize_tuple_struct(self, name: &'static str, len: usize) -> Result<Self::SerializeTupleStruct, S::Error> {
        self.0.serialize_tuple_struct(name, len).map(Finite)
    }

    fn serialize_tuple_variant(
        self,
        name: &'static str,
        index: u32,
        variant: &'static str,
        len: usize,
    ) -> Result<Self::SerializeTupleVariant, S::Error> {
        self.0.serialize_tuple_variant(name, index, variant, len).map(Finite)
    }

    fn serialize_map(self, len: Option<usize>) -> Result<Self::SerializeMap, S::Error> {
        self.0.serialize_map(len).map(Finite)
    }

    fn serialize_struct(self, name: &'static str, len: usize) -> Result<Self::SerializeStruct, S::Error> {
        self.0.serialize_struct(name, len).map(Finite)
    }

    fn serialize_struct_variant(
        self,
        name: &'static str,
        index: u32,
        variant: &'static str,
        len: usize,
    ) -> Result<Self::SerializeStructVariant, S::Error> {
        self.0.serialize_struct_variant(name, index, variant, len).map(Finite)
    }

    fn is_human_readable(&self) -> bool {
        self.0.is_human_readable()
    }
}

/// The compound parts: each element, entry or field through [`Nested`].
macro_rules! compound {
    ($($part:ident { $element:ident($($key:ident: $kty:ty),*) })*) => {
        $(impl<S: ser::$part> ser::$part for Finite<S> {
            type Ok = S::Ok;
            type Error = S::Error;

            fn $element<T: Serialize + ?Sized>(&mut self, $($key: $kty,)* v: &T) -> Result<(), S::Error> {
                self.0.$element($($key,)* &Nested(v))
            }

            fn end(self) -> Result<S::Ok, S::Error> {
                self.0.end()
            }
        })*
    };
}

compound! {
    SerializeSeq { serialize_element() }
    SerializeTuple { serialize_element() }
    SerializeTupleStruct { serialize_field() }
    SerializeTupleVariant { serialize_field() }
    SerializeStruct { serialize_field(key: &'static str) }
    SerializeStructVariant { serialize_field(key: &'static str) }
}

impl<S: ser::SerializeMap> ser::SerializeMap for Finite<S> {
    type Ok = S::Ok;
    type Error = S::Error;

    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), S::Error> {
        self.0.serialize_key(&Nested(key))
    }

    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), S::Error> {
        self.0.serialize_value(&Nested(v))
    }

    fn end(self) -> Result<S::Ok, S::Error> {
        self.0.end()
    }
}

/// A JSON value that reads the strings of non-finite floats (and `null`) as floats where a
/// float is asked for.
struct Lenient(Value);

impl<'de> de::Deserializer<'de> for Lenient {
    type Error = Error;

    /// Untyped (serde's buffering for flattened structs and tagged enums): the strings of
    /// non-finite floats are floats.
    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        match self.0 {
            Value::Array(items) => visitor.visit_seq(Seq(items.into_iter())),
            Value::Object(map) => visitor.visit_map(Entries { entries: map.into_iter(), value: None }),
            Value::String(s) => match float_of(&s) {
                Some(v) => visitor.visit_f64(v),
                None => visitor.visit_string(s),
            },
            other => other.deserialize_any(visitor),
        }
    }

    fn deserialize_f64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        match self.0 {
            Value::Null => visitor.visit_f64(f64::NAN),
            other => Lenient(other).deserialize_any(visitor),
        }
    }

    fn deserialize_f32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        self.deserialize_f64(visitor)
    }

    /// Typed strings are read as they are (a label "NaN" stays a string).
    fn deserialize_string<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        match self.0 {
            Value::String(s) => visitor.visit_string(s),
            other => Lenient(other).deserialize_any(visitor),
        }
    }

    fn deserialize_str<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        self.deserialize_string(visitor)
    }

    fn deserialize_char<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        self.deserialize_string(visitor)
    }

    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        match self.0 {
            Value::Null => visitor.visit_none(),
            other => visitor.visit_some(Lenient(other)),
        }
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(self, _name: &'static str, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_newtype_struct(self)
    }

    /// As serde_json: a unit variant is a string, any other variant an object of one entry.
    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Error> {
        match self.0 {
            Value::String(variant) => visitor.visit_enum(variant.into_deserializer()),
            Value::Object(map) if map.len() == 1 => {
                let (variant, value) = map.into_iter().next().expect("one entry");
                visitor.visit_enum(Variant { variant, value })
            }
            other => Err(de::Error::invalid_type(unexpected(&other), &"a string or an object of one entry")),
        }
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 bytes byte_buf unit
        unit_struct seq tuple tuple_struct map struct identifier ignored_any
    }
}

fn unexpected(v: &Value) -> de::Unexpected<'_> {
    match v {
        Value::Null => de::Unexpected::Unit,
        Value::Bool(b) => de::Unexpected::Bool(*b),
        Value::Number(_) => de::Unexpected::Other("a number"),
        Value::String(s) => de::Unexpected::Str(s),
        Value::Array(_) => de::Unexpected::Seq,
        Value::Object(_) => de::Unexpected::Map,
    }
}

struct Seq(std::vec::IntoIter<Value>);

impl<'de> de::SeqAccess<'de> for Seq {
    type Error = Error;

    fn next_element_seed<T: DeserializeSeed<'de>>(&mut self, seed: T) -> Result<Option<T::Value>, Error> {
        self.0.next().map(|v| seed.deserialize(Lenient(v))).transpose()
    }

    fn size_hint(&self) -> Option<usize> {
        Some(self.0.len())
    }
}

struct Entries {
    entries: serde_json::map::IntoIter,
    value: Option<Value>,
}

impl<'de> de::MapAccess<'de> for Entries {
    type Error = Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> Result<Option<K::Value>, Error> {
        match self.entries.next() {
            Some((key, value)) => {
                self.value = Some(value);
                seed.deserialize(StringDeserializer::<Error>::new(key)).map(Some)
            }
            None => Ok(None),
        }
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, Error> {
        let value = self.value.take().ok_or_else(|| <Error as de::Error>::custom("a map value without its key"))?;
        seed.deserialize(Lenient(value))
    }

    fn size_hint(&self) -> Option<usize> {
        Some(self.entries.len())
    }
}

/// An enum variant with data: its name and its value.
struct Variant {
    variant: String,
    value: Value,
}

impl<'de> de::EnumAccess<'de> for Variant {
    type Error = Error;
    type Variant = Lenient;

    fn variant_seed<V: DeserializeSeed<'de>>(self, seed: V) -> Result<(V::Value, Lenient), Error> {
        let name = seed.deserialize(StringDeserializer::<Error>::new(self.variant))?;
        Ok((name, Lenient(self.value)))
    }
}

impl<'de> de::VariantAccess<'de> for Lenient {
    type Error = Error;

    fn unit_variant(self) -> Result<(), Error> {
        match self.0 {
            Value::Null => Ok(()),
            other => Err(de::Error::invalid_type(unexpected(&other), &"a unit variant")),
        }
    }

    fn newtype_variant_seed<T: DeserializeSeed<'de>>(self, seed: T) -> Result<T::Value, Error> {
        seed.deserialize(self)
    }

    fn tuple_variant<V: Visitor<'de>>(self, _len: usize, visitor: V) -> Result<V::Value, Error> {
        de::Deserializer::deserialize_any(self, visitor)
    }

    fn struct_variant<V: Visitor<'de>>(self, _fields: &'static [&'static str], visitor: V) -> Result<V::Value, Error> {
        de::Deserializer::deserialize_any(self, visitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::{Deserialize, Serialize};
    use std::collections::BTreeMap;

    #[derive(Debug, Serialize, Deserialize, PartialEq)]
    enum Kind {
        Plain,
        Rate(f64),
        Pair(f64, f32),
        Named { value: f64, note: Option<String> },
    }

    /// Read through serde's untyped buffer (as a flattened struct is).
    #[derive(Debug, Serialize, Deserialize)]
    struct Numbers {
        peak: f64,
        stopped: Option<String>,
        label: String,
    }

    #[derive(Debug, Serialize, Deserialize)]
    #[serde(tag = "kind", rename_all = "lowercase")]
    enum Tagged {
        Loop { error: f64, times: Vec<f64> },
        Eddy { error: f64 },
    }

    #[derive(Debug, Serialize, Deserialize)]
    struct Record {
        nan: f64,
        inf: f64,
        neg_inf: f32,
        missing: Option<f64>,
        present: Option<f64>,
        series: Vec<f64>,
        kinds: Vec<Kind>,
        by_name: BTreeMap<String, [f64; 2]>,
        wrapped: Wrapped,
        #[serde(flatten)]
        numbers: Numbers,
        tagged: Vec<Tagged>,
        unit: (),
        count: usize,
        signed: i64,
        text: String,
    }

    #[derive(Debug, Serialize, Deserialize, PartialEq)]
    struct Wrapped(f64);

    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    fn sample() -> Record {
        Record {
            nan: f64::NAN,
            inf: f64::INFINITY,
            neg_inf: f32::NEG_INFINITY,
            missing: None,
            present: Some(1.0 / 3.0),
            series: vec![0.1, f64::NAN, -0.0, 5e-324, f64::NEG_INFINITY],
            kinds: vec![Kind::Plain, Kind::Rate(f64::NAN), Kind::Pair(2.5, f32::NAN), Kind::Named { value: f64::INFINITY, note: None }],
            by_name: BTreeMap::from([("a".to_string(), [f64::NAN, 1e300])]),
            wrapped: Wrapped(f64::NAN),
            numbers: Numbers { peak: f64::NAN, stopped: None, label: "flip".into() },
            tagged: vec![Tagged::Loop { error: f64::NAN, times: vec![f64::NAN, 2.0] }, Tagged::Eddy { error: 0.25 }],
            unit: (),
            count: 7,
            signed: -3,
            text: NAN.into(),
        }
    }

    #[test]
    fn non_finite_numbers_read_back_everywhere_and_finite_ones_bit_for_bit() {
        let text = to_string(&sample()).unwrap();
        // serde_json's own text of it has nulls it cannot read back (the reason for this module).
        assert!(serde_json::from_str::<Record>(&serde_json::to_string(&sample()).unwrap()).is_err());
        let back: Record = from_str(&text).unwrap();
        assert!(back.nan.is_nan() && back.inf == f64::INFINITY && back.neg_inf == f32::NEG_INFINITY);
        assert_eq!((back.missing, back.present.map(f64::to_bits)), (None, Some((1.0f64 / 3.0).to_bits())));
        assert_eq!(bits(&back.series), bits(&sample().series));
        assert_eq!(back.kinds[0], Kind::Plain);
        assert!(matches!(back.kinds[1], Kind::Rate(r) if r.is_nan()));
        assert!(matches!(back.kinds[2], Kind::Pair(a, b) if a == 2.5 && b.is_nan()));
        assert!(matches!(&back.kinds[3], Kind::Named { value, note: None } if *value == f64::INFINITY));
        assert!(back.by_name["a"][0].is_nan() && back.by_name["a"][1] == 1e300);
        assert!(back.wrapped.0.is_nan());
        assert!(back.numbers.peak.is_nan() && back.numbers.stopped.is_none() && back.numbers.label == "flip");
        assert!(matches!(&back.tagged[0], Tagged::Loop { error, times } if error.is_nan() && times[0].is_nan() && times[1] == 2.0));
        assert!(matches!(back.tagged[1], Tagged::Eddy { error } if error == 0.25));
        assert_eq!((back.count, back.signed, back.text.as_str()), (7, -3, NAN));
    }

    #[test]
    fn finite_values_are_written_as_serde_json_writes_them_and_nulls_read_as_nan() {
        let mut r = sample();
        (r.nan, r.inf, r.neg_inf, r.series, r.kinds, r.by_name) = (1.5, 2.0, -3.0, vec![0.1], vec![Kind::Rate(4.0)], BTreeMap::new());
        (r.wrapped, r.numbers.peak, r.tagged) = (Wrapped(0.5), 2.5, vec![]);
        assert_eq!(to_string(&r).unwrap(), serde_json::to_string(&r).unwrap());
        // An older record: serde_json's null for a NaN in a typed f64.
        let older: Vec<f64> = from_str("[1.0, null]").unwrap();
        assert!(older[0] == 1.0 && older[1].is_nan());
    }

    #[test]
    fn wrong_types_are_still_refused() {
        #[derive(Debug, Deserialize)]
        struct Counted {
            #[serde(rename = "count")]
            _count: usize,
        }
        for bad in [r#"{"count": null}"#, r#"{"count": "7"}"#, r#"{"count": "NaN"}"#, "{}"] {
            assert!(from_str::<Counted>(bad).is_err(), "{bad}");
        }
        assert!(from_str::<Kind>(r#"{"Rate": 1, "Plain": null}"#).is_err());
        assert!(from_str::<Kind>(r#""Unknown""#).is_err());
    }
}
