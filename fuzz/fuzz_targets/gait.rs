//! `/gait` on any request of its four forms: structured fuzz input becomes a body — one step,
//! a periodic gait with its unknowns and targets, a subject's gait, or a sweep along a classic
//! curve — with every number in, at or just past its range, read from the tables the validator
//! uses (the solver's `Parameter`/`Setting`, the targets' `TargetKind::range`, the counts and
//! totals of `api::limits`), never copied; now and then two forms at once. It is prepared and,
//! when valid, run with few samples per phase under a deadline. Nothing may panic; a refusal is
//! a 422 naming fields of the request (or the deadline's 503), and a 200 holds only finite
//! numbers.
#![no_main]

mod common;

use std::time::Duration;

use arbitrary::Arbitrary;
use common::{Knob, assert_finite, assert_refusal, numerics_fields, object, params_fields};
use double_support_wire::limits::{Count, Total};
use double_support_wire::{Endpoint, PreparedGait};
use double_support_solver::Deadline;
use double_support_solver::gait::TargetKind;
use double_support_solver::params::{Parameter, Setting};
use libfuzzer_sys::fuzz_target;
use serde_json::{Value, json};

/// The members of a `/gait` request: every field error's path starts with one.
const ROOTS: [&str; 7] = [
    "body",
    "params",
    "numerics",
    "periodic",
    "subject",
    "vary",
    "samples_per_phase",
];

/// The inputs a periodic gait solves for, and the classic curves (the wire's names).
const VARIABLES: [&str; 5] = [
    "speed_start",
    "theta_rear_start",
    "theta_front_end",
    "foot_separation",
    "hip_height",
];
const CURVES: [&str; 3] = [
    "step_length_at_cadence",
    "step_length_at_speed",
    "speed_at_step_length",
];

#[derive(Debug, Arbitrary)]
struct Input {
    form: u8,
    /// Besides the form's own members, another form's (a 422 naming the pair).
    mixed: u8,
    params: [Knob; Parameter::ALL.len()],
    constant_height: bool,
    numerics: [Knob; Setting::ALL.len()],
    scan_points: Option<u8>,
    samples_per_phase: Knob,
    /// Periodic: the unknowns (indices into `VARIABLES`, repeats allowed) and the targets.
    solve_for: Vec<u8>,
    one_name: bool,
    targets: [Knob; TargetKind::ALL.len()],
    /// Subject: mass, hip height or leg length, speed, step length, and the optional rest.
    subject: [Knob; 4],
    stature: u8,
    subject_fraction: Knob,
    subject_gravity: Knob,
    subject_friction: Knob,
    /// Sweep: the curve, its values and settings.
    curve: u8,
    values: Vec<Knob>,
    cadence: Knob,
    speed_mean: Knob,
    sweep_fraction: Knob,
}

