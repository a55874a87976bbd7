//! `double_support._native`: the solver crate for Python. Each function takes a request body as
//! the Python objects `json.loads` would make of it (the package's Python layer builds them from
//! keyword arguments, the same bodies its HTTP client posts), validates it the way the service
//! does, runs the same solver calls as the service with the GIL released, and returns a result
//! object whose parts are converted to Python on demand.
//!
//! This crate depends on the solver alone: no HTTP, no JSON, no async runtime.

use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyByteArray, PyDict, PyList, PyType};

use double_support_solver::optimize::{self as solver_optimize, Optimum};
use double_support_solver::params::{Parameter, Setting};
use double_support_solver::phase_plane::{Forcing, Portrait, portrait};
use double_support_solver::sweep::SweepPoint;
use double_support_solver::warnings;
use double_support_solver::{Deadline, Model, Sample, Solution, SolveError, SolveOptions};
use double_support_solver::{periodic, shooting, solve as solver_solve, sweep as solver_sweep};
use double_support_solver::{requests, sensitivity, sobol};

mod convert;
mod decode;
mod request;

/// The package's exception classes (double_support/_errors.py), imported once.
fn error_class<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyType>> {
    static INVALID: PyOnceLock<Py<PyType>> = PyOnceLock::new();
    static NO_DSP: PyOnceLock<Py<PyType>> = PyOnceLock::new();
    let cell = if name == "InvalidInput" {
        &INVALID
    } else {
        &NO_DSP
    };
    cell.import(py, "double_support._errors", name).cloned()
}

/// `InvalidInput(errors)` with the service's `[{field, message}]`.
fn invalid_input(py: Python<'_>, errors: request::Refused) -> PyErr {
    let list = PyList::empty(py);
    for e in errors.0 {
        let d = PyDict::new(py);
        let made = d
            .set_item("field", e.field)
            .and_then(|_| d.set_item("message", e.message))
            .and_then(|_| list.append(d));
        if let Err(err) = made {
            return err;
        }
    }
    match error_class(py, "InvalidInput").and_then(|c| c.call1((list,))) {
        Ok(exception) => PyErr::from_value(exception),
        Err(err) => err,
    }
}

/// The solver's failure as the package's exception: `NoDsp(reason)`.
fn solve_error(py: Python<'_>, e: SolveError) -> PyErr {
    match e {
        SolveError::NoDsp(reason) => {
            match error_class(py, "NoDsp").and_then(|c| c.call1((reason,))) {
                Ok(exception) => PyErr::from_value(exception),
                Err(err) => err,
            }
        }
        // No local call has a deadline.
        SolveError::DeadlineExceeded => {
            pyo3::exceptions::PyRuntimeError::new_err("the solver's deadline passed")
        }
    }
}

/// A solved `/solve` request.
#[pyclass(frozen, module = "double_support._native")]
struct NativeSolution {
    request: request::Solve,
    solution: Solution,
    /// The solved parameter and its value, for a periodic request.
    periodic: Option<(&'static str, f64)>,
}

#[pymethods]
impl NativeSolution {
    /// `t_f`, s.
    #[getter]
    fn duration(&self) -> f64 {
        self.solution.duration
    }

    /// `shooting`.
    fn shooting<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        convert::shooting(py, &self.solution)
    }

    /// `summary`.
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        convert::summary(py, &self.solution.summary)
    }

    /// `constraints`.
    fn constraints<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        convert::constraints(py, &self.solution.constraints)
    }

    /// `periodicity`.
    fn periodicity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        convert::periodicity(py, &self.solution)
    }

    /// `epsilon_curve`, or None.
    fn epsilon_curve<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        convert::epsilon_curve(py, &self.solution)
    }

    /// `periodic`, or None.
    fn periodic<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.periodic
            .map(|(parameter, value)| {
                let d = PyDict::new(py);
                d.set_item("parameter", parameter)?;
                d.set_item("value", value)?;
                Ok(d)
            })
            .transpose()
    }

    /// The trajectory: a buffer of doubles, column after column, and the number of samples.
    fn trajectory<'py>(&self, py: Python<'py>) -> (Bound<'py, PyByteArray>, usize) {
        (
            convert::trajectory_buffer(py, &self.solution.trajectory),
            self.solution.trajectory.len(),
        )
    }

    /// The request with every default filled in.
    fn inputs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.request.canonical(py)
    }

    /// What the service warns about in this answer (`double_support_solver::warnings`, which
    /// the service reads too): `[{code, field, message}]`, `field` when one input is at fault.
    fn warnings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let mut found = warnings::of_inputs(&self.request.input, &self.request.params);
        found.extend(warnings::of_solution(&self.solution));
        convert::warnings(py, &found)
    }
}

