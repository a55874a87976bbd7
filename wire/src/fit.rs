//! `POST /fit`: a force-plate trace against the model (docs/fit.md). The request holds the trace
//! as JSON columns (`trace: {t, vertical[, fore_aft]}`, or two feet's `vertical_left` and
//! `vertical_right`) or, through [`PreparedFit::from_csv`], as a CSV file (`t,vertical[,fore_aft]`)
//! with the settings beside it; both are read from a reader as they arrive, so that a large trace
//! is never held as text and as numbers at once. The answer: the gait events, the durations with
//! their spreads, the body weight and where it came from, each double support's straight-line
//! test, the model fitted to each, and a summary of both; with a walking speed, the subject's
//! periodic gait at the measured stride and DSP share (`/gait`'s subject form, the solver's
//! `subject_gait`).
//!
//! Every refusal of the solver's trace checks ([`TraceError`], [`DetectionError`]) is worded here,
//! at its field path (`trace.vertical`), with the sample's index and time: the solver names
//! columns and samples, not request fields.

use std::io::{BufRead, Read};

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::gait::{
    GaitForm, STEP_UNITS, StepSummary, SubjectSpec as GaitSubject, error_text, step_summary,
};
use super::units::Units;
use super::warnings::{Warning, WarningCode};
use super::{ApiError, Cost, Endpoint, HASH_PREFIX, Meta};
use double_support_solver::Deadline;
use double_support_solver::fit::analysis::swing_noise;
use double_support_solver::fit::events::{DEFAULT_THRESHOLD, Foot, THRESHOLD_RANGE};
use double_support_solver::fit::model_fit::{INPUT_NAMES, Tie};
use double_support_solver::fit::trace::MAX_SAMPLES;
use double_support_solver::fit::{
    AnalyseError, Analysis, Column, Columns, Detection, DetectionError, FitError, FitReport, Gait,
    LineTest, Spread, SubjectSpec, Trace, TraceError, TraceInput, TraceRules, analyse,
};
use double_support_solver::gait::{GaitError, Stature, StepOptions, subject_gait};
use double_support_solver::limits::Count;
use double_support_solver::params::Parameter;
use double_support_solver::text::{figure, number};
// The wire's field error (a path and words): the trace's refusals are worded here.
use crate::error::FieldError as SolverFieldError;

/// `g` of a fit, m/s²: a measured human walks under the Earth's gravity (the paper's 10 m/s²
/// is a round number).
pub const GRAVITY: f64 = 9.81;

/// The body limit of `/fit`, bytes: 192 MiB, over the 110 MB of JSON an hour of two feet at 1 kHz
/// takes (3.6 million samples, three columns, about ten characters a number).
pub const BODY_LIMIT: usize = 192 << 20;

/// The trace's columns, N and s. Give `vertical` (one foot), or `vertical_left` and
/// `vertical_right` (two feet); each may have its fore-aft force. A `null` sample is a missing
/// one, refused at its index.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct TraceColumns {
    /// Sample times, s, strictly increasing, without gaps (a step over 1.5 × the median is one).
    #[serde(default, deserialize_with = "samples")]
    #[cfg_attr(feature = "openapi", schema(value_type = Vec<Option<f64>>))]
    pub t: Vec<f64>,
    /// One foot's vertical ground force, N.
    #[serde(
        default,
        deserialize_with = "some_samples",
        skip_serializing_if = "Option::is_none"
    )]
    #[cfg_attr(feature = "openapi", schema(value_type = Option<Vec<Option<f64>>>, nullable = false))]
    pub vertical: Option<Vec<f64>>,
    /// One foot's fore-aft ground force, N, positive in the walking direction (the force on the
    /// foot).
    #[serde(
        default,
        deserialize_with = "some_samples",
        skip_serializing_if = "Option::is_none"
    )]
    #[cfg_attr(feature = "openapi", schema(value_type = Option<Vec<Option<f64>>>, nullable = false))]
    pub fore_aft: Option<Vec<f64>>,
    /// The left foot's vertical ground force, N.
    #[serde(
        default,
        deserialize_with = "some_samples",
        skip_serializing_if = "Option::is_none"
    )]
    #[cfg_attr(feature = "openapi", schema(value_type = Option<Vec<Option<f64>>>, nullable = false))]
    pub vertical_left: Option<Vec<f64>>,
    /// The right foot's vertical ground force, N.
    #[serde(
        default,
        deserialize_with = "some_samples",
        skip_serializing_if = "Option::is_none"
    )]
    #[cfg_attr(feature = "openapi", schema(value_type = Option<Vec<Option<f64>>>, nullable = false))]
    pub vertical_right: Option<Vec<f64>>,
    /// The left foot's fore-aft ground force, N, positive forward.
    #[serde(
        default,
        deserialize_with = "some_samples",
        skip_serializing_if = "Option::is_none"
    )]
    #[cfg_attr(feature = "openapi", schema(value_type = Option<Vec<Option<f64>>>, nullable = false))]
    pub fore_aft_left: Option<Vec<f64>>,
    /// The right foot's fore-aft ground force, N, positive forward.
    #[serde(
        default,
        deserialize_with = "some_samples",
        skip_serializing_if = "Option::is_none"
    )]
    #[cfg_attr(feature = "openapi", schema(value_type = Option<Vec<Option<f64>>>, nullable = false))]
    pub fore_aft_right: Option<Vec<f64>>,
}

/// The settings of a fit: everything of a request but its trace (a CSV upload's query string).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct FitSettings {
    /// Whether the trace is one foot's (`vertical`); `false` for two feet's. Read from the
    /// columns when left out; given, it must agree with them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub single_foot: Option<bool>,
    /// The event threshold, N (1 to 500; 50 when left out, the answer says which).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub threshold: Option<f64>,
    /// `m`, kg; left out, the trace's body weight / `g`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// `y0`, m; left out, the paper's (the answer says so): a vertical trace does not give it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hip_height: Option<f64>,
    /// The walking (treadmill) speed, m/s: the start speed held in the fit, and with the stride
    /// the step length `speed × stride / 2` when `foot_separation` is left out. Given, the answer
    /// also has the subject's periodic gait at it (`periodic_gait`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_mean: Option<f64>,
    /// `L`, the step length, m; left out, `speed_mean × stride / 2`, or the paper's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub foot_separation: Option<f64>,
}

/// `POST /fit`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct FitRequest {
    /// The trace.
    #[serde(default)]
    pub trace: TraceColumns,
    /// Whether the trace is one foot's (`vertical`); `false` for two feet's. Read from the
    /// columns when left out; given, it must agree with them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub single_foot: Option<bool>,
    /// The event threshold, N (1 to 500; 50 when left out).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub threshold: Option<f64>,
    /// `m`, kg; left out, the trace's body weight / `g`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// `y0`, m; left out, the paper's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hip_height: Option<f64>,
    /// The walking speed, m/s; given, the answer also has the subject's periodic gait at it
    /// (`periodic_gait`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_mean: Option<f64>,
    /// `L`, m; left out, `speed_mean × stride / 2`, or the paper's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub foot_separation: Option<f64>,
}

impl FitRequest {
    /// The settings part.
    pub fn settings(&self) -> FitSettings {
        FitSettings {
            single_foot: self.single_foot,
            threshold: self.threshold,
            mass: self.mass,
            hip_height: self.hip_height,
            speed_mean: self.speed_mean,
            foot_separation: self.foot_separation,
        }
    }
}

