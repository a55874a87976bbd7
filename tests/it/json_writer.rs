//! The hand-written JSON of the answers (`api::json`, `SolveResponse::to_json`) against
//! serde_json's of the same value, byte for byte: the paper's case and many random valid
//! requests (sample counts, ε curves, periodic solves, warnings, bodies without a DSP skipped),
//! and the pipeline's bytes (which go through the writer) against serde_json's.

use axum::body::Body;
use axum::http::{Request, header};
use http_body_util::BodyExt;
use serde_json::json;
use tower::ServiceExt;

use double_support::api::solve::SolveResponse;
use double_support::api::{Endpoint, PreparedSolve};
use double_support::http::config::ServiceConfig;
use double_support::http::router::{AppState, router};
use double_support_solver::Deadline;

fn answered(body: &[u8]) -> Option<SolveResponse> {
    PreparedSolve::prepare(body)
        .ok()?
        .run(Deadline::default())
        .ok()
}

fn same_bytes(response: &SolveResponse, what: &str) {
    let ours = response.to_json();
    let serde = serde_json::to_vec(response).unwrap();
    if ours != serde {
        let at = ours.iter().zip(&serde).take_while(|(a, b)| a == b).count();
        panic!(
            "{what}: the writer differs from serde_json at byte {at}: {:?} vs {:?}",
            String::from_utf8_lossy(&ours[at.saturating_sub(40)..(at + 40).min(ours.len())]),
            String::from_utf8_lossy(&serde[at.saturating_sub(40)..(at + 40).min(serde.len())]),
        );
    }
}

#[test]
fn the_paper_case_is_serde_jsons_byte_for_byte() {
    let response = answered(b"{}").expect("the paper's case has a DSP");
    same_bytes(&response, "{}");
    let with_curve = answered(br#"{"epsilon_curve": 60, "samples": 2}"#).unwrap();
    same_bytes(&with_curve, "epsilon curve");
    let periodic = answered(br#"{"periodic": {"solve_for": "front_force_end"}}"#).unwrap();
    same_bytes(&periodic, "periodic");
}

/// A deterministic generator (xorshift64*), so that a failure names a reproducible request.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn within(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.next()
    }
}

#[test]
fn random_valid_requests_are_serde_jsons_byte_for_byte() {
    let mut rng = Rng(0x0dd5_eed5_2026_1213);
    let mut compared = 0;
    for i in 0..400 {
        let mut params = json!({
            "mass": rng.within(40.0, 110.0),
            "foot_separation": rng.within(0.6, 1.3),
            "hip_height": rng.within(0.7, 1.2),
            "friction_coefficient": rng.within(0.2, 1.2),
        });
        if rng.next() < 0.5 {
            params["speed_start"] = json!(rng.within(0.6, 2.5));
        }
        if rng.next() < 0.3 {
            params["front_force_end"] = json!(rng.within(300.0, 1500.0));
        }
        if rng.next() < 0.1 {
            // The paper's 720.4126 N with another body: a warning.
            params["front_force_end"] = json!(720.4126);
        }
        let mut body = json!({"params": params});
        if rng.next() < 0.7 {
            body["samples"] = json!(2 + (rng.next() * 600.0) as usize);
        }
        if rng.next() < 0.2 {
            body["epsilon_curve"] = json!(2 + (rng.next() * 80.0) as usize);
        }
        if rng.next() < 0.05 {
            body["periodic"] = json!({"solve_for": "front_force_end"});
        }
        let text = body.to_string();
        if let Some(response) = answered(text.as_bytes()) {
            same_bytes(&response, &format!("request {i}: {text}"));
            compared += 1;
        }
    }
    assert!(
        compared > 200,
        "only {compared} of the random requests had a DSP"
    );
}

#[tokio::test]
async fn the_pipeline_answers_the_writers_bytes() {
    let app = router(AppState::new(ServiceConfig::default()));
    let body = r#"{"params": {"mass": 85}, "samples": 33}"#;
    let request = Request::post("/solve")
        .header(header::CONTENT_TYPE, "application/json")
        .body(Body::from(body))
        .unwrap();
    let response = app.oneshot(request).await.unwrap();
    let bytes = response.into_body().collect().await.unwrap().to_bytes();
    let expected = serde_json::to_vec(&answered(body.as_bytes()).unwrap()).unwrap();
    assert_eq!(bytes.as_ref(), expected.as_slice());
}
