//! `/sensitivity` and `/optimize` through the real router (in-process, `oneshot`) and the real
//! binary (`double-support sensitivity|optimize`): the answers, their CSV, the checks and their
//! messages, determinism, and the known optima.

use std::io::Write;
use std::process::{Command, Stdio};

use axum::Router;
use axum::body::Body;
use axum::http::{Request, header};
use double_support::http::config::ServiceConfig;
use double_support::http::router::{AppState, router};
use http_body_util::BodyExt;
use serde_json::{Value, json};
use tower::ServiceExt;

fn app() -> Router {
    router(AppState::new(ServiceConfig::default()))
}

async fn post(app: &Router, path: &str, body: Value, accept: &str) -> (u16, String) {
    let request = Request::post(path)
        .header(header::CONTENT_TYPE, "application/json")
        .header(header::ACCEPT, accept)
        .body(Body::from(body.to_string()))
        .unwrap();
    let response = app.clone().oneshot(request).await.expect("infallible");
    let status = response.status().as_u16();
    let bytes = response.into_body().collect().await.unwrap().to_bytes();
    (status, String::from_utf8(bytes.to_vec()).unwrap())
}

async fn post_json(path: &str, body: Value) -> (u16, Value) {
    let (status, text) = post(&app(), path, body, "application/json").await;
    (status, serde_json::from_str(&text).expect("JSON"))
}

fn fields(problem: &Value) -> Vec<String> {
    problem["errors"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|e| e["field"].as_str().unwrap().to_string())
                .collect()
        })
        .unwrap_or_default()
}

#[tokio::test]
async fn local_sensitivities_of_the_papers_case_cover_every_default_input_and_output() {
    let (status, body) = post_json("/sensitivity", json!({})).await;
    assert_eq!(status, 200, "{body}");
    assert_eq!(body["method"], "local");
    let rows = body["local"]["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 10 * 10);
    let row = rows
        .iter()
        .find(|r| r["input"] == "foot_separation" && r["output"] == "duration")
        .unwrap();
    assert_eq!(row["derivative_unit"], "s/m");
    assert_eq!(row["derivation"], "variational");
    let (d, e) = (
        row["derivative"].as_f64().unwrap(),
        row["error"].as_f64().unwrap(),
    );
    // dt_f/dL from the sweep's own numbers: (0.12409 − 0.11816) s / 0.008 m ≈ 0.74 s/m.
    assert!(d > 0.7 && d < 0.8 && e < 1e-6 * d, "{d} ± {e}");
    let elasticity = row["elasticity"].as_f64().unwrap();
    assert!((elasticity - d * 0.8 / body["local"]["duration"].as_f64().unwrap()).abs() < 1e-12);
    // min_normal_force is 0 at the paper's case: no elasticity is written.
    let threshold = rows
        .iter()
        .find(|r| r["input"] == "min_normal_force" && r["output"] == "unilateral_margin")
        .unwrap();
    assert_eq!(threshold["derivative"], -1.0);
    assert!(threshold.get("elasticity").is_none());
}

#[tokio::test]
async fn sensitivities_as_csv_are_one_row_per_input_and_output() {
    let body = json!({"inputs": ["foot_separation", "mass"], "outputs": ["duration", "speed_end", "work_total_positive"]});
    let (status, text) = post(&app(), "/sensitivity", body, "text/csv").await;
    assert_eq!(status, 200, "{text}");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "input,output,input_value,output_value,derivative,error,derivative_unit,elasticity,elasticity_error,derivation"
    );
    assert_eq!(lines.len(), 1 + 2 * 3);
    assert!(
        lines[1].starts_with("foot_separation,duration,0.8,"),
        "{}",
        lines[1]
    );
    assert!(
        lines[6].starts_with("mass,work_total_positive,70.0,"),
        "{}",
        lines[6]
    );
}

#[tokio::test]
async fn sobol_indices_are_the_same_bytes_for_the_same_request_and_count_failures() {
    let body = json!({
        "method": "sobol",
        "ranges": [
            {"parameter": "foot_separation", "low": 0.6, "high": 0.9},
            {"parameter": "front_force_end", "distribution": "normal", "mean": 720.0, "sd": 20.0}
        ],
        "outputs": ["duration"],
        "samples": 32,
        "seed": 3,
        "resamples": 20
    });
    // Two services, so the second answer is computed again rather than read from a cache.
    let (s1, a) = post(&app(), "/sensitivity", body.clone(), "application/json").await;
    let (s2, b) = post(&app(), "/sensitivity", body, "application/json").await;
    assert_eq!((s1, s2), (200, 200), "{a}");
    assert_eq!(a, b);
    let v: Value = serde_json::from_str(&a).unwrap();
    let sobol = &v["sobol"];
    assert_eq!(sobol["evaluations"], 32 * 4);
    // Below 0.6498 m there is no DSP: a sixth of the range.
    assert!(sobol["failed_evaluations"].as_u64().unwrap() > 0);
    assert_eq!(
        sobol["rows_used"].as_u64().unwrap() + sobol["rows_left_out"].as_u64().unwrap(),
        32
    );
    assert_eq!(sobol["rows"].as_array().unwrap().len(), 2);
    let first = &sobol["rows"][0];
    assert!(first["first_low"].as_f64() <= first["first_high"].as_f64());
}

