//! The spec, the validator and the tables agree. For every ranged request field — the `params`
//! and `numerics` of the solver's table, the counts, totals and phase-plane settings of
//! `api::limits` — the bounds the OpenAPI document states are the ones the validator enforces:
//! a value at a closed bound is accepted, the next float past it refused with a message that
//! names the field and its range; an open bound is itself refused. The defaults and units of the
//! spec are the tables', and the spec's description of every quantity in a response names the
//! unit its `units` object gives.

use double_support::api::limits::{
    Count, FALL_ANGLE, HORIZON, PortraitSetting, THETA_DOT_GRID, THETA_GRID, Total,
};
use double_support::api::units;
use double_support::api::{
    ApiError, Endpoint, PreparedGait, PreparedOptimize, PreparedSensitivity,
};
use double_support::http::openapi::spec_json;
use double_support_solver::Deadline;
use double_support_solver::params::{Bound, Parameter, Setting};
use serde_json::{Value, json};

use crate::common::{prepare_phase_plane, prepare_solve, prepare_sweep};

fn spec() -> Value {
    serde_json::from_str(spec_json()).expect("the spec is JSON")
}

fn property<'a>(spec: &'a Value, schema: &str, field: &str) -> &'a Value {
    let p = &spec["components"]["schemas"][schema]["properties"][field];
    assert!(!p.is_null(), "{schema}.{field} is not in the spec");
    p
}

/// The spec's bounds of a property as a range (its unit from `x-unit`).
fn spec_range(property: &Value) -> (Bound, Bound) {
    let number = |key: &str| property.get(key).and_then(Value::as_f64);
    let low = match (number("minimum"), number("exclusiveMinimum")) {
        (Some(v), None) => Bound::Closed(v),
        (None, Some(v)) => Bound::Open(v),
        other => panic!("no single lower bound in {property}: {other:?}"),
    };
    let high = match (number("maximum"), number("exclusiveMaximum")) {
        (Some(v), None) => Bound::Closed(v),
        (None, Some(v)) => Bound::Open(v),
        other => panic!("no single upper bound in {property}: {other:?}"),
    };
    (low, high)
}

/// The fields named by a rejection.
fn rejected(result: Result<impl std::fmt::Debug, ApiError>) -> Vec<(String, String)> {
    match result {
        Err(ApiError::Invalid(errors)) => {
            errors.into_iter().map(|e| (e.field, e.message)).collect()
        }
        other => panic!("expected invalid input, got {other:?}"),
    }
}

/// The next float away from zero past `v` in direction `up`.
fn past(v: f64, up: bool) -> f64 {
    let bits = v.to_bits();
    match (v == 0.0, up, v > 0.0) {
        (true, true, _) => f64::from_bits(1),
        (true, false, _) => -f64::from_bits(1),
        (false, true, true) | (false, false, false) => f64::from_bits(bits + 1),
        (false, true, false) | (false, false, true) => f64::from_bits(bits - 1),
    }
}

/// Checks a real-valued field: `body(v)` is a request setting it to `v`, `prepare` the
/// endpoint's validation, `field` the name a problem gives; `(low, high)` the spec's bounds.
fn check_real<T: std::fmt::Debug>(
    what: &str,
    (low, high): (Bound, Bound),
    field: &str,
    body: impl Fn(f64) -> Value,
    prepare: impl Fn(&[u8]) -> Result<T, ApiError>,
    message: &str,
) {
    let send = |v: f64| prepare(&serde_json::to_vec(&body(v)).unwrap());
    for (bound, up) in [(low, false), (high, true)] {
        let (inside, outside) = match bound {
            Bound::Closed(v) => (v, past(v, up)),
            Bound::Open(v) => (past(v, !up), v),
        };
        assert!(
            send(inside).is_ok(),
            "{what}: {inside} is inside the spec's bounds and refused: {:?}",
            send(inside).err()
        );
        let problems = rejected(send(outside));
        assert!(
            problems
                .iter()
                .any(|(f, m)| f == field && m.contains(message)),
            "{what}: {outside} is outside the spec's bounds; expected {field}: {message}, got {problems:?}"
        );
    }
}