/// A JSON array of numbers, `null` read as NaN (a missing sample, refused by the trace's checks
/// at its index).
fn samples<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Vec<f64>, D::Error> {
    struct Samples;
    impl<'de> Visitor<'de> for Samples {
        type Value = Vec<f64>;
        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("an array of numbers")
        }
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<f64>, A::Error> {
            let mut out = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(MAX_SAMPLES));
            while let Some(v) = seq.next_element::<Option<f64>>()? {
                if out.len() >= MAX_SAMPLES {
                    return Err(de::Error::custom(format!(
                        "a trace may have at most {MAX_SAMPLES} samples"
                    )));
                }
                out.push(v.unwrap_or(f64::NAN));
            }
            Ok(out)
        }
    }
    deserializer.deserialize_seq(Samples)
}

fn some_samples<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Option<Vec<f64>>, D::Error> {
    samples(deserializer).map(Some)
}

/// Where a setting came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum Origin {
    /// Given in the request.
    Given,
    /// This service's default (the threshold), or the paper's value (hip height, step length).
    Default,
    /// Estimated from the trace (the body weight: the mean total vertical force over whole
    /// strides).
    Trace,
    /// `speed_mean × stride / 2` (the step length), or `L / (stride / 2)` (the start speed).
    Stride,
}

/// The warnings about the settings as given that look like a unit slip: the mass in grams, the
/// walking speed in km/h (the solver's words, at their fields).
fn stated_warnings(given: &FitSettings) -> Vec<Warning> {
    use double_support_solver::warnings as solver_warnings;
    let mass = given
        .mass
        .and_then(|m| solver_warnings::mass_looks_like_grams("mass", m))
        .map(|w| Warning::at(&w, "mass"));
    let speed = given
        .speed_mean
        .and_then(|v| solver_warnings::speed_looks_like_km_per_hour("speed_mean", v))
        .map(|w| Warning::at(&w, "speed_mean"));
    mass.into_iter().chain(speed).collect()
}

/// A validated `/fit` request.
#[derive(Debug, Clone)]
pub struct PreparedFit {
    trace: Trace,
    detection: Detection,
    /// The settings with every default written out.
    settings: FitSettings,
    /// The settings as given.
    given: FitSettings,
    hip_height: f64,
    hash: String,
}

/// A JSON reading error as the contract words it: a 422 at the field, or a 400.
fn json_error(e: serde_path_to_error::Error<serde_json::Error>) -> ApiError {
    use serde_json::error::Category;
    let field = crate::decode::field_path(&e.path().to_string());
    let inner = e.into_inner();
    let text = inner.to_string();
    let text = match text.rfind(" at line ") {
        Some(i) if inner.classify() == Category::Data => text[..i].to_string(),
        _ => text,
    };
    let text = text
        .replace("expected f64", "expected a number")
        .replace("expected a boolean", "expected true or false");
    match inner.classify() {
        Category::Data => ApiError::invalid(field, text),
        Category::Syntax if text.starts_with("number out of range") => ApiError::invalid(
            field,
            "must be a finite number; this one is beyond the range of a 64-bit float",
        ),
        Category::Syntax | Category::Eof | Category::Io => ApiError::Malformed(text),
    }
}

impl PreparedFit {
    /// Reads a JSON request from `reader` as it arrives (the columns straight into numbers) and
    /// checks it. An empty body is `{}`, which has no trace (422 at `trace.t`).
    pub fn from_json(reader: impl Read) -> Result<PreparedFit, ApiError> {
        let mut peek = std::io::BufReader::with_capacity(64 << 10, reader);
        if peek.fill_buf().map_err(|_| ApiError::Internal)?.is_empty() {
            return PreparedFit::from_request(FitRequest::default());
        }
        let mut deserializer = serde_json::Deserializer::from_reader(peek);
        let request: FitRequest =
            serde_path_to_error::deserialize(&mut deserializer).map_err(json_error)?;
        deserializer
            .end()
            .map_err(|e| ApiError::Malformed(e.to_string()))?;
        PreparedFit::from_request(request)
    }

    /// Reads a CSV trace from `reader` as it arrives, with `settings`: a header row naming the
    /// columns (`t` and `vertical`, or `vertical_left` and `vertical_right`, each optionally with
    /// its fore-aft column), or none, when the first row is numbers: then two columns are
    /// `t,vertical` and three `t,vertical,fore_aft`. `#` lines are comments; an empty cell or
    /// `NaN` is a missing sample.
    pub fn from_csv(reader: impl BufRead, settings: FitSettings) -> Result<PreparedFit, ApiError> {
        let trace = read_csv(reader)?;
        PreparedFit::from_request(FitRequest {
            trace,
            single_foot: settings.single_foot,
            threshold: settings.threshold,
            mass: settings.mass,
            hip_height: settings.hip_height,
            speed_mean: settings.speed_mean,
            foot_separation: settings.foot_separation,
        })
    }

    /// The settings as given.
    pub fn settings(&self) -> &FitSettings {
        &self.settings
    }

    /// Samples in the trace.
    pub fn samples(&self) -> usize {
        self.trace.t().len()
    }
}

/// The columns a CSV header may name, in [`TraceColumns`]' order.
pub const CSV_COLUMNS: [&str; 7] = [
    "t",
    "vertical",
    "fore_aft",
    "vertical_left",
    "vertical_right",
    "fore_aft_left",
    "fore_aft_right",
];

fn read_csv(mut reader: impl BufRead) -> Result<TraceColumns, ApiError> {
    let mut names: Option<Vec<usize>> = None;
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); CSV_COLUMNS.len()];
    let mut line = String::new();
    let mut number_of_line = 0usize;
    let mut rows = 0usize;
    loop {
        line.clear();
        let read = reader
            .read_line(&mut line)
            .map_err(|_| ApiError::Malformed("the CSV body is not UTF-8 text".into()))?;
        if read == 0 {
            break;
        }
        number_of_line += 1;
        let text = line.trim_end_matches(['\n', '\r']);
        if text.trim().is_empty() || text.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = text.split(',').map(str::trim).collect();
        let order = match &names {
            Some(order) => order,
            None => {
                let numeric = cells.iter().all(|c| c.parse::<f64>().is_ok());
                let order: Vec<usize> = if numeric {
                    match cells.len() {
                        2 => vec![0, 1],
                        3 => vec![0, 1, 2],
                        n => {
                            return Err(ApiError::invalid(
                                "body",
                                format!(
                                    "line {number_of_line}: a CSV without a header must have 2 columns (t,vertical) or 3 (t,vertical,fore_aft), not {n}"
                                ),
                            ));
                        }
                    }
                } else {
                    let mut order = Vec::new();
                    for cell in &cells {
                        let Some(k) = CSV_COLUMNS.iter().position(|c| c == cell) else {
                            return Err(ApiError::invalid(
                                "body",
                                format!(
                                    "line {number_of_line}: unknown column {:?}; the columns are {}",
                                    double_support_solver::text::cut(cell),
                                    CSV_COLUMNS.join(", ")
                                ),
                            ));
                        };
                        if order.contains(&k) {
                            return Err(ApiError::invalid(
                                "body",
                                format!("line {number_of_line}: column {cell} is named twice"),
                            ));
                        }
                        order.push(k);
                    }
                    order
                };
                names = Some(order);
                if !numeric {
                    continue;
                }
                names.as_ref().expect("set")
            }
        };
        if cells.len() != order.len() {
            return Err(ApiError::invalid(
                "body",
                format!(
                    "line {number_of_line} has {} cells; the header has {}",
                    cells.len(),
                    order.len()
                ),
            ));
        }
        rows += 1;
        if rows > MAX_SAMPLES {
            return Err(ApiError::invalid(
                "body",
                format!("a trace may have at most {MAX_SAMPLES} samples"),
            ));
        }
        for (cell, &k) in cells.iter().zip(order) {
            let value = if cell.is_empty() {
                f64::NAN
            } else {
                cell.parse::<f64>().map_err(|_| {
                    ApiError::invalid(
                        format!("trace.{}", CSV_COLUMNS[k]),
                        format!(
                            "line {number_of_line}: {:?} is not a number",
                            double_support_solver::text::cut(cell)
                        ),
                    )
                })?
            };
            columns[k].push(value);
        }
    }
    let Some(order) = names else {
        return Err(ApiError::invalid(
            "body",
            "the CSV body is empty: send a header row (t,vertical[,fore_aft]) and one row per sample",
        ));
    };
    let mut take = |k: usize| {
        if order.contains(&k) {
            Some(std::mem::take(&mut columns[k]))
        } else {
            None
        }
    };
    Ok(TraceColumns {
        t: take(0).unwrap_or_default(),
        vertical: take(1),
        fore_aft: take(2),
        vertical_left: take(3),
        vertical_right: take(4),
        fore_aft_left: take(5),
        fore_aft_right: take(6),
    })
}