/// Solves a `/solve` body.
#[pyfunction]
fn solve(py: Python<'_>, body: &Bound<'_, PyAny>) -> PyResult<NativeSolution> {
    let request = request::prepare_solve(body).map_err(|e| invalid_input(py, e))?;
    let deadline = Deadline::default();
    let (solution, periodic) = match request.periodic {
        None => {
            let (params, numerics, options) = (request.params, request.numerics, request.options);
            let solution = py
                .detach(|| solver_solve(&params, &numerics, options, deadline))
                .map_err(|e| solve_error(py, e))?;
            (solution, None)
        }
        Some(parameter) => {
            let (input, numerics, options) = (request.input, request.numerics, request.options);
            let p = py
                .detach(|| {
                    periodic::solve_periodic(&input, parameter, &numerics, options, deadline)
                })
                .map_err(|e| solve_error(py, e))?;
            (p.solution, Some((parameter.name(), p.value)))
        }
    };
    Ok(NativeSolution {
        request,
        solution,
        periodic,
    })
}

/// A solved `/sweep` request.
#[pyclass(frozen, module = "double_support._native")]
struct NativeSweep {
    request: request::Sweep,
    points: Vec<SweepPoint>,
}

#[pymethods]
impl NativeSweep {
    /// `axes`: `[{parameter, values}]`.
    fn axes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for axis in &self.request.axes {
            let d = PyDict::new(py);
            d.set_item("parameter", axis.parameter.name())?;
            d.set_item("values", &axis.values)?;
            list.append(d)?;
        }
        Ok(list)
    }

    /// `shape`: points per axis (for a list of points, their number).
    fn shape(&self) -> Vec<usize> {
        match &self.request.list {
            Some(list) => vec![list.inputs.len()],
            None => self.request.axes.iter().map(|a| a.values.len()).collect(),
        }
    }

    /// `points`, in grid order; with their trajectories when the request asked for them.
    fn points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for p in &self.points {
            list.append(convert::sweep_point(
                py,
                p,
                self.request.include_trajectories,
            )?)?;
        }
        Ok(list)
    }

    /// Every solved point's trajectory stacked (long form): a buffer of doubles, column after
    /// column, the number of rows, and the point of each row.
    fn trajectories<'py>(&self, py: Python<'py>) -> (Bound<'py, PyByteArray>, usize, Vec<usize>) {
        let mut samples: Vec<Sample> = Vec::new();
        let mut point = Vec::new();
        if self.request.include_trajectories {
            for (i, p) in self.points.iter().enumerate() {
                if let Ok(s) = &p.result {
                    samples.extend_from_slice(&s.trajectory);
                    point.extend(std::iter::repeat_n(i, s.trajectory.len()));
                }
            }
        }
        (
            convert::trajectory_buffer(py, &samples),
            samples.len(),
            point,
        )
    }

    /// The request with every default filled in.
    fn inputs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.request.canonical(py)
    }
}