#[test]
fn every_params_field_has_the_tables_range_default_and_unit_in_the_spec_and_the_validator() {
    let spec = spec();
    for p in Parameter::ALL {
        let range = p.range();
        let described = property(&spec, "Params", p.name());
        let union = match p {
            Parameter::FrontForceEnd => Some("FrontForceEnd"),
            Parameter::MinNormalForce => Some("Force"),
            _ => None,
        };
        let bounded = match union {
            // Newtons, body weights or `"constant_height"`: the bounds are on the number side
            // of the union, the multiple's on `BodyWeights` (checked below).
            Some(schema) => spec["components"]["schemas"][schema]["oneOf"]
                .as_array()
                .unwrap()
                .iter()
                .find(|s| s["type"] == "number")
                .expect("a number side")
                .clone(),
            None => described.clone(),
        };
        let bounds = spec_range(&bounded);
        assert_eq!(bounds, (range.low, range.high), "{}", p.name());
        assert_eq!(
            described["x-default"].as_f64(),
            p.paper_value(),
            "{}",
            p.name()
        );
        let unit = if range.unit.is_empty() {
            "1"
        } else {
            range.unit
        };
        assert_eq!(described["x-unit"], unit, "{}", p.name());
        let text = described["description"].as_str().unwrap();
        assert!(text.contains(&range.describe()), "{}: {text}", p.name());
        // The validator: the paper's case with this one field at and past its bounds.
        let field = format!("params.{}", p.name());
        check_real(
            p.name(),
            bounds,
            &field,
            |v| {
                let mut params = json!({ p.name(): v });
                if p == Parameter::SpeedStart {
                    // The alternative to the angular rate: give it alone.
                    params = json!({ "speed_start": v });
                }
                json!({ "params": params })
            },
            prepare_solve,
            &range.describe(),
        );
    }
}

#[test]
fn a_force_in_body_weights_has_the_tables_range_in_the_spec_and_the_validator() {
    let spec = spec();
    let described = property(&spec, "BodyWeights", "body_weights");
    for p in [Parameter::FrontForceEnd, Parameter::MinNormalForce] {
        let range = p.body_weights_range().unwrap();
        let bounds = spec_range(described);
        assert_eq!(bounds, (range.low, range.high), "{}", p.name());
        assert_eq!(described["x-unit"], "1");
        let text = described["description"].as_str().unwrap();
        assert!(text.contains(&range.describe()), "{text}");
        let field = format!("params.{}.body_weights", p.name());
        check_real(
            p.name(),
            bounds,
            &field,
            |v| json!({ "params": { p.name(): { "body_weights": v } } }),
            prepare_solve,
            &range.describe(),
        );
    }
}

#[test]
fn every_numerics_field_has_the_tables_range_and_default_in_the_spec_and_the_validator() {
    let spec = spec();
    for s in Setting::ALL {
        let range = s.range();
        let described = property(&spec, "Numerics", s.name());
        let bounds = spec_range(described);
        assert_eq!(bounds, (range.low, range.high), "{}", s.name());
        assert_eq!(described["x-default"].as_f64(), Some(s.default_value()));
        assert!(
            described["description"]
                .as_str()
                .unwrap()
                .contains(&range.describe())
        );
        // `duration_min < duration_max` is checked too: move the other end out of the way.
        let body = |v: f64| match s {
            Setting::DurationMin => json!({"numerics": {"duration_min": v, "duration_max": 60.0}}),
            Setting::DurationMax => json!({"numerics": {"duration_min": 1e-6, "duration_max": v}}),
            _ => json!({"numerics": { s.name(): v }}),
        };
        let field = format!("numerics.{}", s.name());
        check_real(
            s.name(),
            bounds,
            &field,
            body,
            prepare_solve,
            &range.describe(),
        );
    }
}

/// A request field that is a count: its schema and property, the request setting it, the
/// validation, the field a problem names.
struct CountField {
    schema: &'static str,
    property: &'static str,
    count: Count,
    body: fn(usize) -> Value,
    endpoint: &'static str,
    field: &'static str,
}

fn prepare(endpoint: &str, body: &Value) -> Result<(), ApiError> {
    let bytes = serde_json::to_vec(body).unwrap();
    match endpoint {
        "/solve" => prepare_solve(&bytes).map(drop),
        "/sweep" => prepare_sweep(&bytes).map(drop),
        "/sensitivity" => PreparedSensitivity::prepare(&bytes).map(drop),
        "/optimize" => PreparedOptimize::prepare(&bytes).map(drop),
        "/gait" => PreparedGait::prepare(&bytes).map(drop),
        _ => prepare_phase_plane(&bytes).map(drop),
    }
}