/// The field path of a trace column.
fn field_of(column: Column) -> String {
    format!("trace.{}", column.name())
}

fn at(time: Option<f64>) -> String {
    time.map_or(String::new(), |t| format!(" (t = {} s)", number(t)))
}

/// A refused trace as a field error.
fn trace_error(e: &TraceError) -> SolverFieldError {
    let (field, message) = match e {
        TraceError::Length { samples, min, max } => (
            "trace.t".to_string(),
            format!("has {samples} samples; a trace needs {min} to {max}"),
        ),
        TraceError::UnequalLengths {
            column,
            length,
            expected,
            index,
        } => (
            field_of(*column),
            format!(
                "has {length} samples but trace.t has {expected}: the columns must be equally long (they part at sample {index})"
            ),
        ),
        TraceError::NotFinite {
            column,
            index,
            time,
        } => (
            field_of(*column),
            format!("sample {index}{} is not a finite number", at(*time)),
        ),
        TraceError::NotIncreasing {
            index,
            time,
            previous,
        } => (
            "trace.t".into(),
            format!(
                "must increase strictly: sample {index} (t = {} s) is not after sample {} (t = {} s)",
                number(*time),
                index - 1,
                number(*previous)
            ),
        ),
        TraceError::Gap {
            index,
            time,
            step,
            median,
            factor,
        } => (
            "trace.t".into(),
            format!(
                "has a gap before sample {index} (t = {} s): a step of {} s, over {} × the median step {} s",
                number(*time),
                figure(*step),
                number(*factor),
                figure(*median)
            ),
        ),
        TraceError::NegativeForce {
            column,
            index,
            time,
            value,
            floor,
        } => (
            field_of(*column),
            format!(
                "sample {index} (t = {} s) is {} N, below the noise floor of -{} N: a force plate does not pull (an offset to remove?)",
                number(*time),
                number(*value),
                number(*floor)
            ),
        ),
        TraceError::SampleRateTooLow { median, max } => (
            "trace.t".into(),
            format!(
                "the median step is {} s ({} Hz); a double support of 0.1 s needs at most {} s ({} Hz)",
                figure(*median),
                figure(1.0 / *median),
                number(*max),
                figure(1.0 / *max)
            ),
        ),
    };
    SolverFieldError { field, message }
}

/// A trace whose gait cannot be measured, as a field error.
fn detection_error(e: &DetectionError) -> SolverFieldError {
    let (field, message) = match e {
        DetectionError::FewerThanTwoStances {
            column,
            found,
            threshold,
            heel_strikes,
        } => (
            field_of(*column),
            format!(
                "has {found} complete stance(s) at a {} N threshold; at least two are needed (heel strikes at {heel_strikes} s)",
                number(*threshold)
            ),
        ),
        DetectionError::NoDoubleSupport {
            column,
            time,
            stance,
            half_stride,
        } => (
            field_of(*column),
            format!(
                "the stance from t = {} s lasts {} s, less than half its stride ({} s): there is no double support",
                number(*time),
                number(*stance),
                number(*half_stride)
            ),
        ),
        DetectionError::DspUnresolved {
            time,
            duration,
            samples,
            min,
        } => (
            "trace.t".into(),
            format!(
                "the double support from t = {} s ({} s) holds {samples} sample(s); at least {min} are needed to judge its force, so sample faster",
                number(*time),
                number(*duration)
            ),
        ),
    };
    SolverFieldError { field, message }
}

/// Hashes the canonical request: the settings with every default written out, then each
/// column's name, length and the bits of its numbers.
fn hash_fit(canonical: &FitSettings, trace: &Trace) -> String {
    let mut hasher = Sha256::new();
    hasher.update(HASH_PREFIX.as_bytes());
    hasher.update(serde_json::to_vec(canonical).expect("settings serialize"));
    let mut column = |name: &str, values: &[f64]| {
        hasher.update(name.as_bytes());
        hasher.update((values.len() as u64).to_le_bytes());
        for v in values {
            hasher.update(v.to_bits().to_le_bytes());
        }
    };
    column("t", trace.t());
    match trace.columns() {
        Columns::OneFoot { vertical, fore_aft } => {
            column("vertical", vertical);
            if let Some(f) = fore_aft {
                column("fore_aft", f);
            }
        }
        Columns::TwoFeet {
            vertical_left,
            vertical_right,
            fore_aft_left,
            fore_aft_right,
        } => {
            column("vertical_left", vertical_left);
            column("vertical_right", vertical_right);
            if let Some(f) = fore_aft_left {
                column("fore_aft_left", f);
            }
            if let Some(f) = fore_aft_right {
                column("fore_aft_right", f);
            }
        }
    }
    hasher
        .finalize()
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// Mean, sample standard deviation and each value.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Durations {
    /// Mean, s.
    pub mean: f64,
    /// Sample standard deviation, s (0 for one value).
    pub sd: f64,
    /// How many.
    pub count: usize,
    /// Each value, s, in time order (every foot's, one after the other for two feet).
    pub values: Vec<f64>,
}

impl Durations {
    fn of(spread: Spread, values: Vec<f64>) -> Self {
        Durations {
            mean: spread.mean,
            sd: spread.sd,
            count: spread.count,
            values,
        }
    }
}

/// The event detector as used.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct DetectionUsed {
    /// The threshold, N: a heel strike or toe-off is where the force crosses it.
    pub threshold: f64,
    /// `given`, or `default` (50 N: on the real trace of docs/fit.md it keeps 28 N over the
    /// swing's noise).
    pub threshold_origin: Origin,
    /// The default threshold, N.
    pub threshold_default: f64,
    /// The hysteresis, N: a contact begins at threshold + hysteresis and ends below threshold −
    /// hysteresis.
    pub hysteresis: f64,
    /// Shorter contacts are dropped, s.
    pub min_stance: f64,
    /// Shorter swings are closed, s.
    pub min_swing: f64,
}

/// The trace as read.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct TraceSummary {
    /// Samples.
    pub samples: usize,
    /// From the first sample's time to the last's, s.
    pub duration: f64,
    /// The median time step, s.
    pub median_step: f64,
    /// One foot's trace (`true`) or two feet's.
    pub single_foot: bool,
    /// Whether a fore-aft force was given.
    pub fore_aft: bool,
    /// What a one-foot trace assumes, or `null`.
    pub note: Option<String>,
}

/// One foot's events.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FootEventsOut {
    /// `only` (a one-foot trace), `left` or `right`.
    pub foot: FootName,
    /// Heel strikes, s.
    pub heel_strikes: Vec<f64>,
    /// Toe-offs, s.
    pub toe_offs: Vec<f64>,
    /// Complete stances (heel strike and toe-off inside the trace).
    pub stances: usize,
}

/// Which foot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum FootName {
    /// The one foot of a one-foot trace.
    Only,
    /// The left foot.
    Left,
    /// The right foot.
    Right,
}

impl From<Foot> for FootName {
    fn from(foot: Foot) -> Self {
        match foot {
            Foot::Only => FootName::Only,
            Foot::Left => FootName::Left,
            Foot::Right => FootName::Right,
        }
    }
}