/// Solves a `/sweep` body, the points in parallel on the solver's threads.
#[pyfunction]
fn sweep(py: Python<'_>, body: &Bound<'_, PyAny>) -> PyResult<NativeSweep> {
    let request = request::prepare_sweep(body).map_err(|e| invalid_input(py, e))?;
    let options = SolveOptions {
        samples: if request.include_trajectories {
            request.samples
        } else {
            2
        },
        epsilon_curve: 0,
    };
    let points = py
        .detach(|| match &request.list {
            None => solver_sweep::sweep(
                &request.base,
                &request.axes,
                &request.numerics,
                options,
                Deadline::default(),
            ),
            Some(list) => solver_sweep::solve_each(
                &list.inputs,
                &request.numerics,
                options,
                Deadline::default(),
            )
            .map(|solved| {
                solved
                    .into_iter()
                    .zip(list.values.iter().cloned())
                    .map(|(s, values)| SweepPoint {
                        values,
                        result: s.result,
                        warnings: s.warnings,
                    })
                    .collect()
            }),
        })
        .map_err(|e| solve_error(py, e))?;
    Ok(NativeSweep { request, points })
}

/// A drawn `/phase-plane` portrait.
#[pyclass(frozen, module = "double_support._native")]
struct NativePortrait {
    request: request::PhasePlane,
    portrait: Portrait,
}

#[pymethods]
impl NativePortrait {
    /// The response's parts: `theta_target`, `ramp_duration`, `trajectories`, `vector_field`,
    /// `nullclines`, `equilibria`.
    fn response<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        convert::portrait(py, &self.portrait)
    }

    /// The request with every default filled in.
    fn inputs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.request.canonical(py)
    }
}

/// Draws a `/phase-plane` body: for the ramp, the base case is solved first for its duration
/// (the service's `run`).
#[pyfunction]
fn phase_plane(py: Python<'_>, body: &Bound<'_, PyAny>) -> PyResult<NativePortrait> {
    let request = request::prepare_phase_plane(body).map_err(|e| invalid_input(py, e))?;
    let model = Model::new(request.params);
    let numerics = request.numerics;
    let deadline = Deadline::default();
    let drawn = py.detach(|| {
        let (forcing, default_field_time) = if request.ramp {
            let shot = shooting::shoot(&model, &numerics, deadline).map_err(|e| match e {
                SolveError::NoDsp(reason) => SolveError::NoDsp(format!(
                    "forcing \"ramp\" needs the DSP duration of params, and there is none: {reason}"
                )),
                other => other,
            })?;
            let duration = shot.solution.duration;
            (
                Forcing::Ramp { duration },
                (duration / 2.0).min(request.horizon),
            )
        } else {
            (Forcing::Unforced, 0.0)
        };
        let spec = request.spec(forcing, request.field_time.unwrap_or(default_field_time));
        portrait(&model, &spec, &numerics, deadline)
    });
    let portrait = drawn.map_err(|e| solve_error(py, e))?;
    Ok(NativePortrait { request, portrait })
}

/// A `/sensitivity` study done.
#[pyclass(frozen, module = "double_support._native")]
struct NativeSensitivity {
    request: request::Sensitivity,
    answer: StudyAnswer,
}

/// What a study gave.
enum StudyAnswer {
    Local(Box<sensitivity::Local>),
    Sobol(sobol::SobolResult),
}

#[pymethods]
impl NativeSensitivity {
    /// The answer's parts: `method`, `local` or `sobol`, `units`.
    fn response<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        match (&self.answer, self.request.study()) {
            (StudyAnswer::Local(local), _) => {
                d.set_item("method", "local")?;
                d.set_item("local", convert::local_answer(py, local)?)?;
                d.set_item("units", convert::sensitivity_units(py, false)?)?;
            }
            (StudyAnswer::Sobol(result), requests::SensitivityStudy::Sobol(study)) => {
                d.set_item("method", "sobol")?;
                let seed = self.request.checked.seed.unwrap_or(requests::SEED);
                d.set_item("sobol", convert::sobol_answer(py, study, seed, result)?)?;
                d.set_item("units", convert::sensitivity_units(py, true)?)?;
            }
            (StudyAnswer::Sobol(_), requests::SensitivityStudy::Local(..)) => {
                unreachable!("a Sobol answer comes of a Sobol study")
            }
        }
        Ok(d)
    }

    /// What the service warns about in the base point's inputs: `[{code, field, message}]`.
    fn warnings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let found = warnings::of_inputs(&self.request.input, &self.request.params);
        convert::warnings(py, &found)
    }

    /// The request with every default filled in.
    fn inputs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.request.canonical(py)
    }
}

