//! The requests of API.md, from body bytes to response values, shared by the HTTP handlers and
//! the command line so that both answer the same bytes: decode (naming the field of any type
//! error), fill the defaults, validate into solver types, hash the canonical request, run.
//!
//! Preparing is cheap and done before any work is queued; running is the solver's work.

use serde::Serialize;
use serde::de::DeserializeOwned;
use sha2::{Digest, Sha256};

use super::error::ApiError;
use super::types::{DEFAULT_SAMPLES, MetaDto, SolveRequest, SolveResponse};
use crate::solver::{self, Deadline, FieldError, Numerics, Params, SolveOptions, ValidationErrors};

/// A decoded, validated request, ready to run on a blocking thread. The HTTP layer is generic
/// over this: one pipeline (cache by `hash`, deadline, `spawn_blocking(run)`) serves every
/// endpoint.
pub trait Prepared: Send + Sync + 'static {
    /// The response body.
    type Response: Serialize + Send + Sync + 'static;
    /// SHA-256 of the canonical request: the cache key and the ETag.
    fn hash(&self) -> &str;
    /// Sets the moment the solver gives up.
    fn set_deadline(&mut self, deadline: Deadline);
    /// Does the work.
    fn run(&self) -> Result<Self::Response, ApiError>;
}

impl Prepared for PreparedSolve {
    type Response = SolveResponse;
    fn hash(&self) -> &str {
        &self.hash
    }
    fn set_deadline(&mut self, deadline: Deadline) {
        self.numerics.deadline = deadline;
    }
    fn run(&self) -> Result<SolveResponse, ApiError> {
        run_solve(self)
    }
}

/// Limits on the size of one request's work.
pub mod limits {
    /// Most trajectory samples per solve.
    pub const MAX_SAMPLES: usize = 10_001;
    /// Most points of the ε(t_f) curve.
    pub const MAX_EPSILON_CURVE: usize = 1_000;
}

/// Decodes a JSON body into `T`. Malformed JSON is [`ApiError::Malformed`]; a wrong type or an
/// unknown field is [`ApiError::Invalid`] naming the field's path. An empty body is `{}`.
pub fn decode<T: DeserializeOwned>(body: &[u8]) -> Result<T, ApiError> {
    let body = if body.iter().all(u8::is_ascii_whitespace) {
        b"{}".as_slice()
    } else {
        body
    };
    let mut deserializer = serde_json::Deserializer::from_slice(body);
    let value: T = serde_path_to_error::deserialize(&mut deserializer).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        classify(&path, &inner)
    })?;
    deserializer
        .end()
        .map_err(|e| ApiError::Malformed(message_of(&e)))?;
    Ok(value)
}

fn classify(path: &str, e: &serde_json::Error) -> ApiError {
    use serde_json::error::Category;
    match e.classify() {
        Category::Data => ApiError::Invalid(vec![FieldError {
            field: if path == "." {
                "body".into()
            } else {
                path.into()
            },
            message: message_of(e),
        }]),
        Category::Syntax | Category::Eof | Category::Io => ApiError::Malformed(e.to_string()),
    }
}

/// serde_json's message without its " at line L column C" suffix.
fn message_of(e: &serde_json::Error) -> String {
    let text = e.to_string();
    match text.rfind(" at line ") {
        Some(i) => text[..i].to_string(),
        None => text,
    }
}

/// The SHA-256 of a canonical request, hex.
pub fn hash_of(canonical: &impl Serialize) -> String {
    let bytes = serde_json::to_vec(canonical).expect("request types serialize");
    Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The meta block of a response.
pub fn meta(request_hash: String) -> MetaDto {
    MetaDto {
        version: env!("CARGO_PKG_VERSION").to_string(),
        request_hash,
    }
}

/// Validates `params` and `numerics`, collecting every problem of both.
pub fn validate_inputs(
    params: &solver::ParamsInput,
    numerics: &solver::NumericsInput,
    errors: &mut ValidationErrors,
) -> Option<(Params, Numerics)> {
    let p = Params::parse(params).map_err(|e| errors.0.extend(e.0)).ok();
    let n = Numerics::parse(numerics)
        .map_err(|e| errors.0.extend(e.0))
        .ok();
    p.zip(n)
}

/// Checks a count against its range.
pub fn check_count(errors: &mut ValidationErrors, field: &str, value: usize, lo: usize, hi: usize) {
    if !(lo..=hi).contains(&value) {
        errors.push(field, format!("must be >= {lo} and <= {hi}, got {value}"));
    }
}

/// A validated `/solve` request.
#[derive(Debug, Clone, PartialEq)]
pub struct PreparedSolve {
    /// The request with every default filled in.
    pub canonical: SolveRequest,
    /// SHA-256 of `canonical`.
    pub hash: String,
    /// Validated inputs.
    pub params: Params,
    /// Validated settings.
    pub numerics: Numerics,
    /// What to return.
    pub options: SolveOptions,
    /// The input to solve for, for a periodic request.
    pub periodic: Option<solver::periodic::PeriodicParameter>,
}

/// Decodes and validates a `/solve` body.
pub fn prepare_solve(body: &[u8]) -> Result<PreparedSolve, ApiError> {
    let request: SolveRequest = decode(body)?;
    let canonical = request.canonical();
    let mut errors = ValidationErrors::default();
    let inputs = validate_inputs(
        &request.params.resolve(),
        &request.numerics.resolve(),
        &mut errors,
    );
    let samples = request.samples.unwrap_or(DEFAULT_SAMPLES);
    check_count(&mut errors, "samples", samples, 2, limits::MAX_SAMPLES);
    let epsilon_curve = request.epsilon_curve.unwrap_or(0);
    check_count(
        &mut errors,
        "epsilon_curve",
        epsilon_curve,
        0,
        limits::MAX_EPSILON_CURVE,
    );
    let periodic = match &request.periodic {
        None => None,
        Some(p) => match solver::periodic::PeriodicParameter::parse(&p.solve_for) {
            Ok(parameter) => Some(parameter),
            Err(message) => {
                errors.push("periodic.solve_for", message);
                None
            }
        },
    };
    let (params, numerics) = match inputs {
        Some(pair) if errors.0.is_empty() => pair,
        _ => return Err(errors.into()),
    };
    let hash = hash_of(&canonical);
    Ok(PreparedSolve {
        canonical,
        hash,
        params,
        numerics,
        options: SolveOptions {
            samples,
            epsilon_curve,
        },
        periodic,
    })
}

/// Runs a prepared `/solve`.
pub fn run_solve(prepared: &PreparedSolve) -> Result<SolveResponse, ApiError> {
    let meta = meta(prepared.hash.clone());
    match prepared.periodic {
        None => {
            let solution = solver::solve(&prepared.params, &prepared.numerics, prepared.options)?;
            Ok(SolveResponse::new(&solution, meta, None))
        }
        Some(parameter) => {
            let input = prepared.canonical.params.resolve();
            let periodic = solver::periodic::solve_periodic(
                &input,
                parameter,
                &prepared.numerics,
                prepared.options,
            )?;
            Ok(SolveResponse::new(
                &periodic.solution,
                meta,
                Some(super::types::PeriodicDto {
                    parameter: parameter.name().to_string(),
                    value: periodic.value,
                }),
            ))
        }
    }
}
