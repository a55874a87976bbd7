//! The solver on any validated input: structured fuzz input becomes a request body with numbers
//! in, at and just past the documented ranges — read from the tables the validator and the spec
//! use (the solver's `Parameter`/`Setting`, `api::limits`), never copied — which is prepared and,
//! when valid, run with few samples under a deadline. Nothing may panic, and a 200 may hold only
//! finite numbers.
#![no_main]

use std::time::Duration;

use arbitrary::Arbitrary;
use double_support_wire::limits::PortraitSetting;
use double_support_wire::{Endpoint, PreparedPhasePlane, PreparedSolve, PreparedSweep};
use double_support_solver::Deadline;
use double_support_solver::params::{Bound, Parameter, Range, Setting};
use libfuzzer_sys::fuzz_target;
use serde_json::{Map, Value, json};

/// How one number is chosen.
#[derive(Debug, Arbitrary)]
enum Knob {
    /// Left out: the paper's value.
    Absent,
    /// A fraction of the way across the valid range.
    Inside(u16),
    /// One end of the range, or a hair past it.
    Edge { upper: bool, past: bool },
    /// Any finite number at all.
    Raw(f64),
}

impl Knob {
    fn value(&self, lo: f64, hi: f64) -> Option<f64> {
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
fn ends(range: Range) -> (f64, f64) {
    let value = |b: Bound| match b {
        Bound::Open(v) | Bound::Closed(v) => v,
    };
    (value(range.low), value(range.high))
}

/// The `params` fields with their ranges, from the solver's table.
fn params_fields() -> Vec<(&'static str, f64, f64)> {
    Parameter::ALL
        .iter()
        .map(|p| {
            let (lo, hi) = ends(p.range());
            (p.name(), lo, hi)
        })
        .collect()
}

/// The `numerics` fields with real values and their ranges, from the solver's table.
fn numerics_fields() -> Vec<(&'static str, f64, f64)> {
    Setting::ALL
        .iter()
        .map(|s| {
            let (lo, hi) = ends(s.range());
            (s.name(), lo, hi)
        })
        .collect()
}

#[derive(Debug, Arbitrary)]
struct Input {
    endpoint: u8,
    params: [Knob; Parameter::ALL.len()],
    constant_height: bool,
    numerics: [Knob; Setting::ALL.len()],
    scan_points: Option<u8>,
    samples: u8,
    /// /solve: ε curve points and a periodic solve.
    epsilon_curve: u8,
    periodic: Option<u8>,
    /// /sweep: one or two axes over any of the params.
    axes: Vec<(u8, Knob, Knob, u8)>,
    include_trajectories: bool,
    /// /phase-plane.
    grid: [Knob; 4],
    grid_steps: (u8, u8),
    horizon: Knob,
    forcing_none: bool,
    fall_angle: Knob,
    field_steps: u8,
    field_time: Knob,
}

fn object(fields: &[(&str, f64, f64)], knobs: &[Knob]) -> Value {
    let mut map = Map::new();
    for ((name, lo, hi), knob) in fields.iter().zip(knobs) {
        if let Some(v) = knob.value(*lo, *hi) {
            map.insert((*name).into(), json!(v));
        }
    }
    Value::Object(map)
}

fn body(input: &Input) -> (u8, Value) {
    let params_fields = params_fields();
    let mut params = object(&params_fields, &input.params);
    if input.constant_height {
        params["front_force_end"] = json!("constant_height");
    }
    let mut numerics = object(&numerics_fields(), &input.numerics);
    if let Some(n) = input.scan_points {
        numerics["scan_points"] = json!(n);
    }
    // Few samples: the fuzzer looks for panics and non-finite numbers, not for big answers.
    let samples = 2 + usize::from(input.samples % 16);
    match input.endpoint % 3 {
        0 => {
            let mut body = json!({
                "params": params, "numerics": numerics, "samples": samples,
                "epsilon_curve": input.epsilon_curve % 8,
            });
            if let Some(p) = input.periodic {
                let names = &params_fields;
                body["periodic"] = json!({"solve_for": names[usize::from(p) % names.len()].0});
            }
            (0, body)
        }
        1 => {
            let vary: Vec<Value> = input
                .axes
                .iter()
                .take(2)
                .map(|(which, a, b, steps)| {
                    let (name, lo, hi) = params_fields[usize::from(*which) % params_fields.len()];
                    let start = a.value(lo, hi).unwrap_or(lo);
                    let stop = b.value(lo, hi).unwrap_or(hi);
                    if *steps % 2 == 0 {
                        json!({"parameter": name, "values": [start, stop]})
                    } else {
                        json!({"parameter": name, "start": start, "stop": stop,
                               "steps": 1 + steps % 6})
                    }
                })
                .collect();
            (
                1,
                json!({
                    "params": params, "numerics": numerics, "vary": vary,
                    "include_trajectories": input.include_trajectories, "samples": samples,
                }),
            )
        }
        _ => {
            let g = &input.grid;
            let range = |s: PortraitSetting| ends(s.range());
            let (theta_lo, theta_hi) = range(PortraitSetting::Theta);
            let (rate_lo, rate_hi) = range(PortraitSetting::ThetaDot);
            let mut body = json!({
                "params": params, "numerics": numerics,
                "theta": {"min": g[0].value(theta_lo, theta_hi).unwrap_or(-0.4),
                          "max": g[1].value(theta_lo, theta_hi).unwrap_or(-0.2),
                          "steps": 1 + input.grid_steps.0 % 3},
                "theta_dot": {"min": g[2].value(rate_lo, rate_hi).unwrap_or(-1.5),
                              "max": g[3].value(rate_lo, rate_hi).unwrap_or(-0.5),
                              "steps": 1 + input.grid_steps.1 % 3},
                "forcing": if input.forcing_none { "none" } else { "ramp" },
                "samples": samples,
                "field_steps": 1 + input.field_steps % 4,
            });
            let (lo, hi) = range(PortraitSetting::Horizon);
            if let Some(h) = input.horizon.value(lo, hi) {
                body["horizon"] = json!(h);
            }
            let (lo, hi) = range(PortraitSetting::FallAngle);
            if let Some(a) = input.fall_angle.value(lo, hi) {
                body["fall_angle"] = json!(a);
            }
            let (lo, hi) = range(PortraitSetting::FieldTime);
            if let Some(t) = input.field_time.value(lo, hi) {
                body["field_time"] = json!(t);
            }
            (2, body)
        }
    }
}

/// serde_json writes a NaN or an infinity as `null`, and no response field is ever `null`:
/// a `null` anywhere is a non-finite number.
fn assert_finite(value: &Value, body: &str) {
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

/// Runs a prepared request; `body` is the request, printed with any failure so that it can be
/// added to `tests/corpus/` as a regression test.
fn run<E: Endpoint>(prepared: E, body: &str) {
    match prepared.run(Deadline::after(Duration::from_secs(2))) {
        Ok(response) => {
            let value = serde_json::to_value(&response).expect("responses serialize");
            assert_finite(&value, body);
        }
        Err(error) => {
            let status = error.problem().status;
            assert!(
                status == 422 || status == 503,
                "a valid request fails with {status}: {error:?}; the body: {body}"
            );
        }
    }
}

fuzz_target!(|input: Input| {
    let (endpoint, body) = body(&input);
    let text = serde_json::to_string(&body).expect("json");
    let bytes = text.as_bytes();
    let prepared = match endpoint {
        0 => PreparedSolve::prepare(bytes).map(|p| run(p, &text)),
        1 => PreparedSweep::prepare(bytes).map(|p| run(p, &text)),
        _ => PreparedPhasePlane::prepare(bytes).map(|p| run(p, &text)),
    };
    if let Err(error) = prepared {
        assert_eq!(error.problem().status, 422, "{error:?}; the body: {text}");
    }
});