#[test]
fn every_count_limit_in_the_spec_is_the_validators_and_the_tables() {
    let spec = spec();
    let fields = [
        CountField {
            schema: "SolveRequest",
            property: "samples",
            count: Count::SolveSamples,
            body: |v| json!({"samples": v}),
            endpoint: "/solve",
            field: "samples",
        },
        CountField {
            schema: "SolveRequest",
            property: "epsilon_curve",
            count: Count::EpsilonCurve,
            body: |v| json!({"epsilon_curve": v}),
            endpoint: "/solve",
            field: "epsilon_curve",
        },
        CountField {
            schema: "Numerics",
            property: "scan_points",
            count: Count::ScanPoints,
            body: |v| json!({"numerics": {"scan_points": v}}),
            endpoint: "/solve",
            field: "numerics.scan_points",
        },
        CountField {
            schema: "SweepAxis",
            property: "steps",
            count: Count::SweepSteps,
            body: |v| json!({"vary": [{"parameter": "mass", "start": 60, "stop": 80, "steps": v}]}),
            endpoint: "/sweep",
            field: "vary[0].steps",
        },
        CountField {
            schema: "SweepRequest",
            property: "samples",
            count: Count::SweepSamples,
            body: |v| json!({"vary": [{"parameter": "mass", "values": [60]}], "samples": v}),
            endpoint: "/sweep",
            field: "samples",
        },
        CountField {
            schema: "ThetaGrid",
            property: "steps",
            count: Count::GridSteps,
            body: |v| {
                json!({"theta": {"min": -0.4, "max": -0.2, "steps": v},
                       "theta_dot": {"min": -1.0, "max": -0.5, "steps": 1}})
            },
            endpoint: "/phase-plane",
            field: "theta.steps",
        },
        CountField {
            schema: "ThetaDotGrid",
            property: "steps",
            count: Count::GridSteps,
            body: |v| {
                json!({"theta": {"min": -0.4, "max": -0.2, "steps": 1},
                       "theta_dot": {"min": -1.0, "max": -0.5, "steps": v}})
            },
            endpoint: "/phase-plane",
            field: "theta_dot.steps",
        },
        CountField {
            schema: "PhasePlaneRequest",
            property: "samples",
            count: Count::PortraitSamples,
            body: |v| json!({"samples": v}),
            endpoint: "/phase-plane",
            field: "samples",
        },
        CountField {
            schema: "PhasePlaneRequest",
            property: "field_steps",
            count: Count::FieldSteps,
            body: |v| json!({"field_steps": v}),
            endpoint: "/phase-plane",
            field: "field_steps",
        },
        CountField {
            schema: "SensitivityRequest",
            property: "samples",
            count: Count::SobolSamples,
            body: |v| {
                json!({"method": "sobol", "samples": v,
                       "ranges": [{"parameter": "mass", "low": 60, "high": 80}]})
            },
            endpoint: "/sensitivity",
            field: "samples",
        },
        CountField {
            schema: "SensitivityRequest",
            property: "resamples",
            count: Count::Resamples,
            body: |v| {
                json!({"method": "sobol", "resamples": v,
                       "ranges": [{"parameter": "mass", "low": 60, "high": 80}]})
            },
            endpoint: "/sensitivity",
            field: "resamples",
        },
        CountField {
            schema: "OptimizeRequest",
            property: "starts",
            count: Count::OptimizeStarts,
            body: |v| {
                json!({"objective": "duration", "starts": v,
                       "inputs": [{"parameter": "mass", "low": 60, "high": 80}]})
            },
            endpoint: "/optimize",
            field: "starts",
        },
        CountField {
            schema: "OptimizeRequest",
            property: "max_evaluations",
            count: Count::OptimizeEvaluations,
            body: |v| {
                json!({"objective": "duration", "starts": 1, "max_evaluations": v,
                       "inputs": [{"parameter": "mass", "low": 60, "high": 80}]})
            },
            endpoint: "/optimize",
            field: "max_evaluations",
        },
        CountField {
            schema: "OptimizeRequest",
            property: "samples",
            count: Count::OptimizeSamples,
            body: |v| {
                json!({"objective": "duration", "samples": v,
                       "inputs": [{"parameter": "mass", "low": 60, "high": 80}]})
            },
            endpoint: "/optimize",
            field: "samples",
        },
        CountField {
            schema: "GaitRequest",
            property: "samples_per_phase",
            count: Count::GaitSamples,
            body: |v| json!({"samples_per_phase": v}),
            endpoint: "/gait",
            field: "samples_per_phase",
        },
    ];
    // Every count of the table is some field here.
    for count in Count::ALL {
        assert!(
            fields.iter().any(|f| f.count == count),
            "{count:?} untested"
        );
    }
    for f in &fields {
        let what = format!("{}.{}", f.schema, f.property);
        let p = property(&spec, f.schema, f.property);
        let (lo, hi) = f.count.range();
        assert_eq!(p["minimum"].as_u64(), Some(lo as u64), "{what}");
        assert_eq!(p["maximum"].as_u64(), Some(hi as u64), "{what}");
        assert_eq!(
            p["x-default"].as_u64(),
            f.count.default_value().map(|d| d as u64),
            "{what}"
        );
        let message = format!("must be >= {lo} and <= {hi}");
        assert!(
            p["description"].as_str().unwrap().contains(&message),
            "{what}"
        );
        for ok in [lo, hi] {
            let answer = prepare(f.endpoint, &(f.body)(ok));
            assert!(answer.is_ok(), "{what} = {ok}: {answer:?}");
        }
        let mut outside = vec![hi + 1];
        if lo > 0 {
            outside.push(lo - 1);
        }
        for bad in outside {
            let problems = rejected(prepare(f.endpoint, &(f.body)(bad)));
            assert!(
                problems
                    .iter()
                    .any(|(field, m)| field == f.field && m.contains(&message)),
                "{what} = {bad}: {problems:?}"
            );
        }
    }
}

