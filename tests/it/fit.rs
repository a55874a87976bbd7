//! `/fit` through every front end of the root crate: the real trace of docs/fit.md (JSON and CSV,
//! the router and the command line, the same answer), traces made from the model itself (the
//! identifiable inputs recovered to 1e-6, and within a stated tolerance under noise), every
//! refusal of a bad trace with its field, sample index and time, and with a walking speed the
//! subject's periodic gait at the measured stride (`periodic_gait`), the same as `/gait`'s.

use std::io::Write;
use std::process::{Command, Stdio};

use axum::body::Body;
use axum::http::{Request, StatusCode, header};
use double_support::api::fit::{BODY_LIMIT, FitRequest, FitResponse, TraceColumns};
use double_support::api::{Endpoint, PreparedFit};
use double_support::http::config::ServiceConfig;
use double_support::http::router::{AppState, router};
use double_support_solver::Deadline;
use double_support_solver::fit::sampled::{FitInputs, Subject, sampled};
use http_body_util::BodyExt;
use serde_json::{Value, json};
use tower::ServiceExt;

const BIN: &str = env!("CARGO_BIN_EXE_double-support");
const CSV: &str = include_str!("../data/example_vertical_grf.csv");

fn real_columns() -> (Vec<f64>, Vec<f64>) {
    CSV.lines()
        .map(|l| {
            let (t, f) = l.split_once(',').unwrap();
            (t.parse::<f64>().unwrap(), f.parse::<f64>().unwrap())
        })
        .unzip()
}

fn real_body() -> Value {
    let (t, vertical) = real_columns();
    json!({"trace": {"t": t, "vertical": vertical}, "hip_height": 0.92, "foot_separation": 0.6})
}

async fn post(request: Request<Body>) -> (StatusCode, Value, String) {
    // A debug build fits the real trace in seconds, more on a loaded machine: no deadline here
    // (the deadline's own tests are in http.rs).
    let config = ServiceConfig {
        deadline: std::time::Duration::from_secs(600),
        ..ServiceConfig::default()
    };
    let app = router(AppState::new(config));
    let response = app.oneshot(request).await.expect("infallible");
    let status = response.status();
    let content_type = response
        .headers()
        .get(header::CONTENT_TYPE)
        .map(|v| v.to_str().unwrap().to_string())
        .unwrap_or_default();
    let bytes = response.into_body().collect().await.unwrap().to_bytes();
    let value = if content_type.contains("json") {
        serde_json::from_slice(&bytes).unwrap()
    } else {
        Value::String(String::from_utf8(bytes.to_vec()).unwrap())
    };
    (status, value, content_type)
}

fn json_request(body: &Value) -> Request<Body> {
    Request::post("/fit")
        .header(header::CONTENT_TYPE, "application/json")
        .body(Body::from(serde_json::to_vec(body).unwrap()))
        .unwrap()
}

fn csv_request(query: &str, csv: &str) -> Request<Body> {
    Request::post(format!("/fit{query}"))
        .header(header::CONTENT_TYPE, "text/csv")
        .body(Body::from(csv.to_string()))
        .unwrap()
}

fn cli(args: &[&str], stdin: &[u8]) -> (bool, Value) {
    let mut child = Command::new(BIN)
        .arg("fit")
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let _ = child.stdin.take().unwrap().write_all(stdin);
    let out = child.wait_with_output().unwrap();
    let bytes = if out.status.success() {
        out.stdout
    } else {
        out.stderr
    };
    (
        out.status.success(),
        serde_json::from_slice(&bytes)
            .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&bytes))),
    )
}