/// Runs a `/sensitivity` body: local derivatives or Sobol indices (GIL released; the Sobol
/// design's solves in parallel on the solver's threads).
#[pyfunction(name = "sensitivity")]
fn sensitivity_study(py: Python<'_>, body: &Bound<'_, PyAny>) -> PyResult<NativeSensitivity> {
    let request = request::prepare_sensitivity(body).map_err(|e| invalid_input(py, e))?;
    let numerics = request.numerics;
    let answer = py
        .detach(|| match request.study() {
            requests::SensitivityStudy::Local(study, method) => {
                sensitivity::local(study, &numerics, *method, Deadline::default())
                    .map(|l| StudyAnswer::Local(Box::new(l)))
            }
            requests::SensitivityStudy::Sobol(study) => {
                sobol::sobol(study, &numerics, Deadline::default()).map(StudyAnswer::Sobol)
            }
        })
        .map_err(|e| solve_error(py, e))?;
    Ok(NativeSensitivity { request, answer })
}

/// An `/optimize` problem solved.
#[pyclass(frozen, module = "double_support._native")]
struct NativeOptimum {
    request: request::Optimize,
    optimum: Optimum,
    /// The `/solve` answer at the optimum.
    solution: Py<NativeSolution>,
}

#[pymethods]
impl NativeOptimum {
    /// The answer's parts but `solution`, `warnings` and `meta`.
    fn response<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        convert::optimum(
            py,
            &self.optimum,
            self.request.maximize,
            self.request.objective(),
            &self.request.checked.variables,
        )
    }

    /// The solution at the optimum, as `solve()` returns it (its `inputs` the `/solve` request
    /// that gives it).
    fn solution(&self, py: Python<'_>) -> Py<NativeSolution> {
        self.solution.clone_ref(py)
    }

    /// What the service warns about in the fixed inputs: `[{code, field, message}]` (the
    /// optimum's own are the solution's).
    fn warnings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let found = warnings::of_inputs(&self.request.input, &self.request.params);
        convert::warnings(py, &found)
    }

    /// The request with every default filled in.
    fn inputs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.request.canonical(py)
    }
}

/// Runs an `/optimize` body: COBYLA from every start (GIL released), then the full solution at
/// the optimum.
#[pyfunction]
fn optimize(py: Python<'_>, body: &Bound<'_, PyAny>) -> PyResult<NativeOptimum> {
    let request = request::prepare_optimize(body).map_err(|e| invalid_input(py, e))?;
    let options = SolveOptions {
        samples: request.checked.samples,
        epsilon_curve: 0,
    };
    let optimum = py
        .detach(|| {
            solver_optimize::optimize(
                request.problem(),
                &request.numerics,
                options,
                Deadline::default(),
            )
        })
        .map_err(|e| solve_error(py, e))?;
    let mut input = request.input;
    for (p, x) in &optimum.inputs {
        p.set(&mut input, *x);
    }
    let solution = NativeSolution {
        request: request::Solve {
            input,
            numerics_input: request.numerics_input,
            params: optimum.solution.params,
            numerics: request.numerics,
            options,
            periodic: None,
        },
        solution: optimum.solution.clone(),
        periodic: None,
    };
    Ok(NativeOptimum {
        solution: Py::new(py, solution)?,
        request,
        optimum,
    })
}

/// The complete request (every default filled in) of a body for `endpoint` (`solve`, `sweep`
/// `phase_plane`, `sensitivity` or `optimize`), without running it.
#[pyfunction]
fn canonical<'py>(
    py: Python<'py>,
    endpoint: &str,
    body: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let refused = |e| invalid_input(py, e);
    match endpoint {
        "solve" => request::prepare_solve(body).map_err(refused)?.canonical(py),
        "sweep" => request::prepare_sweep(body).map_err(refused)?.canonical(py),
        "phase_plane" => request::prepare_phase_plane(body)
            .map_err(refused)?
            .canonical(py),
        "sensitivity" => request::prepare_sensitivity(body)
            .map_err(refused)?
            .canonical(py),
        "optimize" => request::prepare_optimize(body)
            .map_err(refused)?
            .canonical(py),
        other => Err(pyo3::exceptions::PyValueError::new_err(format!(
            "no endpoint {other:?}"
        ))),
    }
}

