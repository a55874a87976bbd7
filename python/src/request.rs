//! The three requests of the HTTP API, from a body given as Python objects to validated solver
//! inputs: decode (the first wrong type stops, as in the service), fill the paper's defaults,
//! validate (every problem at once, named by field), in the order and words of the service's
//! `prepare_*` functions, so that a call and the same body posted to the service fail alike. The
//! Python tests hold the two to the same errors, field by field, for every check here.
//!
//! The ranges, limits, defaults and messages are the solver crate's tables (`Params::parse`,
//! `Numerics::parse`, `Parameter`, `limits::{Count, Total}`), which the service reads too; the
//! checks of a sweep's axis, a portrait and the studies are the solver crate's functions that the
//! service calls (`sweep::axis`, `requests::{solve, portrait, sensitivity, optimize}`); what is
//! repeated here is the rest of `/sweep`'s checks (`vary` or `points`, each listed point) and
//! their order.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use double_support_solver::optimize::{Constraint, Goal, Problem, Relation};
use double_support_solver::params::{Force, FrontForceEnd, NumericsInput, Parameter, ParamsInput};
use double_support_solver::periodic::PeriodicParameter;
use double_support_solver::phase_plane::{Forcing, Grid, PortraitSpec};
use double_support_solver::requests::{self, ConstraintKind};
use double_support_solver::sensitivity::Method;
use double_support_solver::study::Output;
use double_support_solver::sweep::Axis;
use double_support_solver::{Numerics, Params, SolveOptions, ValidationErrors, params};

use crate::decode::{self, Decoded, Path};

/// Why a request was refused: every problem, by field.
pub type Refused = ValidationErrors;

fn refused(e: double_support_solver::FieldError) -> Refused {
    ValidationErrors(vec![e])
}

const NUMERICS_FIELDS: [&str; 5] = [
    "rtol",
    "atol",
    "duration_min",
    "duration_max",
    "scan_points",
];

fn param_fields() -> [&'static str; 11] {
    Parameter::ALL.map(Parameter::name)
}

/// The physical inputs as given: absent ones take the paper's value (or a sweep's `params`).
#[derive(Debug, Clone, Copy, Default)]
pub struct GivenParams {
    values: [Option<f64>; 11],
    constant_height: bool,
    /// `front_force_end` given as `{"body_weights": k}`.
    front_force_multiple: Option<f64>,
    /// `min_normal_force` given as `{"body_weights": k}`.
    min_normal_multiple: Option<f64>,
}

impl GivenParams {
    fn get(&self, p: Parameter) -> Option<f64> {
        self.values[Parameter::ALL
            .iter()
            .position(|q| *q == p)
            .expect("every parameter")]
    }

    /// The complete input (the service's `Params::resolve`).
    pub fn resolve(&self) -> ParamsInput {
        self.over(params::paper_input())
    }

    /// `base` with every field given here in its place (the service's `Params::over`): a start
    /// speed replaces the base's angular rate and the other way round (both given are both kept,
    /// for the validator to refuse).
    pub fn over(&self, base: ParamsInput) -> ParamsInput {
        let mut input = base;
        let get = |p: Parameter| self.get(p);
        if let Some(v) = get(Parameter::Gravity) {
            input.gravity = v;
        }
        if let Some(v) = get(Parameter::HipHeight) {
            input.hip_height = v;
        }
        if let Some(v) = get(Parameter::Mass) {
            input.mass = v;
        }
        if let Some(v) = get(Parameter::FootSeparation) {
            input.foot_separation = v;
        }
        if let Some(v) = get(Parameter::ThetaRearStart) {
            input.theta_rear_start = v;
        }
        let (rate, speed) = (
            get(Parameter::ThetaDotRearStart),
            get(Parameter::SpeedStart),
        );
        if rate.is_some() || speed.is_some() {
            input.theta_dot_rear_start = rate;
            input.speed_start = speed;
        }
        if let Some(v) = get(Parameter::ThetaFrontEnd) {
            input.theta_front_end = v;
        }
        if self.constant_height {
            input.front_force_end = FrontForceEnd::ConstantHeight;
        } else if let Some(k) = self.front_force_multiple {
            input.front_force_end = FrontForceEnd::BodyWeights(k);
        } else if let Some(f) = get(Parameter::FrontForceEnd) {
            input.front_force_end = FrontForceEnd::Newtons(f);
        }
        if let Some(k) = self.min_normal_multiple {
            input.min_normal_force = Force::BodyWeights(k);
        } else if let Some(f) = get(Parameter::MinNormalForce) {
            input.min_normal_force = Force::Newtons(f);
        }
        if let Some(v) = get(Parameter::FrictionCoefficient) {
            input.friction_coefficient = v;
        }
        input
    }

    /// The parameters given, in the table's order (the service's `Params::given`).
    fn given(&self) -> Vec<Parameter> {
        Parameter::ALL
            .into_iter()
            .filter(|&p| match p {
                Parameter::FrontForceEnd => {
                    self.constant_height
                        || self.front_force_multiple.is_some()
                        || self.get(p).is_some()
                }
                Parameter::MinNormalForce => {
                    self.min_normal_multiple.is_some() || self.get(p).is_some()
                }
                _ => self.get(p).is_some(),
            })
            .collect()
    }

    /// This object as given, as a body (for a sweep point of `inputs`).
    fn dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let body_weights = |k: f64| -> PyResult<Bound<'py, PyDict>> {
            let multiple = PyDict::new(py);
            multiple.set_item("body_weights", k)?;
            Ok(multiple)
        };
        for p in self.given() {
            match p {
                Parameter::FrontForceEnd if self.constant_height => {
                    d.set_item(p.name(), "constant_height")?
                }
                Parameter::FrontForceEnd if self.front_force_multiple.is_some() => d.set_item(
                    p.name(),
                    body_weights(self.front_force_multiple.unwrap_or(0.0))?,
                )?,
                Parameter::MinNormalForce if self.min_normal_multiple.is_some() => d.set_item(
                    p.name(),
                    body_weights(self.min_normal_multiple.unwrap_or(0.0))?,
                )?,
                _ => d.set_item(p.name(), self.get(p))?,
            }
        }
        Ok(d)
    }
}

