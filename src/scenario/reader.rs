//! A small reader over `serde_json::Value` that knows where it is, so every error names
//! the field (`vehicle.inertia.ixx`) and unknown keys are reported instead of ignored.

use std::cell::{Cell, RefCell};

use serde::de::{DeserializeSeed, Deserializer, Error as _, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Number, Value};

use crate::error::{Error, Result};
use crate::math::DVec3;
use crate::units::{parse_quantity, Dimension};

/// A JSON object being read, with its path and the keys read so far.
pub(crate) struct Obj<'a> {
    map: &'a Map<String, Value>,
    path: String,
    seen: RefCell<Vec<&'static str>>,
    /// Set once [`Obj::entries`] has handed out every key.
    all_seen: Cell<bool>,
}

/// Parse JSON text strictly: a UTF-8 byte-order mark is skipped, and a key repeated in one
/// object is an error (serde_json would silently keep the last one, so a scenario that sets
/// `"altitude"` twice would fly whichever came second).
///
/// # Errors
/// [`Error::Scenario`] at `(json)` with the line and column of the problem.
pub fn parse_json(text: &str) -> Result<Value> {
    if text.len() > crate::limits::SCENARIO_BYTES {
        return Err(Error::scenario(
            "(json)",
            crate::limits::too_large("a scenario", text.len(), false, crate::limits::SCENARIO_BYTES),
        ));
    }
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut de = serde_json::Deserializer::from_str(text);
    let json_error = |e: serde_json::Error| {
        // serde_json ends its message with the position, which is given first here.
        let message = e.to_string();
        let at = format!(" at line {} column {}", e.line(), e.column());
        let message = message.strip_suffix(&at).unwrap_or(&message);
        Error::scenario(
            "(json)",
            format!("line {} column {}: {message}", e.line(), e.column()),
        )
    };
    let v = Strict.deserialize(&mut de).map_err(json_error)?;
    de.end().map_err(json_error)?;
    Ok(v)
}

/// A `serde_json::Value` seed that refuses duplicate keys.
struct Strict;

impl<'de> DeserializeSeed<'de> for Strict {
    type Value = Value;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Strict {
    type Value = Value;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a JSON value")
    }
    fn visit_bool<E>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }
    fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
        Ok(Value::Number(v.into()))
    }
    fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
        Ok(Value::Number(v.into()))
    }
    fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Value, E> {
        Number::from_f64(v)
            .map(Value::Number)
            .ok_or_else(|| E::custom(format!("number {} is not finite", crate::units::show(v))))
    }
    fn visit_str<E>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_string()))
    }
    fn visit_string<E>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }
    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_none<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut out = Vec::new();
        while let Some(v) = seq.next_element_seed(Strict)? {
            out.push(v);
        }
        Ok(Value::Array(out))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut out = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            if out.contains_key(&key) {
                return Err(A::Error::custom(format!(
                    "the key '{key}' appears twice in one object"
                )));
            }
            let v = map.next_value_seed(Strict)?;
            out.insert(key, v);
        }
        Ok(Value::Object(out))
    }
}

/// Join a parent path and a key, as error messages name a field (`initial.velocity`; the key
/// alone at the top).
#[must_use]
pub fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

