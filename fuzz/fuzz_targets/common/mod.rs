//! What the structured targets of `/gait` and `/fit` share with `solve`'s way of choosing
//! numbers: a [`Knob`] picks a value inside, at or past a range read from the tables, and the
//! checks every answer meets (a refusal names its fields, a 200 holds no `null`).
#![allow(dead_code)]

pub mod finite;

use arbitrary::Arbitrary;
use double_support_wire::error::ApiError;
use double_support_solver::params::{Bound, Parameter, Range, Setting};
use serde_json::{Map, Value, json};

/// How one number is chosen (as in `solve`).
#[derive(Debug, Arbitrary)]
pub enum Knob {
    /// Left out: the default.
    Absent,
    /// A fraction of the way across the valid range.
    Inside(u16),
    /// One end of the range, or a hair past it.
    Edge { upper: bool, past: bool },
    /// Any finite number at all.
    Raw(f64),
}

impl Knob {
    pub fn value(&self, lo: f64, hi: f64) -> Option<f64> {
        match *self {
            Knob::Absent => None,
            Knob::Inside(f) => Some(lo + (hi - lo) * f64::from(f) / f64::from(u16::MAX)),
            Knob::Edge { upper, past } => {
                let end = if upper { hi } else { lo };
                let hair = (hi - lo).abs() * 1e-9 + 1e-12;
                Some(match (upper, past) {
                    (_, false) => end,
                    (true, true) => end + hair,
                    (false, true) => end - hair,
                })
            }
            Knob::Raw(v) => v.is_finite().then_some(v),
        }
    }
}

/// The ends of a range (open or closed alike: the knobs probe both sides of each end).
pub fn ends(range: Range) -> (f64, f64) {
    let value = |b: Bound| match b {
        Bound::Open(v) | Bound::Closed(v) => v,
    };
    (value(range.low), value(range.high))
}

/// The `params` fields with their ranges, from the solver's table.
pub fn params_fields() -> Vec<(&'static str, f64, f64)> {
    Parameter::ALL
        .iter()
        .map(|p| {
            let (lo, hi) = ends(p.range());
            (p.name(), lo, hi)
        })
        .collect()
}

/// The `numerics` fields with real values and their ranges, from the solver's table.
pub fn numerics_fields() -> Vec<(&'static str, f64, f64)> {
    Setting::ALL
        .iter()
        .map(|s| {
            let (lo, hi) = ends(s.range());
            (s.name(), lo, hi)
        })
        .collect()
}

/// An object of the fields whose knob gives a value.
pub fn object(fields: &[(&str, f64, f64)], knobs: &[Knob]) -> Value {
    let mut map = Map::new();
    for ((name, lo, hi), knob) in fields.iter().zip(knobs) {
        if let Some(v) = knob.value(*lo, *hi) {
            map.insert((*name).into(), json!(v));
        }
    }
    Value::Object(map)
}

/// serde_json writes a NaN or an infinity as `null`, and no response field is ever `null`:
/// a `null` anywhere is a non-finite number.
pub fn assert_finite(value: &Value, body: &str) {
    fn walk(value: &Value, path: &str, body: &str) {
        match value {
            Value::Null => panic!("a non-finite number (null) at {path}; the body: {body}"),
            Value::Array(items) => {
                for (i, v) in items.iter().enumerate() {
                    walk(v, &format!("{path}[{i}]"), body);
                }
            }
            Value::Object(map) => {
                for (k, v) in map {
                    walk(v, &format!("{path}.{k}"), body);
                }
            }
            _ => {}
        }
    }
    walk(value, "", body);
}

/// A refusal renders as problem JSON with its status; one of bad input (422 `Invalid`) names
/// at least one field, each by a path under one of `roots` (the request's members, or `body`),
/// with words. `allowed` are the statuses this refusal may have.
pub fn assert_refusal(error: &ApiError, allowed: &[u16], roots: &[&str], body: &str) {
    let problem = error.problem();
    let status = problem.status;
    assert!(
        allowed.contains(&status),
        "refused with {status}: {error:?}; the body: {body}"
    );
    serde_json::to_string(&problem).expect("a problem serializes");
    if let ApiError::Invalid(errors) = error {
        assert!(!errors.is_empty(), "a 422 with no field; the body: {body}");
        for e in errors {
            let root = e.field.split(['.', '[']).next().unwrap_or("");
            assert!(
                roots.contains(&root),
                "a refusal at {:?}, not a field of the request; the body: {body}",
                e.field
            );
            assert!(
                !e.message.trim().is_empty(),
                "no words for {}; the body: {body}",
                e.field
            );
        }
    }
}
