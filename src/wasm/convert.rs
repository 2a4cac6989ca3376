//! Conversions between JS values and the core's serde types.
//!
//! Every read of a JS object goes through a function that catches: property access can run
//! user code (a getter, a `Proxy` trap) that throws, and a JS exception must never unwind
//! through wasm frames (it would skip Rust's epilogues and, a few hundred calls later, leave
//! the module's stack pointer in ruins). So objects are walked with `Reflect.ownKeys`,
//! `Reflect.getOwnPropertyDescriptor` and `Reflect.get`, and arrays recognised with a
//! catching `Array.isArray`; whatever they throw becomes an `Error` naming the field.

use js_sys::Reflect;
use serde::Serialize;
use serde_json::{Map, Number, Value};
use wasm_bindgen::prelude::*;

use crate::error::Error;

#[wasm_bindgen]
extern "C" {
    /// `Array.isArray`, which throws on a revoked proxy.
    #[wasm_bindgen(js_namespace = Array, js_name = isArray, catch)]
    fn array_is_array(v: &JsValue) -> Result<bool, JsValue>;
}

/// Deepest nesting [`to_json`] follows: far beyond any scenario or report, and shallow
/// enough that a cyclic object is refused long before the stack runs out.
const MAX_DEPTH: usize = 64;

/// Most elements of one array or properties of one object [`to_json`] reads: far beyond any
/// scenario (a wind profile of a million points), so a sparse `new Array(1e9)` is refused
/// rather than walked.
const MAX_ENTRIES: u32 = 1_000_000;

/// The message of what a JS operation threw.
fn thrown(e: &JsValue) -> String {
    if let Some(s) = e.as_string() {
        return s;
    }
    Reflect::get(e, &"message".into())
        .ok()
        .and_then(|m| m.as_string())
        .unwrap_or_else(|| "an exception".to_string())
}

/// Whether `v` is an array, refusing what cannot even be asked (a revoked proxy).
fn is_array(v: &JsValue, path: &str) -> Result<bool, Error> {
    array_is_array(v).map_err(|e| Error::scenario(path, format!("cannot be read: {}", thrown(&e))))
}

/// The own enumerable string-keyed properties of object `v`, in their order, read without
/// letting anything they throw escape.
fn entries(v: &JsValue, path: &str) -> Result<Vec<(String, JsValue)>, Error> {
    let shown = if path.is_empty() { "(top level)" } else { path };
    let fail = |e: JsValue| Error::scenario(shown, format!("cannot be read: {}", thrown(&e)));
    let object: &js_sys::Object = v.unchecked_ref();
    let keys = Reflect::own_keys(object).map_err(fail)?;
    if keys.length() > MAX_ENTRIES {
        return Err(Error::scenario(
            path,
            format!("has more than {MAX_ENTRIES} properties"),
        ));
    }
    let mut out = Vec::new();
    for key in keys.iter() {
        let Some(name) = key.as_string() else {
            continue; // a symbol: not data
        };
        let descriptor = Reflect::get_own_property_descriptor(object, &key).map_err(fail)?;
        if descriptor.is_undefined() {
            continue;
        }
        let enumerable = Reflect::get(&descriptor, &"enumerable".into()).map_err(fail)?;
        if !enumerable.is_truthy() {
            continue;
        }
        let value = Reflect::get(object, &key).map_err(|e| {
            let at = if path.is_empty() {
                name.clone()
            } else {
                format!("{path}.{name}")
            };
            Error::scenario(at, format!("cannot be read: {}", thrown(&e)))
        })?;
        out.push((name, value));
    }
    Ok(out)
}

/// A call's argument that is not a scenario (a disturbance, a report, options) as JSON,
/// with [`to_json`]'s errors as `what.field: ...`, without the "scenario:" a scenario's
/// errors start with.
pub fn argument_json(v: &JsValue, what: &str) -> Result<Value, JsError> {
    to_json(v, what).map_err(|e| match e {
        Error::Scenario { path, message } => JsError::new(&format!("{path}: {message}")),
        other => JsError::new(&other.to_string()),
    })
}

/// A JS value (a scenario object, say) as JSON, refusing what JSON cannot hold with an
/// error that names the field: `initial.altitude: number is not finite (NaN)`.
pub fn to_json(v: &JsValue, path: &str) -> Result<Value, Error> {
    to_json_at(v, path, 0)
}

