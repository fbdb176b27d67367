//! A JSON tree that keeps integers apart from other numbers, keeps object keys in order and
//! refuses duplicate keys (serde_json's own `Value` silently keeps the last one).

use std::cell::RefCell;
use std::fmt;

use serde::de::{self, DeserializeSeed, MapAccess, SeqAccess, Visitor};

/// A parsed JSON value.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum JVal {
    /// `null`.
    Null,
    /// `true` / `false`.
    Bool(bool),
    /// A number written without fraction or exponent that fits an `i64`/`u64`.
    Int(i128),
    /// Any other number.
    Float(f64),
    /// A string.
    Str(String),
    /// An array.
    Arr(Vec<JVal>),
    /// An object, keys in file order (no duplicates).
    Obj(Vec<(String, JVal)>),
}

impl JVal {
    /// What kind of value this is, for messages.
    pub(crate) fn kind(&self) -> &'static str {
        match self {
            JVal::Null => "null",
            JVal::Bool(_) => "a boolean",
            JVal::Int(_) | JVal::Float(_) => "a number",
            JVal::Str(_) => "a string",
            JVal::Arr(_) => "an array",
            JVal::Obj(_) => "an object",
        }
    }
}

/// A syntax error (numbers out of range included) or a duplicate key.
pub(crate) struct ParseFailure {
    /// serde_json's error (it carries line and column).
    pub(crate) error: serde_json::Error,
    /// The JSON path of the innermost value being read when it failed (empty: the top level).
    pub(crate) path: String,
    /// The failure is a duplicate key (named by `path`).
    pub(crate) duplicate: bool,
}

/// Where parsing failed.
#[derive(Default)]
struct Failure {
    path: Option<String>,
    duplicate: bool,
}

/// Parses `text` as one JSON document.
pub(crate) fn parse(text: &str) -> Result<JVal, ParseFailure> {
    let fail = RefCell::new(Failure::default());
    let mut de = serde_json::Deserializer::from_str(text);
    let res = Seed {
        path: String::new(),
        fail: &fail,
    }
    .deserialize(&mut de)
    .and_then(|v| {
        de.end()?;
        Ok(v)
    });
    res.map_err(|error| {
        let f = fail.into_inner();
        ParseFailure {
            error,
            path: f.path.unwrap_or_default(),
            duplicate: f.duplicate,
        }
    })
}

/// `path.key`, or `key` at the top.
pub(crate) fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

/// Deserialises one value, knowing its path (to name a duplicate key).
struct Seed<'a> {
    path: String,
    fail: &'a RefCell<Failure>,
}

impl Seed<'_> {
    /// Records `path` as the failure's place unless a deeper one was recorded.
    fn blame(&self, path: &str) {
        let mut f = self.fail.borrow_mut();
        if f.path.is_none() {
            f.path = Some(path.to_string());
        }
    }
}

impl<'de> DeserializeSeed<'de> for Seed<'_> {
    type Value = JVal;
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<JVal, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Seed<'_> {
    type Value = JVal;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON value")
    }
    fn visit_bool<E: de::Error>(self, v: bool) -> Result<JVal, E> {
        Ok(JVal::Bool(v))
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<JVal, E> {
        Ok(JVal::Int(v as i128))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<JVal, E> {
        Ok(JVal::Int(v as i128))
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<JVal, E> {
        Ok(JVal::Float(v))
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<JVal, E> {
        Ok(JVal::Str(v.to_string()))
    }
    fn visit_string<E: de::Error>(self, v: String) -> Result<JVal, E> {
        Ok(JVal::Str(v))
    }
    fn visit_unit<E: de::Error>(self) -> Result<JVal, E> {
        Ok(JVal::Null)
    }
    fn visit_none<E: de::Error>(self) -> Result<JVal, E> {
        Ok(JVal::Null)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<JVal, A::Error> {
        let mut out = Vec::new();
        loop {
            let path = format!("{}[{}]", self.path, out.len());
            match seq.next_element_seed(Seed {
                path: path.clone(),
                fail: self.fail,
            }) {
                Ok(Some(v)) => out.push(v),
                Ok(None) => break,
                Err(e) => {
                    self.blame(&path);
                    return Err(e);
                }
            }
        }
        Ok(JVal::Arr(out))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<JVal, A::Error> {
        let mut out: Vec<(String, JVal)> = Vec::new();
        loop {
            let key = match map.next_key::<String>() {
                Ok(Some(k)) => k,
                Ok(None) => break,
                Err(e) => {
                    self.blame(&self.path);
                    return Err(e);
                }
            };
            let path = join(&self.path, &key);
            if out.iter().any(|(k, _)| *k == key) {
                self.fail.borrow_mut().duplicate = true;
                self.blame(&path);
                return Err(de::Error::custom("duplicate key"));
            }
            match map.next_value_seed(Seed {
                path: path.clone(),
                fail: self.fail,
            }) {
                Ok(v) => out.push((key, v)),
                Err(e) => {
                    self.blame(&path);
                    return Err(e);
                }
            }
        }
        Ok(JVal::Obj(out))
    }
}