/// A force given as `{"body_weights": k}`: the multiple.
fn decode_multiple(path: &Path, value: &Bound<'_, PyAny>) -> Decoded<f64> {
    let members = decode::object(path, value, &["body_weights"])?;
    match members.into_iter().next() {
        Some((_, k)) => decode::required_number(&path.key("body_weights"), &k),
        None => Err(decode::missing(path, "body_weights")),
    }
}

fn decode_params(path: &Path, value: Option<&Bound<'_, PyAny>>) -> Decoded<GivenParams> {
    let mut given = GivenParams::default();
    let Some(value) = value else {
        return Ok(given);
    };
    for (key, member) in decode::object(path, value, &param_fields())? {
        let parameter = Parameter::parse(&key).expect("a known field");
        let at = path.key(&key);
        let index = Parameter::ALL
            .iter()
            .position(|q| *q == parameter)
            .expect("every parameter");
        if parameter == Parameter::MinNormalForce {
            // Newtons, or a multiple of body weight.
            const EXPECTED: &str = "a number of newtons or {\"body_weights\": a number}";
            if member.is_instance_of::<PyDict>() {
                given.min_normal_multiple = Some(decode_multiple(&at, &member)?);
            } else if let Ok(text) = decode::string(&at, &member) {
                return Err(at.error(format!(
                    "invalid value: string {text:?}, expected {EXPECTED}"
                )));
            } else {
                given.values[index] = decode::number(&at, &member).map_err(|e| {
                    at.error(
                        e.message
                            .replace("expected a number", &format!("expected {EXPECTED}")),
                    )
                })?;
            }
            continue;
        }
        if parameter != Parameter::FrontForceEnd {
            given.values[index] = decode::number(&at, &member)?;
            continue;
        }
        // Newtons, a multiple of body weight, or the one named choice.
        const EXPECTED: &str =
            "a number of newtons, {\"body_weights\": a number} or the string \"constant_height\"";
        if member.is_instance_of::<PyDict>() {
            given.front_force_multiple = Some(decode_multiple(&at, &member)?);
        } else if let Ok(text) = decode::string(&at, &member) {
            if text != "constant_height" {
                return Err(at.error(format!(
                    "invalid value: string {text:?}, expected {EXPECTED}"
                )));
            }
            given.constant_height = true;
        } else {
            given.values[index] = decode::number(&at, &member).map_err(|e| {
                at.error(
                    e.message
                        .replace("expected a number", &format!("expected {EXPECTED}")),
                )
            })?;
        }
    }
    Ok(given)
}

fn decode_numerics(path: &Path, value: Option<&Bound<'_, PyAny>>) -> Decoded<NumericsInput> {
    let d = NumericsInput::default();
    let mut n = d;
    let Some(value) = value else {
        return Ok(n);
    };
    for (key, member) in decode::object(path, value, &NUMERICS_FIELDS)? {
        let at = path.key(&key);
        match key.as_str() {
            "rtol" => n.rtol = decode::number(&at, &member)?.unwrap_or(d.rtol),
            "atol" => n.atol = decode::number(&at, &member)?.unwrap_or(d.atol),
            "duration_min" => {
                n.duration_min = decode::number(&at, &member)?.unwrap_or(d.duration_min)
            }
            "duration_max" => {
                n.duration_max = decode::number(&at, &member)?.unwrap_or(d.duration_max)
            }
            _ => n.scan_points = decode::count(&at, &member)?.unwrap_or(d.scan_points),
        }
    }
    Ok(n)
}

/// Validates `params` and `numerics`, collecting every problem of both; the parameters' fields
/// are named under `params_key` (the service's `validate_inputs`).
fn validate_inputs(
    params: &ParamsInput,
    numerics: &NumericsInput,
    params_key: &str,
    errors: &mut ValidationErrors,
) -> Option<(Params, Numerics)> {
    let p = Params::parse(params)
        .map_err(|e| {
            errors.0.extend(e.0.into_iter().map(|mut e| {
                if let Some(rest) = e.field.strip_prefix("params.") {
                    e.field = format!("{params_key}.{rest}");
                }
                e
            }))
        })
        .ok();
    let n = Numerics::parse(numerics)
        .map_err(|e| errors.0.extend(e.0))
        .ok();
    p.zip(n)
}

/// A body's members by name, after checking that it is an object of the given fields.
struct Members<'py>(decode::Members<'py>);

impl<'py> Members<'py> {
    fn of(body: &Bound<'py, PyAny>, fields: &[&str]) -> Result<Self, Refused> {
        // A misplaced list is named first, whatever else is wrong (as `api::decode` does).
        decode::check_arrays(body, "", None).map_err(refused)?;
        decode::object(&Path::root(), body, fields)
            .map(Members)
            .map_err(refused)
    }

    fn get(&self, name: &str) -> Option<&Bound<'py, PyAny>> {
        self.0.iter().find(|(k, _)| k == name).map(|(_, v)| v)
    }
}