fn to_json_at(v: &JsValue, path: &str, depth: usize) -> Result<Value, Error> {
    let here = || {
        if path.is_empty() {
            "(top level)".to_string()
        } else {
            path.to_string()
        }
    };
    if depth > MAX_DEPTH {
        return Err(Error::scenario(
            here(),
            format!("nested more than {MAX_DEPTH} levels deep (is the object cyclic?)"),
        ));
    }
    if v.is_null() || v.is_undefined() {
        return Ok(Value::Null);
    }
    if let Some(b) = v.as_bool() {
        return Ok(Value::Bool(b));
    }
    if let Some(x) = v.as_f64() {
        return Number::from_f64(x).map(Value::Number).ok_or_else(|| {
            Error::scenario(
                here(),
                format!("number is not finite ({})", crate::units::show(x)),
            )
        });
    }
    if let Some(s) = v.as_string() {
        return Ok(Value::String(s));
    }
    if v.is_object() && is_array(v, &here())? {
        let length = Reflect::get(v, &"length".into())
            .ok()
            .and_then(|l| l.as_f64())
            .unwrap_or(0.0);
        if length > f64::from(MAX_ENTRIES) {
            return Err(Error::scenario(
                here(),
                format!("has more than {MAX_ENTRIES} elements"),
            ));
        }
        let mut items = Vec::new();
        for i in 0..length as u32 {
            let at = format!("{path}[{i}]");
            let item = Reflect::get_u32(v, i)
                .map_err(|e| Error::scenario(&at, format!("cannot be read: {}", thrown(&e))))?;
            items.push(to_json_at(&item, &at, depth + 1)?);
        }
        return Ok(Value::Array(items));
    }
    if v.is_object() && !v.is_function() {
        let mut map = Map::new();
        for (key, value) in entries(v, path)? {
            let child = crate::scenario::join_path(path, &key);
            let converted = to_json_at(&value, &child, depth + 1)?;
            map.insert(key, converted);
        }
        return Ok(Value::Object(map));
    }
    Err(Error::scenario(
        here(),
        "unsupported value (expected JSON-like data)",
    ))
}

/// A serde value as a plain JS object (maps become objects, not `Map`s).
pub fn to_js<T: Serialize + ?Sized>(v: &T) -> Result<JsValue, JsError> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&format!("internal: cannot convert to JS: {e}")))
}

/// Whether `v` is a plain JS object (`{...}` or `Object.create(null)`), not a `Map`, an
/// array or a class instance; asking must not throw either.
fn is_plain_object(v: &JsValue) -> bool {
    if !v.is_object() || array_is_array(v).unwrap_or(true) {
        return false;
    }
    let Ok(proto) = Reflect::get_prototype_of(v) else {
        return false;
    };
    let proto: JsValue = proto.into();
    let object_proto: JsValue = Reflect::get_prototype_of(&js_sys::Object::new())
        .map(JsValue::from)
        .unwrap_or(JsValue::NULL);
    proto.is_null() || proto == object_proto
}

/// A `{ name: text }` object as (name, text) pairs; `what` names the argument and
/// `expected` describes it in errors.
/// A string's text, refused before it is copied into the module when it is longer than
/// `limit` bytes ([`crate::limits`]; a JS string of n UTF-16 units is at least n bytes in
/// UTF-8). `None` when `v` is not a string.
fn bounded_text(v: &JsValue, at: &str, limit: usize, kind_of_file: &str) -> Result<Option<String>, JsError> {
    let Some(s) = v.dyn_ref::<js_sys::JsString>() else {
        return Ok(None);
    };
    let units = s.length() as usize;
    if units > limit {
        return Err(JsError::new(&format!(
            "{at}: {}",
            crate::limits::too_large(kind_of_file, units, true, limit)
        )));
    }
    let text = v.as_string();
    if let Some(t) = &text {
        if t.len() > limit {
            return Err(JsError::new(&format!(
                "{at}: {}",
                crate::limits::too_large(kind_of_file, t.len(), false, limit)
            )));
        }
    }
    Ok(text)
}

/// A Uint8Array's bytes, refused before they are copied into the module when there are
/// more than `limit`.
pub fn bounded_bytes(v: &JsValue, what: &str, limit: usize, kind_of_file: &str) -> Result<Vec<u8>, JsError> {
    let a = uint8_array(v, what)?;
    let n = a.length() as usize;
    if n > limit {
        return Err(JsError::new(&format!(
            "{what}: {}",
            crate::limits::too_large(kind_of_file, n, false, limit)
        )));
    }
    Ok(a.to_vec())
}

