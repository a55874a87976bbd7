//! The solver's results as Python objects in the wire's shape and names: the dicts `json.loads`
//! would make of the service's response (the Python tests hold the two equal to the last bit,
//! key for key), except that a trajectory's columns travel as one buffer of doubles for numpy.

use pyo3::intern;
use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyDict, PyList};

use double_support_solver::optimize::{Optimum, Outcome as OptimizeOutcome, Stop, Variable};
use double_support_solver::phase_plane::{EquilibriumKind, Outcome, Portrait};
use double_support_solver::requests;
use double_support_solver::sensitivity::{self, Derivation};
use double_support_solver::sobol::{SobolResult, SobolStudy};
use double_support_solver::solution::{self, Leg};
use double_support_solver::study::Output;
use double_support_solver::sweep::SweepPoint;
use double_support_solver::{Sample, Solution, TrialEnd};

type Dict<'py> = PyResult<Bound<'py, PyDict>>;

/// `leg` on the wire.
fn leg(l: Leg) -> &'static str {
    match l {
        Leg::Rear => "rear",
        Leg::Front => "front",
    }
}

/// A trial's `outcome` in the ε(t_f) curve.
fn trial_outcome(e: TrialEnd) -> &'static str {
    match e {
        TrialEnd::Reached | TrialEnd::Crossed(_) => "reached",
        TrialEnd::TurnedBack(_) => "turned_back",
        TrialEnd::Flattened(_) => "flattened",
        TrialEnd::Failed(_) => "failed",
    }
}

fn work_split<'py>(py: Python<'py>, w: &solution::WorkSplit) -> Dict<'py> {
    let d = PyDict::new(py);
    d.set_item(intern!(py, "positive"), w.positive)?;
    d.set_item(intern!(py, "negative"), w.negative)?;
    d.set_item(intern!(py, "net"), w.net)?;
    Ok(d)
}

/// `summary`.
pub fn summary<'py>(py: Python<'py>, s: &solution::Summary) -> Dict<'py> {
    let d = PyDict::new(py);
    d.set_item(intern!(py, "force_rear_start"), s.force_rear_start)?;
    d.set_item(intern!(py, "force_rear_end"), s.force_rear_end)?;
    d.set_item(intern!(py, "force_rear_min"), s.force_rear_min)?;
    d.set_item(intern!(py, "force_rear_max"), s.force_rear_max)?;
    d.set_item(intern!(py, "force_front_end"), s.force_front_end)?;
    let fit = PyDict::new(py);
    fit.set_item(intern!(py, "slope"), s.force_rear_fit.slope)?;
    fit.set_item(intern!(py, "intercept"), s.force_rear_fit.intercept)?;
    fit.set_item(intern!(py, "adjusted_r2"), s.force_rear_fit.adjusted_r2)?;
    fit.set_item(intern!(py, "r2"), s.force_rear_fit.r2)?;
    d.set_item(intern!(py, "force_rear_fit"), fit)?;
    d.set_item(intern!(py, "theta_rear_end"), s.theta_rear_end)?;
    d.set_item(intern!(py, "theta_front_start"), s.theta_front_start)?;
    d.set_item(intern!(py, "theta_dot_front_end"), s.theta_dot_front_end)?;
    d.set_item(intern!(py, "displacement"), s.displacement)?;
    d.set_item(intern!(py, "speed_start"), s.speed_start)?;
    d.set_item(intern!(py, "speed_end"), s.speed_end)?;
    d.set_item(intern!(py, "speed_mean"), s.speed_mean)?;
    let work = PyDict::new(py);
    work.set_item(intern!(py, "rear"), work_split(py, &s.work.rear)?)?;
    work.set_item(intern!(py, "front"), work_split(py, &s.work.front)?)?;
    work.set_item(intern!(py, "total"), work_split(py, &s.work.total)?)?;
    work.set_item(
        intern!(py, "combined_limbs"),
        work_split(py, &s.work.combined_limbs)?,
    )?;
    d.set_item(intern!(py, "work"), work)?;
    d.set_item(
        intern!(py, "kinetic_energy_change"),
        s.kinetic_energy_change,
    )?;
    Ok(d)
}

