//! The answers recorded before the wire contract moved into its own crate (`tests/recorded/`),
//! replayed and compared byte for byte: status, `Content-Type`, ETag and body of every request
//! the HTTP service answers, and exit code, standard output and standard error of every command
//! line run. The requests are the golden cases (`tests/golden/requests.txt`), each in its JSON,
//! CSV and Arrow forms, and a few hundred random requests per endpoint, valid and invalid
//! (out-of-range numbers, wrong types, unknown fields and names, malformed JSON), drawn from a
//! fixed seed by [`cases`]. The Python package replays the same requests
//! (`python/tests/test_recorded.py`).
//!
//! The only differences allowed are the ones made on purpose since the recording, each listed
//! in CHANGELOG.md and applied to the recorded answer by [`on_purpose`] before the comparison.
//!
//! `RECORD_ANSWERS=1 cargo test --test it recorded` writes the files anew instead of comparing
//! (done at the commit before the move, and since: for `null` fields refused by name —
//! CHANGELOG.md, issue 24 item 4 — after checking that the 19 answers with a `null` in their
//! request were the only ones to differ; for the new warnings and `/optimize`'s `diagnosis` —
//! CHANGELOG.md, issue 24 items 1, 3 and 5 — after checking that the 162 HTTP answers, 25
//! command-line runs and 127 Python results that differ are the recorded ones once the warnings
//! `paper_gravity_for_subject`, `mass_looks_like_grams`, `speed_looks_like_km_per_hour`,
//! `optimum_on_*`, `objective_flat` and `starts_disagree`, `/optimize`'s `diagnosis` and its
//! `diagnosis.*` units are taken out (JSON, NDJSON, CSV comment lines and warning columns,
//! Arrow tables read back; `/gait` and `/fit`'s own files, recorded on a branch beside those
//! warnings, likewise: 8 HTTP answers and 3 command-line runs, each differing by
//! `paper_gravity_for_subject` alone); for `/fit`'s `periodic_gait` — CHANGELOG.md, issue 22 —
//! after checking that the one `/fit` case giving `speed_mean` (95 kg, 30 N, 1.1 m/s: 1 HTTP
//! answer and 1 command-line run in `gait-fit-*.jsonl.gz`) was the only one to differ, and only
//! by `periodic_gait` and its `periodic_gait.*` units; never to make a difference go away).

use std::io::{Read, Write};
use std::process::{Command, Stdio};

use axum::body::Body;
use axum::http::{Request, header};
use base64::Engine;
use http_body_util::BodyExt;
use serde_json::{Value, json};
use tower::ServiceExt;

use double_support::http::config::ServiceConfig;
use double_support::http::router::{AppState, router};

const RECORDED: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/recorded");
const GOLDEN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/requests.txt");
const BIN: &str = env!("CARGO_BIN_EXE_double-support");

const JSON: &str = "application/json";
const CSV: &str = "text/csv";
const ARROW: &str = "application/vnd.apache.arrow.stream";

/// One HTTP request of the recording.
#[derive(Debug, Clone)]
pub struct Case {
    pub route: &'static str,
    pub accept: &'static str,
    pub body: String,
}

/// The five computing routes.
const ROUTES: [&str; 5] = [
    "/solve",
    "/sweep",
    "/phase-plane",
    "/sensitivity",
    "/optimize",
];

/// splitmix64: a fixed, dependency-free stream of numbers, so that the cases are the same on
/// every machine.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn between(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.unit()
    }
    fn pick<T: Clone>(&mut self, items: &[T]) -> T {
        items[self.below(items.len())].clone()
    }
    fn count(&mut self, low: usize, high: usize) -> usize {
        low + self.below(high - low + 1)
    }
}

/// A value that no field takes: a wrong type, a bound far off, an unknown name.
fn wrong(rng: &mut Rng) -> Value {
    rng.pick(&[
        json!("abc"),
        json!(true),
        json!([1, 2]),
        json!({"x": 1}),
        json!(-1e300),
        json!(1e300),
        json!(-1),
        json!(0),
        json!(2.5),
        json!(1e6),
        json!("constant_height"),
        json!("bogus"),
        Value::Null,
    ])
}

const PARAMETERS: [&str; 11] = [
    "gravity",
    "hip_height",
    "mass",
    "foot_separation",
    "theta_rear_start",
    "theta_dot_rear_start",
    "speed_start",
    "theta_front_end",
    "front_force_end",
    "min_normal_force",
    "friction_coefficient",
];

const OUTPUTS: [&str; 14] = [
    "duration",
    "force_rear_end",
    "force_rear_min",
    "work_total_positive",
    "work_total_negative",
    "work_total_net",
    "work_combined_positive",
    "work_combined_negative",
    "work_total_positive_per_metre",
    "work_combined_positive_per_metre",
    "speed_end",
    "speed_mismatch",
    "unilateral_margin",
    "friction_margin",
];