/// The body weight used.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct BodyWeight {
    /// `m g`, N: the unit of every force in body weights.
    pub value: f64,
    /// `given` (from `mass`) or `trace`.
    pub origin: Origin,
    /// The trace's estimate, N: the mean total vertical force over whole strides (with one foot,
    /// twice the trace's mean between its first and last heel strikes).
    pub trace_estimate: f64,
}

/// The subject used by the fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SubjectUsed {
    /// `m`, kg.
    pub mass: f64,
    /// `given` or `trace`.
    pub mass_origin: Origin,
    /// `y0`, m.
    pub hip_height: f64,
    /// `given` or `default` (the paper's).
    pub hip_height_origin: Origin,
    /// `L`, m.
    pub foot_separation: f64,
    /// `given`, `stride` (`speed_mean × stride / 2`) or `default` (the paper's).
    pub foot_separation_origin: Origin,
    /// `g`, m/s^2 (9.81).
    pub gravity: f64,
}

/// A straight line through a force over one DSP.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Line {
    /// Slope, N/s.
    pub slope: f64,
    /// The line at the DSP's start, N.
    pub intercept: f64,
    /// `R²`.
    pub r_squared: f64,
    /// The largest deviation from the line, body weights.
    pub max_deviation: f64,
    /// Where it lies, from 0 (the DSP's start) to 1 (its end).
    pub max_deviation_at: f64,
    /// RMS of the deviations, body weights.
    pub rms: f64,
}

impl From<LineTest> for Line {
    fn from(l: LineTest) -> Self {
        Line {
            slope: l.slope,
            intercept: l.intercept,
            r_squared: l.r_squared,
            max_deviation: l.max_deviation,
            max_deviation_at: l.max_deviation_at,
            rms: l.rms,
        }
    }
}

/// The four inputs a fit adjusts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Inputs {
    /// `θ_Ri`, rad.
    pub theta_rear_start: f64,
    /// `V_i`, m/s.
    pub speed_start: f64,
    /// `θ_Ff`, rad.
    pub theta_front_end: f64,
    /// `F_iSSP`, N.
    pub front_force_end: f64,
}

impl Inputs {
    fn of(a: [f64; 4]) -> Self {
        Inputs {
            theta_rear_start: a[0],
            speed_start: a[1],
            theta_front_end: a[2],
            front_force_end: a[3],
        }
    }
}

/// The same, each where defined.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Uncertainties {
    /// `θ_Ri`, rad.
    pub theta_rear_start: Option<f64>,
    /// `V_i`, m/s.
    pub speed_start: Option<f64>,
    /// `θ_Ff`, rad.
    pub theta_front_end: Option<f64>,
    /// `F_iSSP`, N.
    pub front_force_end: Option<f64>,
}

/// Why a fit stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum FitStop {
    /// The step fell below the tolerance.
    SmallStep,
    /// The gradient fell below the tolerance.
    SmallGradient,
    /// The iteration budget ran out.
    MaxIterations,
    /// No step could reduce the cost any more.
    NoProgress,
}

/// The model fitted to one DSP.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct DspFit {
    /// The inputs (the held and tied ones as used).
    pub inputs: Inputs,
    /// One-sigma uncertainties of the fitted inputs (`null` for held or tied ones).
    pub uncertainties: Uncertainties,
    /// `θ_Fi`, the front leg's angle at the heel strike, rad.
    pub theta_front_start: f64,
    /// `θ_Rf`, the rear leg's angle at the end, rad.
    pub theta_rear_end: f64,
    /// The model's DSP, s.
    pub duration: f64,
    /// RMS of the vertical residuals `F_F cos θ_F − F_z`, body weights: the judge of the fit.
    pub vertical_rms: f64,
    /// The largest vertical residual, body weights.
    pub vertical_max: f64,
    /// RMS of the fore-aft residuals, body weights, where the trace has a fore-aft force.
    pub fore_aft_rms: Option<f64>,
    /// The Jacobian's singular values over all four inputs (angles per rad, speed per m/s, force
    /// per body weight), descending: how many combinations the data identify.
    pub singular_values: Vec<f64>,
    /// Over the fitted unknowns only.
    pub free_singular_values: Vec<f64>,
    /// The model's vertical force `F_F cos θ_F` at the DSP's samples, N.
    pub vertical: Vec<f64>,
    /// The model's fore-aft force `−F_F sin θ_F` there, N, where the trace has a fore-aft force.
    pub fore_aft: Option<Vec<f64>>,
    /// The straight-line test of the front leg's force `F_z / cos θ_F` (θ_F the fitted model's):
    /// the paper's assumption on what it is about.
    pub front_force_line: Line,
    /// Levenberg–Marquardt iterations.
    pub iterations: usize,
    /// Why it stopped.
    pub stop: FitStop,
}

/// One measured DSP.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct DspOut {
    /// The rising (front) foot.
    pub rising_foot: FootName,
    /// Its heel strike, s: the DSP's start.
    pub start: f64,
    /// The measured duration, s.
    pub duration: f64,
    /// The samples inside it: time since its start, s.
    pub t: Vec<f64>,
    /// The rising foot's vertical force there, N.
    pub vertical: Vec<f64>,
    /// The rising foot's vertical force against a straight line in time.
    pub vertical_line: Line,
    /// The resultant `√(F_z² + F_x²)` against a straight line, where fore-aft force is given.
    pub resultant_line: Option<Line>,
    /// The model fitted to it, or `null` with `fit_error`.
    pub fit: Option<DspFit>,
    /// Why the model could not be fitted, or `null`.
    pub fit_error: Option<String>,
}

/// A figure's mean, spread and extremes over the DSPs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Stat {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub sd: f64,
    /// Smallest.
    pub min: f64,
    /// Largest.
    pub max: f64,
}

impl Stat {
    fn of(values: &[f64]) -> Option<Stat> {
        if values.is_empty() {
            return None;
        }
        let s = Spread::of(values);
        Some(Stat {
            mean: s.mean,
            sd: s.sd,
            min: values.iter().copied().fold(f64::INFINITY, f64::min),
            max: values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        })
    }
}

/// The straight-line test over every DSP.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct LineSummary {
    /// `R²`.
    pub r_squared: Stat,
    /// The largest deviation from the line, body weights.
    pub max_deviation: Stat,
    /// Where along the DSP it lies (0 to 1).
    pub max_deviation_at: Stat,
    /// RMS of the deviations, body weights.
    pub rms: Stat,
}

impl LineSummary {
    fn of<'a>(lines: impl Iterator<Item = &'a Line> + Clone) -> Option<LineSummary> {
        let get = |f: fn(&Line) -> f64| Stat::of(&lines.clone().map(f).collect::<Vec<_>>());
        Some(LineSummary {
            r_squared: get(|l| l.r_squared)?,
            max_deviation: get(|l| l.max_deviation)?,
            max_deviation_at: get(|l| l.max_deviation_at)?,
            rms: get(|l| l.rms)?,
        })
    }
}

/// Whether a straight line holds the rising force within the trace's noise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The line's mean RMS deviation is at most twice the swing's noise.
    LinearWithinNoise,
    /// It is larger: the rise is not a straight line to within the noise.
    NotLinearWithinNoise,
}

/// The paper's linear increment tested on the trace.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Linearity {
    /// The measured vertical force of the rising foot against a straight line.
    pub vertical: LineSummary,
    /// The front leg's force `F_z / cos θ_F` (the fitted model's angle) against a straight line:
    /// the assumption on what it is about, `F_F`.
    pub front_force: Option<LineSummary>,
    /// The resultant `√(F_z² + F_x²)`, where fore-aft force is given.
    pub resultant: Option<LineSummary>,
    /// The model's `F_F cos θ_F` against the measured vertical force: RMS of the
    /// residuals, body weights.
    pub model_vertical_rms: Option<Stat>,
    /// The standard deviation of the force in swing (more than 0.05 s from any
    /// event), body weights: the trace's noise, `null` where no swing is long enough.
    pub noise: Option<f64>,
    /// `linear_within_noise` when the vertical line's mean RMS deviation is at most twice the
    /// noise, else `not_linear_within_noise`; `null` without a noise figure.
    pub verdict: Option<Verdict>,
}