/// `constraints`.
pub fn constraints<'py>(py: Python<'py>, c: &solution::Constraints) -> Dict<'py> {
    let d = PyDict::new(py);
    d.set_item(intern!(py, "feasible"), c.feasible)?;
    let u = PyDict::new(py);
    u.set_item(intern!(py, "ok"), c.unilateral.ok)?;
    u.set_item(
        intern!(py, "min_normal_force"),
        c.unilateral.min_normal_force,
    )?;
    u.set_item(intern!(py, "leg"), leg(c.unilateral.leg))?;
    u.set_item(intern!(py, "time"), c.unilateral.time)?;
    u.set_item(intern!(py, "threshold"), c.unilateral.threshold)?;
    u.set_item(intern!(py, "margin"), c.unilateral.margin)?;
    d.set_item(intern!(py, "unilateral"), u)?;
    let f = PyDict::new(py);
    f.set_item(intern!(py, "ok"), c.friction.ok)?;
    f.set_item(intern!(py, "max_ratio"), c.friction.max_ratio)?;
    f.set_item(intern!(py, "leg"), leg(c.friction.leg))?;
    f.set_item(intern!(py, "time"), c.friction.time)?;
    f.set_item(intern!(py, "coefficient"), c.friction.coefficient)?;
    f.set_item(intern!(py, "margin"), c.friction.margin)?;
    d.set_item(intern!(py, "friction"), f)?;
    d.set_item(intern!(py, "verdict"), &c.verdict)?;
    Ok(d)
}

/// `shooting`.
pub fn shooting<'py>(py: Python<'py>, s: &Solution) -> Dict<'py> {
    let d = PyDict::new(py);
    d.set_item(intern!(py, "roots"), &s.shooting.roots)?;
    d.set_item(intern!(py, "residual"), s.shooting.residual)?;
    d.set_item(intern!(py, "iterations"), s.shooting.iterations)?;
    d.set_item(intern!(py, "scan_points"), s.shooting.scan_points)?;
    Ok(d)
}

/// `periodicity`.
pub fn periodicity<'py>(py: Python<'py>, s: &Solution) -> Dict<'py> {
    let d = PyDict::new(py);
    d.set_item(intern!(py, "speed_mismatch"), s.speed_mismatch)?;
    Ok(d)
}

/// `epsilon_curve`, when there is one.
pub fn epsilon_curve<'py>(py: Python<'py>, s: &Solution) -> PyResult<Option<Bound<'py, PyDict>>> {
    if s.epsilon_curve.is_empty() {
        return Ok(None);
    }
    let d = PyDict::new(py);
    let curve = &s.epsilon_curve;
    d.set_item(
        intern!(py, "duration"),
        curve.iter().map(|p| p.duration).collect::<Vec<_>>(),
    )?;
    d.set_item(
        intern!(py, "epsilon"),
        curve.iter().map(|p| p.epsilon).collect::<Vec<_>>(),
    )?;
    d.set_item(
        intern!(py, "outcome"),
        curve
            .iter()
            .map(|p| trial_outcome(p.end))
            .collect::<Vec<_>>(),
    )?;
    Ok(Some(d))
}

/// The trajectory as one buffer of native-endian doubles, column after column in
/// [`Sample::COLUMNS`] order, each `samples.len()` long.
pub fn trajectory_buffer<'py>(py: Python<'py>, samples: &[Sample]) -> Bound<'py, PyByteArray> {
    let columns = Sample::COLUMNS.len();
    let mut bytes = Vec::with_capacity(columns * samples.len() * 8);
    let rows: Vec<[f64; 22]> = samples.iter().map(Sample::values).collect();
    for column in 0..columns {
        for row in &rows {
            bytes.extend_from_slice(&row[column].to_ne_bytes());
        }
    }
    PyByteArray::new(py, &bytes)
}

/// A trajectory as the wire's columnar object of lists.
pub fn trajectory_lists<'py>(py: Python<'py>, samples: &[Sample]) -> Dict<'py> {
    let d = PyDict::new(py);
    let rows: Vec<[f64; 22]> = samples.iter().map(Sample::values).collect();
    for (i, (name, _)) in Sample::COLUMNS.iter().enumerate() {
        d.set_item(*name, rows.iter().map(|r| r[i]).collect::<Vec<_>>())?;
    }
    Ok(d)
}

