//! `/fit` on traces that look like walking and ones that almost do: structured fuzz input
//! becomes a force-plate trace — one foot or two, with or without fore-aft force, its sample
//! rate, stride, stance, body weight, jitter and noise chosen by the fuzzer — then one fault now
//! and then (a missing sample, a time out of order, a gap, a pull below the noise floor, a short
//! column, a spike), and the settings in, at or just past their ranges (read from the tables:
//! the solver's `Parameter` and the event threshold's `THRESHOLD_RANGE`). It is sent as JSON
//! (`PreparedFit::prepare`, the settings in the body) or as a CSV upload
//! (`PreparedFit::from_csv`, with or without a header, the settings as a query string gives
//! them) and, when valid, analysed and fitted under a deadline. Nothing may panic; a refusal is
//! a 422 naming fields of the request (`trace.<column>` for the trace's), or the deadline's 503;
//! a 200 holds only finite numbers (its `null`s are values not defined for the trace).
#![no_main]

mod common;

use std::fmt::Write as _;
use std::time::Duration;

use arbitrary::Arbitrary;
use common::finite::non_finite;
use common::{Knob, assert_refusal, ends};
use double_support_wire::fit::FitSettings;
use double_support_wire::{Endpoint, PreparedFit};
use double_support_solver::Deadline;
use double_support_solver::fit::events::THRESHOLD_RANGE;
use double_support_solver::params::Parameter;
use libfuzzer_sys::fuzz_target;
use serde_json::{Map, Value, json};

/// The members of a `/fit` request (and a CSV upload's `body` and `query`): every field
/// error's path starts with one.
const ROOTS: [&str; 9] = [
    "body",
    "query",
    "trace",
    "single_foot",
    "threshold",
    "mass",
    "hip_height",
    "speed_mean",
    "foot_separation",
];

#[derive(Debug, Arbitrary)]
struct Shape {
    /// Samples per second: 20 to 275 Hz (below 50 Hz a double support is not resolved).
    rate: u8,
    /// Strides: 0 to 5.
    strides: u8,
    /// The stride, 0.6 to 1.9 s, and the stance's share of it, 0.3 to 0.8 (a DSP past 0.5).
    stride: u8,
    stance: u8,
    /// The body weight, 100 to 2,650 N; the second peak's height against the first.
    weight: u8,
    peaks: u8,
    /// The time step's jitter and the swing's noise, fractions of 1/255.
    jitter: u8,
    noise: u8,
    two_feet: bool,
    fore_aft: bool,
}

#[derive(Debug, Arbitrary)]
enum Fault {
    None,
    /// A sample of a column (0: t, then the forces) made NaN (a `null`, an empty CSV cell).
    Missing(u8, u16),
    /// A time set to the one before it, or earlier.
    Unsorted(u16, bool),
    /// Samples left out after an index.
    Gap(u16, u8),
    /// A force sample set to this value.
    Force(u8, u16, f64),
    /// A column cut short by this many samples.
    Short(u8, u8),
}

#[derive(Debug, Arbitrary)]
struct Input {
    shape: Shape,
    fault: Fault,
    csv: bool,
    header: bool,
    /// JSON: `single_foot` given (and maybe wrong).
    single_foot: Option<bool>,
    /// threshold, mass, hip_height, speed_mean, foot_separation.
    settings: [Knob; 5],
}

/// The columns of a trace, by name, in the CSV's order.
fn trace(shape: &Shape) -> Vec<(&'static str, Vec<f64>)> {
    let rate = 20.0 + f64::from(shape.rate);
    let strides = f64::from(shape.strides % 6);
    let stride = 0.6 + 1.3 * f64::from(shape.stride) / 255.0;
    let stance = stride * (0.3 + 0.5 * f64::from(shape.stance) / 255.0);
    let weight = 100.0 + 10.0 * f64::from(shape.weight);
    let second = 0.6 + 0.8 * f64::from(shape.peaks) / 255.0;
    let jitter = 0.4 * f64::from(shape.jitter) / 255.0;
    let noise = 30.0 * f64::from(shape.noise) / 255.0;
    let samples = ((strides * stride + 0.3 * stride) * rate).ceil() as usize;
    let samples = samples.clamp(2, 4_000);
    // A fixed pseudo-random sequence: the same input, the same trace.
    let mut state =
        0x9e37_79b9_7f4a_7c15_u64 ^ u64::from(shape.jitter) << 8 ^ u64::from(shape.noise);
    let mut unit = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut t = Vec::with_capacity(samples);
    for i in 0..samples {
        t.push((i as f64 + jitter * unit()) / rate);
    }
    // One foot's vertical and fore-aft force at time `s` of its own stride pattern.
    let foot = |s: f64, n: f64| -> (f64, f64) {
        let phase = s.rem_euclid(stride);
        if s < 0.0 || s > strides * stride + stance || phase >= stance {
            return (n, 0.0);
        }
        let x = phase / stance;
        let peaks = (std::f64::consts::PI * x).sin() * (1.0 + (second - 1.0) * x);
        let vertical = weight * 1.1 * peaks + n;
        let fore_aft = -0.2 * weight * (2.0 * std::f64::consts::PI * x).sin();
        (vertical, fore_aft)
    };
    if shape.two_feet {
        let (mut vl, mut vr, mut fl, mut fr) = (vec![], vec![], vec![], vec![]);
        for &s in &t {
            let (v, f) = foot(s, noise * unit());
            vl.push(v);
            fl.push(f);
            let (v, f) = foot(s - stride / 2.0, noise * unit());
            vr.push(v);
            fr.push(f);
        }
        let mut out = vec![("t", t), ("vertical_left", vl), ("vertical_right", vr)];
        if shape.fore_aft {
            out.push(("fore_aft_left", fl));
            out.push(("fore_aft_right", fr));
        }
        out
    } else {
        let (mut v, mut f) = (vec![], vec![]);
        for &s in &t {
            let (a, b) = foot(s, noise * unit());
            v.push(a);
            f.push(b);
        }
        let mut out = vec![("t", t), ("vertical", v)];
        if shape.fore_aft {
            out.push(("fore_aft", f));
        }
        out
    }
}