#[tokio::test]
async fn a_sensitivity_request_with_problems_names_each_field() {
    let (status, p) = post_json(
        "/sensitivity",
        json!({"method": "sobol", "inputs": ["mass"]}),
    )
    .await;
    assert_eq!(status, 422);
    assert_eq!(fields(&p), ["inputs", "ranges"]);
    let (status, p) = post_json(
        "/sensitivity",
        json!({"inputs": ["mass", "nonsense"], "outputs": ["duration", "nothing"], "samples": 64}),
    )
    .await;
    assert_eq!(status, 422);
    assert_eq!(fields(&p), ["outputs[1]", "samples", "inputs[1]"]);
    let (status, p) = post_json(
        "/sensitivity",
        json!({"method": "sobol", "samples": 65536, "ranges": [
            {"parameter": "mass", "low": 60, "high": 80},
            {"parameter": "gravity", "low": 9, "high": 11},
            {"parameter": "hip_height", "low": 0.9, "high": 1.1}]}),
    )
    .await;
    assert_eq!(status, 422);
    assert_eq!(fields(&p), ["samples"]);
    assert!(
        p["errors"][0]["message"]
            .as_str()
            .unwrap()
            .contains("327680 solves"),
        "{p}"
    );
}

#[tokio::test]
async fn the_periodic_constraint_alone_finds_the_periodic_front_force() {
    let (status, o) = post_json(
        "/optimize",
        json!({"objective": "duration",
               "inputs": [{"parameter": "front_force_end", "low": 600, "high": 900}],
               "constraints": [{"kind": "periodic", "tolerance": 1e-8}],
               "starts": 2, "samples": 3}),
    )
    .await;
    assert_eq!(status, 200, "{o}");
    assert_eq!(o["outcome"], "optimal");
    let f = o["optimum"][0]["value"].as_f64().unwrap();
    assert!((f - 747.763).abs() < 1e-3, "{f}");
    assert_eq!(o["constraints"][0]["met"], true);
    assert_eq!(o["units"]["optimum.front_force_end"], "N");
    // The full /solve answer at the optimum, and the path for plots.
    assert_eq!(
        o["solution"]["trajectory"]["t"].as_array().unwrap().len(),
        3
    );
    assert_eq!(o["solution"]["constraints"]["unilateral"]["ok"], false);
    assert_eq!(
        o["path"]["inputs"].as_array().unwrap().len(),
        o["evaluations"].as_u64().unwrap() as usize
    );
}

#[tokio::test]
async fn an_infeasible_problem_says_which_constraint_and_how_close() {
    let (status, o) = post_json(
        "/optimize",
        json!({"objective": "work_total_positive",
               "inputs": [{"parameter": "front_force_end", "low": 600, "high": 900}],
               "constraints": [{"kind": "feasible"},
                               {"kind": "output", "output": "duration", "relation": ">=", "value": 0.2}],
               "starts": 2, "samples": 2}),
    )
    .await;
    assert_eq!(status, 200, "{o}");
    assert_eq!(o["outcome"], "infeasible");
    assert_eq!(o["infeasible"]["constraint"], "duration >= 0.2");
    let margin = o["infeasible"]["margin"].as_f64().unwrap();
    assert!(margin < -0.07 && margin > -0.09, "{margin}");
}

#[tokio::test]
async fn an_optimize_request_with_problems_names_each_field() {
    let (status, p) = post_json(
        "/optimize",
        json!({"objective": "nothing",
               "inputs": [{"parameter": "friction_coefficient", "low": 1, "high": 0.5}],
               "constraints": [{"kind": "output", "output": "duration"}, {"kind": "periodic", "value": 1}],
               "starts": 0}),
    )
    .await;
    assert_eq!(status, 422, "{p}");
    assert_eq!(
        fields(&p),
        [
            "objective",
            "constraints[0].relation",
            "constraints[0].value",
            "constraints[1].value",
            "starts"
        ]
    );
    let (status, p) = post_json("/optimize", json!({})).await;
    assert_eq!(status, 422);
    assert_eq!(fields(&p), ["objective"]);
}

fn run_binary(args: &[&str], stdin: &str) -> (bool, Value) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_double-support"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let text = if out.status.success() {
        out.stdout
    } else {
        out.stderr
    };
    (
        out.status.success(),
        serde_json::from_slice(&text).expect("JSON"),
    )
}

#[test]
fn the_command_line_answers_as_the_endpoints_do() {
    let (ok, s) = run_binary(
        &["sensitivity"],
        r#"{"inputs": ["foot_separation"], "outputs": ["duration"]}"#,
    );
    assert!(ok, "{s}");
    assert_eq!(s["local"]["rows"].as_array().unwrap().len(), 1);
    // The bound optimum: work per metre of hip travel is least at the shortest step allowed.
    let (ok, o) = run_binary(
        &["optimize"],
        r#"{"objective": "work_total_positive_per_metre",
            "inputs": [{"parameter": "foot_separation", "low": 0.7, "high": 1.4}],
            "starts": 2, "samples": 2}"#,
    );
    assert!(ok, "{o}");
    assert_eq!(o["optimum"][0]["at_bound"], true);
    assert!((o["optimum"][0]["value"].as_f64().unwrap() - 0.7).abs() < 1e-9);
    let (ok, p) = run_binary(&["optimize"], "{}");
    assert!(!ok);
    assert_eq!(p["status"], 422);
}