/// The canonical params of a request, every field written out (`ParamsDto::canonical`).
pub fn params_dict<'py>(py: Python<'py>, input: &ParamsInput) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("gravity", input.gravity)?;
    d.set_item("hip_height", input.hip_height)?;
    d.set_item("mass", input.mass)?;
    d.set_item("foot_separation", input.foot_separation)?;
    d.set_item("theta_rear_start", input.theta_rear_start)?;
    // The one of the two alternatives given: the other is left out, as in the service's `inputs`.
    if let Some(rate) = input.theta_dot_rear_start {
        d.set_item("theta_dot_rear_start", rate)?;
    }
    if let Some(speed) = input.speed_start {
        d.set_item("speed_start", speed)?;
    }
    d.set_item("theta_front_end", input.theta_front_end)?;
    // A multiple of body weight, as the service writes it: `{"body_weights": k}`.
    let body_weights = |k: f64| -> PyResult<Bound<'py, PyDict>> {
        let multiple = PyDict::new(py);
        multiple.set_item("body_weights", k)?;
        Ok(multiple)
    };
    match input.front_force_end {
        FrontForceEnd::Newtons(f) => d.set_item("front_force_end", f)?,
        FrontForceEnd::BodyWeights(k) => d.set_item("front_force_end", body_weights(k)?)?,
        FrontForceEnd::ConstantHeight => d.set_item("front_force_end", "constant_height")?,
    }
    match input.min_normal_force {
        Force::Newtons(f) => d.set_item("min_normal_force", f)?,
        Force::BodyWeights(k) => d.set_item("min_normal_force", body_weights(k)?)?,
    }
    d.set_item("friction_coefficient", input.friction_coefficient)?;
    Ok(d)
}

/// The canonical numerics.
pub fn numerics_dict<'py>(py: Python<'py>, n: &NumericsInput) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("rtol", n.rtol)?;
    d.set_item("atol", n.atol)?;
    d.set_item("duration_min", n.duration_min)?;
    d.set_item("duration_max", n.duration_max)?;
    d.set_item("scan_points", n.scan_points)?;
    Ok(d)
}

/// A validated `/solve` body.
#[derive(Debug, Clone)]
pub struct Solve {
    /// The complete inputs, before validation (for `inputs`; a periodic solve varies them).
    pub input: ParamsInput,
    /// The complete numerics.
    pub numerics_input: NumericsInput,
    /// Validated inputs.
    pub params: Params,
    /// Validated settings.
    pub numerics: Numerics,
    /// What to return.
    pub options: SolveOptions,
    /// The input to solve for, for a periodic request.
    pub periodic: Option<PeriodicParameter>,
}

impl Solve {
    /// The request with every default filled in, as a body.
    pub fn canonical<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("params", params_dict(py, &self.input)?)?;
        d.set_item("numerics", numerics_dict(py, &self.numerics_input)?)?;
        d.set_item("samples", self.options.samples)?;
        d.set_item("epsilon_curve", self.options.epsilon_curve)?;
        // Left out when not asked for, as in the service's `inputs`.
        if let Some(p) = self.periodic {
            let periodic = PyDict::new(py);
            periodic.set_item("solve_for", p.name())?;
            d.set_item("periodic", periodic)?;
        }
        Ok(d)
    }
}

/// A count member of the body (`None` when absent or null).
fn count_at(m: &Members<'_>, name: &str) -> Result<Option<usize>, Refused> {
    match m.get(name) {
        Some(v) => decode::count(&Path::root().key(name), v).map_err(refused),
        None => Ok(None),
    }
}

/// A number member of the body (`None` when absent or null).
fn number_at(m: &Members<'_>, name: &str) -> Result<Option<f64>, Refused> {
    match m.get(name) {
        Some(v) => decode::number(&Path::root().key(name), v).map_err(refused),
        None => Ok(None),
    }
}

/// Decodes and validates a `/solve` body (the service's `PreparedSolve::prepare`).
pub fn prepare_solve(body: &Bound<'_, PyAny>) -> Result<Solve, Refused> {
    let m = Members::of(
        body,
        &["params", "numerics", "samples", "epsilon_curve", "periodic"],
    )?;
    let root = Path::root();
    let given = decode_params(&root.key("params"), m.get("params")).map_err(refused)?;
    let numerics_input =
        decode_numerics(&root.key("numerics"), m.get("numerics")).map_err(refused)?;
    let samples = count_at(&m, "samples")?;
    let epsilon_curve = count_at(&m, "epsilon_curve")?;
    let solve_for = match m.get("periodic") {
        Some(v) => {
            let path = root.key("periodic");
            let members = decode::object(&path, v, &["solve_for"]).map_err(refused)?;
            match members.into_iter().next() {
                Some((_, name)) => {
                    Some(decode::string(&path.key("solve_for"), &name).map_err(refused)?)
                }
                None => return Err(refused(decode::missing(&path, "solve_for"))),
            }
        }
        None => None,
    };

    let input = given.resolve();
    let mut errors = ValidationErrors::default();
    let inputs = validate_inputs(&input, &numerics_input, "params", &mut errors);
    let (options, periodic) = requests::solve(
        &requests::Solve {
            samples,
            epsilon_curve,
            solve_for: solve_for.as_deref(),
        },
        &mut errors,
    );
    let (params, numerics) = match inputs {
        Some(pair) if errors.0.is_empty() => pair,
        _ => return Err(errors),
    };
    Ok(Solve {
        input,
        numerics_input,
        params,
        numerics,
        options,
        periodic,
    })
}

/// The held inputs of `/sweep` and `/phase-plane`: `params`, or its deprecated alias `base`
/// (the service's `params_or_base`); problems are named under the key given.
fn params_or_base<'py>(
    m: &Members<'py>,
    errors: &mut ValidationErrors,
) -> Result<(GivenParams, &'static str), Refused> {
    let root = Path::root();
    let params = match m.get("params") {
        Some(v) => Some(decode_params(&root.key("params"), Some(v)).map_err(refused)?),
        None => None,
    };
    let base = match m.get("base") {
        Some(v) => Some(decode_params(&root.key("base"), Some(v)).map_err(refused)?),
        None => None,
    };
    Ok(match (params, base) {
        (Some(p), Some(_)) => {
            errors.push("base", "give params or its deprecated alias base, not both");
            (p, "params")
        }
        (Some(p), None) => (p, "params"),
        (None, Some(b)) => (b, "base"),
        (None, None) => (GivenParams::default(), "params"),
    })
}