fn apply(fault: &Fault, columns: &mut [(&'static str, Vec<f64>)]) {
    let n = columns.len();
    let len = columns[0].1.len();
    let at = |i: u16| usize::from(i) % len;
    match *fault {
        Fault::None => {}
        Fault::Missing(c, i) => columns[usize::from(c) % n].1[at(i)] = f64::NAN,
        Fault::Unsorted(i, earlier) => {
            let i = at(i).max(1);
            let t = &mut columns[0].1;
            t[i] = if earlier { t[i - 1] - 0.5 } else { t[i - 1] };
        }
        Fault::Gap(i, k) => {
            let from = at(i);
            let to = (from + 1 + usize::from(k)).min(len);
            for (_, column) in columns.iter_mut() {
                column.drain(from..to);
            }
        }
        Fault::Force(c, i, v) => {
            if v.is_finite() {
                columns[1 + usize::from(c) % (n - 1)].1[at(i)] = v;
            }
        }
        Fault::Short(c, k) => {
            let column = &mut columns[usize::from(c) % n].1;
            let keep = column.len().saturating_sub(1 + usize::from(k));
            column.truncate(keep);
        }
    }
}

/// The settings of a fit, each in, at or past its range (the table's), or left out.
fn settings(input: &Input) -> FitSettings {
    let range = |p: Parameter| ends(p.range());
    let (lo, hi) = THRESHOLD_RANGE;
    let k = &input.settings;
    let of = |knob: &Knob, (lo, hi): (f64, f64)| knob.value(lo, hi);
    FitSettings {
        single_foot: input.single_foot,
        threshold: of(&k[0], (lo, hi)),
        mass: of(&k[1], range(Parameter::Mass)),
        hip_height: of(&k[2], range(Parameter::HipHeight)),
        speed_mean: of(&k[3], range(Parameter::SpeedStart)),
        foot_separation: of(&k[4], range(Parameter::FootSeparation)),
    }
}

/// The JSON request: the columns (NaN written as `null`, a missing sample) and the settings.
fn json_body(columns: &[(&'static str, Vec<f64>)], settings: &FitSettings) -> String {
    let mut trace = Map::new();
    for (name, values) in columns {
        let values: Vec<Value> = values
            .iter()
            .map(|v| if v.is_finite() { json!(v) } else { Value::Null })
            .collect();
        trace.insert((*name).into(), Value::Array(values));
    }
    let mut body = serde_json::to_value(settings).expect("settings serialize");
    body["trace"] = Value::Object(trace);
    body.to_string()
}

/// The CSV upload: a header row (or none: then only the two- and three-column one-foot forms
/// are read by position), one row per sample; NaN an empty cell. A short column ends early,
/// leaving rows with fewer cells.
fn csv_body(columns: &[(&'static str, Vec<f64>)], header: bool) -> String {
    let mut out = String::new();
    if header {
        let names: Vec<&str> = columns.iter().map(|c| c.0).collect();
        out.push_str(&names.join(","));
        out.push('\n');
    }
    let rows = columns.iter().map(|c| c.1.len()).max().unwrap_or(0);
    for i in 0..rows {
        let cells: Vec<String> = columns
            .iter()
            .filter_map(|c| c.1.get(i))
            .map(|v| {
                if v.is_finite() {
                    v.to_string()
                } else {
                    String::new()
                }
            })
            .collect();
        let _ = writeln!(out, "{}", cells.join(","));
    }
    out
}

/// Runs a prepared fit; `body` is the request, printed with any failure so that it can be made
/// a regression test.
fn run(prepared: PreparedFit, body: &str) {
    match prepared.run(Deadline::after(Duration::from_secs(3))) {
        // A `/fit` answer has `null`s of its own (a value not defined for this trace): the
        // numbers are read from the answer itself, not from its JSON.
        Ok(response) => {
            if let Some(path) = non_finite(&response) {
                panic!("a non-finite number at {path}; the body: {body}");
            }
        }
        Err(error) => assert_refusal(&error, &[422, 503], &ROOTS, body),
    }
}

fuzz_target!(|input: Input| {
    let mut columns = trace(&input.shape);
    apply(&input.fault, &mut columns);
    let settings = settings(&input);
    if input.csv {
        let body = csv_body(&columns, input.header);
        let shown = format!("CSV with {settings:?}:\n{body}");
        match PreparedFit::from_csv(body.as_bytes(), settings) {
            Ok(prepared) => run(prepared, &shown),
            Err(error) => assert_refusal(&error, &[422], &ROOTS, &shown),
        }
    } else {
        let body = json_body(&columns, &settings);
        match PreparedFit::prepare(body.as_bytes()) {
            Ok(prepared) => run(prepared, &body),
            Err(error) => assert_refusal(&error, &[422], &ROOTS, &body),
        }
    }
});