/// One sweep point, as the wire has it; its trajectory when `with_trajectory`.
pub fn sweep_point<'py>(py: Python<'py>, p: &SweepPoint, with_trajectory: bool) -> Dict<'py> {
    let d = PyDict::new(py);
    // The wire's `values` is an ordered map: by name.
    let mut values: Vec<(&str, f64)> = p.values.iter().map(|(k, v)| (k.name(), *v)).collect();
    values.sort_by(|a, b| a.0.cmp(b.0));
    let v = PyDict::new(py);
    for (name, value) in values {
        v.set_item(name, value)?;
    }
    d.set_item(intern!(py, "values"), v)?;
    match &p.result {
        Ok(s) => {
            d.set_item(intern!(py, "status"), "ok")?;
            d.set_item(intern!(py, "duration"), s.duration)?;
            d.set_item(intern!(py, "summary"), summary(py, &s.summary)?)?;
            d.set_item(intern!(py, "constraints"), constraints(py, &s.constraints)?)?;
            d.set_item(intern!(py, "periodicity"), periodicity(py, s)?)?;
            if with_trajectory {
                d.set_item(
                    intern!(py, "trajectory"),
                    trajectory_lists(py, &s.trajectory)?,
                )?;
            }
        }
        Err(reason) => {
            d.set_item(intern!(py, "status"), "no_solution")?;
            d.set_item(intern!(py, "error"), reason)?;
        }
    }
    if !p.warnings.is_empty() {
        d.set_item(intern!(py, "warnings"), warnings(py, &p.warnings)?)?;
    }
    Ok(d)
}

/// Warnings as the service writes them: `[{code, field, message}]`, `field` when one input is
/// at fault.
pub fn warnings<'py>(
    py: Python<'py>,
    found: &[double_support_solver::Warning],
) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for w in found {
        let d = PyDict::new(py);
        d.set_item("code", w.code.code())?;
        if let Some(p) = w.parameter {
            d.set_item("field", format!("params.{}", p.name()))?;
        }
        d.set_item("message", &w.message)?;
        list.append(d)?;
    }
    Ok(list)
}

/// The whole portrait, as the wire has it (without `meta`).
pub fn portrait<'py>(py: Python<'py>, p: &Portrait) -> Dict<'py> {
    let d = PyDict::new(py);
    d.set_item(intern!(py, "theta_target"), p.theta_target)?;
    if let Some(duration) = p.ramp_duration {
        d.set_item(intern!(py, "ramp_duration"), duration)?;
    }
    let trajectories = PyList::empty(py);
    for t in &p.trajectories {
        let item = PyDict::new(py);
        item.set_item(intern!(py, "theta_start"), t.theta_start)?;
        item.set_item(intern!(py, "theta_dot_start"), t.theta_dot_start)?;
        item.set_item(
            intern!(py, "outcome"),
            match t.outcome {
                Outcome::ReachesTarget => "reaches_target",
                Outcome::TurnsBack => "turns_back",
                Outcome::Falls => "falls",
                Outcome::Horizon => "horizon",
            },
        )?;
        item.set_item(intern!(py, "end_time"), t.end_time)?;
        item.set_item(
            intern!(py, "acceleration_sign_changes"),
            t.acceleration_sign_changes,
        )?;
        item.set_item(intern!(py, "t"), &t.t)?;
        item.set_item(intern!(py, "theta"), &t.theta)?;
        item.set_item(intern!(py, "theta_dot"), &t.theta_dot)?;
        trajectories.append(item)?;
    }
    d.set_item(intern!(py, "trajectories"), trajectories)?;
    let field = PyDict::new(py);
    field.set_item(intern!(py, "time"), p.field_time)?;
    field.set_item(
        intern!(py, "theta"),
        p.vector_field.iter().map(|a| a.theta).collect::<Vec<_>>(),
    )?;
    field.set_item(
        intern!(py, "theta_dot"),
        p.vector_field
            .iter()
            .map(|a| a.theta_dot)
            .collect::<Vec<_>>(),
    )?;
    field.set_item(
        intern!(py, "theta_ddot"),
        p.vector_field
            .iter()
            .map(|a| a.theta_ddot)
            .collect::<Vec<_>>(),
    )?;
    d.set_item(intern!(py, "vector_field"), field)?;
    let nullclines = PyList::empty(py);
    for line in &p.nullclines {
        let item = PyDict::new(py);
        item.set_item(
            intern!(py, "theta"),
            line.iter().map(|(t, _)| *t).collect::<Vec<_>>(),
        )?;
        item.set_item(
            intern!(py, "theta_dot"),
            line.iter().map(|(_, w)| *w).collect::<Vec<_>>(),
        )?;
        nullclines.append(item)?;
    }
    d.set_item(intern!(py, "nullclines"), nullclines)?;
    let equilibria = PyList::empty(py);
    for e in &p.equilibria {
        let item = PyDict::new(py);
        item.set_item(intern!(py, "theta"), e.theta)?;
        item.set_item(intern!(py, "theta_dot"), e.theta_dot)?;
        item.set_item(
            intern!(py, "kind"),
            match e.kind {
                EquilibriumKind::Saddle => "saddle",
                EquilibriumKind::Center => "center",
                EquilibriumKind::FlatLimit => "flat_limit",
            },
        )?;
        equilibria.append(item)?;
    }
    d.set_item(intern!(py, "equilibria"), equilibria)?;
    Ok(d)
}