/// The fitted inputs over every DSP.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FitSummary {
    /// The inputs fitted.
    pub fitted: Vec<String>,
    /// The inputs held, at the value used: `speed_start` at `speed_mean`, or `L / (stride / 2)`.
    pub held: Vec<String>,
    /// The ties: `theta_front_end = -theta_rear_start` with a vertical force only.
    pub tied: Vec<String>,
    /// The start speed held, m/s.
    pub speed_start_held: f64,
    /// `given` (`speed_mean`) or `stride` (`L / (stride / 2)`).
    pub speed_start_origin: Origin,
    /// DSPs fitted.
    pub fitted_dsps: usize,
    /// `θ_Ri`, rad: each input's mean and spread over the DSPs fitted.
    pub theta_rear_start: Stat,
    /// `V_i`, m/s.
    pub speed_start: Stat,
    /// `θ_Ff`, rad.
    pub theta_front_end: Stat,
    /// `F_iSSP`, N.
    pub front_force_end: Stat,
    /// The mean of each singular value over the DSPs, descending.
    pub singular_values: Vec<f64>,
    /// RMS of the vertical residuals, body weights.
    pub vertical_rms: Stat,
    /// RMS of the fore-aft residuals, body weights, where fitted.
    pub fore_aft_rms: Option<Stat>,
    /// The model's DSP durations, s.
    pub duration: Stat,
    /// The measured ones, s.
    pub measured_duration: Stat,
    /// The largest `|model − measured| / measured` over the DSPs.
    pub duration_error_max: f64,
}

/// The measured figures beside the periodic gait's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct GaitBesideTrace {
    /// The measured mean stride, s (`stride.mean`).
    pub stride_measured: f64,
    /// The gait's stride, `2 × summary.step_duration`, s: the measured one when the step length
    /// is `speed_mean × stride / 2` (left out), `2 L / speed_mean` when `foot_separation` is
    /// given.
    pub stride_model: f64,
    /// The measured mean DSP, s (`dsp.mean`).
    pub dsp_measured: f64,
    /// The gait's DSP, `summary.dsp_duration`, s.
    pub dsp_model: f64,
    /// The measured DSP's share of a step, `dsp.mean / (stride.mean / 2) = 2 × dsp_share` (a
    /// stride has two steps, each with one DSP): the gait's target, dimensionless.
    pub dsp_fraction_measured: f64,
    /// The gait's `summary.dsp_fraction`, dimensionless.
    pub dsp_fraction_model: f64,
}

/// The subject's periodic gait at the measured stride: the whole step (DSP and single support,
/// docs/model.md §9) repeating itself at `speed_mean`, with the fit's step length and the
/// measured DSP share, as `/gait` answers `{"subject": subject}`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct PeriodicGaitFit {
    /// The `/gait` subject it is: the fit's mass, hip height, step length and gravity,
    /// `speed_mean`, and `dsp_fraction = 2 × dsp_share`. `{"subject": this}` to `/gait` gives
    /// the same gait with its trajectory and stride.
    pub subject: GaitSubject,
    /// The gait's step inputs (`theta_rear_start`, `speed_start`, `theta_front_end` solved,
    /// `front_force_end` the constant-height force), beside `fit`'s means fitted DSP by DSP.
    pub inputs: Inputs,
    /// The step's figures.
    pub summary: StepSummary,
    /// Whether the step holds its unilateral and friction constraints.
    pub feasible: bool,
    /// Newton iterations.
    pub iterations: usize,
    /// The measured stride and DSP beside the gait's.
    pub measured: GaitBesideTrace,
}

/// The answer of `/fit`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FitResponse {
    /// The trace as read.
    pub trace: TraceSummary,
    /// The event detector as used.
    pub detection: DetectionUsed,
    /// Each foot's events.
    pub events: Vec<FootEventsOut>,
    /// Complete stances, every foot.
    pub stances: usize,
    /// Stance durations, s.
    pub stance: Durations,
    /// Swing durations, s.
    pub swing: Durations,
    /// Stride durations (heel strike to the same foot's next), s.
    pub stride: Durations,
    /// DSP durations, s.
    pub dsp: Durations,
    /// The mean DSP over the mean stride, dimensionless: each DSP's share of the stride (a
    /// stride has two DSPs; twice this is the DSP's share of a step, `/gait`'s `dsp_fraction`).
    pub dsp_share: f64,
    /// The body weight used.
    pub body_weight: BodyWeight,
    /// The subject used by the fit.
    pub subject: SubjectUsed,
    /// The linear increment tested.
    pub linearity: Linearity,
    /// The fit's summary, or `null` if no DSP could be fitted.
    pub fit: Option<FitSummary>,
    /// With `speed_mean`: the subject's periodic gait (`/gait`'s subject form) at that speed, the
    /// fit's step length and the measured DSP's share of a step. Absent without `speed_mean`,
    /// and where no such gait is found (then the warning `no_periodic_gait_for_trace` says why).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub periodic_gait: Option<PeriodicGaitFit>,
    /// Every DSP, in time order.
    pub dsps: Vec<DspOut>,
    /// The unit of each quantity.
    pub units: Units,
    /// Valid settings that are probably not what was meant (`mass_looks_like_grams`,
    /// `speed_looks_like_km_per_hour`), and `no_periodic_gait_for_trace`; empty when there is
    /// none.
    pub warnings: Vec<Warning>,
    /// The settings with every default written out.
    pub inputs: FitSettings,
    /// The service's version and the request's hash.
    pub meta: Meta,
}

/// The units of `/fit`'s answer, by dotted path.
pub const UNITS: [(&str, &str); 40] = [
    ("trace.duration", "s"),
    ("trace.median_step", "s"),
    ("detection.threshold", "N"),
    ("detection.threshold_default", "N"),
    ("detection.hysteresis", "N"),
    ("detection.min_stance", "s"),
    ("detection.min_swing", "s"),
    ("events.heel_strikes", "s"),
    ("events.toe_offs", "s"),
    ("stance", "s"),
    ("swing", "s"),
    ("stride", "s"),
    ("dsp", "s"),
    ("dsp_share", "1"),
    ("body_weight.value", "N"),
    ("body_weight.trace_estimate", "N"),
    ("subject.mass", "kg"),
    ("subject.hip_height", "m"),
    ("subject.foot_separation", "m"),
    ("subject.gravity", "m/s^2"),
    ("linearity.noise", "body weights"),
    ("linearity.model_vertical_rms", "body weights"),
    ("fit.speed_start_held", "m/s"),
    ("fit.theta_rear_start", "rad"),
    ("fit.speed_start", "m/s"),
    ("fit.theta_front_end", "rad"),
    ("fit.front_force_end", "N"),
    ("fit.vertical_rms", "body weights"),
    ("fit.duration", "s"),
    ("fit.measured_duration", "s"),
    ("dsps.start", "s"),
    ("dsps.duration", "s"),
    ("dsps.t", "s"),
    ("dsps.vertical", "N"),
    ("dsps.vertical_line.slope", "N/s"),
    ("dsps.vertical_line.intercept", "N"),
    ("dsps.vertical_line.max_deviation", "body weights"),
    ("dsps.fit.duration", "s"),
    ("dsps.fit.vertical", "N"),
    ("dsps.fit.vertical_rms", "body weights"),
];