fn range_of(fields: &[(&'static str, f64, f64)], name: &str) -> (f64, f64) {
    let (_, lo, hi) = fields.iter().find(|f| f.0 == name).expect("in the table");
    (*lo, *hi)
}

fn targets(input: &Input, into: &mut serde_json::Map<String, Value>) {
    for (kind, knob) in TargetKind::ALL.iter().zip(&input.targets) {
        let (lo, hi) = kind.range();
        if let Some(v) = knob.value(lo, hi) {
            into.insert(kind.name().into(), json!(v));
        }
    }
}

fn body(input: &Input) -> Value {
    let fields = params_fields();
    let mut params = object(&fields, &input.params);
    if input.constant_height {
        params["front_force_end"] = json!("constant_height");
    }
    let mut numerics = object(&numerics_fields(), &input.numerics);
    if let Some(n) = input.scan_points {
        numerics["scan_points"] = json!(n);
    }
    let mut body = json!({"params": params, "numerics": numerics});
    // Few samples: the fuzzer looks for panics and non-finite numbers, not for big answers; the
    // limit's low end is probed by its knob (a fraction is refused, a whole float read as its
    // integer), but a sample count is at most 64 here.
    let (lo, hi) = Count::GaitSamples.range();
    if let Some(n) = input.samples_per_phase.value(lo as f64, hi as f64) {
        body["samples_per_phase"] = json!(n.min(64.0));
    }
    let periodic = || {
        let names: Vec<&str> = input
            .solve_for
            .iter()
            .take(4)
            .map(|i| VARIABLES[usize::from(*i) % VARIABLES.len()])
            .collect();
        let mut spec = serde_json::Map::new();
        spec.insert(
            "solve_for".into(),
            match (input.one_name, names.first()) {
                (true, Some(name)) => json!(name),
                _ => json!(names),
            },
        );
        targets(input, &mut spec);
        Value::Object(spec)
    };
    let subject = || {
        let mut s = serde_json::Map::new();
        let names = ["mass", "hip_height", "speed_mean", "foot_separation"];
        for (name, knob) in names.iter().zip(&input.subject) {
            let (lo, hi) = match *name {
                "speed_mean" => TargetKind::SpeedMean.range(),
                _ => range_of(&fields, name),
            };
            // The required members are always there (their absence is decode's business).
            let v = knob.value(lo, hi).unwrap_or((lo + hi) / 2.0);
            s.insert((*name).into(), json!(v));
        }
        match input.stature % 3 {
            0 => {}
            1 => {
                let y0 = s.remove("hip_height").expect("set");
                s.insert("leg_length".into(), y0);
            }
            _ => {
                let (lo, hi) = range_of(&fields, "hip_height");
                s.insert("leg_length".into(), json!(hi.min(3.0) - lo));
            }
        }
        let optional = [
            ("dsp_fraction", &input.subject_fraction),
            ("gravity", &input.subject_gravity),
            ("friction_coefficient", &input.subject_friction),
        ];
        for (name, knob) in optional {
            let (lo, hi) = match name {
                "dsp_fraction" => TargetKind::DspFraction.range(),
                _ => range_of(&fields, name),
            };
            if let Some(v) = knob.value(lo, hi) {
                s.insert(name.into(), json!(v));
            }
        }
        Value::Object(s)
    };
    let vary = || {
        let curve = CURVES[usize::from(input.curve) % CURVES.len()];
        let (lo, hi) = if curve == "speed_at_step_length" {
            TargetKind::SpeedMean.range()
        } else {
            range_of(&fields, "foot_separation")
        };
        // At most four gaits (the limit itself is probed by one past it, never solved).
        let mut values: Vec<Value> = input
            .values
            .iter()
            .take(4)
            .filter_map(|k| k.value(lo, hi))
            .map(|v| json!(v))
            .collect();
        if input.curve >= 250 {
            values = vec![json!(0.7); Total::GaitSweepPoints.limit() + 1];
        }
        let mut v = serde_json::Map::new();
        v.insert("curve".into(), json!(curve));
        v.insert("values".into(), json!(values));
        let settings = [
            ("cadence", &input.cadence, TargetKind::Cadence),
            ("speed_mean", &input.speed_mean, TargetKind::SpeedMean),
            (
                "dsp_fraction",
                &input.sweep_fraction,
                TargetKind::DspFraction,
            ),
        ];
        for (name, knob, kind) in settings {
            let (lo, hi) = kind.range();
            if let Some(x) = knob.value(lo, hi) {
                v.insert(name.into(), json!(x));
            }
        }
        Value::Object(v)
    };
    match input.form % 4 {
        0 => {}
        1 => body["periodic"] = periodic(),
        2 => {
            body["subject"] = subject();
            body.as_object_mut().expect("object").remove("params");
        }
        _ => body["vary"] = vary(),
    }
    // Another form's member beside this one's, now and then.
    match input.mixed % 16 {
        1 => body["periodic"] = periodic(),
        2 => body["subject"] = subject(),
        3 => body["vary"] = vary(),
        4 => body["params"] = json!({}),
        _ => {}
    }
    body
}

/// Runs a prepared request; `body` is the request, printed with any failure so that it can be
/// added to `tests/corpus/` as a regression test.
fn run(prepared: PreparedGait, body: &str) {
    match prepared.run(Deadline::after(Duration::from_secs(2))) {
        Ok(response) => {
            let value = serde_json::to_value(&response).expect("responses serialize");
            assert_finite(&value, body);
        }
        Err(error) => assert_refusal(&error, &[422, 503], &ROOTS, body),
    }
}

fuzz_target!(|input: Input| {
    let body = body(&input);
    let text = serde_json::to_string(&body).expect("json");
    match PreparedGait::prepare(text.as_bytes()) {
        Ok(prepared) => run(prepared, &text),
        Err(error) => assert_refusal(&error, &[422], &ROOTS, &text),
    }
});
