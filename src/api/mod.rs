//! The service's wire layer: request and response types with their OpenAPI schemas, the error
//! type and its problem-JSON form, and the request pipeline shared by the HTTP handlers and the
//! command line. Only this module knows about JSON and OpenAPI.

pub mod error;
pub mod service;
pub mod types;

pub use error::{ApiError, Problem};