/// A real-valued phase-plane field: schema, property, setting, the request setting it, the field
/// a problem names.
type PortraitField = (
    &'static str,
    &'static str,
    PortraitSetting,
    fn(f64) -> Value,
    &'static str,
);

#[test]
fn every_phase_plane_limit_in_the_spec_is_the_validators_and_the_tables() {
    let spec = spec();
    let fields: [PortraitField; 7] = [
        (
            "PhasePlaneRequest",
            "horizon",
            PortraitSetting::Horizon,
            |v| json!({"horizon": v}),
            "horizon",
        ),
        (
            "PhasePlaneRequest",
            "fall_angle",
            PortraitSetting::FallAngle,
            // The start grid must stay inside ±fall_angle.
            |v| json!({"fall_angle": v, "theta": {"min": 0.0, "max": 0.0, "steps": 1}}),
            "fall_angle",
        ),
        (
            "PhasePlaneRequest",
            "field_time",
            PortraitSetting::FieldTime,
            // At most the horizon: the longest one.
            |v| json!({"field_time": v, "horizon": 30.0}),
            "field_time",
        ),
        (
            "ThetaGrid",
            "min",
            PortraitSetting::Theta,
            // Inside ±fall_angle: the widest one.
            |v| {
                json!({"theta": {"min": v, "max": 0.0, "steps": 2},
                       "fall_angle": f64::from_bits(std::f64::consts::FRAC_PI_2.to_bits() - 1)})
            },
            "theta.min",
        ),
        (
            "ThetaGrid",
            "max",
            PortraitSetting::Theta,
            |v| {
                json!({"theta": {"min": 0.0, "max": v, "steps": 2},
                       "fall_angle": f64::from_bits(std::f64::consts::FRAC_PI_2.to_bits() - 1)})
            },
            "theta.max",
        ),
        (
            "ThetaDotGrid",
            "min",
            PortraitSetting::ThetaDot,
            |v| json!({"theta_dot": {"min": v, "max": 0.0, "steps": 2}}),
            "theta_dot.min",
        ),
        (
            "ThetaDotGrid",
            "max",
            PortraitSetting::ThetaDot,
            |v| json!({"theta_dot": {"min": 0.0, "max": v, "steps": 2}}),
            "theta_dot.max",
        ),
    ];
    for setting in PortraitSetting::ALL {
        assert!(
            fields.iter().any(|f| f.2 == setting),
            "{setting:?} untested"
        );
    }
    for (schema, name, setting, body, field) in fields {
        let what = format!("{schema}.{name}");
        let p = property(&spec, schema, name);
        let range = setting.range();
        let bounds = spec_range(p);
        assert_eq!(bounds, (range.low, range.high), "{what}");
        assert_eq!(p["x-default"].as_f64(), setting.default_value(), "{what}");
        assert_eq!(p["x-unit"], range.unit, "{what}");
        if setting == PortraitSetting::Theta {
            // The spec's bound is the widest fall angle's, which is open: the angle at it is
            // refused, and so is the widest fall angle itself as a start angle.
            let (low, high) = bounds;
            for (bound, v) in [(low, -FALL_ANGLE), (high, FALL_ANGLE)] {
                let Bound::Open(edge) = bound else {
                    panic!("{what}: the fall angle's bound is open")
                };
                let problems = rejected(prepare_phase_plane(
                    &serde_json::to_vec(&body(edge)).unwrap(),
                ));
                assert!(
                    problems.iter().any(|(f, _)| f == field),
                    "{what}: {problems:?}"
                );
                // With the default fall angle, the start angle at it is refused too, and the
                // message gives the range the fall angle makes.
                let request = json!({"theta": {"min": v.min(0.0), "max": v.max(0.0), "steps": 2}});
                let problems =
                    rejected(prepare_phase_plane(&serde_json::to_vec(&request).unwrap()));
                let narrowed = setting.range_given(FALL_ANGLE, HORIZON).describe();
                assert!(
                    problems.iter().any(|(_, m)| m.contains(&narrowed)),
                    "{what}: {problems:?}"
                );
            }
            continue;
        }
        let message = setting.range_given(FALL_ANGLE, 30.0).describe();
        check_real(&what, bounds, field, body, prepare_phase_plane, &message);
    }
    // The drift this table ended: |θ̇| = 50 is allowed, as the spec says.
    let at_fifty = json!({"theta_dot": {"min": -50.0, "max": 50.0, "steps": 2}});
    assert!(prepare_phase_plane(&serde_json::to_vec(&at_fifty).unwrap()).is_ok());
    // A field time past the horizon, inside the spec's static bound, is refused naming it.
    let problems = rejected(prepare_phase_plane(
        br#"{"field_time": 2.5, "horizon": 2.0}"#,
    ));
    assert!(
        problems
            .iter()
            .any(|(f, m)| f == "field_time" && m.contains("<= 2 s")),
        "{problems:?}"
    );
}