/// `local` of a `/sensitivity` answer: `duration`, `rows` (one per input × output, input-major),
/// `solves`, `integrations`.
pub fn local_answer<'py>(py: Python<'py>, local: &sensitivity::Local) -> Dict<'py> {
    let rows = PyList::empty(py);
    for e in &local.entries {
        let x = local
            .inputs
            .iter()
            .find(|(p, _)| *p == e.input)
            .map_or(0.0, |(_, v)| *v);
        let y = local
            .outputs
            .iter()
            .find(|(o, _)| *o == e.output)
            .map_or(0.0, |(_, v)| *v);
        let r = PyDict::new(py);
        r.set_item("input", e.input.name())?;
        r.set_item("output", e.output.name())?;
        r.set_item("input_value", x)?;
        r.set_item("output_value", y)?;
        r.set_item("derivative", e.derivative)?;
        r.set_item("error", e.error)?;
        r.set_item(
            "derivative_unit",
            requests::derivative_unit(e.output, e.input),
        )?;
        // Absent where `x` or `y` is zero, as the answer leaves it out.
        if let Some(v) = e.elasticity {
            r.set_item("elasticity", v)?;
        }
        if let Some(v) = e.elasticity_error {
            r.set_item("elasticity_error", v)?;
        }
        r.set_item(
            "derivation",
            match e.derivation {
                Derivation::Variational => "variational",
                Derivation::Kink => "kink",
                Derivation::Differences => "differences",
            },
        )?;
        rows.append(r)?;
    }
    let d = PyDict::new(py);
    d.set_item("duration", local.base.duration)?;
    d.set_item("rows", rows)?;
    d.set_item("solves", local.solves)?;
    d.set_item("integrations", local.integrations)?;
    Ok(d)
}

/// `sobol` of a `/sensitivity` answer: the design's counts, each output's mean and variance, and
/// one row per input × output that varies, input-major.
pub fn sobol_answer<'py>(
    py: Python<'py>,
    study: &SobolStudy,
    seed: u32,
    result: &SobolResult,
) -> Dict<'py> {
    let outputs = PyList::empty(py);
    for o in &result.outputs {
        let d = PyDict::new(py);
        d.set_item("output", o.output.name())?;
        d.set_item("mean", o.mean)?;
        d.set_item("variance", o.variance)?;
        d.set_item("constant", o.indices.is_none())?;
        outputs.append(d)?;
    }
    let rows = PyList::empty(py);
    for (k, input) in study.inputs().iter().enumerate() {
        for o in &result.outputs {
            if let Some(indices) = &o.indices {
                let ix = indices[k];
                let r = PyDict::new(py);
                r.set_item("input", input.parameter.name())?;
                r.set_item("output", o.output.name())?;
                r.set_item("first", ix.first)?;
                r.set_item("first_low", ix.first_interval.0)?;
                r.set_item("first_high", ix.first_interval.1)?;
                r.set_item("total", ix.total)?;
                r.set_item("total_low", ix.total_interval.0)?;
                r.set_item("total_high", ix.total_interval.1)?;
                rows.append(r)?;
            }
        }
    }
    let d = PyDict::new(py);
    d.set_item("samples", study.samples())?;
    d.set_item("seed", seed)?;
    d.set_item("evaluations", result.evaluations)?;
    d.set_item("failed_evaluations", result.failed_evaluations)?;
    d.set_item("rows_used", result.rows_used)?;
    d.set_item("rows_left_out", result.rows_left_out)?;
    d.set_item("outputs", outputs)?;
    d.set_item("rows", rows)?;
    Ok(d)
}

/// The `units` of a `/sensitivity` answer.
pub fn sensitivity_units<'py>(py: Python<'py>, sobol: bool) -> Dict<'py> {
    let d = PyDict::new(py);
    if sobol {
        for field in [
            "first",
            "first_low",
            "first_high",
            "total",
            "total_low",
            "total_high",
        ] {
            d.set_item(format!("sobol.rows.{field}"), "1")?;
        }
    } else {
        d.set_item("local.duration", "s")?;
        d.set_item("local.rows.elasticity", "1")?;
        d.set_item("local.rows.elasticity_error", "1")?;
    }
    Ok(d)
}