/// The figures docs/fit.md gives for the real trace at the default 50 N threshold.
fn check_real(a: &Value) {
    let close = |v: &Value, want: f64, tol: f64| {
        let v = v.as_f64().unwrap();
        assert!((v - want).abs() <= tol, "{v} vs {want}");
    };
    assert_eq!(a["detection"]["threshold"], 50.0);
    assert_eq!(a["detection"]["threshold_origin"], "default");
    assert_eq!(a["trace"]["samples"], 5559);
    assert_eq!(a["trace"]["single_foot"], true);
    assert!(
        a["trace"]["note"]
            .as_str()
            .unwrap()
            .contains("half a stride later")
    );
    assert_eq!(a["events"][0]["heel_strikes"].as_array().unwrap().len(), 46);
    assert_eq!(a["events"][0]["toe_offs"].as_array().unwrap().len(), 47);
    assert_eq!(a["stances"], 46);
    assert_eq!(a["stride"]["count"], 45);
    assert_eq!(a["dsp"]["count"], 45);
    assert_eq!(a["dsps"].as_array().unwrap().len(), 45);
    close(&a["stance"]["mean"], 0.7510, 5e-5);
    close(&a["stride"]["mean"], 1.2007, 5e-5);
    close(&a["swing"]["mean"], 0.4503, 5e-5);
    close(&a["dsp"]["mean"], 0.1501, 5e-5);
    close(&a["body_weight"]["value"], 959.6, 0.05);
    assert_eq!(a["body_weight"]["origin"], "trace");
    // The straight line: R² 0.972 on average (lowest 0.916), max deviation 0.085 BW.
    let line = &a["linearity"]["vertical"];
    close(&line["r_squared"]["mean"], 0.972, 5e-4);
    close(&line["r_squared"]["min"], 0.916, 5e-4);
    close(&line["max_deviation"]["mean"], 0.085, 5e-4);
    // The line's RMS is several times the swing's noise: not linear within noise.
    assert_eq!(a["linearity"]["verdict"], "not_linear_within_noise");
    assert!(
        line["rms"]["mean"].as_f64().unwrap() > 4.0 * a["linearity"]["noise"].as_f64().unwrap()
    );
    let fit = &a["fit"];
    assert_eq!(fit["fitted_dsps"], 45);
    assert_eq!(
        fit["fitted"],
        json!(["theta_rear_start", "front_force_end"])
    );
    assert_eq!(fit["held"], json!(["speed_start"]));
    assert_eq!(fit["tied"], json!(["theta_front_end = -theta_rear_start"]));
    // The model's DSP within 2 % of the measured one, every DSP.
    assert!(fit["duration_error_max"].as_f64().unwrap() < 0.02);
    let sv: Vec<f64> = fit["singular_values"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!(sv[2] < 0.01 * sv[0] && sv[3] < 1e-4 * sv[0], "{sv:?}");
    close(&fit["theta_rear_start"]["mean"], -0.236, 1e-3);
    // No walking speed, no periodic gait (nor its units).
    assert!(a.get("periodic_gait").is_none(), "{}", a["periodic_gait"]);
    assert_no_periodic_gait_units(a);
}

#[tokio::test]
async fn the_real_trace_as_json_and_as_csv_gives_the_documented_figures_and_the_same_answer() {
    let (status, from_json, _) = post(json_request(&real_body())).await;
    assert_eq!(status, StatusCode::OK, "{from_json}");
    check_real(&from_json);
    let (status, from_csv, _) =
        post(csv_request("?hip_height=0.92&foot_separation=0.6", CSV)).await;
    assert_eq!(status, StatusCode::OK, "{from_csv}");
    assert_eq!(from_json, from_csv);
    // With a header, the same; the per-DSP table as CSV.
    let with_header = format!("t,vertical\n{CSV}");
    let (_, headed, _) = post(csv_request(
        "?hip_height=0.92&foot_separation=0.6",
        &with_header,
    ))
    .await;
    assert_eq!(headed, from_json);
    let request = Request::post("/fit")
        .header(header::CONTENT_TYPE, "application/json")
        .header(header::ACCEPT, "text/csv")
        .body(Body::from(serde_json::to_vec(&real_body()).unwrap()))
        .unwrap();
    let (status, table, content_type) = post(request).await;
    assert_eq!(status, StatusCode::OK);
    assert!(content_type.starts_with("text/csv"));
    let table = table.as_str().unwrap();
    assert_eq!(table.lines().count(), 1 + 45);
    assert!(table.starts_with("dsp,rising_foot,start,duration,samples,r_squared"));
}

#[test]
fn the_command_line_reads_the_real_csv_and_the_json_body_alike() {
    let (ok, from_csv) = cli(
        &[
            "--input",
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/tests/data/example_vertical_grf.csv"
            ),
            "--hip-height",
            "0.92",
            "--foot-separation",
            "0.6",
        ],
        b"",
    );
    assert!(ok, "{from_csv}");
    check_real(&from_csv);
    let (ok, from_json) = cli(&[], &serde_json::to_vec(&real_body()).unwrap());
    assert!(ok);
    assert_eq!(from_csv, from_json);
    // The service's answer, byte for byte in value.
    let answer = PreparedFit::prepare(&serde_json::to_vec(&real_body()).unwrap())
        .unwrap()
        .run(Deadline::default())
        .unwrap();
    assert_eq!(serde_json::to_value(answer).unwrap(), from_json);
}