#[test]
fn the_grid_defaults_in_the_spec_are_the_tables() {
    let spec = spec();
    for (name, grid) in [("theta", THETA_GRID), ("theta_dot", THETA_DOT_GRID)] {
        let p = property(&spec, "PhasePlaneRequest", name);
        assert_eq!(
            p["x-default"],
            json!({"min": grid.min, "max": grid.max, "steps": grid.steps}),
            "{name}"
        );
    }
}

#[test]
fn every_total_limit_is_stated_in_the_spec_and_enforced_at_it() {
    let spec = spec();
    for (schema, name, total) in [
        ("SweepRequest", "vary", Total::SweepPoints),
        ("SweepRequest", "samples", Total::SweepTrajectorySamples),
        ("ThetaGrid", "steps", Total::Trajectories),
        ("ThetaDotGrid", "steps", Total::Trajectories),
        ("SensitivityRequest", "samples", Total::SobolEvaluations),
        ("GaitVary", "values", Total::GaitSweepPoints),
    ] {
        let text = property(&spec, schema, name)["description"]
            .as_str()
            .unwrap();
        assert!(
            text.contains(&format!("At most {} ", total.limit())),
            "{schema}.{name}: {text}"
        );
    }
    // Sweep points: 100 × 100 is the limit, 100 × 101 one past it.
    let grid = |n: usize| {
        json!({"vary": [{"parameter": "mass", "start": 60, "stop": 80, "steps": 100},
                        {"parameter": "gravity", "start": 9, "stop": 11, "steps": n}]})
    };
    assert_eq!(Total::SweepPoints.limit(), 100 * 100);
    assert!(prepare("/sweep", &grid(100)).is_ok());
    let problems = rejected(prepare("/sweep", &grid(101)));
    assert!(problems.iter().any(|(f, _)| f == "vary"), "{problems:?}");
    // Trajectory samples: 10000 points of 200 samples is the limit, of 201 past it.
    let with = |samples: usize| {
        json!({"vary": [{"parameter": "mass", "start": 60, "stop": 80, "steps": 100},
                        {"parameter": "gravity", "start": 9, "stop": 11, "steps": 100}],
               "include_trajectories": true, "samples": samples})
    };
    assert_eq!(Total::SweepTrajectorySamples.limit(), 100 * 100 * 200);
    assert!(prepare("/sweep", &with(200)).is_ok());
    let problems = rejected(prepare("/sweep", &with(201)));
    assert!(problems.iter().any(|(f, _)| f == "samples"), "{problems:?}");
    // Portrait trajectories: 32 × 32 is the limit, 32 × 33 past it.
    let portrait = |n: usize| {
        json!({"theta": {"min": -0.4, "max": -0.2, "steps": 32},
               "theta_dot": {"min": -1.0, "max": -0.5, "steps": n}})
    };
    assert_eq!(Total::Trajectories.limit(), 32 * 32);
    assert!(prepare("/phase-plane", &portrait(32)).is_ok());
    let problems = rejected(prepare("/phase-plane", &portrait(33)));
    assert!(
        problems.iter().any(|(f, _)| f == "theta_dot.steps"),
        "{problems:?}"
    );
    // Sobol solves: 60,000 samples of 3 inputs are 300,000 solves, the limit; 60,001 past it.
    let sobol = |samples: usize| {
        json!({"method": "sobol", "samples": samples, "ranges": [
            {"parameter": "mass", "low": 60, "high": 80},
            {"parameter": "gravity", "low": 9, "high": 11},
            {"parameter": "hip_height", "low": 0.9, "high": 1.1}]})
    };
    assert_eq!(Total::SobolEvaluations.limit(), 60_000 * 5);
    assert!(prepare("/sensitivity", &sobol(60_000)).is_ok());
    let problems = rejected(prepare("/sensitivity", &sobol(60_001)));
    assert!(problems.iter().any(|(f, _)| f == "samples"), "{problems:?}");
    // Gaits of one sweep: 200 values is the limit, 201 past it.
    let gaits = |n: usize| {
        json!({"vary": {"curve": "speed_at_step_length",
                        "values": (0..n).map(|k| 1.0 + k as f64 * 1e-3).collect::<Vec<_>>()}})
    };
    assert_eq!(Total::GaitSweepPoints.limit(), 200);
    assert!(prepare("/gait", &gaits(200)).is_ok());
    let problems = rejected(prepare("/gait", &gaits(201)));
    assert!(
        problems.iter().any(|(f, _)| f == "vary.values"),
        "{problems:?}"
    );
}

