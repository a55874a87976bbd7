//! Measured force-plate traces against the model (docs/fit.md): a validated trace
//! ([`trace`]), its gait events and double supports ([`events`]), the straight-line test of each
//! double support's rising force ([`ramp`]), and the least-squares fit of the model's inputs to a
//! measured double support ([`model_fit`], by the small Levenberg–Marquardt of [`lm`] on the
//! forward sensitivities of [`sampled`]).
//!
//! Everything here takes plain columns (`Vec<f64>` of times and forces) and returns plain values:
//! reading a CSV or JSON body into those columns is the wire layer's work.

pub mod analysis;
pub mod events;
pub mod lm;
pub mod model_fit;
pub mod ramp;
pub mod sampled;
pub mod trace;

#[cfg(test)]
mod real_trace_tests;

pub use analysis::{
    AnalyseError, Analysis, DspAnalysis, Spread, SubjectSpec, analyse, default_choice,
};
pub use events::{Detection, DetectionError, Dsp, Gait, Stance};
pub use model_fit::{FitChoice, FitError, FitInputs, FitReport, Subject, fit_dsp};
pub use ramp::{LineTest, line_test};
pub use trace::{Column, Columns, Trace, TraceError, TraceInput, TraceRules};