/// A two-feet trace made from the model: each foot's force is the model's `F_F cos θ_F` over the
/// DSP from its heel strike, then level, then a straight fall through the threshold at its toe-off;
/// the samples around each event are placed so that the detector's interpolated crossing is the
/// event itself (a 10 N threshold). `noise` adds a deterministic ±`noise` N to every sample.
fn model_trace(subject: &Subject, inputs: &FitInputs, noise: f64) -> (TraceColumns, f64) {
    let threshold = 10.0;
    let model = sampled(subject, inputs, &[], 0.15).unwrap();
    let d = model.duration;
    let force = |taus: &[f64]| sampled(subject, inputs, taus, d).unwrap().vertical;
    let stride = 1.1;
    let stance = stride / 2.0 + d;
    let f_d = force(&[d])[0];
    let tau1 = 0.004;
    let f1 = force(&[tau1])[0];
    assert!(f1 > 1.5 * threshold, "{f1}");
    let u = tau1 * f1 / (f1 - threshold);
    let sigma = (f_d - threshold) / d;
    let after_off = 0.5 * threshold / sigma;
    let strikes = |first: f64| (0..5).map(move |k| first + k as f64 * stride);
    let left: Vec<f64> = strikes(0.3).collect();
    let right: Vec<f64> = strikes(0.3 + stride / 2.0).collect();
    let end = 0.3 + 4.0 * stride + 0.05;
    let mut special = Vec::new();
    let mut forbidden = Vec::new();
    for &hs in left.iter().chain(&right).chain([&(0.3 - stride / 2.0)]) {
        special.extend([hs + tau1 - u, hs + tau1]);
        forbidden.push((hs + tau1 - u - 1e-4, hs + tau1 + 1e-4));
        let off = hs + stance;
        special.push(off + after_off);
        forbidden.push((off - 1e-4, off + after_off + 1e-4));
    }
    let mut t: Vec<f64> = (0..)
        .map(|i| i as f64 * 0.01)
        .take_while(|&s| s <= end)
        .filter(|s| !forbidden.iter().any(|(a, b)| s > a && s < b))
        .chain(special.into_iter().filter(|&s| (0.0..=end).contains(&s)))
        .collect();
    t.sort_by(f64::total_cmp);
    let foot = |strikes: &[f64]| -> Vec<f64> {
        let mut f = vec![0.0; t.len()];
        for &hs in strikes.iter().chain([&(strikes[0] - stride)]) {
            let idx: Vec<usize> = (0..t.len())
                .filter(|&i| t[i] >= hs && t[i] <= hs + stance + after_off + 0.01)
                .collect();
            let rising: Vec<f64> = idx
                .iter()
                .map(|&i| t[i] - hs)
                .filter(|&tau| tau <= d)
                .collect();
            let modelled = if rising.is_empty() {
                Vec::new()
            } else {
                force(&rising)
            };
            for &i in &idx {
                let tau = t[i] - hs;
                f[i] = if tau <= d {
                    modelled[rising.iter().position(|&r| r == tau).unwrap()]
                } else if tau < stance - d {
                    f_d
                } else {
                    (threshold + sigma * (stance - tau)).max(0.0)
                };
            }
        }
        f
    };
    let mut vertical_left = foot(&left);
    let mut vertical_right = foot(&right);
    if noise > 0.0 {
        let mut state: u64 = 0x2545_f491_4f6c_dd1d;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for v in vertical_left.iter_mut().chain(vertical_right.iter_mut()) {
            if *v > 0.0 {
                *v += noise * next();
            }
        }
    }
    (
        TraceColumns {
            t,
            vertical_left: Some(vertical_left),
            vertical_right: Some(vertical_right),
            ..TraceColumns::default()
        },
        d,
    )
}

fn synthetic_request(trace: TraceColumns, subject: &Subject, speed: f64) -> FitRequest {
    FitRequest {
        trace,
        threshold: Some(10.0),
        mass: Some(subject.mass),
        hip_height: Some(subject.hip_height),
        speed_mean: Some(speed),
        foot_separation: Some(subject.foot_separation),
        ..FitRequest::default()
    }
}

const SUBJECT: Subject = Subject {
    mass: 70.0,
    hip_height: 0.95,
    foot_separation: 0.7,
    gravity: 9.81,
};

const INPUTS: FitInputs = FitInputs {
    theta_rear_start: -0.27,
    speed_start: 1.1,
    theta_front_end: 0.27,
    front_force_end: 760.0,
};

fn fit_of(request: FitRequest) -> FitResponse {
    PreparedFit::from_request(request)
        .unwrap()
        .run(Deadline::default())
        .unwrap()
}

#[test]
fn a_trace_made_from_the_model_gives_back_its_identifiable_inputs_to_1e_6() {
    let (trace, d) = model_trace(&SUBJECT, &INPUTS, 0.0);
    let a = fit_of(synthetic_request(trace, &SUBJECT, INPUTS.speed_start));
    assert!(!a.trace.single_foot);
    assert_eq!(a.events.len(), 2);
    assert_eq!(a.dsps.len(), 8, "{:?}", a.dsp);
    assert!((a.stride.mean - 1.1).abs() < 1e-9, "{}", a.stride.mean);
    for dsp in &a.dsps {
        assert!((dsp.duration - d).abs() < 1e-9, "{} vs {d}", dsp.duration);
        let f = dsp.fit.as_ref().unwrap();
        assert!((f.inputs.theta_rear_start - INPUTS.theta_rear_start).abs() < 1e-6);
        assert!((f.inputs.front_force_end - INPUTS.front_force_end).abs() < 1e-6 * 760.0);
        assert!(f.vertical_rms < 1e-8);
        assert!((f.duration - d).abs() < 1e-9);
    }
    assert_eq!(
        a.body_weight.origin,
        double_support::api::fit::Origin::Given
    );
}