/// A parameter's name, now and then one that is not.
fn parameter_name(rng: &mut Rng, names: &[&'static str]) -> Value {
    if rng.chance(0.1) {
        rng.pick(&[
            json!("Mass"),
            json!("speed"),
            json!(""),
            json!(3),
            json!("min_normal_forc"),
        ])
    } else {
        json!(rng.pick(names))
    }
}

/// A value of the parameter `name` near the paper's (a DSP, or none, either way valid).
fn parameter_value(rng: &mut Rng, name: &str) -> Value {
    let near = |rng: &mut Rng, v: f64| json!(v * rng.between(0.8, 1.2));
    match name {
        "gravity" => near(rng, 10.0),
        "hip_height" => near(rng, 1.0),
        "mass" => near(rng, 70.0),
        "foot_separation" => near(rng, 0.8),
        "theta_rear_start" => near(rng, -0.314),
        "theta_dot_rear_start" => near(rng, -1.0854),
        "speed_start" => near(rng, 1.2),
        "theta_front_end" => near(rng, 0.314),
        "front_force_end" => match rng.below(4) {
            0 => json!("constant_height"),
            1 => json!({"body_weights": rng.between(0.8, 1.3)}),
            _ => near(rng, 720.0),
        },
        "min_normal_force" => match rng.below(3) {
            0 => json!({"body_weights": rng.between(0.0, 0.2)}),
            _ => json!(rng.between(0.0, 50.0)),
        },
        _ => json!(rng.between(0.3, 2.0)),
    }
}

/// A `params` object: a few fields, mostly valid, now and then a wrong one or an unknown field.
fn params(rng: &mut Rng, bad: f64) -> Value {
    let mut object = serde_json::Map::new();
    for _ in 0..rng.below(4) {
        let name = rng.pick(&PARAMETERS);
        if name == "speed_start" && object.contains_key("theta_dot_rear_start") && !rng.chance(bad)
        {
            continue;
        }
        let value = if rng.chance(bad) {
            wrong(rng)
        } else {
            parameter_value(rng, name)
        };
        object.insert(name.to_string(), value);
    }
    if rng.chance(bad / 3.0) {
        object.insert("bogus".to_string(), json!(1));
    }
    Value::Object(object)
}

/// A `numerics` object.
fn numerics(rng: &mut Rng, bad: f64) -> Value {
    let mut object = serde_json::Map::new();
    for _ in 0..rng.below(3) {
        let (name, value) = match rng.below(5) {
            0 => ("rtol", json!(rng.pick(&[1e-8, 1e-10, 1e-12]))),
            1 => ("atol", json!(rng.pick(&[1e-10, 1e-12, 1e-14]))),
            2 => ("scan_points", json!(rng.count(4, 40))),
            3 => ("duration_min", json!(rng.pick(&[1e-3, 1e-4, 0.01]))),
            _ => ("duration_max", json!(rng.pick(&[1.0, 5.0, 10.0]))),
        };
        let value = if rng.chance(bad) { wrong(rng) } else { value };
        object.insert(name.to_string(), value);
    }
    Value::Object(object)
}

/// A count field: a small valid count, or (bad) a wrong one.
fn count(rng: &mut Rng, bad: f64, low: usize, high: usize) -> Value {
    if rng.chance(bad) {
        rng.pick(&[
            json!(0),
            json!(1),
            json!(-2),
            json!(1_000_000),
            json!(2.5),
            json!("3"),
        ])
    } else {
        json!(rng.count(low, high))
    }
}

/// Puts `name: value` into `object` with probability `p`.
fn maybe(
    rng: &mut Rng,
    p: f64,
    object: &mut serde_json::Map<String, Value>,
    name: &str,
    value: impl FnOnce(&mut Rng) -> Value,
) {
    if rng.chance(p) {
        let value = value(rng);
        object.insert(name.to_string(), value);
    }
}

fn solve_body(rng: &mut Rng, bad: f64) -> Value {
    let mut o = serde_json::Map::new();
    maybe(rng, 0.7, &mut o, "params", |rng| params(rng, bad));
    maybe(rng, 0.3, &mut o, "numerics", |rng| numerics(rng, bad));
    let samples = count(rng, bad, 2, 25);
    maybe(rng, 0.9, &mut o, "samples", |_| samples);
    let epsilon_curve = count(rng, bad, 0, 5);
    maybe(rng, 0.3, &mut o, "epsilon_curve", |_| epsilon_curve);
    let solve_for = parameter_name(rng, &PARAMETERS);
    maybe(
        rng,
        0.15,
        &mut o,
        "periodic",
        |_| json!({ "solve_for": solve_for }),
    );
    Value::Object(o)
}

fn axis(rng: &mut Rng, bad: f64) -> Value {
    let parameter = parameter_name(rng, &PARAMETERS);
    let name = parameter.as_str().unwrap_or("mass").to_string();
    let name = if PARAMETERS.contains(&name.as_str()) {
        name
    } else {
        "mass".to_string()
    };
    match rng.below(4) {
        0 => {
            let values: Vec<Value> = (0..rng.count(1, 3))
                .map(|_| {
                    if rng.chance(bad / 2.0) {
                        wrong(rng)
                    } else {
                        parameter_value(rng, &name)
                    }
                })
                .collect();
            json!({"parameter": parameter, "values": values})
        }
        1 if rng.chance(bad) => json!({"parameter": parameter, "start": 1, "values": [1]}),
        _ => {
            let a = parameter_value(rng, &name);
            let b = parameter_value(rng, &name);
            let steps = count(rng, bad, 1, 3);
            json!({"parameter": parameter, "start": a, "stop": b, "steps": steps})
        }
    }
}

fn sweep_body(rng: &mut Rng, bad: f64) -> Value {
    let mut o = serde_json::Map::new();
    let base = if rng.chance(0.2) { "base" } else { "params" };
    maybe(rng, 0.5, &mut o, base, |rng| params(rng, bad));
    if rng.chance(0.75) {
        let axes: Vec<Value> = (0..rng.count(1, 2)).map(|_| axis(rng, bad)).collect();
        o.insert("vary".to_string(), json!(axes));
    } else {
        let points: Vec<Value> = (0..rng.count(1, 3)).map(|_| params(rng, bad)).collect();
        o.insert("points".to_string(), json!(points));
    }
    if rng.chance(bad / 2.0) {
        o.insert("points".to_string(), json!([{}]));
    }
    maybe(rng, 0.2, &mut o, "numerics", |rng| numerics(rng, bad));
    let include = if rng.chance(bad) {
        json!("yes")
    } else {
        json!(rng.chance(0.5))
    };
    maybe(rng, 0.4, &mut o, "include_trajectories", |_| include);
    let samples = count(rng, bad, 2, 6);
    maybe(rng, 0.9, &mut o, "samples", |_| samples);
    Value::Object(o)
}

fn grid(rng: &mut Rng, bad: f64, low: f64, high: f64) -> Value {
    let a = rng.between(low, high);
    let b = rng.between(low, high);
    let steps = count(rng, bad, 1, 3);
    if rng.chance(bad / 2.0) {
        json!({"min": a, "steps": steps})
    } else {
        json!({"min": a.min(b), "max": a.max(b), "steps": steps})
    }
}

fn phase_plane_body(rng: &mut Rng, bad: f64) -> Value {
    let mut o = serde_json::Map::new();
    let base = if rng.chance(0.2) { "base" } else { "params" };
    maybe(rng, 0.5, &mut o, base, |rng| params(rng, bad));
    maybe(rng, 0.2, &mut o, "numerics", |rng| numerics(rng, bad));
    let theta = grid(rng, bad, -0.6, 0.3);
    o.insert("theta".to_string(), theta);
    let theta_dot = grid(rng, bad, -3.0, 0.5);
    o.insert("theta_dot".to_string(), theta_dot);
    let field_steps = count(rng, bad, 1, 4);
    o.insert("field_steps".to_string(), field_steps);
    let samples = count(rng, bad, 2, 12);
    o.insert("samples".to_string(), samples);
    let forcing = if rng.chance(bad) {
        json!(rng.pick(&["Ramp", "constant", ""]))
    } else {
        json!(rng.pick(&["ramp", "none"]))
    };
    maybe(rng, 0.5, &mut o, "forcing", |_| forcing);
    let horizon = if rng.chance(bad) {
        wrong(rng)
    } else {
        json!(rng.between(0.05, 0.6))
    };
    maybe(rng, 0.5, &mut o, "horizon", |_| horizon);
    let fall = if rng.chance(bad) {
        wrong(rng)
    } else {
        json!(rng.between(0.5, 1.4))
    };
    maybe(rng, 0.3, &mut o, "fall_angle", |_| fall);
    let field_time = if rng.chance(bad) {
        wrong(rng)
    } else {
        json!(rng.between(0.0, 0.2))
    };
    maybe(rng, 0.3, &mut o, "field_time", |_| field_time);
    Value::Object(o)
}

fn names(rng: &mut Rng, bad: f64, from: &[&'static str]) -> Value {
    let least = usize::from(!rng.chance(bad / 2.0));
    let n = rng.count(least, 3);
    json!(
        (0..n)
            .map(|_| parameter_name(rng, from))
            .collect::<Vec<_>>()
    )
}

const LOCAL_INPUTS: [&str; 9] = [
    "gravity",
    "hip_height",
    "mass",
    "foot_separation",
    "theta_rear_start",
    "theta_dot_rear_start",
    "speed_start",
    "theta_front_end",
    "front_force_end",
];

fn sensitivity_body(rng: &mut Rng, bad: f64) -> Value {
    let mut o = serde_json::Map::new();
    maybe(rng, 0.4, &mut o, "params", |rng| params(rng, bad));
    maybe(rng, 0.2, &mut o, "numerics", |rng| numerics(rng, bad));
    let outputs = names(rng, bad, &OUTPUTS);
    maybe(rng, 0.6, &mut o, "outputs", |_| outputs);
    let sobol = rng.chance(0.4);
    let method = if rng.chance(bad / 2.0) {
        json!(rng.pick(&["Sobol", "global", "morris"]))
    } else if sobol {
        json!("sobol")
    } else {
        json!("local")
    };
    if sobol || rng.chance(0.5) {
        o.insert("method".to_string(), method);
    }
    let local_fields = !sobol || rng.chance(bad / 2.0);
    let sobol_fields = sobol || rng.chance(bad / 2.0);
    if local_fields {
        let inputs = names(rng, bad, &LOCAL_INPUTS);
        maybe(rng, 0.6, &mut o, "inputs", |_| inputs);
        let derivatives = if rng.chance(bad / 2.0) {
            json!(rng.pick(&["exactly", "numeric"]))
        } else {
            json!(rng.pick(&["exact", "differences"]))
        };
        maybe(rng, 0.5, &mut o, "derivatives", |_| derivatives);
    }
    if sobol_fields {
        let least = usize::from(!rng.chance(bad / 2.0));
        let ranges: Vec<Value> = (0..rng.count(least, 2))
            .map(|_| {
                let parameter = parameter_name(rng, &PARAMETERS);
                let name = parameter.as_str().unwrap_or("mass").to_string();
                let name = if PARAMETERS.contains(&name.as_str()) { name } else { "mass".into() };
                let a = parameter_value(rng, &name);
                let b = parameter_value(rng, &name);
                let (a, b) = match (a.as_f64(), b.as_f64()) {
                    (Some(a), Some(b)) if !rng.chance(bad / 2.0) => (json!(a.min(b)), json!(a.max(b))),
                    _ => (a, b),
                };
                if rng.chance(0.3) {
                    let sd = if rng.chance(bad / 2.0) { json!(-1) } else { json!(0.01) };
                    json!({"parameter": parameter, "distribution": "normal", "mean": a, "sd": sd})
                } else if rng.chance(bad / 3.0) {
                    json!({"parameter": parameter, "distribution": "lognormal", "low": a, "high": b})
                } else {
                    json!({"parameter": parameter, "low": a, "high": b})
                }
            })
            .collect();
        o.insert("ranges".to_string(), json!(ranges));
        let samples = count(rng, bad, 8, 16);
        o.insert("samples".to_string(), samples);
        let resamples = count(rng, bad, 10, 12);
        o.insert("resamples".to_string(), resamples);
        let seed = if rng.chance(bad) {
            json!(-1)
        } else {
            json!(rng.below(100))
        };
        maybe(rng, 0.5, &mut o, "seed", |_| seed);
    }
    Value::Object(o)
}

fn optimize_body(rng: &mut Rng, bad: f64) -> Value {
    let mut o = serde_json::Map::new();
    maybe(rng, 0.4, &mut o, "params", |rng| params(rng, bad));
    maybe(rng, 0.2, &mut o, "numerics", |rng| numerics(rng, bad));
    let objective = parameter_name(rng, &OUTPUTS);
    maybe(rng, 0.95, &mut o, "objective", |_| objective);
    let goal = if rng.chance(bad / 2.0) {
        json!("min")
    } else {
        json!(rng.pick(&["minimize", "maximize"]))
    };
    maybe(rng, 0.7, &mut o, "goal", |_| goal);
    let least = usize::from(!rng.chance(bad / 2.0));
    let inputs: Vec<Value> = (0..rng.count(least, 2))
        .map(|_| {
            let parameter = parameter_name(rng, &LOCAL_INPUTS);
            let name = parameter.as_str().unwrap_or("mass").to_string();
            let name = if LOCAL_INPUTS.contains(&name.as_str()) {
                name
            } else {
                "mass".into()
            };
            let a = parameter_value(rng, &name);
            let b = parameter_value(rng, &name);
            let (a, b) = match (a.as_f64(), b.as_f64()) {
                (Some(a), Some(b)) if !rng.chance(bad / 2.0) => (json!(a.min(b)), json!(a.max(b))),
                _ => (a, b),
            };
            json!({"parameter": parameter, "low": a, "high": b})
        })
        .collect();
    maybe(rng, 0.95, &mut o, "inputs", |_| json!(inputs));
    let constraints: Vec<Value> = (0..rng.below(3))
        .map(|_| match rng.below(4) {
            0 => json!({"kind": "feasible"}),
            1 => {
                if rng.chance(0.5) {
                    json!({"kind": "periodic", "tolerance": rng.pick(&[1e-6, 1e-3])})
                } else {
                    json!({"kind": "periodic"})
                }
            }
            2 if rng.chance(bad) => json!({"kind": rng.pick(&["Feasible", "output", "equal"]), "value": 1}),
            _ => {
                let output = parameter_name(rng, &OUTPUTS);
                let relation = if rng.chance(bad / 2.0) { json!("==") } else { json!(rng.pick(&["<=", ">="])) };
                json!({"kind": "output", "output": output, "relation": relation, "value": rng.between(-10.0, 10.0)})
            }
        })
        .collect();
    maybe(rng, 0.5, &mut o, "constraints", |_| json!(constraints));
    let starts = count(rng, bad, 1, 2);
    maybe(rng, 0.8, &mut o, "starts", |_| starts);
    let evaluations = count(rng, bad, 10, 40);
    o.insert("max_evaluations".to_string(), evaluations);
    let samples = count(rng, bad, 2, 6);
    maybe(rng, 0.8, &mut o, "samples", |_| samples);
    let xtol = if rng.chance(bad) {
        wrong(rng)
    } else {
        json!(rng.pick(&[1e-6, 1e-4]))
    };
    maybe(rng, 0.3, &mut o, "xtol", |_| xtol);
    Value::Object(o)
}

/// A body that is not a valid request at the JSON level: malformed, truncated, not an object.
fn malformed(rng: &mut Rng, valid: &str) -> String {
    match rng.below(5) {
        0 => valid[..valid.len() / 2].to_string(),
        1 => "{}x".to_string(),
        2 => rng
            .pick(&["[]", "null", "3", "\"x\"", "{", "}", "{\"params\":}"])
            .to_string(),
        3 => valid.replacen(':', "=", 1),
        _ => format!("{valid} {{}}"),
    }
}

/// Random cases per endpoint.
pub const RANDOM_PER_ROUTE: usize = 300;

/// Every HTTP case of the recording, in a fixed order.
pub fn cases() -> Vec<Case> {
    let mut cases = Vec::new();
    let golden = std::fs::read_to_string(GOLDEN).unwrap();
    for line in golden
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
    {
        let mut parts = line.splitn(4, '|').map(str::trim);
        let _name = parts.next().unwrap();
        let route = parts.next().unwrap();
        let _accept = parts.next().unwrap();
        let body = parts.next().unwrap().to_string();
        let route = *ROUTES.iter().find(|r| **r == route).unwrap();
        for accept in [JSON, CSV, ARROW] {
            cases.push(Case {
                route,
                accept,
                body: body.clone(),
            });
        }
    }
    for route in ["/solve", "/sweep"] {
        cases.push(Case {
            route,
            accept: JSON,
            body: String::new(),
        });
    }
    for route in ROUTES {
        for accept in [JSON, CSV, ARROW] {
            cases.push(
                Case {
                    route,
                    accept,
                    body: "{}".into(),
                }
                .small(route),
            );
        }
    }
    let mut rng = Rng(20);
    for route in ROUTES {
        for k in 0..RANDOM_PER_ROUTE {
            // A third of the cases valid, the rest with one wrong field in five on average.
            let bad = if k % 3 == 0 { 0.0 } else { 0.2 };
            let value = match route {
                "/solve" => solve_body(&mut rng, bad),
                "/sweep" => sweep_body(&mut rng, bad),
                "/phase-plane" => phase_plane_body(&mut rng, bad),
                "/sensitivity" => sensitivity_body(&mut rng, bad),
                _ => optimize_body(&mut rng, bad),
            };
            let mut body = value.to_string();
            if k % 25 == 24 {
                body = malformed(&mut rng, &body);
            }
            let accept = match k % 6 {
                1 => CSV,
                4 => ARROW,
                _ => JSON,
            };
            cases.push(Case {
                route,
                accept,
                body,
            });
        }
    }
    cases
}

impl Case {
    /// The empty request of `/phase-plane`, `/sensitivity` and `/optimize` takes long in a debug
    /// build (the default grids and sample counts): the recording sends small counts instead.
    fn small(mut self, route: &str) -> Case {
        self.body = match route {
            "/phase-plane" => r#"{"theta":{"min":-0.5,"max":0.2,"steps":2},"theta_dot":{"min":-2,"max":0,"steps":2},"field_steps":2,"samples":5}"#.into(),
            "/sensitivity" => r#"{"outputs":["duration"]}"#.into(),
            "/optimize" => r#"{"objective":"duration","inputs":[{"parameter":"mass","low":60,"high":80}],"max_evaluations":20,"starts":1,"samples":3}"#.into(),
            _ => self.body,
        };
        self
    }
}

/// The body of an answer as stored: text, or base64 when it is not UTF-8 (Arrow).
fn stored_body(bytes: &[u8]) -> Value {
    match std::str::from_utf8(bytes) {
        Ok(text) => json!({ "text": text }),
        Err(_) => json!({ "base64": base64::engine::general_purpose::STANDARD.encode(bytes) }),
    }
}

async fn answer(case: &Case) -> Value {
    let app = router(AppState::new(ServiceConfig::default()));
    let request = Request::post(case.route)
        .header(header::CONTENT_TYPE, "application/json")
        .header(header::ACCEPT, case.accept)
        .body(Body::from(case.body.clone()))
        .unwrap();
    let response = app.oneshot(request).await.unwrap();
    let header = |name| {
        response
            .headers()
            .get(name)
            .map(|v: &axum::http::HeaderValue| v.to_str().unwrap().to_string())
    };
    let content_type = header(header::CONTENT_TYPE);
    let etag = header(header::ETAG);
    let status = response.status().as_u16();
    let bytes = response.into_body().collect().await.unwrap().to_bytes();
    json!({
        "route": case.route,
        "accept": case.accept,
        "request": case.body,
        "status": status,
        "content_type": content_type,
        "etag": etag,
        "body": stored_body(&bytes),
    })
}

/// The command-line runs: every golden body and the first random ones of each route through
/// the matching subcommand, some with `--pretty`, and an unreadable `--input`.
fn cli_runs(cases: &[Case]) -> Vec<Vec<String>> {
    let mut runs = Vec::new();
    let mut per_route = std::collections::BTreeMap::new();
    for case in cases.iter().filter(|c| c.accept == JSON) {
        let n = per_route.entry(case.route).or_insert(0usize);
        *n += 1;
        if *n > 30 {
            continue;
        }
        let command = case.route.trim_start_matches('/').to_string();
        let mut run = vec![command];
        if *n % 4 == 0 {
            run.push("--pretty".into());
        }
        run.push(case.body.clone());
        runs.push(run);
    }
    runs.push(vec![
        "solve".into(),
        "--input".into(),
        "/nonexistent/request.json".into(),
        String::new(),
    ]);
    runs
}

fn cli(run: &[String]) -> Value {
    let (args, stdin) = run.split_at(run.len() - 1);
    let mut child = Command::new(BIN)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    let written = child
        .stdin
        .take()
        .expect("piped")
        .write_all(stdin[0].as_bytes());
    if let Err(e) = written {
        assert_eq!(e.kind(), std::io::ErrorKind::BrokenPipe, "{e}");
    }
    let out = child.wait_with_output().expect("the binary finishes");
    json!({
        "args": args,
        "stdin": stdin[0],
        "code": out.status.code(),
        "stdout": String::from_utf8(out.stdout).unwrap(),
        "stderr": String::from_utf8(out.stderr).unwrap(),
    })
}

fn read_lines(name: &str) -> Vec<Value> {
    let path = format!("{RECORDED}/{name}");
    let file = std::fs::File::open(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut text = String::new();
    flate2::read::GzDecoder::new(file)
        .read_to_string(&mut text)
        .unwrap();
    text.lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

fn write_lines(name: &str, records: &[Value]) {
    std::fs::create_dir_all(RECORDED).unwrap();
    let file = std::fs::File::create(format!("{RECORDED}/{name}")).unwrap();
    let mut gz = flate2::write::GzEncoder::new(file, flate2::Compression::best());
    for r in records {
        writeln!(gz, "{r}").unwrap();
    }
    gz.finish().unwrap();
}

fn recording() -> bool {
    std::env::var_os("RECORD_ANSWERS").is_some()
}

/// The changes made on purpose since the recording (CHANGELOG.md), applied to a recorded answer.
///
/// - A 406 names the forms its route offers (CHANGELOG.md, "406 names what the route offers"):
///   `/optimize` answers JSON only, so its 406 no longer offers `text/csv`.
fn on_purpose(mut recorded: Value) -> Value {
    let json_only = recorded["route"] == "/optimize";
    if json_only
        && recorded["status"] == 406
        && let Some(text) = recorded["body"]["text"].as_str()
    {
        let text = text.replace(
            "available as application/json or text/csv",
            "available as application/json",
        );
        recorded["body"]["text"] = Value::String(text);
    }
    recorded
}

/// Compares `now` with `recorded` one record at a time, and fails naming the first few that
/// differ (the record, then the field).
fn compare(what: &str, recorded: Vec<Value>, now: Vec<Value>) {
    assert_eq!(
        recorded.len(),
        now.len(),
        "{what}: the number of cases changed"
    );
    let mut differences = Vec::new();
    for (k, (old, new)) in recorded.into_iter().map(on_purpose).zip(now).enumerate() {
        if old != new {
            let fields: Vec<String> = old
                .as_object()
                .unwrap()
                .iter()
                .filter(|(key, value)| new.get(key.as_str()) != Some(value))
                .map(|(key, value)| {
                    let shorten = |v: &Value| v.to_string().chars().take(600).collect::<String>();
                    format!(
                        "  {key}: recorded {}\n  {key}: now      {}",
                        shorten(value),
                        shorten(&new[key.as_str()])
                    )
                })
                .collect();
            differences.push(format!(
                "{what} #{k} ({}):\n{}",
                old.get("request").or(old.get("args")).unwrap(),
                fields.join("\n")
            ));
        }
    }
    assert!(
        differences.is_empty(),
        "{} of the recorded answers differ; the first:\n{}",
        differences.len(),
        differences
            .iter()
            .take(5)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n")
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_service_gives_the_recorded_answers() {
    let cases = cases();
    let mut now = Vec::with_capacity(cases.len());
    for case in &cases {
        now.push(answer(case).await);
    }
    if recording() {
        write_lines("http.jsonl.gz", &now);
    } else {
        compare("http", read_lines("http.jsonl.gz"), now);
    }
}

#[test]
fn the_command_line_gives_the_recorded_answers() {
    let runs = cli_runs(&cases());
    let now: Vec<Value> = runs.iter().map(|run| cli(run)).collect();
    if recording() {
        write_lines("cli.jsonl.gz", &now);
    } else {
        compare("cli", read_lines("cli.jsonl.gz"), now);
    }
}

// `/gait` and `/fit`, recorded when they landed (after the wire crate), in files of their own
// (`tests/recorded/gait-fit-http.jsonl.gz`, `gait-fit-cli.jsonl.gz`): the recordings above stay
// as they are, and these hold the two endpoints' answers to the bit from now on. Each of the
// four `/gait` forms in JSON, CSV and Arrow, refusals of each kind, random bodies near the
// reference step from a fixed seed, and `/fit` with a JSON trace and CSV uploads (with and
// without a header, settings in the query string), its per-DSP CSV and its refusals.

/// One request of the `/gait` and `/fit` recording: besides its route and `Accept`, the
/// `Content-Type` it is sent with and a query string (a CSV upload's settings).
#[derive(Debug, Clone)]
pub struct Sent {
    pub route: &'static str,
    pub content_type: &'static str,
    pub query: &'static str,
    pub accept: &'static str,
    pub body: String,
}

/// The first 7 s of the real trace (`tests/data/example_vertical_grf.csv`): five stances, a
/// fit that a debug build makes in well under a second.
fn real_trace_head() -> (Vec<f64>, Vec<f64>) {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/example_vertical_grf.csv"
    ))
    .unwrap();
    text.lines()
        .take(700)
        .map(|line| {
            let (t, f) = line.split_once(',').unwrap();
            (t.parse::<f64>().unwrap(), f.parse::<f64>().unwrap())
        })
        .unzip()
}

const REFERENCE_STEP: &str = r#"{"params": {"mass": 70, "gravity": 9.81, "hip_height": 0.9, "foot_separation": 0.8, "speed_start": 1.2, "theta_rear_start": -0.3141592653589793, "theta_front_end": 0.3141592653589793}, "samples_per_phase": 7}"#;

/// `/gait` bodies: each form, then refusals.
const GAIT_BODIES: [&str; 22] = [
    REFERENCE_STEP,
    r#"{}"#,
    r#"{"params": {"theta_dot_rear_start": -1.2, "min_normal_force": {"body_weights": 0.05}}, "numerics": {"rtol": 1e-10}, "samples_per_phase": 4}"#,
    r#"{"params": {"gravity": 9.81, "hip_height": 0.9, "foot_separation": 0.8, "speed_start": 1.2, "theta_front_end": 0.3141592653589793}, "periodic": {"solve_for": "theta_rear_start"}, "samples_per_phase": 5}"#,
    r#"{"params": {"gravity": 9.81, "hip_height": 0.9, "foot_separation": 0.8, "speed_start": 1.2, "theta_front_end": 0.3141592653589793}, "periodic": {"solve_for": ["speed_start", "theta_rear_start"], "speed_mean": 1.2}, "samples_per_phase": 5}"#,
    r#"{"params": {"gravity": 9.81, "hip_height": 0.9, "foot_separation": 0.8, "speed_start": 1.2, "theta_front_end": 0.3141592653589793}, "periodic": {"solve_for": ["speed_start", "theta_rear_start", "theta_front_end"], "speed_mean": 1.2, "dsp_fraction": 0.2}, "samples_per_phase": 4}"#,
    r#"{"subject": {"mass": 70, "hip_height": 0.9, "speed_mean": 1.3, "foot_separation": 0.7}, "samples_per_phase": 5}"#,
    r#"{"subject": {"mass": 82, "leg_length": 0.95, "speed_mean": 1.1, "foot_separation": 0.65, "dsp_fraction": 0.25, "gravity": 9.8}, "samples_per_phase": 4}"#,
    r#"{"params": {"mass": 70, "gravity": 9.81, "hip_height": 0.9, "speed_start": 1.2}, "vary": {"curve": "step_length_at_cadence", "cadence": 110, "values": [0.5, 0.6, 0.7, 0.8, 0.9]}, "samples_per_phase": 2}"#,
    r#"{"params": {"gravity": 9.81, "hip_height": 0.9}, "vary": {"curve": "step_length_at_speed", "speed_mean": 1.25, "values": [0.6, 0.7]}, "samples_per_phase": 2}"#,
    r#"{"params": {"gravity": 9.81, "hip_height": 0.9, "foot_separation": 0.7}, "vary": {"curve": "speed_at_step_length", "values": [1.0, 1.3, 60]}, "samples_per_phase": 2}"#,
    // Refusals: no step, no periodic gait, the dependent pair, the front force, two forms at once,
    // a subject without a stature, a sweep without its cadence, an unknown unknown, counts,
    // types and malformed JSON.
    r#"{"params": {"mass": 70, "gravity": 9.81, "hip_height": 0.9, "foot_separation": 0.8, "speed_start": 0.6, "theta_rear_start": -0.3141592653589793, "theta_front_end": 0.3141592653589793}}"#,
    r#"{"params": {"gravity": 9.81, "hip_height": 0.9, "foot_separation": 0.8, "speed_start": 1.2}, "periodic": {"solve_for": "speed_start"}}"#,
    r#"{"params": {"foot_separation": 0.8}, "periodic": {"solve_for": ["speed_start", "theta_rear_start", "theta_front_end"], "speed_mean": 1.2, "cadence": 90}}"#,
    r#"{"params": {"front_force_end": 700}}"#,
    r#"{"params": {}, "subject": {"mass": 70, "hip_height": 0.9, "speed_mean": 1.3, "foot_separation": 0.7}, "periodic": {"solve_for": "speed_start"}}"#,
    r#"{"subject": {"mass": 70, "speed_mean": 1.3, "foot_separation": 0.7}}"#,
    r#"{"vary": {"curve": "step_length_at_cadence", "values": [0.6, -1]}, "periodic": {"solve_for": "mass"}}"#,
    r#"{"periodic": {"solve_for": "mass", "cadence": 2000}}"#,
    r#"{"samples_per_phase": 1, "numerics": {"rtol": 0}}"#,
    r#"{"params": {"speed_start": "fast"}, "vary": null}"#,
    r#"{"params": {"speed_start": 1.2}"#,
];

/// A random `/gait` body near the reference step: one of the four forms, now and then a wrong
/// value, field or name.
fn gait_body(rng: &mut Rng, bad: f64) -> Value {
    let mut o = serde_json::Map::new();
    let mut p = serde_json::Map::new();
    for (name, value) in [
        ("gravity", 9.81),
        ("hip_height", 0.9),
        ("mass", 70.0),
        ("foot_separation", 0.8),
        ("speed_start", 1.2),
        ("theta_front_end", 0.314),
        ("theta_rear_start", -0.314),
    ] {
        if rng.chance(0.6) {
            let v = if rng.chance(bad) {
                wrong(rng)
            } else {
                json!(value * rng.between(0.9, 1.1))
            };
            p.insert(name.into(), v);
        }
    }
    let samples = count(rng, bad, 2, 6);
    o.insert("samples_per_phase".into(), samples);
    maybe(rng, 0.2, &mut o, "numerics", |rng| numerics(rng, bad));
    let unknowns = [
        "speed_start",
        "theta_rear_start",
        "theta_front_end",
        "foot_separation",
    ];
    match rng.below(4) {
        0 => {}
        1 => {
            let n = rng.count(1, 3);
            let solve_for: Vec<Value> = (0..n).map(|_| parameter_name(rng, &unknowns)).collect();
            let mut spec = serde_json::Map::new();
            spec.insert("solve_for".into(), json!(solve_for));
            let targets = [
                ("speed_mean", 1.0, 1.4),
                ("cadence", 90.0, 120.0),
                ("dsp_fraction", 0.15, 0.25),
            ];
            for _ in 1..n {
                let (name, low, high) = rng.pick(&targets);
                spec.insert(name.into(), json!(rng.between(low, high)));
            }
            o.insert("periodic".into(), Value::Object(spec));
        }
        2 => {
            let mut s = serde_json::Map::new();
            s.insert("mass".into(), json!(rng.between(50.0, 90.0)));
            s.insert(
                rng.pick(&["hip_height", "leg_length"]).into(),
                json!(rng.between(0.85, 1.0)),
            );
            s.insert("speed_mean".into(), json!(rng.between(1.0, 1.5)));
            s.insert("foot_separation".into(), json!(rng.between(0.6, 0.8)));
            if rng.chance(bad) {
                s.insert("hip_height".into(), wrong(rng));
            }
            o.insert("subject".into(), Value::Object(s));
            p.clear();
        }
        _ => {
            let curve = rng.pick(&[
                "step_length_at_cadence",
                "step_length_at_speed",
                "speed_at_step_length",
            ]);
            let values: Vec<Value> = (0..rng.count(1, 3))
                .map(|_| json!(rng.between(0.6, 1.3)))
                .collect();
            let mut v = serde_json::Map::new();
            v.insert("curve".into(), json!(curve));
            v.insert("values".into(), json!(values));
            if curve == "step_length_at_cadence" || rng.chance(bad) {
                v.insert("cadence".into(), json!(rng.between(95.0, 120.0)));
            }
            if curve == "step_length_at_speed" || rng.chance(bad) {
                v.insert("speed_mean".into(), json!(rng.between(1.0, 1.4)));
            }
            o.insert("vary".into(), Value::Object(v));
        }
    }
    if !p.is_empty() {
        o.insert("params".into(), Value::Object(p));
    }
    if rng.chance(bad / 3.0) {
        o.insert("bogus".into(), json!(1));
    }
    Value::Object(o)
}

/// Random `/gait` cases.
pub const RANDOM_GAITS: usize = 45;

/// Every request of the `/gait` and `/fit` recording, in a fixed order.
pub fn gait_fit_cases() -> Vec<Sent> {
    let mut cases = Vec::new();
    let sent = |route, content_type, query, accept, body: String| Sent {
        route,
        content_type,
        query,
        accept,
        body,
    };
    for (k, body) in GAIT_BODIES.iter().enumerate() {
        let forms: &[&'static str] = if k < 11 { &[JSON, CSV, ARROW] } else { &[JSON] };
        for accept in forms {
            cases.push(sent("/gait", JSON, "", accept, body.to_string()));
        }
    }
    let mut rng = Rng(21);
    for k in 0..RANDOM_GAITS {
        let bad = if k % 3 == 0 { 0.0 } else { 0.2 };
        let accept = match k % 5 {
            1 => CSV,
            3 => ARROW,
            _ => JSON,
        };
        cases.push(sent(
            "/gait",
            JSON,
            "",
            accept,
            gait_body(&mut rng, bad).to_string(),
        ));
    }
    let (t, vertical) = real_trace_head();
    let csv_rows: String = t
        .iter()
        .zip(&vertical)
        .map(|(t, f)| format!("{t},{f}\n"))
        .collect();
    let trace = json!({"trace": {"t": t, "vertical": vertical}, "hip_height": 0.92, "foot_separation": 0.6});
    cases.push(sent("/fit", JSON, "", JSON, trace.to_string()));
    cases.push(sent("/fit", JSON, "", CSV, trace.to_string()));
    let mut with_mass = trace.clone();
    with_mass["mass"] = json!(95.0);
    with_mass["threshold"] = json!(30);
    with_mass["speed_mean"] = json!(1.1);
    with_mass.as_object_mut().unwrap().remove("foot_separation");
    cases.push(sent("/fit", JSON, "", JSON, with_mass.to_string()));
    cases.push(sent(
        "/fit",
        CSV,
        "hip_height=0.92&foot_separation=0.6",
        JSON,
        csv_rows.clone(),
    ));
    cases.push(sent(
        "/fit",
        CSV,
        "hip_height=0.92&foot_separation=0.6",
        CSV,
        csv_rows.clone(),
    ));
    cases.push(sent(
        "/fit",
        CSV,
        "threshold=40&single_foot=true",
        JSON,
        format!("# a comment\nt,vertical\n{csv_rows}"),
    ));
    // Refusals: too short, unsorted, a missing sample, a pull, unequal columns, two forms, a bad
    // threshold; CSV with a word, an unknown column, a bad or unknown query setting, a JSON body
    // with a query string, and Arrow, which /fit does not offer.
    let refusals = [
        json!({"trace": {"t": [0.0, 0.01, 0.02], "vertical": [0.0, 120.0, 350.0]}, "hip_height": 0.92}),
        json!({"trace": {"t": [0.0, 0.02, 0.01, 0.03], "vertical": [1, 2, 3, 4]}}),
        json!({"trace": {"t": t, "vertical": vertical.iter().enumerate().map(|(i, v)| if i == 300 { Value::Null } else { json!(v) }).collect::<Vec<_>>()}}),
        json!({"trace": {"t": t, "vertical": vertical.iter().enumerate().map(|(i, v)| json!(if i == 20 { -400.0 } else { *v })).collect::<Vec<_>>()}}),
        json!({"trace": {"t": t, "vertical": &vertical[..600]}}),
        json!({"trace": {"t": [0, 1], "vertical": [0, 1], "vertical_left": [0, 1]}, "single_foot": false}),
        json!({"trace": {"t": t, "vertical": vertical}, "threshold": 600, "mass": -1}),
        json!({"trace": {"t": "soon"}}),
    ];
    for body in refusals {
        cases.push(sent("/fit", JSON, "", JSON, body.to_string()));
    }
    cases.push(sent(
        "/fit",
        CSV,
        "",
        JSON,
        "t,vertical\n0,1\n0.01,heavy\n".into(),
    ));
    cases.push(sent(
        "/fit",
        CSV,
        "",
        JSON,
        "t,vertical,force\n0,1,2\n".into(),
    ));
    cases.push(sent(
        "/fit",
        CSV,
        "threshold=high&single_foot=maybe",
        JSON,
        csv_rows.clone(),
    ));
    cases.push(sent("/fit", CSV, "hip=0.9", JSON, csv_rows.clone()));
    cases.push(sent("/fit", JSON, "threshold=50", JSON, trace.to_string()));
    cases.push(sent("/fit", JSON, "", ARROW, trace.to_string()));
    cases.push(sent(
        "/fit",
        JSON,
        "",
        JSON,
        "{\"trace\": {\"t\": [0,".into(),
    ));
    cases
}

async fn sent_answer(case: &Sent) -> Value {
    let app = router(AppState::new(ServiceConfig::default()));
    let uri = if case.query.is_empty() {
        case.route.to_string()
    } else {
        format!("{}?{}", case.route, case.query)
    };
    let request = Request::post(uri)
        .header(header::CONTENT_TYPE, case.content_type)
        .header(header::ACCEPT, case.accept)
        .body(Body::from(case.body.clone()))
        .unwrap();
    let response = app.oneshot(request).await.unwrap();
    let header = |name| {
        response
            .headers()
            .get(name)
            .map(|v: &axum::http::HeaderValue| v.to_str().unwrap().to_string())
    };
    let content_type = header(header::CONTENT_TYPE);
    let etag = header(header::ETAG);
    let status = response.status().as_u16();
    let bytes = response.into_body().collect().await.unwrap().to_bytes();
    json!({
        "route": case.route,
        "sent_as": case.content_type,
        "query": case.query,
        "accept": case.accept,
        "request": case.body,
        "status": status,
        "content_type": content_type,
        "etag": etag,
        "body": stored_body(&bytes),
    })
}

/// The command-line runs of the `/gait` and `/fit` recording: every JSON-answered case through
/// `double-support gait` or `fit` (a CSV upload's query settings as the flags of the same
/// names), some with `--pretty` or `--format csv`.
fn gait_fit_cli_runs(cases: &[Sent]) -> Vec<Vec<String>> {
    let mut runs = Vec::new();
    for (k, case) in cases.iter().filter(|c| c.accept == JSON).enumerate() {
        let mut run = vec![case.route.trim_start_matches('/').to_string()];
        let flags: Option<Vec<String>> = case
            .query
            .split('&')
            .filter(|p| !p.is_empty())
            .map(|pair| {
                let (key, value) = pair.split_once('=')?;
                [
                    "threshold",
                    "mass",
                    "hip_height",
                    "speed_mean",
                    "foot_separation",
                    "single_foot",
                ]
                .contains(&key)
                .then(|| format!("--{}={value}", key.replace('_', "-")))
            })
            .collect();
        // A setting the command line has no flag for, or a JSON body with settings flags (a
        // refusal of its own, recorded once): the service's cases only.
        let Some(flags) = flags else { continue };
        if case.content_type == JSON && !flags.is_empty() {
            continue;
        }
        run.extend(flags);
        match k % 5 {
            2 => run.push("--pretty".into()),
            4 if case.route == "/gait" => run.push("--format=csv".into()),
            _ => {}
        }
        run.push(case.body.clone());
        runs.push(run);
    }
    runs
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_service_gives_the_recorded_gait_and_fit_answers() {
    let cases = gait_fit_cases();
    let mut now = Vec::with_capacity(cases.len());
    for case in &cases {
        now.push(sent_answer(case).await);
    }
    let answered = |route: &str, status: u64| {
        now.iter()
            .filter(|r| r["route"] == route && r["status"] == status)
            .count()
    };
    // The recording holds answers and refusals of both routes (not only one kind).
    assert!(answered("/gait", 200) >= 40 && answered("/gait", 422) >= 20);
    assert!(answered("/fit", 200) >= 6 && answered("/fit", 422) >= 10);
    if recording() {
        write_lines("gait-fit-http.jsonl.gz", &now);
    } else {
        compare("gait-fit-http", read_lines("gait-fit-http.jsonl.gz"), now);
    }
}

#[test]
fn the_command_line_gives_the_recorded_gait_and_fit_answers() {
    let runs = gait_fit_cli_runs(&gait_fit_cases());
    let now: Vec<Value> = runs.iter().map(|run| cli(run)).collect();
    assert!(now.iter().filter(|r| r["code"] == 0).count() >= 20);
    if recording() {
        write_lines("gait-fit-cli.jsonl.gz", &now);
    } else {
        compare("gait-fit-cli", read_lines("gait-fit-cli.jsonl.gz"), now);
    }
}
