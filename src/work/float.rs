//! `f64` fields that survive a JSON round trip whatever their value: finite numbers as JSON
//! numbers (shortest round-trip form), `NaN`, `inf` and `-inf` as those strings — JSON has no
//! non-finite numbers, and `serde_json` would write them as `null` and then refuse to read them.
//!
//! Use it as `#[serde(with = "mcint::work::float")]` on an `f64` field of a block's result.
//!
//! # Example
//! ```
//! #[derive(serde::Serialize, serde::Deserialize, PartialEq, Debug)]
//! struct Row {
//!     #[serde(with = "mcint::work::float")]
//!     x: f64,
//! }
//! let text = serde_json::to_string(&Row { x: f64::INFINITY }).unwrap();
//! assert_eq!(text, r#"{"x":"inf"}"#);
//! assert_eq!(serde_json::from_str::<Row>(&text).unwrap(), Row { x: f64::INFINITY });
//! let back: Row = serde_json::from_str(r#"{"x":0.1}"#).unwrap();
//! assert_eq!(back.x, 0.1);
//! ```

use serde::de::{self, Deserializer, Visitor};
use serde::ser::Serializer;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Writes `x`: a number when finite, else `"NaN"`, `"inf"` or `"-inf"`.
///
/// # Errors
/// The serializer's.
pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    if x.is_finite() {
        s.serialize_f64(*x)
    } else if x.is_nan() {
        s.serialize_str("NaN")
    } else if *x > 0.0 {
        s.serialize_str("inf")
    } else {
        s.serialize_str("-inf")
    }
}

/// Reads what [`serialize`] writes (any JSON number, or one of the three strings).
///
/// # Errors
/// Anything else.
pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    d.deserialize_any(FloatVisitor)
}

struct FloatVisitor;

impl Visitor<'_> for FloatVisitor {
    type Value = f64;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(r#"a number, or "NaN", "inf" or "-inf""#)
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<f64, E> {
        Ok(v)
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<f64, E> {
        Ok(v as f64)
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<f64, E> {
        Ok(v as f64)
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<f64, E> {
        match v {
            "NaN" => Ok(f64::NAN),
            "inf" => Ok(f64::INFINITY),
            "-inf" => Ok(f64::NEG_INFINITY),
            _ => Err(E::invalid_value(de::Unexpected::Str(v), &self)),
        }
    }
}

/// An `f64` written by this module's rules, for sequences of them (`Vec<Float>`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Float(#[serde(with = "self")] pub f64);