#[test]
fn noise_of_a_hundredth_of_a_body_weight_moves_the_fitted_inputs_by_less_than_their_tolerance() {
    // ±6.9 N uniform noise (0.01 body weights, sd 0.0058): each DSP's θ_Ri within 0.005 rad and
    // F_iSSP within 2 %, and the model's duration within 1 % of the measured one.
    let (trace, _) = model_trace(&SUBJECT, &INPUTS, 0.01 * 70.0 * 9.81);
    let a = fit_of(synthetic_request(trace, &SUBJECT, INPUTS.speed_start));
    assert_eq!(a.dsps.len(), 8);
    for dsp in &a.dsps {
        let f = dsp.fit.as_ref().unwrap();
        assert!(
            (f.inputs.theta_rear_start - INPUTS.theta_rear_start).abs() < 0.005,
            "{}",
            f.inputs.theta_rear_start
        );
        assert!(
            (f.inputs.front_force_end / INPUTS.front_force_end - 1.0).abs() < 0.02,
            "{}",
            f.inputs.front_force_end
        );
        assert!(((f.duration - dsp.duration) / dsp.duration).abs() < 0.01);
        assert!(f.vertical_rms > 0.001 && f.vertical_rms < 0.01);
    }
}

/// A clean one-foot trace to spoil: the first 400 samples (4 s, three stances) of the real one.
fn short_real() -> (Vec<f64>, Vec<f64>) {
    let (t, f) = real_columns();
    (t[..400].to_vec(), f[..400].to_vec())
}

/// Every refusal: the body, the field, and words the message must hold.
fn refusals() -> Vec<(&'static str, Value, &'static str, Vec<String>)> {
    let (t, f) = short_real();
    let body = |t: &[f64], f: &[Value]| json!({"trace": {"t": t, "vertical": f}});
    let values = |f: &[f64]| f.iter().map(|v| json!(v)).collect::<Vec<_>>();
    let mut out = Vec::new();
    out.push((
        "too short",
        body(&t[..10], &values(&f[..10])),
        "trace.t",
        vec!["has 10 samples".to_string(), "16 to 4000000".into()],
    ));
    let mut unsorted = t.clone();
    unsorted.swap(100, 101);
    out.push((
        "unsorted",
        body(&unsorted, &values(&f)),
        "trace.t",
        vec![
            "sample 101".into(),
            format!("t = {} s", t[100]),
            "not after sample 100".into(),
        ],
    ));
    let mut gap_t = t.clone();
    for s in gap_t.iter_mut().skip(200) {
        *s += 0.02;
    }
    out.push((
        "gap",
        body(&gap_t, &values(&f)),
        "trace.t",
        vec!["gap before sample 200".into(), "1.5 × the median".into()],
    ));
    let mut nan = values(&f);
    nan[150] = Value::Null;
    out.push((
        "NaN",
        body(&t, &nan),
        "trace.vertical",
        vec![
            "sample 150".into(),
            format!("t = {} s", t[150]),
            "not a finite number".into(),
        ],
    ));
    let mut negative = f.clone();
    negative[60] = -80.0;
    out.push((
        "negative",
        body(&t, &values(&negative)),
        "trace.vertical",
        vec![
            "sample 60".into(),
            "-80 N".into(),
            "noise floor of -50 N".into(),
        ],
    ));
    out.push((
        "fewer than two stances",
        body(&t[..150], &values(&f[..150])),
        "trace.vertical",
        vec!["1 complete stance(s)".into(), "at least two".into()],
    ));
    let coarse: Vec<usize> = (0..t.len()).step_by(3).collect();
    out.push((
        "sample rate too low",
        body(
            &coarse.iter().map(|&i| t[i]).collect::<Vec<_>>(),
            &coarse.iter().map(|&i| json!(f[i])).collect::<Vec<_>>(),
        ),
        "trace.t",
        vec!["median step is 0.0300 s".into(), "at most 0.02 s".into()],
    ));
    out.push((
        "unequal columns",
        body(&t, &values(&f[..399])),
        "trace.vertical",
        vec![
            "has 399 samples but trace.t has 400".into(),
            "sample 399".into(),
        ],
    ));
    out
}

fn check_refusal(name: &str, problem: &Value, field: &str, words: &[String]) {
    assert_eq!(
        problem["type"], "urn:double-support:problem:invalid-input",
        "{name}: {problem}"
    );
    let error = &problem["errors"][0];
    assert_eq!(error["field"], field, "{name}: {problem}");
    let message = error["message"].as_str().unwrap();
    for w in words {
        assert!(
            message.contains(w.as_str()),
            "{name}: {message:?} lacks {w:?}"
        );
    }
}