fn stop_of(t: double_support_solver::fit::lm::Termination) -> FitStop {
    use double_support_solver::fit::lm::Termination as T;
    match t {
        T::SmallStep => FitStop::SmallStep,
        T::SmallGradient => FitStop::SmallGradient,
        T::MaxIterations => FitStop::MaxIterations,
        T::NoProgress => FitStop::NoProgress,
    }
}

fn fit_out(r: &FitReport, fore_aft: bool) -> DspFit {
    let u = r.uncertainties;
    DspFit {
        inputs: Inputs::of(r.inputs.to_array()),
        uncertainties: Uncertainties {
            theta_rear_start: u[0],
            speed_start: u[1],
            theta_front_end: u[2],
            front_force_end: u[3],
        },
        theta_front_start: r.theta_front_start,
        theta_rear_end: r.theta_rear_end,
        duration: r.duration,
        vertical_rms: r.vertical_rms,
        vertical_max: r.vertical_max,
        fore_aft_rms: r.fore_aft_rms,
        singular_values: r.singular_values.to_vec(),
        free_singular_values: r.free_singular_values.clone(),
        vertical: r.vertical.clone(),
        fore_aft: fore_aft.then(|| r.fore_aft.clone()),
        front_force_line: r.front_force_line.into(),
        iterations: r.iterations,
        stop: stop_of(r.termination),
    }
}

impl PreparedFit {
    fn analyse(&self, deadline: &Deadline) -> Result<(Gait, Analysis), ApiError> {
        let gait = Gait::measure(&self.trace, &self.detection)
            .map_err(|e| ApiError::Invalid(vec![detection_error(&e)]))?;
        if gait.dsps.is_empty() {
            // Stances, but no complete double support: two feet never on the ground together,
            // or one foot's only DSPs running past the trace's end (found by the `fit` fuzz
            // target: the answer's summaries need at least one).
            let field = match self.trace.columns() {
                Columns::OneFoot { .. } => "trace.vertical",
                Columns::TwoFeet { .. } => "trace.vertical_left",
            };
            return Err(ApiError::invalid(
                field,
                format!(
                    "has stances at a {} N threshold but no complete double support (both feet on the ground) within the trace: give a longer trace, or check that the feet's stances overlap",
                    number(self.detection.threshold())
                ),
            ));
        }
        deadline.check()?;
        let spec = SubjectSpec {
            mass: self.settings.mass,
            hip_height: self.hip_height,
            foot_separation: self.settings.foot_separation.or_else(|| {
                self.settings
                    .speed_mean
                    .is_none()
                    .then(|| paper(Parameter::FootSeparation))
            }),
            speed_mean: self.settings.speed_mean,
            gravity: GRAVITY,
        };
        let analysis = analyse(&gait, &spec, None, deadline).map_err(|e| match e {
            AnalyseError::Invalid(e) => ApiError::Invalid(crate::error::Paths::TOP.errors(&e)),
            AnalyseError::DeadlineExceeded => ApiError::Deadline(None),
        })?;
        Ok((gait, analysis))
    }
}

/// The units of `periodic_gait`.
fn add_periodic_gait_units(units: &mut Units) {
    for (path, unit) in [
        ("subject.mass", "kg"),
        ("subject.hip_height", "m"),
        ("subject.speed_mean", "m/s"),
        ("subject.foot_separation", "m"),
        ("subject.dsp_fraction", "1"),
        ("subject.gravity", "m/s^2"),
        ("inputs.theta_rear_start", "rad"),
        ("inputs.speed_start", "m/s"),
        ("inputs.theta_front_end", "rad"),
        ("inputs.front_force_end", "N"),
        ("measured.stride_measured", "s"),
        ("measured.stride_model", "s"),
        ("measured.dsp_measured", "s"),
        ("measured.dsp_model", "s"),
        ("measured.dsp_fraction_measured", "1"),
        ("measured.dsp_fraction_model", "1"),
    ] {
        units.insert(format!("periodic_gait.{path}"), unit.to_string());
    }
    let summary = STEP_UNITS
        .iter()
        .filter(|(path, _)| path.starts_with("summary."));
    for (path, unit) in summary {
        units.insert(format!("periodic_gait.{path}"), unit.to_string());
    }
}

/// The subject's periodic gait at the measured stride, from the answer's own figures: `/gait`'s
/// subject form (the solver's `subject_gait`, at `/gait`'s default numerics and samples) with
/// the fit's subject, `speed_mean`, and the measured DSP's share of a step, `2 × dsp_share`.
/// `Ok(Err(warning))` where it has none; an error only past the deadline.
fn periodic_gait(
    answer: &FitResponse,
    speed_mean: f64,
    deadline: Deadline,
) -> Result<Result<PeriodicGaitFit, Warning>, ApiError> {
    use double_support_solver::warnings::figure as five;
    let used = &answer.subject;
    let dsp_fraction = 2.0 * answer.dsp_share;
    let subject = GaitSubject {
        mass: used.mass,
        hip_height: Some(used.hip_height),
        leg_length: None,
        speed_mean,
        foot_separation: used.foot_separation,
        dsp_fraction: Some(dsp_fraction),
        gravity: Some(used.gravity),
        min_normal_force: None,
        friction_coefficient: None,
    };
    let input = subject.input(Stature::HipHeight(used.hip_height));
    let numerics =
        double_support_solver::Numerics::parse(&crate::inputs::Numerics::default().resolve())
            .map_err(|_| ApiError::Internal)?;
    let options = StepOptions {
        samples_per_phase: Count::GaitSamples.or_default(None),
    };
    match subject_gait(&input, &numerics, options, deadline) {
        Ok(found) => {
            let g = &found.gait;
            let p = g.step.params.params();
            let summary = step_summary(&g.step);
            Ok(Ok(PeriodicGaitFit {
                subject,
                inputs: Inputs {
                    theta_rear_start: p.theta_rear_start(),
                    speed_start: p.speed_start(),
                    theta_front_end: p.theta_front_end(),
                    front_force_end: p.front_force_end(),
                },
                summary,
                feasible: g.step.constraints.feasible,
                iterations: g.iterations,
                measured: GaitBesideTrace {
                    stride_measured: answer.stride.mean,
                    stride_model: 2.0 * summary.step_duration,
                    dsp_measured: answer.dsp.mean,
                    dsp_model: summary.dsp_duration,
                    dsp_fraction_measured: dsp_fraction,
                    dsp_fraction_model: summary.dsp_fraction,
                },
            }))
        }
        Err(GaitError::DeadlineExceeded) => Err(ApiError::Deadline(None)),
        Err(e) => Ok(Err(Warning {
            code: WarningCode::NoPeriodicGaitForTrace,
            field: Some("speed_mean".into()),
            message: format!(
                "no periodic gait for this trace at speed_mean {} m/s, so periodic_gait is left \
                 out: /gait's subject {{mass: {} kg, hip_height: {} m, speed_mean: {} m/s, \
                 foot_separation: {} m, dsp_fraction: {} (2 x dsp_share), gravity: {} m/s^2}} \
                 has none ({})",
                number(speed_mean),
                five(used.mass),
                five(used.hip_height),
                number(speed_mean),
                five(used.foot_separation),
                five(dsp_fraction),
                five(used.gravity),
                error_text(GaitForm::Subject, e)
            ),
            points: None,
        })),
    }
}

fn paper(p: Parameter) -> f64 {
    p.paper_value().expect("the paper gives it")
}

impl Endpoint for PreparedFit {
    const ROUTE: &'static str = "/fit";
    type Response = FitResponse;
    #[cfg(feature = "csv")]
    const CSV: Option<fn(&FitResponse) -> String> = Some(csv_of);
    #[cfg(feature = "arrow")]
    const ARROW: Option<super::arrow::Form<FitResponse>> = None;
    type Request = FitRequest;

    fn prepare(body: &[u8]) -> Result<Self, ApiError> {
        PreparedFit::from_json(body)
    }

