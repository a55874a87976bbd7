//! The OpenAPI document, generated from the handlers' annotations and the request/response
//! types. `double-support openapi` prints [`spec_json`]; `openapi/openapi.json` is its
//! checked-in copy (a test fails when the two differ).

use std::sync::OnceLock;

use utoipa::OpenApi;

use super::dashboard;
use super::error::{FieldErrorDto, Problem};
use super::handlers::{self, HealthDto};

/// The service's OpenAPI description.
#[derive(OpenApi)]
#[openapi(
    info(
        title = "double-support",
        description = "The double-support phase of walking (a point mass on two telescopic legs, \
                       linear front-force ramp), solved by shooting. All quantities SI: m, s, kg, \
                       N, J, rad. Errors are RFC 9457 problem JSON."
    ),
    paths(
        handlers::solve,
        handlers::sweep,
        handlers::phase_plane,
        handlers::healthz,
        handlers::readyz,
        handlers::metrics,
        handlers::openapi_json,
        dashboard::index
    ),
    components(schemas(Problem, FieldErrorDto, HealthDto)),
    tags(
        (name = "solver", description = "The computations of API.md"),
        (name = "operations", description = "Health, readiness, metrics and this document"),
        (name = "dashboard", description = "The page at / that plots the computations in a browser")
    )
)]
pub struct ApiDoc;

/// The document, pretty JSON with a final newline (the checked-in file's exact bytes).
pub fn spec_json() -> &'static str {
    static SPEC: OnceLock<String> = OnceLock::new();
    SPEC.get_or_init(|| {
        let mut text = ApiDoc::openapi()
            .to_pretty_json()
            .expect("the spec serializes");
        text.push('\n');
        text
    })
}