#[tokio::test]
async fn every_bad_trace_is_a_422_naming_the_column_the_sample_and_its_time() {
    for (name, body, field, words) in refusals() {
        let (status, problem, _) = post(json_request(&body)).await;
        assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{name}");
        check_refusal(name, &problem, field, &words);
        // The same refusal from the command line and from the wire crate alike.
        let (ok, from_cli) = cli(&[], &serde_json::to_vec(&body).unwrap());
        assert!(!ok, "{name}");
        assert_eq!(from_cli, problem, "{name}");
        let direct = PreparedFit::prepare(&serde_json::to_vec(&body).unwrap())
            .and_then(|p| p.run(Deadline::default()))
            .unwrap_err();
        assert_eq!(serde_json::to_value(direct.problem()).unwrap(), problem);
    }
}

#[tokio::test]
async fn a_csv_upload_is_refused_as_json_is_and_its_own_faults_are_named() {
    // A NaN cell (empty) and a word.
    let (t, f) = short_real();
    let mut csv = String::from("t,vertical\n");
    for (i, (t, f)) in t.iter().zip(&f).enumerate() {
        if i == 150 {
            csv.push_str(&format!("{t},\n"));
        } else {
            csv.push_str(&format!("{t},{f}\n"));
        }
    }
    let (status, problem, _) = post(csv_request("", &csv)).await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY);
    check_refusal(
        "csv NaN",
        &problem,
        "trace.vertical",
        &["sample 150".into()],
    );
    let (_, problem, _) = post(csv_request("", "t,vertical\n0,1\n0.01,abc\n")).await;
    check_refusal(
        "csv word",
        &problem,
        "trace.vertical",
        &["line 3".into(), "\"abc\" is not a number".into()],
    );
    let (_, problem, _) = post(csv_request("", "t,force\n0,1\n")).await;
    check_refusal(
        "csv header",
        &problem,
        "body",
        &["unknown column \"force\"".into()],
    );
    let (_, problem, _) = post(csv_request("?threshold=5000", CSV)).await;
    check_refusal("threshold", &problem, "threshold", &["<= 500 N".into()]);
    let (_, problem, _) = post(csv_request("?speed=1", CSV)).await;
    check_refusal(
        "query",
        &problem,
        "query",
        &["unknown setting \"speed\"".into()],
    );
    // The command line reads the same CSV.
    let (ok, from_cli) = cli(&[], csv.as_bytes());
    assert!(!ok);
    check_refusal(
        "cli csv NaN",
        &from_cli,
        "trace.vertical",
        &["sample 150".into()],
    );
}

#[tokio::test]
async fn the_fit_has_its_own_body_limit_far_above_the_services() {
    const { assert!(BODY_LIMIT >= 110_000_000) };
    // Announced larger than the limit: 413 before a byte is read.
    let request = Request::post("/fit")
        .header(header::CONTENT_TYPE, "application/json")
        .header(header::CONTENT_LENGTH, (BODY_LIMIT + 1).to_string())
        .body(Body::empty())
        .unwrap();
    let (status, problem, _) = post(request).await;
    assert_eq!(status, StatusCode::PAYLOAD_TOO_LARGE, "{problem}");
    assert!(
        problem["detail"]
            .as_str()
            .unwrap()
            .contains(&BODY_LIMIT.to_string())
    );
    // A body over the 1 MiB limit of the other routes is read: the real trace with 2 MB of
    // JSON whitespace after it.
    let mut bytes = serde_json::to_vec(&real_body()).unwrap();
    bytes.extend(std::iter::repeat_n(b' ', 2 << 20));
    let (status, answer, _) = post(
        Request::post("/fit")
            .header(header::CONTENT_TYPE, "application/json")
            .body(Body::from(bytes))
            .unwrap(),
    )
    .await;
    assert_eq!(status, StatusCode::OK, "{answer}");
    assert_eq!(answer["stances"], 46);
    // A JSON body with a query string is refused: its settings belong in the body.
    let (_, problem, _) = post(
        Request::post("/fit?threshold=50")
            .header(header::CONTENT_TYPE, "application/json")
            .body(Body::from("{}"))
            .unwrap(),
    )
    .await;
    assert_eq!(problem["errors"][0]["field"], "query");
}

#[tokio::test]
async fn a_mass_in_grams_and_a_speed_in_km_per_hour_are_warned_about_in_a_fit() {
    // The real trace's subject, given in grams and km/h: the fit still runs (the mass scales
    // the model's forces), and the answer names both slips at their settings.
    let (status, a, _) = post(csv_request(
        "?hip_height=0.92&foot_separation=0.6&mass=70000&speed_mean=4.5",
        CSV,
    ))
    .await;
    assert_eq!(status, StatusCode::OK, "{a}");
    let warnings = a["warnings"].as_array().unwrap();
    let codes: Vec<&str> = warnings
        .iter()
        .map(|w| w["code"].as_str().unwrap())
        .collect();
    assert_eq!(
        codes,
        ["mass_looks_like_grams", "speed_looks_like_km_per_hour"]
    );
    assert_eq!(warnings[0]["field"], "mass");
    assert!(
        warnings[0]["message"]
            .as_str()
            .unwrap()
            .contains("70 kg was probably meant: give 70")
    );
    assert_eq!(warnings[1]["field"], "speed_mean");
    assert!(
        warnings[1]["message"]
            .as_str()
            .unwrap()
            .contains("1.25 m/s was probably meant")
    );
    // The settings in their units: no warning.
    let (_, a, _) = post(json_request(&real_body())).await;
    assert_eq!(a["warnings"], json!([]));
}