/// A sweep's list of points (the service's `Points::List`).
#[derive(Debug, Clone)]
pub struct PointList {
    /// Each point as given.
    pub given: Vec<GivenParams>,
    /// Each point's complete inputs, over the request's `params`.
    pub inputs: Vec<ParamsInput>,
    /// Each point's given parameters with their values as used.
    pub values: Vec<Vec<(Parameter, f64)>>,
}

/// A validated `/sweep` body.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The held inputs, complete.
    pub base: ParamsInput,
    /// The complete numerics.
    pub numerics_input: NumericsInput,
    /// Validated settings.
    pub numerics: Numerics,
    /// The axes (none for a list of points).
    pub axes: Vec<Axis>,
    /// For a list of `points`: each point as given, its complete inputs, and the value of each
    /// parameter it gives.
    pub list: Option<PointList>,
    /// Whether trajectories are returned.
    pub include_trajectories: bool,
    /// Trajectory samples per point.
    pub samples: usize,
}

impl Sweep {
    /// The request with every default filled in and the axes as value lists.
    pub fn canonical<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("params", params_dict(py, &self.base)?)?;
        d.set_item("numerics", numerics_dict(py, &self.numerics_input)?)?;
        // `vary` left out when empty, `points` when not given, as in the service's `inputs`.
        if !self.axes.is_empty() {
            let vary = PyList::empty(py);
            for axis in &self.axes {
                let a = PyDict::new(py);
                a.set_item("parameter", axis.parameter.name())?;
                a.set_item("values", axis.values.clone())?;
                vary.append(a)?;
            }
            d.set_item("vary", vary)?;
        }
        if let Some(list) = &self.list {
            let points = PyList::empty(py);
            for point in &list.given {
                points.append(point.dict(py)?)?;
            }
            d.set_item("points", points)?;
        }
        d.set_item("include_trajectories", self.include_trajectories)?;
        d.set_item("samples", self.samples)?;
        Ok(d)
    }
}

/// One decoded axis.
struct AxisGiven {
    parameter: String,
    values: Option<Vec<f64>>,
    start: Option<f64>,
    stop: Option<f64>,
    steps: Option<usize>,
}

fn decode_axis(path: &Path, value: &Bound<'_, PyAny>) -> Decoded<AxisGiven> {
    let mut axis = AxisGiven {
        parameter: String::new(),
        values: None,
        start: None,
        stop: None,
        steps: None,
    };
    let mut parameter = None;
    for (key, member) in decode::object(
        path,
        value,
        &["parameter", "values", "start", "stop", "steps"],
    )? {
        let at = path.key(&key);
        match key.as_str() {
            "parameter" => parameter = Some(decode::string(&at, &member)?),
            "values" => {
                axis.values = match decode::list(&at, &member)? {
                    None => None,
                    Some(items) => Some(
                        items
                            .iter()
                            .enumerate()
                            .map(|(i, v)| decode::required_number(&at.index(i), v))
                            .collect::<Decoded<_>>()?,
                    ),
                }
            }
            "start" => axis.start = decode::number(&at, &member)?,
            "stop" => axis.stop = decode::number(&at, &member)?,
            _ => axis.steps = decode::count(&at, &member)?,
        }
    }
    axis.parameter = parameter.ok_or_else(|| decode::missing(path, "parameter"))?;
    Ok(axis)
}

/// Decodes and validates a `/sweep` body (the service's `PreparedSweep::prepare`).
pub fn prepare_sweep(body: &Bound<'_, PyAny>) -> Result<Sweep, Refused> {
    let m = Members::of(
        body,
        &[
            "params",
            "base",
            "numerics",
            "vary",
            "points",
            "include_trajectories",
            "samples",
        ],
    )?;
    let root = Path::root();
    let mut errors = ValidationErrors::default();
    let (given, field) = params_or_base(&m, &mut errors)?;
    let numerics_input =
        decode_numerics(&root.key("numerics"), m.get("numerics")).map_err(refused)?;
    let mut vary = Vec::new();
    if let Some(v) = m.get("vary") {
        let path = root.key("vary");
        for (i, item) in decode::list(&path, v)
            .map_err(refused)?
            .unwrap_or_default()
            .iter()
            .enumerate()
        {
            vary.push(decode_axis(&path.index(i), item).map_err(refused)?);
        }
    }
    let given_points = match m.get("points") {
        None => None,
        Some(v) => {
            let path = root.key("points");
            let items = decode::list(&path, v).map_err(refused)?.unwrap_or_default();
            let mut points = Vec::with_capacity(items.len());
            for (i, item) in items.iter().enumerate() {
                points.push(decode_params(&path.index(i), Some(item)).map_err(refused)?);
            }
            Some(points)
        }
    };
    let include = match m.get("include_trajectories") {
        Some(v) => decode::boolean(&root.key("include_trajectories"), v).map_err(refused)?,
        None => None,
    };
    let samples = count_at(&m, "samples")?;

    let base = given.resolve();
    // The held inputs must be valid in themselves (a point may still fail, and says why).
    let numerics =
        validate_inputs(&base, &numerics_input, field, &mut errors).map(|(_, numerics)| numerics);
    // `vary` (a grid) or `points` (a list), as the service's `prepare` decides.
    let both = given_points.is_some() && !vary.is_empty();
    if both {
        errors.push("points", "give vary or points, not both");
        vary.clear();
    }
    let list = match given_points {
        Some(points) if !both => Some(prepare_list(points, base, &mut errors)),
        _ => None,
    };
    // A grid when no list was given (the service's `prepare_grid`).
    let axes = if list.is_none() && !both {
        let views: Vec<requests::SweepAxis<'_>> = vary
            .iter()
            .map(|a| requests::SweepAxis {
                parameter: &a.parameter,
                values: a.values.as_deref(),
                start: a.start,
                stop: a.stop,
                steps: a.steps,
            })
            .collect();
        requests::grid(&views, &mut errors)
    } else {
        None
    };
    let points: usize = match (&list, &axes) {
        (Some(Some(l)), _) => l.inputs.len(),
        (None, Some(axes)) => axes.iter().map(|a| a.values.len()).product(),
        _ => 0,
    };
    let include_trajectories = include.unwrap_or(false);
    let samples = requests::sweep_samples(points, include_trajectories, samples, &mut errors);
    let numerics = match numerics {
        Some(n) if errors.0.is_empty() => n,
        _ => return Err(errors),
    };
    Ok(Sweep {
        base,
        numerics_input,
        numerics,
        axes: axes.unwrap_or_default(),
        list: list.flatten(),
        include_trajectories,
        samples,
    })
}