fn text_map(
    v: &JsValue,
    what: &str,
    expected: &str,
    limit: usize,
    kind_of_file: &str,
) -> Result<Vec<(String, String)>, JsError> {
    if v.is_null() || v.is_undefined() {
        return Ok(Vec::new());
    }
    if !is_plain_object(v) {
        return Err(JsError::new(&format!(
            "{what}: expected a plain object of {expected}"
        )));
    }
    let mut out = Vec::new();
    for (name, value) in entries(v, what).map_err(|e| JsError::new(&e.to_string()))? {
        let text =
            bounded_text(&value, &format!("{what}['{name}']"), limit, kind_of_file)?.ok_or_else(|| {
                JsError::new(&format!("{what}['{name}']: expected the file's text as a string"))
            })?;
        out.push((name, text));
    }
    Ok(out)
}

/// Model files, `{ "nesc:All_models/F16_aero.dml": "DAVE-ML text", ... }`: each key is a
/// reference exactly as a scenario's `vehicle.models[*].dml` writes it. `what` names the
/// argument in errors.
pub fn model_files(v: &JsValue, what: &str) -> Result<Vec<(String, String)>, JsError> {
    text_map(
        v,
        what,
        "{ reference: dmlText } (a scenario's vehicle.models[*].dml to the file's text)",
        crate::limits::DAVE_ML_BYTES,
        "a DAVE-ML file",
    )
}

// verifyCase's, which the page's module leaves out.
#[cfg(not(feature = "web"))]
/// Case `id`'s NASA files, `{ "Atmos_<id>_sim_<nn>.csv": "CSV text", ... }`, as
/// (name, text) pairs sorted by name. Anything else (a `Map`, an array, a name that is not
/// one of this case's NASA files) is an error, so a typo never passes as "no data".
pub fn files(v: &JsValue, id: &str) -> Result<Vec<(String, String)>, JsError> {
    let mut out = text_map(
        v,
        "files",
        "{ fileName: csvText }",
        crate::limits::CSV_BYTES,
        "a NASA CSV file",
    )?;
    if let Some((name, _)) = out
        .iter()
        .find(|(name, _)| crate::check::tool_from_file_name(id, name).is_none())
    {
        return Err(JsError::new(&format!(
            "files: '{name}' is not one of case {id}'s NASA files (Atmos_{id}_sim_<nn>.csv)"
        )));
    }
    out.sort();
    Ok(out)
}

#[cfg(feature = "web")]
/// A NASA tool file as the page has it: the CSV text, or the compact binary form
/// ([`crate::check::ToolData::to_binary`]).
pub enum ToolFile {
    /// CSV text.
    Text(String),
    /// The compact binary form.
    Binary(Vec<u8>),
}

/// One part of a tool file: CSV text or the binary form.
#[cfg(feature = "web")]
fn tool_file(value: &JsValue, at: &str) -> Result<ToolFile, JsError> {
    if let Some(text) = bounded_text(value, at, crate::limits::CSV_BYTES, "a NASA CSV file")? {
        return Ok(ToolFile::Text(text));
    }
    if uint8_array(value, at).is_err() {
        return Err(JsError::new(&format!(
            "{at}: expected the file's CSV text or its compact binary form (a Uint8Array), got {}",
            kind(value)
        )));
    }
    Ok(ToolFile::Binary(bounded_bytes(
        value,
        at,
        crate::limits::CSV_BYTES,
        "a NASA tool file",
    )?))
}