#[test]
fn a_fits_settings_have_the_validators_ranges_in_the_body_and_the_query() {
    use double_support::api::PreparedFit;
    let spec = spec();
    let query = spec["paths"]["/fit"]["post"]["parameters"]
        .as_array()
        .expect("/fit's query parameters")
        .clone();
    // A trace whose shape is valid (what it holds is judged when the fit runs).
    let t: Vec<f64> = (0..200).map(|k| k as f64 * 1e-3).collect();
    let vertical: Vec<f64> = t.iter().map(|_| 700.0).collect();
    for (name, message) in [
        ("mass", "kg"),
        ("hip_height", " m"),
        ("foot_separation", " m"),
        ("speed_mean", "m/s"),
        ("threshold", " N"),
    ] {
        let body_bounds = spec_range(property(&spec, "FitRequest", name));
        let in_query = query
            .iter()
            .find(|p| p["name"] == name)
            .unwrap_or_else(|| panic!("{name} is not in /fit's query"));
        assert_eq!(
            spec_range(&in_query["schema"]),
            body_bounds,
            "{name}: the query's bounds are the body's"
        );
        let body = |v: f64| json!({"trace": {"t": t, "vertical": vertical}, name: v});
        check_real(
            &format!("/fit {name}"),
            body_bounds,
            name,
            body,
            PreparedFit::prepare,
            message,
        );
    }
}

#[test]
fn a_gait_subjects_quantities_have_bounds_in_the_spec_the_validator_enforces() {
    let spec = spec();
    let subject = |name: &str, v: f64| {
        let mut s = json!({"mass": 70, "hip_height": 0.9, "speed_mean": 1.3,
                           "foot_separation": 0.7});
        s[name] = json!(v);
        json!({"subject": s})
    };
    for name in [
        "mass",
        "hip_height",
        "foot_separation",
        "gravity",
        "friction_coefficient",
        "speed_mean",
    ] {
        let (low, high) = spec_range(property(&spec, "SubjectSpec", name));
        for (bound, up) in [(low, false), (high, true)] {
            let outside = match bound {
                Bound::Closed(v) => past(v, up),
                Bound::Open(v) => v,
            };
            let bytes = serde_json::to_vec(&subject(name, outside)).unwrap();
            // A subject's quantities are judged when the gait is solved.
            let result = PreparedGait::prepare(&bytes)
                .and_then(|g| g.run(Deadline::after(std::time::Duration::from_secs(60))));
            let problems = rejected(result.map(drop));
            let field = format!("subject.{name}");
            assert!(
                problems.iter().any(|(f, _)| *f == field),
                "{field} = {outside} is outside the spec's bounds: {problems:?}"
            );
        }
    }
}