/// A request's list of points over `base`, or `None` with the problems recorded (the service's
/// `prepare_list`): at least one point and at most `Total::SweepPoints`
/// (`requests::list_length`), each valid, its fields
/// named `points[i].<field>`.
fn prepare_list(
    given: Vec<GivenParams>,
    base: ParamsInput,
    errors: &mut ValidationErrors,
) -> Option<PointList> {
    if !requests::list_length(given.len(), errors) {
        return None;
    }
    let before = errors.0.len();
    let mut inputs = Vec::with_capacity(given.len());
    let mut values = Vec::with_capacity(given.len());
    for (i, point) in given.iter().enumerate() {
        let input = point.over(base);
        let prefix = format!("points[{i}]");
        match Params::parse(&input) {
            Ok(valid) => values.push(
                point
                    .given()
                    .into_iter()
                    .map(|p| (p, p.get(&valid)))
                    .collect(),
            ),
            Err(e) => errors.0.extend(e.0.into_iter().map(|mut e| {
                if let Some(rest) = e.field.strip_prefix("params.") {
                    e.field = format!("{prefix}.{rest}");
                }
                e
            })),
        }
        inputs.push(input);
    }
    (errors.0.len() == before).then_some(PointList {
        given,
        inputs,
        values,
    })
}

/// A validated `/phase-plane` body.
#[derive(Debug, Clone)]
pub struct PhasePlane {
    /// The complete inputs.
    pub input: ParamsInput,
    /// The complete numerics.
    pub numerics_input: NumericsInput,
    /// Validated inputs.
    pub params: Params,
    /// Validated settings.
    pub numerics: Numerics,
    /// Start angles, rad.
    pub theta: Grid,
    /// Start rates, rad/s.
    pub theta_dot: Grid,
    /// Integration time per trajectory, s.
    pub horizon: f64,
    /// Whether `forcing` is the ramp (its duration is the base case's, solved when drawing).
    pub ramp: bool,
    /// `|θ_R|` at which a trajectory falls, rad.
    pub fall_angle: f64,
    /// Points per trajectory.
    pub samples: usize,
    /// Arrows per side of the field.
    pub field_steps: usize,
    /// The field time, if given, s.
    pub field_time: Option<f64>,
}

impl PhasePlane {
    /// The portrait to draw, once the forcing and the field time are known.
    pub fn spec(&self, forcing: Forcing, field_time: f64) -> PortraitSpec {
        PortraitSpec {
            theta: self.theta,
            theta_dot: self.theta_dot,
            horizon: self.horizon,
            forcing,
            fall_angle: self.fall_angle,
            samples: self.samples,
            field_steps: self.field_steps,
            field_time,
        }
    }

    /// The request with every default filled in.
    pub fn canonical<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("params", params_dict(py, &self.input)?)?;
        d.set_item("numerics", numerics_dict(py, &self.numerics_input)?)?;
        for (name, g) in [("theta", self.theta), ("theta_dot", self.theta_dot)] {
            let grid = PyDict::new(py);
            grid.set_item("min", g.min)?;
            grid.set_item("max", g.max)?;
            grid.set_item("steps", g.steps)?;
            d.set_item(name, grid)?;
        }
        d.set_item("horizon", self.horizon)?;
        d.set_item("forcing", if self.ramp { "ramp" } else { "none" })?;
        d.set_item("fall_angle", self.fall_angle)?;
        d.set_item("samples", self.samples)?;
        d.set_item("field_steps", self.field_steps)?;
        // Given, or decided by the forcing after the base solve (then left out, as in the
        // service's `inputs`).
        if let Some(t) = self.field_time {
            d.set_item("field_time", t)?;
        }
        Ok(d)
    }
}

fn decode_grid(path: &Path, value: &Bound<'_, PyAny>) -> Decoded<Grid> {
    let (mut min, mut max, mut steps) = (None, None, None);
    for (key, member) in decode::object(path, value, &["min", "max", "steps"])? {
        let at = path.key(&key);
        match key.as_str() {
            "min" => min = Some(decode::required_number(&at, &member)?),
            "max" => max = Some(decode::required_number(&at, &member)?),
            _ => steps = Some(decode::required_count(&at, &member)?),
        }
    }
    Ok(Grid {
        min: min.ok_or_else(|| decode::missing(path, "min"))?,
        max: max.ok_or_else(|| decode::missing(path, "max"))?,
        steps: steps.ok_or_else(|| decode::missing(path, "steps"))?,
    })
}