fn gait_request(body: &Value) -> Request<Body> {
    Request::post("/gait")
        .header(header::CONTENT_TYPE, "application/json")
        .body(Body::from(serde_json::to_vec(body).unwrap()))
        .unwrap()
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// The periodic gait's inputs as `/gait` lists them (`step_inputs`), by name.
fn step_input(gait: &Value, name: &str) -> Value {
    gait["step_inputs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|i| i["name"] == name)
        .unwrap_or_else(|| panic!("no {name} in {}", gait["step_inputs"]))["value"]
        .clone()
}

/// `/gait`'s subject answer has the numbers of `/fit`'s `periodic_gait`, exactly.
fn check_same_as_gait(periodic: &Value, direct: &Value) {
    assert_eq!(direct["form"], "subject");
    assert_eq!(direct["step"]["summary"], periodic["summary"]);
    for name in [
        "theta_rear_start",
        "speed_start",
        "theta_front_end",
        "front_force_end",
    ] {
        assert_eq!(step_input(direct, name), periodic["inputs"][name], "{name}");
    }
    assert_eq!(
        direct["step"]["constraints"]["feasible"],
        periodic["feasible"]
    );
    assert_eq!(direct["periodic"]["iterations"], periodic["iterations"]);
}

#[tokio::test]
async fn with_a_walking_speed_the_answer_has_the_subjects_periodic_gait_at_the_measured_stride() {
    // The real trace at an assumed 1.0 m/s and 0.92 m hip (its source gives neither), the step
    // length left to the stride: L = V × stride / 2.
    let (t, vertical) = real_columns();
    let body =
        json!({"trace": {"t": t, "vertical": vertical}, "hip_height": 0.92, "speed_mean": 1.0});
    let (status, a, _) = post(json_request(&body)).await;
    assert_eq!(status, StatusCode::OK, "{a}");
    assert_eq!(a["warnings"], json!([]));
    let g = &a["periodic_gait"];
    let (stride, dsp) = (num(&a["stride"]["mean"]), num(&a["dsp"]["mean"]));
    // The subject is the fit's own, with the measured DSP's share of a step: a stride is two
    // steps, each with one DSP, so twice the share of the stride.
    assert_eq!(a["subject"]["foot_separation_origin"], "stride");
    assert!((num(&a["subject"]["foot_separation"]) - stride / 2.0).abs() <= 1e-12);
    let subject = json!({
        "mass": a["subject"]["mass"],
        "hip_height": 0.92,
        "speed_mean": 1.0,
        "foot_separation": a["subject"]["foot_separation"],
        "dsp_fraction": 2.0 * num(&a["dsp_share"]),
        "gravity": 9.81,
    });
    assert_eq!(g["subject"], subject);
    assert!((num(&subject["dsp_fraction"]) - 2.0 * dsp / stride).abs() <= 1e-15);
    // By construction, to the periodic solver's 1e-10: a step of L = V × stride / 2 at V takes
    // half the measured stride (the cadence is 2 / stride per second), and its DSP is the
    // measured share of it, so the measured mean DSP.
    let s = &g["summary"];
    assert!((num(&s["step_duration"]) - stride / 2.0).abs() <= 1e-10);
    assert!((num(&s["cadence"]) / 60.0 - 2.0 / stride).abs() <= 1e-9);
    assert!((num(&s["dsp_fraction"]) - 2.0 * dsp / stride).abs() <= 1e-10);
    assert!((num(&s["dsp_duration"]) - dsp).abs() <= 1e-10);
    assert!((num(&s["step_speed_mean"]) - 1.0).abs() <= 1e-10);
    assert!(num(&s["speed_mismatch"]).abs() <= 1e-10);
    let m = &g["measured"];
    assert_eq!(m["stride_measured"], a["stride"]["mean"]);
    assert_eq!(num(&m["stride_model"]), 2.0 * num(&s["step_duration"]));
    assert!((num(&m["stride_model"]) - stride).abs() <= 2e-10);
    assert_eq!(m["dsp_measured"], a["dsp"]["mean"]);
    assert_eq!(m["dsp_model"], s["dsp_duration"]);
    assert_eq!(m["dsp_fraction_measured"], subject["dsp_fraction"]);
    assert_eq!(m["dsp_fraction_model"], s["dsp_fraction"]);
    // The step's inputs: the start speed is the step's, the front force the constant-height one
    // `m g / cos θ_Ff`; the figures docs/fit.md gives beside the DSP fit's.
    let i = &g["inputs"];
    assert_eq!(i["speed_start"], s["speed_start"]);
    let weight = num(&a["subject"]["mass"]) * 9.81;
    let constant_height = weight / num(&i["theta_front_end"]).cos();
    assert!((num(&i["front_force_end"]) / constant_height - 1.0).abs() <= 1e-12);
    let close = |v: &Value, want: f64, tol: f64| {
        let v = num(v);
        assert!((v - want).abs() <= tol, "{v} vs {want}");
    };
    close(&i["theta_rear_start"], -0.2258, 5e-5);
    close(&i["speed_start"], 1.1063, 5e-5);
    close(&i["theta_front_end"], 0.2285, 5e-5);
    close(&i["front_force_end"], 985.2, 0.05);
    assert_eq!(g["feasible"], true);
    // Beside the fit, which holds V_i at the walking speed: a shallower rear leg and a smaller
    // front force for the periodic gait's faster start.
    assert_eq!(a["fit"]["speed_start_held"], 1.0);
    assert!(num(&i["theta_rear_start"]) > num(&a["fit"]["theta_rear_start"]["mean"]));
    assert!(num(&i["front_force_end"]) < num(&a["fit"]["front_force_end"]["mean"]));
    for (path, unit) in [
        ("periodic_gait.inputs.theta_rear_start", "rad"),
        ("periodic_gait.inputs.front_force_end", "N"),
        ("periodic_gait.summary.cadence", "steps/min"),
        ("periodic_gait.summary.dsp_fraction", "1"),
        ("periodic_gait.measured.stride_model", "s"),
    ] {
        assert_eq!(a["units"][path], unit, "{path}");
    }
    // An independent path: `/gait`'s subject form with the subject built from the fit's figures
    // above gives the same numbers, bit for bit.
    let (status, direct, _) = post(gait_request(&json!({"subject": subject}))).await;
    assert_eq!(status, StatusCode::OK, "{direct}");
    check_same_as_gait(g, &direct);
}

/// The first 7 s of the real trace (five stances): a quick fit.
fn head_csv() -> String {
    CSV.lines().take(700).map(|l| format!("{l}\n")).collect()
}

#[tokio::test]
async fn a_given_step_length_sets_the_gaits_stride_and_a_gait_that_cannot_be_found_is_a_warning() {
    let head = head_csv();
    // With the step length given, the gait's stride is 2 L / V, whatever the trace's; its DSP
    // share is still the measured one.
    let query = "?hip_height=0.92&speed_mean=1.1&foot_separation=0.65";
    let (status, a, _) = post(csv_request(query, &head)).await;
    assert_eq!(status, StatusCode::OK, "{a}");
    let g = &a["periodic_gait"];
    assert_eq!(g["subject"]["foot_separation"], 0.65);
    let s = &g["summary"];
    assert!((num(&s["step_duration"]) - 0.65 / 1.1).abs() <= 1e-10);
    assert!((num(&g["measured"]["stride_model"]) - 2.0 * 0.65 / 1.1).abs() <= 2e-10);
    assert!((num(&s["dsp_fraction"]) - 2.0 * num(&a["dsp_share"])).abs() <= 1e-10);
    assert!(
        (num(&g["measured"]["stride_measured"]) - num(&g["measured"]["stride_model"])).abs() > 0.01
    );
    let (status, direct, _) = post(gait_request(&json!({"subject": g["subject"]}))).await;
    assert_eq!(status, StatusCode::OK, "{direct}");
    check_same_as_gait(g, &direct);
    // The command line prints the same answer.
    let (ok, from_cli) = cli(
        &[
            "--hip-height",
            "0.92",
            "--speed-mean",
            "1.1",
            "--foot-separation",
            "0.65",
        ],
        head.as_bytes(),
    );
    assert!(ok, "{from_cli}");
    assert_eq!(from_cli, a);

    // A slow walk with a long step has no periodic gait: the fit is answered, the gait left out
    // with a warning that gives `/gait`'s own reason for the same subject.
    let query = "?hip_height=0.92&speed_mean=0.1&foot_separation=1.5";
    let (status, a, _) = post(csv_request(query, &head)).await;
    assert_eq!(status, StatusCode::OK, "{a}");
    assert!(a.get("periodic_gait").is_none());
    assert!(a["fit"]["fitted_dsps"].as_u64().unwrap() > 0);
    assert_no_periodic_gait_units(&a);
    let warnings = a["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert_eq!(warnings[0]["code"], "no_periodic_gait_for_trace");
    assert_eq!(warnings[0]["field"], "speed_mean");
    let message = warnings[0]["message"].as_str().unwrap();
    assert!(
        message.starts_with("no periodic gait for this trace at speed_mean 0.1 m/s"),
        "{message}"
    );
    assert!(message.contains("foot_separation: 1.5 m"), "{message}");
    let subject = json!({
        "mass": a["subject"]["mass"],
        "hip_height": 0.92,
        "speed_mean": 0.1,
        "foot_separation": 1.5,
        "dsp_fraction": 2.0 * num(&a["dsp_share"]),
        "gravity": 9.81,
    });
    let (status, refused, _) = post(gait_request(&json!({"subject": subject}))).await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{refused}");
    assert_eq!(refused["errors"][0]["field"], "subject");
    let reason = refused["errors"][0]["message"].as_str().unwrap();
    assert!(message.contains(reason), "{message} lacks {reason}");
    // The per-DSP CSV has no place for the gait; its warning heads the table.
    let request = Request::post(format!("/fit{query}"))
        .header(header::CONTENT_TYPE, "text/csv")
        .header(header::ACCEPT, "text/csv")
        .body(Body::from(head.clone()))
        .unwrap();
    let (status, table, _) = post(request).await;
    assert_eq!(status, StatusCode::OK);
    let lines: Vec<&str> = table.as_str().unwrap().lines().collect();
    assert!(
        lines[0].starts_with("# warning no_periodic_gait_for_trace (speed_mean): no periodic gait"),
        "{}",
        lines[0]
    );
    assert!(lines[1].starts_with("dsp,rising_foot,"));
    assert_eq!(lines.len(), 2 + a["dsps"].as_array().unwrap().len());
}

#[tokio::test]
async fn rawdata_at_its_belt_speed_has_a_periodic_gait_beside_the_fit_with_fore_aft_force() {
    // tests/data/rawdata.txt (docs/fit.md): 67.2 kg, the trochanter's 0.9185 m, the belt's
    // 0.936 m/s; one foot's plate with its fore-aft force (columns 1, 14 and 15).
    let (mut t, mut fore_aft, mut vertical) = (Vec::new(), Vec::new(), Vec::new());
    for line in include_str!("../data/rawdata.txt").lines() {
        if line.starts_with('%') || line.trim().is_empty() {
            continue;
        }
        let row: Vec<f64> = line
            .split_whitespace()
            .map(|v| v.parse().unwrap())
            .collect();
        t.push(row[0]);
        fore_aft.push(row[13]);
        vertical.push(row[14]);
    }
    let body = json!({
        "trace": {"t": t, "vertical": vertical, "fore_aft": fore_aft},
        "mass": 67.2, "hip_height": 0.9185, "speed_mean": 0.936,
    });
    let (status, a, _) = post(json_request(&body)).await;
    assert_eq!(status, StatusCode::OK, "{a}");
    assert_eq!(a["dsps"].as_array().unwrap().len(), 2);
    assert_eq!(
        a["fit"]["fitted"],
        json!(["theta_rear_start", "theta_front_end", "front_force_end"])
    );
    let g = &a["periodic_gait"];
    let (stride, dsp) = (num(&a["stride"]["mean"]), num(&a["dsp"]["mean"]));
    let s = &g["summary"];
    assert!((num(&g["subject"]["foot_separation"]) - 0.936 * stride / 2.0).abs() <= 1e-12);
    assert!((num(&s["cadence"]) / 60.0 - 2.0 / stride).abs() <= 1e-9);
    assert!((num(&s["dsp_duration"]) - dsp).abs() <= 1e-10);
    assert!((num(&s["dsp_fraction"]) - 2.0 * num(&a["dsp_share"])).abs() <= 1e-10);
    let close = |v: &Value, want: f64, tol: f64| {
        let v = num(v);
        assert!((v - want).abs() <= tol, "{v} vs {want}");
    };
    // The figures docs/fit.md sets beside the fit's and the markers'.
    close(&s["dsp_fraction"], 0.2510, 5e-5);
    close(&g["inputs"]["theta_rear_start"], -0.2113, 5e-5);
    close(&g["inputs"]["speed_start"], 1.0348, 5e-5);
    close(&g["inputs"]["theta_front_end"], 0.2136, 5e-5);
    close(&g["inputs"]["front_force_end"], 674.56, 0.005);
    close(&a["fit"]["theta_rear_start"]["mean"], -0.3314, 5e-5);
    close(&a["fit"]["theta_front_end"]["mean"], 0.0883, 5e-5);
    close(&a["fit"]["front_force_end"]["mean"], 666.47, 0.005);
    let (status, direct, _) = post(gait_request(&json!({"subject": g["subject"]}))).await;
    assert_eq!(status, StatusCode::OK, "{direct}");
    check_same_as_gait(g, &direct);
}

/// An answer without `periodic_gait` names none of its units either.
fn assert_no_periodic_gait_units(a: &Value) {
    assert!(
        a["units"]
            .as_object()
            .unwrap()
            .keys()
            .all(|k| !k.starts_with("periodic_gait"))
    );
}