    fn from_request(request: FitRequest) -> Result<Self, ApiError> {
        let settings = request.settings();
        let mut errors: Vec<SolverFieldError> = Vec::new();
        let mut range = |field: &str, p: Parameter, v: Option<f64>| {
            if let Some(problem) = v.and_then(|v| p.range().problem(v)) {
                errors.push(SolverFieldError {
                    field: field.to_string(),
                    message: problem.to_string(),
                });
            }
        };
        range("mass", Parameter::Mass, settings.mass);
        range("hip_height", Parameter::HipHeight, settings.hip_height);
        range(
            "foot_separation",
            Parameter::FootSeparation,
            settings.foot_separation,
        );
        range("speed_mean", Parameter::SpeedStart, settings.speed_mean);
        let threshold = settings.threshold.unwrap_or(DEFAULT_THRESHOLD);
        let detection = match Detection::with_threshold(threshold) {
            Ok(d) => Some(d),
            Err(_) => {
                errors.push(SolverFieldError {
                    field: "threshold".into(),
                    message: format!(
                        "must be >= {} N and <= {} N, got {}",
                        number(THRESHOLD_RANGE.0),
                        number(THRESHOLD_RANGE.1),
                        number(threshold)
                    ),
                });
                None
            }
        };
        let c = request.trace;
        let one = c.vertical.is_some() || c.fore_aft.is_some();
        let two = c.vertical_left.is_some()
            || c.vertical_right.is_some()
            || c.fore_aft_left.is_some()
            || c.fore_aft_right.is_some();
        let mut columns = None;
        if one && two {
            errors.push(SolverFieldError {
                field: "trace".into(),
                message: "give one foot's vertical (and fore_aft), or two feet's vertical_left and vertical_right (and fore_aft_left, fore_aft_right), not both".into(),
            });
        } else if two {
            if settings.single_foot == Some(true) {
                errors.push(SolverFieldError {
                    field: "single_foot".into(),
                    message: "is true, but the trace has two feet's columns (vertical_left, vertical_right); give vertical for one foot".into(),
                });
            }
            match (c.vertical_left, c.vertical_right) {
                (Some(vertical_left), Some(vertical_right)) => {
                    columns = Some(Columns::TwoFeet {
                        vertical_left,
                        vertical_right,
                        fore_aft_left: c.fore_aft_left,
                        fore_aft_right: c.fore_aft_right,
                    })
                }
                (l, _) => errors.push(SolverFieldError {
                    field: if l.is_none() {
                        "trace.vertical_left".into()
                    } else {
                        "trace.vertical_right".into()
                    },
                    message:
                        "is missing: a two-feet trace needs both vertical_left and vertical_right"
                            .into(),
                }),
            }
        } else if let Some(vertical) = c.vertical {
            if settings.single_foot == Some(false) {
                errors.push(SolverFieldError {
                    field: "single_foot".into(),
                    message: "is false, but the trace has one foot's column (vertical); give vertical_left and vertical_right for two feet".into(),
                });
            }
            columns = Some(Columns::OneFoot {
                vertical,
                fore_aft: c.fore_aft,
            });
        } else {
            errors.push(SolverFieldError {
                field: "trace.vertical".into(),
                message: "is missing: give the times trace.t (s) and one foot's vertical force trace.vertical (N), or two feet's vertical_left and vertical_right".into(),
            });
        }
        let trace = match columns {
            Some(columns) if errors.is_empty() => {
                match Trace::parse(TraceInput { t: c.t, columns }, &TraceRules::default()) {
                    Ok(trace) => Some(trace),
                    Err(e) => {
                        errors.push(trace_error(&e));
                        None
                    }
                }
            }
            _ => None,
        };
        if !errors.is_empty() {
            return Err(ApiError::Invalid(errors));
        }
        let trace = trace.expect("no problem recorded");
        let detection = detection.expect("no problem recorded");
        let hip_height = settings
            .hip_height
            .unwrap_or_else(|| paper(Parameter::HipHeight));
        let canonical = FitSettings {
            single_foot: Some(trace.single_foot()),
            threshold: Some(detection.threshold()),
            hip_height: Some(hip_height),
            ..settings
        };
        let hash = hash_fit(&canonical, &trace);
        Ok(PreparedFit {
            trace,
            detection,
            settings: canonical,
            given: settings,
            hip_height,
            hash,
        })
    }

    fn hash(&self) -> &str {
        &self.hash
    }

    fn run(&self, deadline: Deadline) -> Result<FitResponse, ApiError> {
        let (gait, analysis) = self.analyse(&deadline)?;
        let mut answer = response(self, &gait, &analysis);
        if let Some(speed_mean) = self.settings.speed_mean {
            match periodic_gait(&answer, speed_mean, deadline)? {
                Ok(found) => {
                    add_periodic_gait_units(&mut answer.units);
                    answer.periodic_gait = Some(found);
                }
                Err(warning) => answer.warnings.push(warning),
            }
        }
        Ok(answer)
    }

    fn warnings(response: &FitResponse) -> &[Warning] {
        &response.warnings
    }

    fn cost(&self) -> Cost {
        // The trace's columns are held (already counted by the caller that read them); the
        // gait, the DSPs' samples and the answer are a few numbers per sample.
        let samples = self.trace.t().len() as u64;
        Cost {
            whole: 48 * samples + (1 << 20),
            streamed: 48 * samples + (1 << 20),
            output: 24 * samples + (64 << 10),
            // In solves: each DSP's Levenberg-Marquardt fit takes tens of DSP solves, and a
            // DSP comes about every 60 samples at 100 Hz; one per sample bounds it.
            work: samples.max(1)
                + if self.settings.speed_mean.is_some() {
                    // The periodic gait: a Newton solve of a few steps (as `/gait`'s subject).
                    10
                } else {
                    0
                },
        }
    }
}