/// Decodes and validates a `/phase-plane` body (the service's `PreparedPhasePlane::prepare`).
pub fn prepare_phase_plane(body: &Bound<'_, PyAny>) -> Result<PhasePlane, Refused> {
    let m = Members::of(
        body,
        &[
            "params",
            "base",
            "numerics",
            "theta",
            "theta_dot",
            "horizon",
            "forcing",
            "fall_angle",
            "samples",
            "field_steps",
            "field_time",
        ],
    )?;
    let root = Path::root();
    let mut errors = ValidationErrors::default();
    let (given, field) = params_or_base(&m, &mut errors)?;
    let numerics_input =
        decode_numerics(&root.key("numerics"), m.get("numerics")).map_err(refused)?;
    let grid = |name: &str| match m.get(name) {
        Some(v) => decode_grid(&root.key(name), v).map(Some).map_err(refused),
        None => Ok(None),
    };
    let theta = grid("theta")?;
    let theta_dot = grid("theta_dot")?;
    let horizon = number_at(&m, "horizon")?;
    let forcing = match m.get("forcing") {
        Some(v) => decode::choice(&root.key("forcing"), v, &["ramp", "none"]).map_err(refused)?,
        None => None,
    };
    let fall_angle = number_at(&m, "fall_angle")?;
    let samples = count_at(&m, "samples")?;
    let field_steps = count_at(&m, "field_steps")?;
    let field_time = number_at(&m, "field_time")?;

    let input = given.resolve();
    let inputs = validate_inputs(&input, &numerics_input, field, &mut errors);
    let requests::CheckedPortrait {
        theta,
        theta_dot,
        horizon,
        fall_angle,
        samples,
        field_steps,
        field_time,
    } = requests::portrait(
        &requests::Portrait {
            theta,
            theta_dot,
            horizon,
            fall_angle,
            samples,
            field_steps,
            field_time,
        },
        &mut errors,
    );
    let ramp = forcing.as_deref() != Some("none");
    let (params, numerics) = match inputs {
        Some(pair) if errors.0.is_empty() => pair,
        _ => return Err(errors),
    };
    Ok(PhasePlane {
        input,
        numerics_input,
        params,
        numerics,
        theta,
        theta_dot,
        horizon,
        ramp,
        fall_angle,
        samples,
        field_steps,
        field_time,
    })
}

/// A Sobol range as decoded, owned.
#[derive(Debug, Clone)]
pub struct RangeGiven {
    parameter: String,
    normal: bool,
    low: Option<f64>,
    high: Option<f64>,
    mean: Option<f64>,
    sd: Option<f64>,
}

fn decode_range(path: &Path, value: &Bound<'_, PyAny>) -> Decoded<RangeGiven> {
    let mut parameter = None;
    let mut r = RangeGiven {
        parameter: String::new(),
        normal: false,
        low: None,
        high: None,
        mean: None,
        sd: None,
    };
    for (key, member) in decode::object(
        path,
        value,
        &["parameter", "distribution", "low", "high", "mean", "sd"],
    )? {
        let at = path.key(&key);
        match key.as_str() {
            "parameter" => parameter = Some(decode::string(&at, &member)?),
            "distribution" => {
                r.normal =
                    decode::required_choice(&at, &member, &["uniform", "normal"])? == "normal"
            }
            "low" => r.low = decode::number(&at, &member)?,
            "high" => r.high = decode::number(&at, &member)?,
            "mean" => r.mean = decode::number(&at, &member)?,
            _ => r.sd = decode::number(&at, &member)?,
        }
    }
    r.parameter = parameter.ok_or_else(|| decode::missing(path, "parameter"))?;
    Ok(r)
}

/// A validated `/sensitivity` body.
#[derive(Debug, Clone)]
pub struct Sensitivity {
    /// The base point, complete.
    pub input: ParamsInput,
    /// The complete numerics.
    pub numerics_input: NumericsInput,
    /// The base point, validated.
    pub params: Params,
    /// Validated settings.
    pub numerics: Numerics,
    /// The Sobol ranges as given.
    ranges: Vec<RangeGiven>,
    /// The checked study and the request's fields with their defaults.
    pub checked: requests::CheckedSensitivity,
}

impl Sensitivity {
    /// The study to run.
    pub fn study(&self) -> &requests::SensitivityStudy {
        self.checked.study.as_ref().expect("a checked study")
    }

    /// The request with every default filled in, as a body (the fields of the other method
    /// left out).
    pub fn canonical<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let c = &self.checked;
        d.set_item("params", params_dict(py, &self.input)?)?;
        d.set_item("numerics", numerics_dict(py, &self.numerics_input)?)?;
        let sobol = matches!(self.study(), requests::SensitivityStudy::Sobol(_));
        d.set_item("method", if sobol { "sobol" } else { "local" })?;
        let outputs: Vec<&str> = c.outputs.iter().map(|o| o.name()).collect();
        d.set_item("outputs", outputs)?;
        if let Some(inputs) = &c.inputs {
            let names: Vec<&str> = inputs.iter().map(|p| p.name()).collect();
            d.set_item("inputs", names)?;
        }
        if let Some(m) = c.derivatives {
            d.set_item(
                "derivatives",
                match m {
                    Method::Exact => "exact",
                    Method::Differences => "differences",
                },
            )?;
        }
        if sobol {
            let ranges = PyList::empty(py);
            for r in &self.ranges {
                let range = PyDict::new(py);
                range.set_item("parameter", &r.parameter)?;
                range.set_item("distribution", if r.normal { "normal" } else { "uniform" })?;
                for (name, v) in [
                    ("low", r.low),
                    ("high", r.high),
                    ("mean", r.mean),
                    ("sd", r.sd),
                ] {
                    if let Some(v) = v {
                        range.set_item(name, v)?;
                    }
                }
                ranges.append(range)?;
            }
            d.set_item("ranges", ranges)?;
            d.set_item("samples", c.samples)?;
            d.set_item("seed", c.seed)?;
            d.set_item("resamples", c.resamples)?;
        }
        Ok(d)
    }
}

