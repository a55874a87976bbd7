//! Reading a request body given as Python objects (the dicts, lists, numbers and strings that
//! `json.loads` would make of the HTTP body) the way the service's JSON decoder reads the bytes:
//! the first wrong type, unknown field or missing field stops the decoding, and is reported with
//! the same field path and message as the HTTP API's 422 (serde's wording, as `src/api` rephrases
//! it). The Python tests compare these messages with the command line's for each kind.

use double_support_solver::FieldError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// The first problem met, as the service's decoder reports it.
pub type Decoded<T> = Result<T, FieldError>;

/// A field path: `params.mass`, `vary[0].values[2]`; the empty path is the body.
#[derive(Clone, Debug, Default)]
pub struct Path(String);

impl Path {
    /// The body itself.
    pub fn root() -> Self {
        Path(String::new())
    }

    /// The member `key` of this object.
    pub fn key(&self, key: &str) -> Path {
        if self.0.is_empty() {
            Path(key.to_string())
        } else {
            Path(format!("{}.{key}", self.0))
        }
    }

    /// The element `i` of this list.
    pub fn index(&self, i: usize) -> Path {
        Path(format!("{}[{i}]", self.0))
    }

    /// The path as the API names fields (`body` for the body itself).
    pub fn field(&self) -> String {
        if self.0.is_empty() {
            "body".to_string()
        } else {
            self.0.clone()
        }
    }

    /// A problem at this path.
    pub fn error(&self, message: impl Into<String>) -> FieldError {
        FieldError {
            field: self.field(),
            message: message.into(),
        }
    }

    fn invalid_type(&self, value: &Bound<'_, PyAny>, expected: &str) -> FieldError {
        self.error(format!(
            "invalid type: {}, expected {expected}",
            unexpected(value)
        ))
    }
}

/// A float as serde_json writes it in its messages: the shortest round-trip digits, in decimal
/// notation for magnitudes from 1e-5 up to 1e16 (`0.00001`, `201.0`), in scientific notation
/// outside (`2.5e-7`, `1e+16`).
fn json_float(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return if v.is_sign_negative() { "-0.0" } else { "0.0" }.into();
    }
    // `{:e}` gives the shortest round-trip digits: `d.ddde±x`.
    let scientific = format!("{v:e}");
    let (mantissa, exponent) = scientific.split_once('e').expect("{:e} has an exponent");
    let exponent: i32 = exponent.parse().expect("an integer exponent");
    // Digits before the decimal point in decimal notation.
    let integer_digits = exponent + 1;
    if -5 < integer_digits && integer_digits <= 16 {
        let decimal = format!("{v}");
        if decimal.contains('.') {
            decimal
        } else {
            format!("{decimal}.0")
        }
    } else if exponent >= 0 {
        format!("{mantissa}e+{exponent}")
    } else {
        format!("{mantissa}e{exponent}")
    }
}

/// serde's description of a value of the wrong type: `string "abc"`, `boolean `true``, `map`.
fn unexpected(value: &Bound<'_, PyAny>) -> String {
    if value.is_none() {
        "null".into()
    } else if let Ok(b) = value.cast::<PyBool>() {
        format!("boolean `{}`", b.is_true())
    } else if value.is_instance_of::<PyInt>() {
        if let Ok(i) = value.extract::<i64>() {
            format!("integer `{i}`")
        } else if let Ok(u) = value.extract::<u64>() {
            format!("integer `{u}`")
        } else {
            // JSON reads an integer beyond 64 bits as a float.
            let f: f64 = value.extract().unwrap_or(f64::INFINITY);
            format!("floating point `{}`", json_float(f))
        }
    } else if let Ok(f) = value.cast::<PyFloat>() {
        format!("floating point `{}`", json_float(f.value()))
    } else if let Ok(s) = value.cast::<PyString>() {
        format!(
            "string {:?}",
            s.to_cow().map(|c| c.into_owned()).unwrap_or_default()
        )
    } else if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        "sequence".into()
    } else if value.is_instance_of::<PyDict>() {
        "map".into()
    } else {
        let name = value
            .get_type()
            .name()
            .and_then(|n| n.to_cow().map(|c| c.into_owned()))
            .unwrap_or_else(|_| "object".into());
        format!("a Python {name}")
    }
}

/// The request fields that are lists (of numbers, names or objects), as `api::decode` has them.
const LIST_FIELDS: [&str; 7] = [
    "vary",
    "values",
    "points",
    "outputs",
    "inputs",
    "ranges",
    "constraints",
];