fn response(prepared: &PreparedFit, gait: &Gait, a: &Analysis) -> FitResponse {
    let trace = &prepared.trace;
    let t = trace.t();
    let single_foot = trace.single_foot();
    let fore_aft = match trace.columns() {
        Columns::OneFoot { fore_aft, .. } => fore_aft.is_some(),
        Columns::TwoFeet {
            fore_aft_left,
            fore_aft_right,
            ..
        } => fore_aft_left.is_some() || fore_aft_right.is_some(),
    };
    let body_weight = a.subject.mass * a.subject.gravity;
    let stances: Vec<f64> = gait
        .feet
        .iter()
        .flat_map(|f| f.stances())
        .map(|s| s.duration())
        .collect();
    let swings: Vec<f64> = gait.feet.iter().flat_map(|f| f.swings()).collect();
    let strides: Vec<f64> = gait.feet.iter().flat_map(|f| f.strides()).collect();
    let dsp_durations: Vec<f64> = gait.dsps.iter().map(|d| d.duration).collect();
    let dsps: Vec<DspOut> = gait
        .dsps
        .iter()
        .zip(&a.dsps)
        .map(|(d, da)| {
            let (fit, fit_error) = match &da.fit {
                Ok(r) => (Some(fit_out(r, d.fore_aft.is_some())), None),
                Err(FitError::Start(e)) => (None, Some(format!("the fit's start has {e}"))),
            };
            DspOut {
                rising_foot: d.rising.into(),
                start: d.start,
                duration: d.duration,
                t: d.times.clone(),
                vertical: d.vertical.clone(),
                vertical_line: da.vertical_line.into(),
                resultant_line: da.resultant_line.map(Line::from),
                fit,
                fit_error,
            }
        })
        .collect();
    let columns: Vec<&[f64]> = match trace.columns() {
        Columns::OneFoot { vertical, .. } => vec![vertical],
        Columns::TwoFeet {
            vertical_left,
            vertical_right,
            ..
        } => vec![vertical_left, vertical_right],
    };
    let noise = swing_noise(t, &columns, &gait.feet, 0.05).map(|n| n / body_weight);
    let vertical =
        LineSummary::of(dsps.iter().map(|d| &d.vertical_line)).expect("a measured gait has a DSP");
    let fits: Vec<&DspFit> = dsps.iter().filter_map(|d| d.fit.as_ref()).collect();
    let front_force = LineSummary::of(fits.iter().map(|f| &f.front_force_line));
    let resultant = LineSummary::of(dsps.iter().filter_map(|d| d.resultant_line.as_ref()));
    let model_vertical_rms = Stat::of(&fits.iter().map(|f| f.vertical_rms).collect::<Vec<_>>());
    let verdict = noise.map(|n| {
        if vertical.rms.mean <= 2.0 * n {
            Verdict::LinearWithinNoise
        } else {
            Verdict::NotLinearWithinNoise
        }
    });
    let fit = (!fits.is_empty()).then(|| {
        let choice = a.choice;
        let tied_front = choice.tie == Some(Tie::SymmetricAngles);
        let mut fitted = Vec::new();
        let mut held = Vec::new();
        for (j, name) in INPUT_NAMES.iter().enumerate() {
            if j == 2 && tied_front {
                continue;
            }
            if choice.free[j] {
                fitted.push(name.to_string());
            } else {
                held.push(name.to_string());
            }
        }
        let tied = if tied_front {
            vec!["theta_front_end = -theta_rear_start".to_string()]
        } else {
            Vec::new()
        };
        let stat = |f: fn(&DspFit) -> f64| {
            Stat::of(&fits.iter().map(|x| f(x)).collect::<Vec<_>>()).expect("not empty")
        };
        let measured: Vec<f64> = dsps
            .iter()
            .filter(|d| d.fit.is_some())
            .map(|d| d.duration)
            .collect();
        let duration_error_max = dsps
            .iter()
            .filter_map(|d| {
                d.fit
                    .as_ref()
                    .map(|f| ((f.duration - d.duration) / d.duration).abs())
            })
            .fold(0.0, f64::max);
        let singular_values = (0..4)
            .map(|k| fits.iter().map(|f| f.singular_values[k]).sum::<f64>() / fits.len() as f64)
            .collect();
        FitSummary {
            fitted,
            held,
            tied,
            speed_start_held: a.speed_held,
            speed_start_origin: if prepared.settings.speed_mean.is_some() {
                Origin::Given
            } else {
                Origin::Stride
            },
            fitted_dsps: fits.len(),
            theta_rear_start: stat(|f| f.inputs.theta_rear_start),
            speed_start: stat(|f| f.inputs.speed_start),
            theta_front_end: stat(|f| f.inputs.theta_front_end),
            front_force_end: stat(|f| f.inputs.front_force_end),
            singular_values,
            vertical_rms: stat(|f| f.vertical_rms),
            fore_aft_rms: Stat::of(
                &fits
                    .iter()
                    .filter_map(|f| f.fore_aft_rms)
                    .collect::<Vec<_>>(),
            ),
            duration: stat(|f| f.duration),
            measured_duration: Stat::of(&measured).expect("not empty"),
            duration_error_max,
        }
    });
    let mut units = Units::new();
    for (path, unit) in UNITS {
        units.insert(path.to_string(), unit.to_string());
    }
    FitResponse {
        trace: TraceSummary {
            samples: t.len(),
            duration: t[t.len() - 1] - t[0],
            median_step: trace.median_step(),
            single_foot,
            fore_aft,
            note: single_foot.then(|| {
                "one foot: the other foot is taken to be this trace half a stride later (a steady treadmill), so both DSPs of a stride are equal and left-right differences are not seen".to_string()
            }),
        },
        detection: DetectionUsed {
            threshold: prepared.detection.threshold(),
            threshold_origin: if prepared_threshold_given(prepared) {
                Origin::Given
            } else {
                Origin::Default
            },
            threshold_default: DEFAULT_THRESHOLD,
            hysteresis: prepared.detection.hysteresis(),
            min_stance: prepared.detection.min_stance(),
            min_swing: prepared.detection.min_swing(),
        },
        events: gait
            .feet
            .iter()
            .map(|f| FootEventsOut {
                foot: f.foot.into(),
                heel_strikes: f.heel_strikes(),
                toe_offs: f.toe_offs(),
                stances: f.stances().len(),
            })
            .collect(),
        stances: gait.stance_count(),
        stance: Durations::of(a.stance, stances),
        swing: Durations::of(a.swing, swings),
        stride: Durations::of(a.stride, strides),
        dsp: Durations::of(a.dsp, dsp_durations),
        dsp_share: a.dsp.mean / a.stride.mean,
        body_weight: BodyWeight {
            value: body_weight,
            origin: if a.mass_from_trace {
                Origin::Trace
            } else {
                Origin::Given
            },
            trace_estimate: gait.body_weight,
        },
        subject: SubjectUsed {
            mass: a.subject.mass,
            mass_origin: if a.mass_from_trace {
                Origin::Trace
            } else {
                Origin::Given
            },
            hip_height: a.subject.hip_height,
            hip_height_origin: if prepared.settings_hip_given() {
                Origin::Given
            } else {
                Origin::Default
            },
            foot_separation: a.subject.foot_separation,
            foot_separation_origin: if prepared.foot_separation_given() {
                Origin::Given
            } else if a.foot_separation_from_speed {
                Origin::Stride
            } else {
                Origin::Default
            },
            gravity: a.subject.gravity,
        },
        linearity: Linearity {
            vertical,
            front_force,
            resultant,
            model_vertical_rms,
            noise,
            verdict,
        },
        fit,
        periodic_gait: None,
        dsps,
        units,
        warnings: stated_warnings(&prepared.given),
        inputs: prepared.settings,
        meta: Meta::new(&prepared.hash),
    }
}

fn prepared_threshold_given(p: &PreparedFit) -> bool {
    p.given.threshold.is_some()
}

impl PreparedFit {
    fn settings_hip_given(&self) -> bool {
        self.given.hip_height.is_some()
    }
    fn foot_separation_given(&self) -> bool {
        self.given.foot_separation.is_some()
    }
}

/// The header of the CSV form.
pub const CSV_HEADER: &str = "dsp,rising_foot,start,duration,samples,r_squared,max_deviation,max_deviation_at,front_force_r_squared,resultant_r_squared,theta_rear_start,speed_start,theta_front_end,front_force_end,model_duration,vertical_rms,fore_aft_rms,fit_error\n";

/// The CSV form: one row per DSP.
#[cfg(feature = "csv")]
pub fn csv_of(r: &FitResponse) -> String {
    use std::fmt::Write;
    let mut out = super::csv::warning_lines(&r.warnings);
    out.push_str(CSV_HEADER);
    let opt = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
    for (k, d) in r.dsps.iter().enumerate() {
        let f = d.fit.as_ref();
        let _ = writeln!(
            out,
            "{k},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            match d.rising_foot {
                FootName::Only => "only",
                FootName::Left => "left",
                FootName::Right => "right",
            },
            d.start,
            d.duration,
            d.t.len(),
            d.vertical_line.r_squared,
            d.vertical_line.max_deviation,
            d.vertical_line.max_deviation_at,
            opt(f.map(|f| f.front_force_line.r_squared)),
            opt(d.resultant_line.as_ref().map(|l| l.r_squared)),
            opt(f.map(|f| f.inputs.theta_rear_start)),
            opt(f.map(|f| f.inputs.speed_start)),
            opt(f.map(|f| f.inputs.theta_front_end)),
            opt(f.map(|f| f.inputs.front_force_end)),
            opt(f.map(|f| f.duration)),
            opt(f.map(|f| f.vertical_rms)),
            opt(f.and_then(|f| f.fore_aft_rms)),
            super::csv::text_field(d.fit_error.as_deref().unwrap_or("")),
        );
    }
    out
}