#[test]
fn a_gait_sweeps_values_are_positive_in_the_spec_and_the_validator() {
    let spec = spec();
    let items = &property(&spec, "GaitVary", "values")["items"];
    assert_eq!(items["exclusiveMinimum"], json!(0), "{items}");
    let sweep = |v: f64| json!({"vary": {"curve": "speed_at_step_length", "values": [1.2, v]}});
    assert!(prepare("/gait", &sweep(1.3)).is_ok());
    for v in [0.0, -2.0e-16, -1.5] {
        let problems = rejected(prepare("/gait", &sweep(v)));
        assert!(
            problems
                .iter()
                .any(|(f, m)| f == "vary.values[1]" && m.contains("positive")),
            "{v}: {problems:?}"
        );
    }
}

/// The schema of the property at a dotted path below `schema`, following references, arrays
/// and `oneOf`s with `null`.
fn schema_at<'a>(spec: &'a Value, schema: &str, path: &str) -> &'a Value {
    let schemas = &spec["components"]["schemas"];
    let resolve = |mut s: &'a Value| -> &'a Value {
        loop {
            if let Some(r) = s.get("$ref").and_then(Value::as_str) {
                s = &schemas[r.trim_start_matches("#/components/schemas/")];
            } else if let Some(items) = s.get("oneOf").and_then(Value::as_array) {
                s = items.iter().find(|i| i["type"] != "null").unwrap();
            } else if s["type"] == "array" {
                s = &s["items"];
            } else {
                return s;
            }
        }
    };
    let mut current = resolve(&schemas[schema]);
    let mut property = current;
    for part in path.split('.') {
        property = &current["properties"][part];
        if property.is_null() {
            // A record of like members (a step's three hand-overs, each a `HandOver`): a unit's
            // path names the member's figure once for all of them.
            let members: Vec<&Value> = current["properties"]
                .as_object()
                .map(|m| m.values().map(resolve).collect())
                .unwrap_or_default();
            if let Some(first) = members.first()
                && members.iter().all(|m| m == first)
            {
                property = &first["properties"][part];
            }
        }
        assert!(!property.is_null(), "{schema}: no {path}");
        current = resolve(property);
    }
    property
}