/// A list where the contract has none (serde would read it as a struct's fields in order), a
/// sweep axis that is not an object, or a list or object inside a list of numbers: the service
/// names such a problem before any other (`api::decode`'s `check_arrays`), members by name in
/// sorted order as its JSON tree holds them.
pub fn check_arrays(value: &Bound<'_, PyAny>, path: &str, key: Option<&str>) -> Decoded<()> {
    let at = |field: &str, message: &str| FieldError {
        field: if field.is_empty() { "body" } else { field }.to_string(),
        message: message.to_string(),
    };
    if let Ok(dict) = value.cast::<PyDict>() {
        let mut members: Vec<(String, Bound<'_, PyAny>)> = dict
            .iter()
            .filter_map(|(k, v)| k.extract::<String>().ok().map(|k| (k, v)))
            .collect();
        members.sort_by(|a, b| a.0.cmp(&b.0));
        for (k, v) in members {
            let field = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            check_arrays(&v, &field, Some(&k))?;
        }
        return Ok(());
    }
    let is_list =
        |v: &Bound<'_, PyAny>| v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>();
    if !is_list(value) {
        return Ok(());
    }
    if !key.is_some_and(|k| LIST_FIELDS.contains(&k)) {
        return Err(at(
            path,
            "invalid type: array, expected an object or a value",
        ));
    }
    for (i, item) in value
        .try_iter()
        .map_err(|_| at(path, "not a list"))?
        .enumerate()
    {
        let Ok(item) = item else { continue };
        let field = format!("{path}[{i}]");
        let object = item.is_instance_of::<PyDict>();
        match key {
            // Lists of objects: sweep axes and points, Sobol ranges, optimiser constraints and
            // inputs (the optimiser's inputs are objects, the local study's names).
            Some("vary" | "points" | "ranges" | "constraints" | "inputs") if object => {
                check_arrays(&item, &field, None)?
            }
            Some("vary") => return Err(at(&field, "invalid type, expected an axis object")),
            Some("points") => return Err(at(&field, "invalid type, expected a params object")),
            _ if object || is_list(&item) => {
                return Err(at(&field, "invalid type, expected a number"));
            }
            _ => {}
        }
    }
    Ok(())
}

/// serde's list of expected names: "`a`", "`a` or `b`", "one of `a`, `b`, `c`".
fn one_of(names: &[&str]) -> String {
    match names {
        [] => "nothing".into(),
        [one] => format!("`{one}`"),
        [a, b] => format!("`{a}` or `{b}`"),
        many => format!(
            "one of {}",
            many.iter()
                .map(|n| format!("`{n}`"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// An object's members, in order.
pub type Members<'py> = Vec<(String, Bound<'py, PyAny>)>;

/// An object with the given fields: its members in order, an unknown one refused (the request
/// types deny unknown fields). A list where an object belongs is refused as the service does.
pub fn object<'py>(
    path: &Path,
    value: &Bound<'py, PyAny>,
    fields: &[&str],
) -> Decoded<Members<'py>> {
    let Ok(dict) = value.cast::<PyDict>() else {
        if let Ok(n) = value.len()
            && (value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>())
        {
            // serde reads a list as the fields in order, and runs out of them.
            return Err(path.error(format!("invalid length {n}, expected an object")));
        }
        return Err(path.invalid_type(value, "an object"));
    };
    let mut members = Vec::with_capacity(dict.len());
    for (key, member) in dict.iter() {
        let Ok(key) = key.extract::<String>() else {
            return Err(path.error(format!("key must be a string, got {}", unexpected(&key))));
        };
        if !fields.contains(&key.as_str()) {
            return Err(path.key(&key).error(format!(
                "unknown field `{key}`, expected {}",
                one_of(fields)
            )));
        }
        members.push((key, member));
    }
    Ok(members)
}

/// `missing field `name``, at the object's path.
pub fn missing(path: &Path, name: &str) -> FieldError {
    path.error(format!("missing field `{name}`"))
}

/// A number (`None` when absent or null): an int or a float, not a bool or a string; numpy's
/// scalars are taken as their float.
pub fn number(path: &Path, value: &Bound<'_, PyAny>) -> Decoded<Option<f64>> {
    if value.is_none() {
        return Ok(None);
    }
    if value.is_instance_of::<PyBool>()
        || value.is_instance_of::<PyString>()
        || value.is_instance_of::<PyList>()
        || value.is_instance_of::<PyTuple>()
        || value.is_instance_of::<PyDict>()
    {
        return Err(path.invalid_type(value, "a number"));
    }
    match value.extract::<f64>() {
        Ok(v) => Ok(Some(v)),
        // An integer past the doubles, as JSON's reader refuses it.
        Err(_) if value.is_instance_of::<PyInt>() => {
            Err(path
                .error("must be a finite number; this one is beyond the range of a 64-bit float"))
        }
        Err(_) => Err(path.invalid_type(value, "a number")),
    }
}

/// A number that must be there (null is a wrong type).
pub fn required_number(path: &Path, value: &Bound<'_, PyAny>) -> Decoded<f64> {
    number(path, value)?.ok_or_else(|| path.invalid_type(value, "a number"))
}

/// A whole number `>= 0` (`None` when absent or null).
pub fn count(path: &Path, value: &Bound<'_, PyAny>) -> Decoded<Option<usize>> {
    whole(path, value, "a whole number >= 0", usize::MAX as u64)
        .map(|n| n.map(|n| usize::try_from(n).unwrap_or(usize::MAX)))
}

/// A whole number from 0 to `u32::MAX` (`None` when absent or null), refused in serde's words
/// for a `u32`, which the service leaves as they are.
pub fn unsigned32(path: &Path, value: &Bound<'_, PyAny>) -> Decoded<Option<u32>> {
    whole(path, value, "u32", u64::from(u32::MAX))
        .map(|n| n.map(|n| u32::try_from(n).unwrap_or(u32::MAX)))
}

/// A whole number from 0 to `max`, refused as `expected` when not.
fn whole(path: &Path, value: &Bound<'_, PyAny>, expected: &str, max: u64) -> Decoded<Option<u64>> {
    if value.is_none() {
        return Ok(None);
    }
    if value.is_instance_of::<PyBool>() {
        return Err(path.invalid_type(value, expected));
    }
    // A whole number written with a fraction (`201.0`) is a whole number, as JSON Schema's
    // `integer` and the service read it.
    if value.is_instance_of::<PyFloat>()
        && let Ok(f) = value.extract::<f64>()
        && f.fract() == 0.0
        && (0.0..9_007_199_254_740_992.0).contains(&f)
        && f as u64 <= max
    {
        return Ok(Some(f as u64));
    }
    if value.is_instance_of::<PyInt>() || value.hasattr("__index__").unwrap_or(false) {
        let index = value.call_method0("__index__").unwrap_or(value.clone());
        if let Ok(n) = index.extract::<u64>() {
            return if n <= max {
                Ok(Some(n))
            } else {
                Err(path.error(format!("invalid value: integer `{n}`, expected {expected}")))
            };
        }
        if let Ok(i) = index.extract::<i64>() {
            return Err(path.error(format!("invalid value: integer `{i}`, expected {expected}")));
        }
    }
    Err(path.invalid_type(value, expected))
}

/// A whole number that must be there.
pub fn required_count(path: &Path, value: &Bound<'_, PyAny>) -> Decoded<usize> {
    count(path, value)?.ok_or_else(|| path.invalid_type(value, "a whole number >= 0"))
}

/// `True` or `False` (`None` when absent or null).
pub fn boolean(path: &Path, value: &Bound<'_, PyAny>) -> Decoded<Option<bool>> {
    if value.is_none() {
        return Ok(None);
    }
    value
        .cast::<PyBool>()
        .map(|b| Some(b.is_true()))
        .map_err(|_| path.invalid_type(value, "true or false"))
}

/// A string.
pub fn string(path: &Path, value: &Bound<'_, PyAny>) -> Decoded<String> {
    value
        .cast::<PyString>()
        .ok()
        .and_then(|s| s.to_cow().ok().map(|c| c.into_owned()))
        .ok_or_else(|| path.invalid_type(value, "a string"))
}

/// One of the named strings of an enumeration (`None` when absent or null).
pub fn choice(path: &Path, value: &Bound<'_, PyAny>, names: &[&str]) -> Decoded<Option<String>> {
    if value.is_none() {
        return Ok(None);
    }
    let Ok(text) = value.cast::<PyString>() else {
        return Err(path.invalid_type(value, "one of the documented strings"));
    };
    let text = text.to_cow().map(|c| c.into_owned()).unwrap_or_default();
    if names.contains(&text.as_str()) {
        Ok(Some(text))
    } else {
        Err(path.error(format!(
            "unknown variant `{text}`, expected {}",
            one_of(names)
        )))
    }
}

/// One of the named strings of an enumeration that has a default: null is a wrong type.
pub fn required_choice(path: &Path, value: &Bound<'_, PyAny>, names: &[&str]) -> Decoded<String> {
    choice(path, value, names)?
        .ok_or_else(|| path.invalid_type(value, "one of the documented strings"))
}

/// A list that has a default: null is a wrong type.
pub fn required_list<'py>(
    path: &Path,
    value: &Bound<'py, PyAny>,
) -> Decoded<Vec<Bound<'py, PyAny>>> {
    list(path, value)?.ok_or_else(|| path.invalid_type(value, "a sequence"))
}

/// A list of strings (`None` when absent or null).
pub fn strings(path: &Path, value: &Bound<'_, PyAny>) -> Decoded<Option<Vec<String>>> {
    match list(path, value)? {
        None => Ok(None),
        Some(items) => items
            .iter()
            .enumerate()
            .map(|(i, v)| string(&path.index(i), v))
            .collect::<Decoded<Vec<_>>>()
            .map(Some),
    }
}

/// A list, element by element (`None` when absent or null).
pub fn list<'py>(
    path: &Path,
    value: &Bound<'py, PyAny>,
) -> Decoded<Option<Vec<Bound<'py, PyAny>>>> {
    if value.is_none() {
        return Ok(None);
    }
    if let Ok(l) = value.cast::<PyList>() {
        return Ok(Some(l.iter().collect()));
    }
    if let Ok(t) = value.cast::<PyTuple>() {
        return Ok(Some(t.iter().collect()));
    }
    Err(path.invalid_type(value, "a sequence"))
}