/// Case `id`'s NASA files as [`files`] takes them, where each value may also be a `Uint8Array`
/// of the compact binary form, or an array of such parts of one file (the page downloads a
/// file's first part, then the rest: `[first, more]`).
#[cfg(feature = "web")]
pub fn tool_files(v: &JsValue, id: &str) -> Result<Vec<(String, Vec<ToolFile>)>, JsError> {
    if v.is_null() || v.is_undefined() {
        return Ok(Vec::new());
    }
    if !is_plain_object(v) {
        return Err(JsError::new(
            "files: expected a plain object of { fileName: csvText | Uint8Array | parts[] }",
        ));
    }
    let mut out = Vec::new();
    for (name, value) in entries(v, "files").map_err(|e| JsError::new(&e.to_string()))? {
        if crate::check::tool_from_file_name(id, &name).is_none() {
            return Err(JsError::new(&format!(
                "files: '{name}' is not one of case {id}'s NASA files (Atmos_{id}_sim_<nn>.csv)"
            )));
        }
        let at = format!("files['{name}']");
        let parts = if value.is_object() && is_array(&value, &at).map_err(|e| JsError::new(&e.to_string()))? {
            // The length through a catching `Reflect` call: a proxy's trap may throw.
            let length = Reflect::get(&value, &"length".into())
                .map_err(|e| JsError::new(&format!("{at} cannot be read: {}", thrown(&e))))?
                .as_f64()
                .unwrap_or(0.0);
            if !(1.0..=8.0).contains(&length) {
                return Err(JsError::new(&format!(
                    "{at}: expected 1 to 8 parts of the file, got {length}"
                )));
            }
            (0..length as u32)
                .map(|i| {
                    let part = Reflect::get_u32(&value, i)
                        .map_err(|e| JsError::new(&format!("{at}[{i}] cannot be read: {}", thrown(&e))))?;
                    tool_file(&part, &format!("{at}[{i}]"))
                })
                .collect::<Result<Vec<_>, _>>()?
        } else {
            vec![tool_file(&value, &at)?]
        };
        out.push((name, parts));
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    Ok(out)
}

/// A string argument, or an `Error` naming the argument when JS passed something else
/// (wasm-bindgen's own `&str` conversion would trap on a number).
pub fn string_arg(v: &JsValue, what: &str) -> Result<String, JsError> {
    v.as_string()
        .ok_or_else(|| JsError::new(&format!("{what} must be a string, got {}", kind(v))))
}

/// A number argument, refusing strings, booleans and the rest (wasm-bindgen's `f64`
/// conversion would quietly turn `"5"` into 5 and `true` into 1).
pub fn number_arg(v: &JsValue, what: &str) -> Result<f64, JsError> {
    v.as_f64()
        .ok_or_else(|| JsError::new(&format!("{what} must be a number, got {}", kind(v))))
}

/// What a JS value is, for a message: `null`, its `typeof`, or for an object its
/// constructor's name (`Float32Array`, `Array`). Both properties are read with `Reflect.get`,
/// whose exceptions (a throwing getter, a revoked proxy) are caught: nothing here can throw
/// through wasm.
fn kind(v: &JsValue) -> String {
    if v.is_null() {
        return "null".to_string();
    }
    let typeof_ = v.js_typeof().as_string().unwrap_or_default();
    if typeof_ != "object" {
        return typeof_;
    }
    js_sys::Reflect::get(v, &JsValue::from_str("constructor"))
        .ok()
        .filter(JsValue::is_function)
        .and_then(|c| js_sys::Reflect::get(&c, &JsValue::from_str("name")).ok())
        .and_then(|n| n.as_string())
        .filter(|n| !n.is_empty())
        .unwrap_or(typeof_)
}

/// A `Float64Array` argument, checked (a plain array or anything else is an `Error` naming
/// the argument; calling typed-array methods on it would throw inside wasm).
pub fn float64_array(v: &JsValue, what: &str) -> Result<js_sys::Float64Array, JsError> {
    v.clone()
        .dyn_into::<js_sys::Float64Array>()
        .map_err(|_| JsError::new(&format!("{what} must be a Float64Array, got {}", kind(v))))
}

/// A `Uint8Array` argument, checked.
pub fn uint8_array(v: &JsValue, what: &str) -> Result<js_sys::Uint8Array, JsError> {
    v.clone()
        .dyn_into::<js_sys::Uint8Array>()
        .map_err(|_| JsError::new(&format!("{what} must be a Uint8Array, got {}", kind(v))))
}

/// An array of strings, read as JSON.
pub fn string_list(v: &JsValue, what: &str) -> Result<Vec<String>, JsError> {
    let value = argument_json(v, what)?;
    value
        .as_array()
        .and_then(|a| {
            a.iter()
                .map(|s| s.as_str().map(str::to_string))
                .collect::<Option<Vec<_>>>()
        })
        .ok_or_else(|| JsError::new(&format!("{what} must be an array of strings")))
}

/// A vector of three finite numbers (`[x, y, z]`), or `None` for `undefined`.
pub fn vec3_arg(v: &JsValue, what: &str) -> Result<Option<crate::math::DVec3>, JsError> {
    if v.is_undefined() || v.is_null() {
        return Ok(None);
    }
    let value = argument_json(v, what)?;
    let a = value
        .as_array()
        .filter(|a| a.len() == 3)
        .and_then(|a| {
            a.iter()
                .map(serde_json::Value::as_f64)
                .collect::<Option<Vec<_>>>()
        })
        .ok_or_else(|| JsError::new(&format!("{what} must be an array of three numbers")))?;
    Ok(Some(crate::math::DVec3::new(a[0], a[1], a[2])))
}

/// Copy `src` into the JS array `out` (at least as long), without allocating in wasm.
pub fn copy_into(out: &js_sys::Float64Array, src: &[f64], what: &str) -> Result<(), JsError> {
    let len = out.length() as usize;
    if len < src.len() {
        return Err(JsError::new(&format!(
            "{what}: the array holds {len} values, {} are needed",
            src.len()
        )));
    }
    if len == src.len() {
        out.copy_from(src);
    } else {
        out.subarray(0, src.len() as u32).copy_from(src);
    }
    Ok(())
}