/// Decodes and validates a `/sensitivity` body (the service's `PreparedSensitivity::prepare`,
/// whose checks past decoding are `requests::sensitivity`, called here too).
pub fn prepare_sensitivity(body: &Bound<'_, PyAny>) -> Result<Sensitivity, Refused> {
    let m = Members::of(
        body,
        &[
            "params",
            "numerics",
            "method",
            "outputs",
            "inputs",
            "derivatives",
            "ranges",
            "samples",
            "seed",
            "resamples",
        ],
    )?;
    let root = Path::root();
    let mut given = GivenParams::default();
    let mut numerics_input = NumericsInput::default();
    let mut sobol = false;
    let (mut outputs, mut inputs, mut derivatives, mut ranges) = (None, None, None, None);
    let (mut samples, mut seed, mut resamples) = (None, None, None);
    // Member by member in the body's order: the first wrong type stops, as serde's reading does.
    for (key, member) in &m.0 {
        let at = root.key(key);
        let decoded: Decoded<()> = (|| {
            match key.as_str() {
                "params" => given = decode_params(&at, Some(member))?,
                "numerics" => numerics_input = decode_numerics(&at, Some(member))?,
                "method" => {
                    sobol = decode::required_choice(&at, member, &["local", "sobol"])? == "sobol"
                }
                "outputs" => outputs = decode::strings(&at, member)?,
                "inputs" => inputs = decode::strings(&at, member)?,
                "derivatives" => {
                    derivatives = decode::choice(&at, member, &["exact", "differences"])?.map(|m| {
                        if m == "exact" {
                            Method::Exact
                        } else {
                            Method::Differences
                        }
                    })
                }
                "ranges" => {
                    ranges = match decode::list(&at, member)? {
                        None => None,
                        Some(items) => Some(
                            items
                                .iter()
                                .enumerate()
                                .map(|(i, v)| decode_range(&at.index(i), v))
                                .collect::<Decoded<Vec<_>>>()?,
                        ),
                    }
                }
                "samples" => samples = decode::count(&at, member)?,
                "seed" => seed = decode::unsigned32(&at, member)?,
                _ => resamples = decode::count(&at, member)?,
            }
            Ok(())
        })();
        decoded.map_err(refused)?;
    }
    let input = given.resolve();
    let mut errors = ValidationErrors::default();
    let valid = validate_inputs(&input, &numerics_input, "params", &mut errors);
    let views: Vec<requests::SobolRange<'_>> = ranges
        .iter()
        .flatten()
        .map(|r: &RangeGiven| requests::SobolRange {
            parameter: &r.parameter,
            normal: r.normal,
            low: r.low,
            high: r.high,
            mean: r.mean,
            sd: r.sd,
        })
        .collect();
    let checked = requests::sensitivity(
        &input,
        &requests::Sensitivity {
            sobol,
            outputs: outputs.as_deref(),
            inputs: inputs.as_deref(),
            derivatives,
            ranges: ranges.as_ref().map(|_| views.as_slice()),
            samples,
            seed,
            resamples,
        },
        &mut errors,
    );
    match valid {
        Some((params, numerics)) if errors.0.is_empty() && checked.study.is_some() => {
            Ok(Sensitivity {
                input,
                numerics_input,
                params,
                numerics,
                ranges: ranges.unwrap_or_default(),
                checked,
            })
        }
        _ => Err(errors),
    }
}

/// One optimiser input as decoded.
#[derive(Debug, Clone)]
struct InputGiven {
    parameter: String,
    low: f64,
    high: f64,
}

fn decode_input(path: &Path, value: &Bound<'_, PyAny>) -> Decoded<InputGiven> {
    let (mut parameter, mut low, mut high) = (None, None, None);
    for (key, member) in decode::object(path, value, &["parameter", "low", "high"])? {
        let at = path.key(&key);
        match key.as_str() {
            "parameter" => parameter = Some(decode::string(&at, &member)?),
            "low" => low = Some(decode::required_number(&at, &member)?),
            _ => high = Some(decode::required_number(&at, &member)?),
        }
    }
    Ok(InputGiven {
        parameter: parameter.ok_or_else(|| decode::missing(path, "parameter"))?,
        low: low.ok_or_else(|| decode::missing(path, "low"))?,
        high: high.ok_or_else(|| decode::missing(path, "high"))?,
    })
}

/// One constraint as decoded.
#[derive(Debug, Clone)]
struct ConstraintGiven {
    kind: ConstraintKind,
    tolerance: Option<f64>,
    output: Option<String>,
    relation: Option<Relation>,
    value: Option<f64>,
}

fn decode_constraint(path: &Path, value: &Bound<'_, PyAny>) -> Decoded<ConstraintGiven> {
    let mut kind = None;
    let mut c = ConstraintGiven {
        kind: ConstraintKind::Feasible,
        tolerance: None,
        output: None,
        relation: None,
        value: None,
    };
    for (key, member) in decode::object(
        path,
        value,
        &["kind", "tolerance", "output", "relation", "value"],
    )? {
        let at = path.key(&key);
        match key.as_str() {
            "kind" => {
                kind = Some(
                    match decode::required_choice(
                        &at,
                        &member,
                        &["feasible", "periodic", "output"],
                    )?
                    .as_str()
                    {
                        "feasible" => ConstraintKind::Feasible,
                        "periodic" => ConstraintKind::Periodic,
                        _ => ConstraintKind::Output,
                    },
                )
            }
            "tolerance" => c.tolerance = decode::number(&at, &member)?,
            "output" => {
                c.output = if member.is_none() {
                    None
                } else {
                    Some(decode::string(&at, &member)?)
                }
            }
            "relation" => {
                c.relation = decode::choice(&at, &member, &["<=", ">="])?.map(|r| {
                    if r == "<=" {
                        Relation::AtMost
                    } else {
                        Relation::AtLeast
                    }
                })
            }
            _ => c.value = decode::number(&at, &member)?,
        }
    }
    c.kind = kind.ok_or_else(|| decode::missing(path, "kind"))?;
    Ok(c)
}

/// A validated `/optimize` body.
#[derive(Debug, Clone)]
pub struct Optimize {
    /// The fixed inputs, complete (the optimum is these with the variables set).
    pub input: ParamsInput,
    /// The complete numerics.
    pub numerics_input: NumericsInput,
    /// The fixed inputs, validated.
    pub params: Params,
    /// Validated settings.
    pub numerics: Numerics,
    /// Maximise (else minimise).
    pub maximize: bool,
    /// The checked problem and the request's fields with their defaults.
    pub checked: requests::CheckedOptimize,
}