fn type_name(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

impl<'a> Obj<'a> {
    /// Read `v` as an object at `path`.
    pub(crate) fn new(v: &'a Value, path: &str) -> Result<Self> {
        match v {
            Value::Object(map) => Ok(Self {
                map,
                path: path.to_string(),
                seen: RefCell::new(Vec::new()),
                all_seen: Cell::new(false),
            }),
            other => Err(Error::scenario(
                if path.is_empty() { "(top level)" } else { path },
                format!("expected an object, found {}", type_name(other)),
            )),
        }
    }

    /// This object's own path.
    pub(crate) fn here(&self) -> &str {
        &self.path
    }

    pub(crate) fn path(&self, key: &str) -> String {
        join(&self.path, key)
    }

    pub(crate) fn err(&self, key: &str, message: impl Into<String>) -> Error {
        Error::scenario(self.path(key), message)
    }

    /// The raw value of `key`, if present (null counts as absent).
    pub(crate) fn get(&self, key: &'static str) -> Option<&'a Value> {
        self.seen.borrow_mut().push(key);
        self.map.get(key).filter(|v| !v.is_null())
    }

    pub(crate) fn require(&self, key: &'static str) -> Result<&'a Value> {
        self.get(key)
            .ok_or_else(|| self.err(key, "required field is missing"))
    }

    pub(crate) fn obj(&self, key: &'static str) -> Result<Obj<'a>> {
        Obj::new(self.require(key)?, &self.path(key))
    }

    pub(crate) fn opt_obj(&self, key: &'static str) -> Result<Option<Obj<'a>>> {
        self.get(key).map(|v| Obj::new(v, &self.path(key))).transpose()
    }

    /// The elements of the optional array `key`, each read as an object at its own path
    /// (`key[i]`), in order and one at a time (an element that is not an object is an error
    /// when it is reached); none when `key` is absent.
    pub(crate) fn opt_objects(
        &self,
        key: &'static str,
    ) -> Result<impl Iterator<Item = Result<Obj<'a>>> + 'a> {
        let arr: &'a [Value] = match self.get(key) {
            None => &[],
            Some(v) => v.as_array().ok_or_else(|| self.err(key, "expected an array"))?,
        };
        let path = self.path(key);
        Ok(arr
            .iter()
            .enumerate()
            .map(move |(i, e)| Obj::new(e, &format!("{path}[{i}]"))))
    }

    pub(crate) fn string(&self, key: &'static str) -> Result<&'a str> {
        let v = self.require(key)?;
        v.as_str()
            .ok_or_else(|| self.err(key, format!("expected a string, found {}", type_name(v))))
    }

    pub(crate) fn opt_string(&self, key: &'static str) -> Result<Option<&'a str>> {
        match self.get(key) {
            None => Ok(None),
            Some(v) => v
                .as_str()
                .map(Some)
                .ok_or_else(|| self.err(key, format!("expected a string, found {}", type_name(v)))),
        }
    }

    pub(crate) fn number(&self, key: &'static str) -> Result<f64> {
        number_at(self.require(key)?, &self.path(key))
    }

    pub(crate) fn opt_number(&self, key: &'static str, default: f64) -> Result<f64> {
        self.get(key)
            .map_or(Ok(default), |v| number_at(v, &self.path(key)))
    }

    pub(crate) fn quantity(&self, key: &'static str, dim: Dimension) -> Result<f64> {
        quantity_at(self.require(key)?, &self.path(key), dim)
    }

    pub(crate) fn opt_quantity(&self, key: &'static str, dim: Dimension, default: f64) -> Result<f64> {
        self.get(key)
            .map_or(Ok(default), |v| quantity_at(v, &self.path(key), dim))
    }

    pub(crate) fn vec3(&self, key: &'static str, dim: Dimension) -> Result<DVec3> {
        vec3_at(self.require(key)?, &self.path(key), dim)
    }

    pub(crate) fn opt_vec3(&self, key: &'static str, dim: Dimension) -> Result<DVec3> {
        self.get(key)
            .map_or(Ok(DVec3::ZERO), |v| vec3_at(v, &self.path(key), dim))
    }

    pub(crate) fn array(&self, key: &'static str) -> Result<&'a Vec<Value>> {
        let v = self.require(key)?;
        v.as_array()
            .ok_or_else(|| self.err(key, format!("expected an array, found {}", type_name(v))))
    }

    /// Every key and its value (for objects whose keys are names: file names, inputs), all
    /// counted as read.
    pub(crate) fn entries(&self) -> impl Iterator<Item = (&'a String, &'a Value)> {
        self.all_seen.set(true);
        self.map.iter()
    }

    /// Fail on keys that were never read (typos), listing the ones that are accepted.
    pub(crate) fn finish(self, accepted: &[&str]) -> Result<()> {
        if self.all_seen.get() {
            return Ok(());
        }
        let seen = self.seen.borrow();
        for key in self.map.keys() {
            if !seen.contains(&key.as_str()) {
                return Err(self.err(
                    key,
                    format!("unknown field (accepted here: {})", accepted.join(", ")),
                ));
            }
        }
        Ok(())
    }
}

pub(crate) fn number_at(v: &Value, path: &str) -> Result<f64> {
    match v.as_f64() {
        Some(x) if x.is_finite() => Ok(x),
        Some(_) => Err(Error::scenario(path, "number is not finite")),
        None => Err(Error::scenario(
            path,
            format!("expected a number, found {}", type_name(v)),
        )),
    }
}

/// A quantity: a number in SI units, or a string `"<number> <unit>"`.
fn quantity_at(v: &Value, path: &str, dim: Dimension) -> Result<f64> {
    match v {
        Value::Number(_) => number_at(v, path),
        Value::String(s) => parse_quantity(s, dim).map_err(|m| Error::scenario(path, m)),
        other => Err(Error::scenario(
            path,
            format!(
                "expected {} (a number in {} or a string like \"10 {}\"), found {}",
                dim.name(),
                dim.units()[0].0,
                dim.units().last().map_or("", |u| u.0),
                type_name(other)
            ),
        )),
    }
}

fn vec3_at(v: &Value, path: &str, dim: Dimension) -> Result<DVec3> {
    let arr = v.as_array().ok_or_else(|| {
        Error::scenario(
            path,
            format!("expected an array of 3 values, found {}", type_name(v)),
        )
    })?;
    if arr.len() != 3 {
        return Err(Error::scenario(
            path,
            format!("expected 3 values, found {}", arr.len()),
        ));
    }
    Ok(DVec3::new(
        quantity_at(&arr[0], &format!("{path}[0]"), dim)?,
        quantity_at(&arr[1], &format!("{path}[1]"), dim)?,
        quantity_at(&arr[2], &format!("{path}[2]"), dim)?,
    ))
}