#[test]
fn the_spec_describes_every_quantity_of_a_response_in_the_unit_of_its_units_object() {
    let spec = spec();
    let solve = serde_json::to_value(
        crate::common::run_solve(
            &prepare_solve(
                br#"{"periodic": {"solve_for": "theta_front_end"}, "epsilon_curve": 3,
                     "params": {"speed_start": 1.3, "front_force_end": "constant_height"},
                     "samples": 3}"#,
            )
            .unwrap(),
            double_support_solver::Deadline::default(),
        )
        .unwrap(),
    )
    .unwrap();
    let sweep = serde_json::to_value(
        crate::common::run_sweep(
            &prepare_sweep(
                br#"{"vary": [{"parameter": "friction_coefficient", "values": [1]}],
                     "include_trajectories": true, "samples": 2}"#,
            )
            .unwrap(),
            double_support_solver::Deadline::default(),
        )
        .unwrap(),
    )
    .unwrap();
    let portrait = serde_json::to_value(
        crate::common::run_phase_plane(
            &prepare_phase_plane(
                br#"{"theta": {"min": -0.3, "max": -0.3, "steps": 1},
                     "theta_dot": {"min": -1, "max": -1, "steps": 1}, "samples": 2,
                     "field_steps": 1}"#,
            )
            .unwrap(),
            double_support_solver::Deadline::default(),
        )
        .unwrap(),
    )
    .unwrap();
    // `/gait` in each of its forms (each answer's `units` names what that form holds), and
    // `/fit` on the first 7 s of the real trace (five stances, every DSP fitted).
    let gait = |body: &str| {
        let prepared = PreparedGait::prepare(body.as_bytes()).unwrap();
        let answer = prepared
            .run(double_support_solver::Deadline::default())
            .unwrap();
        serde_json::to_value(answer).unwrap()
    };
    let step = gait(r#"{"samples_per_phase": 2}"#);
    let periodic = gait(
        r#"{"params": {"gravity": 9.81, "hip_height": 0.9, "foot_separation": 0.8,
             "speed_start": 1.2}, "periodic": {"solve_for": "theta_rear_start"},
             "samples_per_phase": 2}"#,
    );
    let subject = gait(
        r#"{"subject": {"mass": 70, "hip_height": 0.9, "speed_mean": 1.3,
             "foot_separation": 0.7}, "samples_per_phase": 2}"#,
    );
    let gait_sweep = gait(
        r#"{"params": {"gravity": 9.81, "hip_height": 0.9}, "vary": {"curve":
             "step_length_at_cadence", "cadence": 110, "values": [0.6, 0.7]},
             "samples_per_phase": 2}"#,
    );
    let trace = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/example_vertical_grf.csv"
    ))
    .unwrap();
    let head: String = trace.lines().take(700).map(|l| format!("{l}\n")).collect();
    let settings = double_support::api::fit::FitSettings {
        hip_height: Some(0.92),
        foot_separation: Some(0.6),
        ..Default::default()
    };
    let fit = serde_json::to_value(
        double_support::api::PreparedFit::from_csv(head.as_bytes(), settings)
            .unwrap()
            .run(double_support_solver::Deadline::default())
            .unwrap(),
    )
    .unwrap();
    assert!(fit["dsps"][0]["fit"].is_object(), "the first DSP is fitted");
    // With a walking speed: the periodic gait at the measured stride, and its units.
    let with_speed = double_support::api::fit::FitSettings {
        hip_height: Some(0.92),
        speed_mean: Some(1.1),
        ..Default::default()
    };
    let fit_gait = serde_json::to_value(
        double_support::api::PreparedFit::from_csv(head.as_bytes(), with_speed)
            .unwrap()
            .run(double_support_solver::Deadline::default())
            .unwrap(),
    )
    .unwrap();
    assert!(fit_gait["periodic_gait"].is_object(), "{fit_gait}");
    let mut misnamed = Vec::new();
    for (schema, response) in [
        ("SolveResponse", &solve),
        ("SweepResponse", &sweep),
        ("PhasePlaneResponse", &portrait),
        ("GaitResponse", &step),
        ("GaitResponse", &periodic),
        ("GaitResponse", &subject),
        ("GaitResponse", &gait_sweep),
        ("FitResponse", &fit),
        ("FitResponse", &fit_gait),
    ] {
        let units = response["units"].as_object().expect("a units object");
        assert!(!units.is_empty());
        for (path, unit) in units {
            let unit = unit.as_str().unwrap();
            // `periodic.value` is in the unit of the input solved for (checked below), and
            // `points.values.mass` is a map entry in the unit of its parameter.
            if path == "periodic.value" {
                continue;
            }
            if let Some(name) = path.strip_prefix("points.values.") {
                let p = Parameter::parse(name).unwrap();
                assert_eq!(unit, units::of_parameter(p), "{path}");
                continue;
            }
            let property = schema_at(&spec, schema, path);
            // A value that may be `null` (`/fit`'s) has its description beside its reference.
            let text = property["description"]
                .as_str()
                .or_else(|| {
                    property["oneOf"]
                        .as_array()?
                        .iter()
                        .find_map(|item| item["description"].as_str())
                })
                .unwrap_or_else(|| panic!("{schema}.{path} has no description"));
            let named = if unit == "1" {
                text.contains("dimensionless")
            } else {
                [".", ";", " ", ",", ")", ":"]
                    .iter()
                    .any(|end| text.contains(&format!(", {unit}{end}")))
                    || text.ends_with(&format!(", {unit}"))
            };
            if !named {
                misnamed.push(format!(
                    "{schema}.{path} is in {unit}; its description: {text}"
                ));
            }
        }
    }
    assert!(misnamed.is_empty(), "{misnamed:#?}");
    // The periodic value carries the unit of the input solved for.
    assert_eq!(solve["units"]["periodic.value"], "rad");
    assert_eq!(sweep["units"]["points.values.friction_coefficient"], "1");
}

#[test]
fn no_description_in_the_spec_speaks_of_the_code() {
    fn walk(value: &Value, path: &str) {
        match value {
            Value::Object(map) => {
                for (k, v) in map {
                    if k == "description" {
                        let text = v.as_str().unwrap_or("");
                        assert!(!text.contains("::"), "{path}: {text}");
                    }
                    walk(v, &format!("{path}.{k}"));
                }
            }
            Value::Array(items) => items.iter().for_each(|v| walk(v, path)),
            _ => {}
        }
    }
    walk(&spec(), "");
}