/// A start's `stop`: `{reason, description}`.
fn stop<'py>(py: Python<'py>, s: Stop) -> Dict<'py> {
    let d = PyDict::new(py);
    d.set_item(
        "reason",
        match s {
            Stop::StepTolerance => "step_tolerance",
            Stop::ObjectiveTolerance => "objective_tolerance",
            Stop::EvaluationBudget => "evaluation_budget",
            Stop::Roundoff => "roundoff",
            Stop::Failed => "failed",
            Stop::Deadline => "deadline",
        },
    )?;
    d.set_item("description", s.describe())?;
    Ok(d)
}

/// An `/optimize` answer but its `solution` (an object of its own), `warnings` and `meta`:
/// `outcome`, `infeasible`, `goal`, `objective`, `optimum`, `constraints`, `iterations`,
/// `evaluations`, `stop`, `starts`, `path` and `units`.
pub fn optimum<'py>(
    py: Python<'py>,
    o: &Optimum,
    maximize: bool,
    objective: Output,
    variables: &[Variable],
) -> Dict<'py> {
    let d = PyDict::new(py);
    match &o.outcome {
        OptimizeOutcome::Optimal => d.set_item("outcome", "optimal")?,
        OptimizeOutcome::Infeasible { constraint, margin } => {
            d.set_item("outcome", "infeasible")?;
            let i = PyDict::new(py);
            i.set_item("constraint", constraint)?;
            i.set_item("margin", *margin)?;
            d.set_item("infeasible", i)?;
        }
    }
    d.set_item("goal", if maximize { "maximize" } else { "minimize" })?;
    let value = PyDict::new(py);
    value.set_item("output", objective.name())?;
    value.set_item("value", o.objective)?;
    value.set_item("unit", requests::output_unit(objective))?;
    d.set_item("objective", value)?;
    let optimum = PyList::empty(py);
    for ((p, x), v) in o.inputs.iter().zip(variables) {
        let i = PyDict::new(py);
        i.set_item("parameter", p.name())?;
        i.set_item("value", *x)?;
        i.set_item(
            "at_bound",
            (x - v.low).abs() <= 1e-9 * (v.high - v.low)
                || (v.high - x).abs() <= 1e-9 * (v.high - v.low),
        )?;
        optimum.append(i)?;
    }
    d.set_item("optimum", optimum)?;
    let constraints = PyList::empty(py);
    for c in &o.constraints {
        let a = PyDict::new(py);
        a.set_item("name", &c.name)?;
        a.set_item("value", c.value)?;
        a.set_item("margin", c.margin)?;
        a.set_item("met", c.met)?;
        constraints.append(a)?;
    }
    d.set_item("constraints", constraints)?;
    d.set_item("iterations", o.iterations)?;
    d.set_item("evaluations", o.evaluations)?;
    d.set_item("stop", stop(py, o.stop)?)?;
    let starts = PyList::empty(py);
    for s in &o.starts {
        let a = PyDict::new(py);
        a.set_item("from", &s.from)?;
        a.set_item("to", &s.to)?;
        if let Some(v) = s.objective {
            a.set_item("objective", v)?;
        }
        a.set_item("feasible", s.feasible)?;
        a.set_item("evaluations", s.evaluations)?;
        a.set_item("stop", stop(py, s.stop)?)?;
        starts.append(a)?;
    }
    d.set_item("starts", starts)?;
    let path = PyDict::new(py);
    path.set_item("start", o.path.iter().map(|p| p.start).collect::<Vec<_>>())?;
    path.set_item(
        "inputs",
        o.path.iter().map(|p| p.inputs.clone()).collect::<Vec<_>>(),
    )?;
    path.set_item(
        "objective",
        o.path.iter().map(|p| p.objective).collect::<Vec<_>>(),
    )?;
    path.set_item(
        "feasible",
        o.path.iter().map(|p| p.feasible).collect::<Vec<_>>(),
    )?;
    d.set_item("path", path)?;
    let units = PyDict::new(py);
    units.set_item("objective.value", requests::output_unit(objective))?;
    for v in variables {
        units.set_item(
            format!("optimum.{}", v.parameter.name()),
            requests::input_unit(v.parameter),
        )?;
    }
    d.set_item("units", units)?;
    Ok(d)
}