impl Optimize {
    /// The problem to solve.
    pub fn problem(&self) -> &Problem {
        self.checked.problem.as_ref().expect("a checked problem")
    }

    /// The objective.
    pub fn objective(&self) -> Output {
        self.checked.objective.expect("a checked objective")
    }

    /// The request with every default filled in, as a body.
    pub fn canonical<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let c = &self.checked;
        d.set_item("params", params_dict(py, &self.input)?)?;
        d.set_item("numerics", numerics_dict(py, &self.numerics_input)?)?;
        d.set_item(
            "goal",
            if self.maximize {
                "maximize"
            } else {
                "minimize"
            },
        )?;
        d.set_item("objective", self.objective().name())?;
        let inputs = PyList::empty(py);
        for v in &c.variables {
            let i = PyDict::new(py);
            i.set_item("parameter", v.parameter.name())?;
            i.set_item("low", v.low)?;
            i.set_item("high", v.high)?;
            inputs.append(i)?;
        }
        d.set_item("inputs", inputs)?;
        let constraints = PyList::empty(py);
        for k in &c.constraints {
            let spec = PyDict::new(py);
            match *k {
                Constraint::Feasible => spec.set_item("kind", "feasible")?,
                Constraint::Periodic { tolerance } => {
                    spec.set_item("kind", "periodic")?;
                    spec.set_item("tolerance", tolerance)?;
                }
                Constraint::Output {
                    output,
                    relation,
                    value,
                } => {
                    spec.set_item("kind", "output")?;
                    spec.set_item("output", output.name())?;
                    spec.set_item(
                        "relation",
                        match relation {
                            Relation::AtMost => "<=",
                            Relation::AtLeast => ">=",
                        },
                    )?;
                    spec.set_item("value", value)?;
                }
            }
            constraints.append(spec)?;
        }
        d.set_item("constraints", constraints)?;
        d.set_item("starts", c.starts)?;
        d.set_item("max_evaluations", c.max_evaluations)?;
        d.set_item("xtol", c.xtol)?;
        d.set_item("samples", c.samples)?;
        Ok(d)
    }
}

/// Decodes and validates an `/optimize` body (the service's `PreparedOptimize::prepare`, whose
/// checks past decoding are `requests::optimize`, called here too).
pub fn prepare_optimize(body: &Bound<'_, PyAny>) -> Result<Optimize, Refused> {
    let m = Members::of(
        body,
        &[
            "params",
            "numerics",
            "goal",
            "objective",
            "inputs",
            "constraints",
            "starts",
            "max_evaluations",
            "xtol",
            "samples",
        ],
    )?;
    let root = Path::root();
    let mut given = GivenParams::default();
    let mut numerics_input = NumericsInput::default();
    let mut maximize = false;
    let mut objective = None;
    let mut inputs: Vec<InputGiven> = Vec::new();
    let mut constraints: Vec<ConstraintGiven> = Vec::new();
    let (mut starts, mut max_evaluations, mut xtol, mut samples) = (None, None, None, None);
    // Member by member in the body's order: the first wrong type stops, as serde's reading does.
    for (key, member) in &m.0 {
        let at = root.key(key);
        let decoded: Decoded<()> = (|| {
            match key.as_str() {
                "params" => given = decode_params(&at, Some(member))?,
                "numerics" => numerics_input = decode_numerics(&at, Some(member))?,
                "goal" => {
                    maximize = decode::required_choice(&at, member, &["minimize", "maximize"])?
                        == "maximize"
                }
                "objective" => {
                    objective = if member.is_none() {
                        None
                    } else {
                        Some(decode::string(&at, member)?)
                    }
                }
                "inputs" => {
                    inputs = decode::required_list(&at, member)?
                        .iter()
                        .enumerate()
                        .map(|(i, v)| decode_input(&at.index(i), v))
                        .collect::<Decoded<_>>()?
                }
                "constraints" => {
                    constraints = decode::required_list(&at, member)?
                        .iter()
                        .enumerate()
                        .map(|(i, v)| decode_constraint(&at.index(i), v))
                        .collect::<Decoded<_>>()?
                }
                "starts" => starts = decode::count(&at, member)?,
                "max_evaluations" => max_evaluations = decode::count(&at, member)?,
                "xtol" => xtol = decode::number(&at, member)?,
                _ => samples = decode::count(&at, member)?,
            }
            Ok(())
        })();
        decoded.map_err(refused)?;
    }
    let input = given.resolve();
    let mut errors = ValidationErrors::default();
    let valid = validate_inputs(&input, &numerics_input, "params", &mut errors);
    let input_views: Vec<requests::InputSpec<'_>> = inputs
        .iter()
        .map(|i| requests::InputSpec {
            parameter: &i.parameter,
            low: i.low,
            high: i.high,
        })
        .collect();
    let constraint_views: Vec<requests::ConstraintSpec<'_>> = constraints
        .iter()
        .map(|c| requests::ConstraintSpec {
            kind: c.kind,
            tolerance: c.tolerance,
            output: c.output.as_deref(),
            relation: c.relation,
            value: c.value,
        })
        .collect();
    let checked = requests::optimize(
        &input,
        &requests::Optimize {
            goal: if maximize {
                Goal::Maximize
            } else {
                Goal::Minimize
            },
            objective: objective.as_deref(),
            inputs: &input_views,
            constraints: &constraint_views,
            starts,
            max_evaluations,
            xtol,
            samples,
        },
        &mut errors,
    );
    match valid {
        Some((params, numerics)) if errors.0.is_empty() && checked.problem.is_some() => {
            Ok(Optimize {
                input,
                numerics_input,
                params,
                numerics,
                maximize,
                checked,
            })
        }
        _ => Err(errors),
    }
}