/// Seconds per solve of a `/solve` body, the solver called `repeats` times from Rust with the
/// GIL released: the floor under `solve()`'s time, for `python/bench.py`. With `duration_only`,
/// the shooting alone (the duration, as the peers compute it: no summary, work or trajectory).
#[pyfunction]
#[pyo3(signature = (body, repeats, duration_only = false))]
fn bench_solve(
    py: Python<'_>,
    body: &Bound<'_, PyAny>,
    repeats: usize,
    duration_only: bool,
) -> PyResult<f64> {
    let r = request::prepare_solve(body).map_err(|e| invalid_input(py, e))?;
    let (params, numerics, options) = (r.params, r.numerics, r.options);
    let seconds = py.detach(|| {
        let start = std::time::Instant::now();
        for _ in 0..repeats.max(1) {
            if duration_only {
                let model = Model::new(*std::hint::black_box(&params));
                let shot = shooting::shoot(&model, &numerics, Deadline::default());
                std::hint::black_box(shot.map(|s| s.solution.duration).ok());
            } else {
                let s = solver_solve(
                    std::hint::black_box(&params),
                    &numerics,
                    options,
                    Deadline::default(),
                );
                std::hint::black_box(s.ok());
            }
        }
        start.elapsed().as_secs_f64()
    });
    Ok(seconds / repeats.max(1) as f64)
}

/// Seconds per sweep of a `/sweep` body run from Rust `repeats` times (GIL released).
#[pyfunction]
fn bench_sweep(py: Python<'_>, body: &Bound<'_, PyAny>, repeats: usize) -> PyResult<f64> {
    let r = request::prepare_sweep(body).map_err(|e| invalid_input(py, e))?;
    let options = SolveOptions {
        samples: if r.include_trajectories { r.samples } else { 2 },
        epsilon_curve: 0,
    };
    let seconds = py.detach(|| {
        let start = std::time::Instant::now();
        for _ in 0..repeats.max(1) {
            let points = solver_sweep::sweep(
                std::hint::black_box(&r.base),
                &r.axes,
                &r.numerics,
                options,
                Deadline::default(),
            );
            std::hint::black_box(points.ok());
        }
        start.elapsed().as_secs_f64()
    });
    Ok(seconds / repeats.max(1) as f64)
}

/// The physical inputs: `(name, unit, paper value or None, range, description)` each.
#[pyfunction]
fn parameters() -> Vec<(
    &'static str,
    &'static str,
    Option<f64>,
    String,
    &'static str,
)> {
    Parameter::ALL
        .iter()
        .map(|p| {
            (
                p.name(),
                p.range().unit,
                p.paper_value(),
                p.range().describe(),
                p.description(),
            )
        })
        .collect()
}

/// The numerical settings with a real value: `(name, unit, default, range, description)` each.
#[pyfunction]
fn settings() -> Vec<(&'static str, &'static str, f64, String, &'static str)> {
    Setting::ALL
        .iter()
        .map(|s| {
            (
                s.name(),
                s.range().unit,
                s.default_value(),
                s.range().describe(),
                s.description(),
            )
        })
        .collect()
}

/// The trajectory's columns: `(name, unit)` each, in order.
#[pyfunction]
fn trajectory_columns() -> Vec<(&'static str, &'static str)> {
    Sample::COLUMNS.to_vec()
}

/// The solver in Rust: `solve`, `sweep`, `phase_plane`, `sensitivity` and `optimize` take
/// request bodies.
#[pymodule(name = "_native")]
mod native {
    use pyo3::prelude::*;

    #[pymodule_export]
    use super::{
        NativeOptimum, NativePortrait, NativeSensitivity, NativeSolution, NativeSweep, bench_solve,
        bench_sweep, canonical, optimize, parameters, phase_plane, sensitivity_study, settings,
        solve, sweep, trajectory_columns,
    };

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        m.add("__version__", env!("CARGO_PKG_VERSION"))
    }
}
