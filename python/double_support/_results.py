"""What the calls return: :class:`Solution`, :class:`Sweep`, :class:`PhasePlane`, the studies and
:class:`Gait`.

Each wraps either the extension's result (converted to Python the first time a part is read) or a
response of the HTTP API (``Client``), and shows both the same way: the parts of the response by
their JSON names, arrays as numpy arrays, tables as pandas DataFrames.
"""

from __future__ import annotations

import math
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from . import _native

#: The columns of the answers' tables, as the rows' JSON and the CSV name them (the wire crate's).
_TABLES: Dict[str, Tuple[str, ...]] = {name: tuple(cols) for name, cols in _native.table_columns()}

#: The trajectory's columns, in order, and their units (the solver's table).
TRAJECTORY_COLUMNS: Tuple[Tuple[str, str], ...] = tuple(_native.trajectory_columns())
_NAMES: Tuple[str, ...] = tuple(name for name, _ in TRAJECTORY_COLUMNS)
TRAJECTORY_UNITS: Dict[str, str] = dict(TRAJECTORY_COLUMNS)


def _pandas() -> Any:
    try:
        import pandas
    except ImportError:
        raise ImportError(
            "to_pandas() needs pandas, which is not installed: pip install pandas "
            "(or pip install 'double-support[pandas]')"
        ) from None
    return pandas


def _columns(buffer: Any, rows: int) -> Dict[str, np.ndarray]:
    """The extension's column-after-column buffer of doubles as named arrays."""
    block = np.frombuffer(buffer, dtype=np.float64).reshape(len(_NAMES), rows)
    return dict(zip(_NAMES, block))


def _arrays(columns: Mapping[str, Sequence[float]]) -> Dict[str, np.ndarray]:
    return {name: np.asarray(values, dtype=np.float64) for name, values in columns.items()}


class Solution:
    """One double-support phase: the answer to ``solve()`` (``POST /solve``).

    Attributes, in the response's words (SI units: s, m, kg, N, J, rad):

    - ``duration``: the DSP duration ``t_f``, s.
    - ``summary``: forces (N), angles (rad), speeds (m/s), work (J), the line fitted to ``F_R``.
    - ``constraints``: the unilateral and friction checks and the verdict in plain words.
    - ``shooting``, ``periodicity``, ``epsilon_curve`` (when asked for), ``periodic`` (for a
      periodic request).
    - ``trajectory``: a dict of numpy arrays, one per quantity, each ``samples`` long
      (``units`` gives each column's unit).
    - ``warnings``: the service's warnings, each a dict ``{code, field, message}`` (``field``
      when one input is at fault): valid inputs that are probably not what was meant.
    - ``inputs``: the complete request, every default filled in, as a request body.
    """

    __slots__ = ("_native", "_wire", "_inputs", "_cache")

    def __init__(
        self,
        native: Any = None,
        wire: Optional[Dict[str, Any]] = None,
        inputs: Optional[Dict[str, Any]] = None,
    ) -> None:
        self._native = native
        self._wire = wire
        self._inputs = inputs
        self._cache: Dict[str, Any] = {}

    def _part(self, name: str) -> Any:
        cache = self._cache
        if name not in cache:
            if self._native is not None:
                cache[name] = getattr(self._native, name)()
            else:
                cache[name] = self._wire.get(name)  # type: ignore[union-attr]
        return cache[name]

    @property
    def duration(self) -> float:
        """The DSP duration ``t_f``, s."""
        if self._native is not None:
            return self._native.duration
        return self._wire["duration"]  # type: ignore[index]

    @property
    def summary(self) -> Dict[str, Any]:
        """Summary figures: ``force_rear_start`` … ``kinetic_energy_change`` (N, rad, m/s, J)."""
        return self._part("summary")

    @property
    def constraints(self) -> Dict[str, Any]:
        """``feasible``, ``unilateral`` (N), ``friction`` and the ``verdict``."""
        return self._part("constraints")

    @property
    def shooting(self) -> Dict[str, Any]:
        """``roots`` (s), ``residual`` (rad), ``iterations``, ``scan_points``."""
        return self._part("shooting")

    @property
    def periodicity(self) -> Dict[str, Any]:
        """``speed_mismatch`` ``V_f - V_i``, m/s."""
        return self._part("periodicity")

    @property
    def epsilon_curve(self) -> Optional[Dict[str, Any]]:
        """The paper's ``ε(t_f)`` curve (``duration`` s, ``epsilon`` rad, ``outcome``), if asked
        for with ``epsilon_curve=N``; else None."""
        return self._part("epsilon_curve")

    @property
    def periodic(self) -> Optional[Dict[str, Any]]:
        """For a periodic request, the solved ``parameter`` and its ``value``; else None."""
        return self._part("periodic")

    @property
    def warnings(self) -> List[Dict[str, str]]:
        """What the service warns about in this answer, each ``{code, field, message}``: the
        paper's force or start rate with another body, an angle that looks like degrees, a rear
        leg still loaded at the end (an empty list when none)."""
        if self._native is not None:
            return self._part("warnings")
        return list(self._wire.get("warnings", []))  # type: ignore[union-attr]

    @property
    def inputs(self) -> Dict[str, Any]:
        """The complete request: ``params``, ``numerics``, ``samples``, ``epsilon_curve`` and
        ``periodic``, every default filled in."""
        if "inputs" not in self._cache:
            self._cache["inputs"] = (
                self._native.inputs() if self._native is not None else self._inputs
            )
        return self._cache["inputs"]

    @property
    def trajectory(self) -> Dict[str, np.ndarray]:
        """The time series: ``t`` (s), ``theta_rear`` (rad), … ``tangential_front`` (N), each a
        numpy array of ``samples`` values evenly spaced over ``[0, duration]``."""
        cache = self._cache
        if "trajectory" not in cache:
            if self._native is not None:
                cache["trajectory"] = _columns(*self._native.trajectory())
            else:
                cache["trajectory"] = _arrays(self._wire["trajectory"])  # type: ignore[index]
        return cache["trajectory"]

    @property
    def units(self) -> Dict[str, str]:
        """The unit of each trajectory column."""
        return dict(TRAJECTORY_UNITS)

    def to_dict(self) -> Dict[str, Any]:
        """The response as the HTTP API writes it (without ``meta``), lists for arrays: what
        ``json.dumps`` would write."""
        out: Dict[str, Any] = {
            "duration": self.duration,
            "shooting": self.shooting,
            "summary": self.summary,
            "constraints": self.constraints,
            "periodicity": self.periodicity,
            "trajectory": {k: v.tolist() for k, v in self.trajectory.items()},
        }
        if self.epsilon_curve is not None:
            out["epsilon_curve"] = self.epsilon_curve
        if self.periodic is not None:
            out["periodic"] = self.periodic
        return out

    def to_pandas(self) -> Any:
        """The trajectory as a DataFrame, one row per sample, one column per quantity (the JSON
        names; ``df.attrs["units"]`` has the units). Needs pandas."""
        pd = _pandas()
        frame = pd.DataFrame(self.trajectory)
        frame.attrs["units"] = self.units
        return frame

    def __repr__(self) -> str:
        return (
            f"<Solution duration={self.duration!r} s "
            f"feasible={self.constraints['feasible']!r}>"
        )


def _flatten(prefix: str, value: Any, out: Dict[str, Any]) -> None:
    if isinstance(value, dict):
        for k, v in value.items():
            _flatten(f"{prefix}.{k}" if prefix else k, v, out)
    else:
        out[prefix] = value


_POINT_TEMPLATE: Optional[Dict[str, Any]] = None


def _point_template() -> Dict[str, Any]:
    """A solved point's figures as the response nests them (``duration``, ``summary``,
    ``constraints``, ``periodicity``), read off the paper's case."""
    global _POINT_TEMPLATE
    if _POINT_TEMPLATE is None:
        s = _native.solve({})
        _POINT_TEMPLATE = {
            "duration": s.duration,
            "summary": s.summary(),
            "constraints": s.constraints(),
            "periodicity": s.periodicity(),
        }
    return _POINT_TEMPLATE


def _point_kinds() -> Dict[str, type]:
    """The dotted names of a solved point's figures (``duration``, ``summary.…``,
    ``constraints.…``, ``periodicity.…``) and each one's Python type (float, bool or str)."""
    flat: Dict[str, Any] = {}
    _flatten("", _point_template(), flat)
    return {k: type(v) for k, v in flat.items()}


def _figure_columns(
    parts: List[Optional[Dict[str, Any]]], template: Mapping[str, Any], prefix: str, out: Dict[str, List[Any]]
) -> None:
    """The figures of every point as columns, ``out[dotted name]`` one value per point (None
    where the point, or the part of it, is None): one pass over the points per member of the
    template, not one walk of every point's dicts."""
    for key, sub in template.items():
        values = [None if part is None else part.get(key) for part in parts]
        name = f"{prefix}.{key}" if prefix else key
        if isinstance(sub, dict):
            _figure_columns(values, sub, name, out)
        else:
            out[name] = values


def sweep_dtypes(parameters: Sequence[str]) -> Dict[str, Any]:
    """The columns of a sweep's table (:meth:`Sweep.to_pandas`) and their dtypes, the same
    whatever the points' outcomes: the varied inputs and every number ``float64`` (NaN where a
    point has none), the flags ``boolean`` (pandas' nullable booleans, ``<NA>`` where a point
    has none), ``status``, ``error`` and the words pandas' string dtype (``str`` from pandas 3
    on, NaN where missing; ``object`` before). Needs pandas."""
    pd = _pandas()
    text: Any = "str" if int(pd.__version__.split(".")[0]) >= 3 else object
    kinds = {float: np.float64, bool: pd.BooleanDtype(), str: text}
    return {
        **{n: np.float64 for n in parameters},
        "status": text,
        **{f: kinds[k] for f, k in _point_kinds().items()},
        "error": text,
    }


class Sweep:
    """A parameter sweep: the answer to ``sweep()`` (``POST /sweep``).

    - ``axes``: ``[{"parameter": ..., "values": [...]}]``, one or two; ``shape``: points per axis.
    - ``points``: one dict per grid point, first axis outermost, as the HTTP API has them:
      ``values``, ``status`` (``"ok"`` or ``"no_solution"``), ``duration``, ``summary``,
      ``constraints``, ``periodicity`` (and ``trajectory``), or ``error`` saying why there is none.
    - ``to_pandas()``: one row per point (tidy); ``trajectories_to_pandas()``: one row per sample
      of every point (long form, with ``include_trajectories=True``).
    - ``inputs``: the complete request, every default filled in.
    """

    __slots__ = ("_native", "_wire", "_inputs", "_cache")

    def __init__(
        self,
        native: Any = None,
        wire: Optional[Dict[str, Any]] = None,
        inputs: Optional[Dict[str, Any]] = None,
    ) -> None:
        self._native = native
        self._wire = wire
        self._inputs = inputs
        self._cache: Dict[str, Any] = {}

    def _part(self, name: str) -> Any:
        cache = self._cache
        if name not in cache:
            if self._native is not None:
                cache[name] = getattr(self._native, name)()
            else:
                cache[name] = self._wire[name]  # type: ignore[index]
        return cache[name]

    @property
    def axes(self) -> List[Dict[str, Any]]:
        """The axes as solved: ``parameter`` and its ``values`` (in its unit)."""
        return self._part("axes")

    @property
    def shape(self) -> List[int]:
        """Points per axis."""
        return self._part("shape")

    @property
    def points(self) -> List[Dict[str, Any]]:
        """One dict per grid point, first axis outermost (the HTTP API's ``points``)."""
        return self._part("points")

    @property
    def inputs(self) -> Dict[str, Any]:
        """The complete request, every default filled in, the axes as value lists."""
        if "inputs" not in self._cache:
            self._cache["inputs"] = (
                self._native.inputs() if self._native is not None else self._inputs
            )
        return self._cache["inputs"]

    def __len__(self) -> int:
        n = 1
        for s in self.shape:
            n *= s
        return n

    def _parameters(self) -> List[str]:
        return [a["parameter"] for a in self.axes]

    def to_pandas(self) -> Any:
        """One row per grid point, in order: the varied inputs (by name), ``status``,
        ``duration`` (s), every figure of ``summary``, ``constraints`` and ``periodicity`` under
        its dotted JSON path (``summary.work.total.net``, J; ``constraints.feasible``), and
        ``error`` (missing where solved, as the figures are where not). The dtypes are the same
        whatever the points' outcomes (:func:`sweep_dtypes`): ``float64`` numbers, ``boolean``
        flags, string words. Needs pandas."""
        pd = _pandas()
        names = self._parameters()
        dtypes = sweep_dtypes(names)
        points = self.points
        columns: Dict[str, List[Any]] = {n: [p["values"][n] for p in points] for n in names}
        columns["status"] = [p["status"] for p in points]
        solved = [p if p["status"] == "ok" else None for p in points]
        _figure_columns(solved, _point_template(), "", columns)
        columns["error"] = [p.get("error") for p in points]
        return pd.DataFrame({n: pd.Series(v, dtype=dtypes[n]) for n, v in columns.items()})

    @property
    def trajectories(self) -> Dict[str, np.ndarray]:
        """Every solved point's trajectory, stacked: ``point`` (the index into ``points``), the
        varied inputs, then the trajectory's columns (``t`` s, …), one entry per sample. Needs
        ``include_trajectories=True``."""
        cache = self._cache
        if "trajectories" not in cache:
            if not self.inputs.get("include_trajectories"):
                raise ValueError(
                    "this sweep has no trajectories: call sweep(..., include_trajectories=True)"
                )
            if self._native is not None:
                buffer, rows, point = self._native.trajectories()
                point = np.asarray(point, dtype=np.int64)
                samples = _columns(buffer, rows)
            else:
                index: List[int] = []
                stacked: Dict[str, List[float]] = {n: [] for n in _NAMES}
                for i, p in enumerate(self.points):
                    if p["status"] != "ok":
                        continue
                    for n in _NAMES:
                        stacked[n].extend(p["trajectory"][n])
                    index.extend([i] * len(p["trajectory"]["t"]))
                point = np.asarray(index, dtype=np.int64)
                samples = _arrays(stacked)
            out: Dict[str, np.ndarray] = {"point": point}
            for n in self._parameters():
                values = np.asarray([p["values"][n] for p in self.points], dtype=np.float64)
                out[n] = values[point]
            out.update(samples)
            cache["trajectories"] = out
        return cache["trajectories"]

    def trajectories_to_pandas(self) -> Any:
        """``trajectories`` as a long-form DataFrame (``df.attrs["units"]`` has the units).
        Needs pandas."""
        pd = _pandas()
        frame = pd.DataFrame(self.trajectories)
        frame.attrs["units"] = dict(TRAJECTORY_UNITS)
        return frame

    def to_dict(self) -> Dict[str, Any]:
        """The response as the HTTP API writes it (without ``meta``)."""
        return {"axes": self.axes, "shape": self.shape, "points": self.points}

    def __repr__(self) -> str:
        solved = sum(1 for p in self.points if p["status"] == "ok")
        return f"<Sweep {self._parameters()} shape={self.shape} solved={solved}/{len(self)}>"


class PhasePlane:
    """A phase portrait in ``(θ_R, θ̇_R)``: the answer to ``phase_plane()``
    (``POST /phase-plane``).

    - ``theta_target``: ``θ_Rf``, rad; ``ramp_duration``: the base case's ``t_f`` (s) for the
      ramp, else None.
    - ``trajectories``: one dict per start state (``theta`` outermost): ``theta_start`` (rad),
      ``theta_dot_start`` (rad/s), ``outcome``, ``end_time`` (s), ``acceleration_sign_changes``,
      and numpy arrays ``t`` (s), ``theta`` (rad), ``theta_dot`` (rad/s).
    - ``vector_field``: ``time`` (s) and arrays ``theta``, ``theta_dot``, ``theta_ddot``
      (rad/s²); ``nullclines``: polylines ``theta``, ``theta_dot``; ``equilibria``: ``theta``,
      ``theta_dot``, ``kind``.
    - ``to_pandas()``: the trajectories in long form.
    """

    __slots__ = ("_native", "_wire", "_inputs", "_response", "_cache")

    _ARRAYS = ("t", "theta", "theta_dot")

    def __init__(
        self,
        native: Any = None,
        wire: Optional[Dict[str, Any]] = None,
        inputs: Optional[Dict[str, Any]] = None,
    ) -> None:
        self._native = native
        self._wire = wire
        self._inputs = inputs
        self._response: Optional[Dict[str, Any]] = None
        self._cache: Dict[str, Any] = {}

    def _raw(self) -> Dict[str, Any]:
        if self._response is None:
            self._response = self._native.response() if self._native is not None else self._wire
        return self._response  # type: ignore[return-value]

    @property
    def theta_target(self) -> float:
        """``θ_Rf``, the rear-leg angle the DSP must end at, rad."""
        return self._raw()["theta_target"]

    @property
    def ramp_duration(self) -> Optional[float]:
        """The base case's DSP duration ``t_f`` for ``forcing="ramp"``, s; else None."""
        return self._raw().get("ramp_duration")

    @property
    def trajectories(self) -> List[Dict[str, Any]]:
        """One per start state, ``theta`` outermost; ``t``, ``theta``, ``theta_dot`` arrays."""
        if "trajectories" not in self._cache:
            self._cache["trajectories"] = [
                {k: (np.asarray(v, dtype=np.float64) if k in self._ARRAYS else v) for k, v in t.items()}
                for t in self._raw()["trajectories"]
            ]
        return self._cache["trajectories"]

    @property
    def vector_field(self) -> Dict[str, Any]:
        """``time`` (s) and the arrows ``(θ̇, θ̈)`` at points ``(θ, θ̇)``: arrays ``theta``
        (rad), ``theta_dot`` (rad/s), ``theta_ddot`` (rad/s²)."""
        if "vector_field" not in self._cache:
            field = self._raw()["vector_field"]
            self._cache["vector_field"] = {
                k: (v if k == "time" else np.asarray(v, dtype=np.float64))
                for k, v in field.items()
            }
        return self._cache["vector_field"]

    @property
    def nullclines(self) -> List[Dict[str, np.ndarray]]:
        """Polylines on which ``θ̈_R = 0``: arrays ``theta`` (rad) and ``theta_dot`` (rad/s)."""
        if "nullclines" not in self._cache:
            self._cache["nullclines"] = [_arrays(line) for line in self._raw()["nullclines"]]
        return self._cache["nullclines"]

    @property
    def equilibria(self) -> List[Dict[str, Any]]:
        """States with ``θ̇ = 0`` and ``θ̈ = 0``: ``theta`` (rad), ``theta_dot``, ``kind``."""
        return self._raw()["equilibria"]

    @property
    def inputs(self) -> Dict[str, Any]:
        """The complete request, every default filled in."""
        if "inputs" not in self._cache:
            self._cache["inputs"] = (
                self._native.inputs() if self._native is not None else self._inputs
            )
        return self._cache["inputs"]

    def to_dict(self) -> Dict[str, Any]:
        """The response as the HTTP API writes it (without ``meta``, and without ``inputs`` and
        ``warnings``, which the service adds: ``inputs`` is a property of its own)."""
        return {
            k: v
            for k, v in self._raw().items()
            if k not in ("meta", "units", "inputs", "warnings")
        }

    def to_pandas(self) -> Any:
        """The trajectories in long form: ``trajectory`` (its index), ``theta_start``,
        ``theta_dot_start``, ``outcome``, ``end_time``, ``acceleration_sign_changes``, and one row
        per sample of ``t`` (s), ``theta`` (rad), ``theta_dot`` (rad/s). Needs pandas."""
        pd = _pandas()
        columns: Dict[str, List[Any]] = {k: [] for k in _TABLES["portrait"]}
        for i, t in enumerate(self._raw()["trajectories"]):
            n = len(t["t"])
            columns["trajectory"].extend([i] * n)
            for k in ("theta_start", "theta_dot_start", "outcome", "end_time",
                      "acceleration_sign_changes"):
                columns[k].extend([t[k]] * n)
            for k in self._ARRAYS:
                columns[k].extend(t[k])
        frame = pd.DataFrame(columns)
        frame.attrs["units"] = {
            "theta_start": "rad",
            "theta_dot_start": "rad/s",
            "end_time": "s",
            "t": "s",
            "theta": "rad",
            "theta_dot": "rad/s",
        }
        return frame

    def __repr__(self) -> str:
        return f"<PhasePlane trajectories={len(self._raw()['trajectories'])}>"


#: The columns of a local sensitivity table, as the answer's rows and the CSV have them.
LOCAL_COLUMNS: Tuple[str, ...] = _TABLES["local"]
#: The columns of a Sobol table.
SOBOL_COLUMNS: Tuple[str, ...] = _TABLES["sobol"]


class _Study:
    """What the study results share: the answer's parts, the warnings and the complete request,
    from the extension or from a service's JSON."""

    __slots__ = ("_native", "_wire", "_inputs", "_response", "_cache")

    def __init__(
        self,
        native: Any = None,
        wire: Optional[Dict[str, Any]] = None,
        inputs: Optional[Dict[str, Any]] = None,
    ) -> None:
        self._native = native
        self._wire = wire
        self._inputs = inputs
        self._response: Optional[Dict[str, Any]] = None
        self._cache: Dict[str, Any] = {}

    def _raw(self) -> Dict[str, Any]:
        if self._response is None:
            self._response = self._native.response() if self._native is not None else self._wire
        return self._response  # type: ignore[return-value]

    @property
    def units(self) -> Dict[str, str]:
        """The unit of each fixed-unit quantity of the answer, by its dotted path."""
        return dict(self._raw()["units"])

    @property
    def warnings(self) -> List[Dict[str, str]]:
        """What the service warns about in ``params`` (valid inputs that are probably not what
        was meant), each ``{code, field, message}``; an empty list when none."""
        if "warnings" not in self._cache:
            self._cache["warnings"] = (
                self._native.warnings()
                if self._native is not None
                else list(self._wire.get("warnings", []))  # type: ignore[union-attr]
            )
        return self._cache["warnings"]

    @property
    def inputs(self) -> Dict[str, Any]:
        """The complete request, every default filled in, as a request body: passed back as
        keyword arguments (or posted), it gives the same answer."""
        if "inputs" not in self._cache:
            self._cache["inputs"] = (
                self._native.inputs() if self._native is not None else self._inputs
            )
        return self._cache["inputs"]


class Sensitivity(_Study):
    """Which inputs matter: the answer to ``sensitivity()`` (``POST /sensitivity``).

    - ``method``: ``"local"`` or ``"sobol"``.
    - ``local`` (for ``"local"``, else None): ``duration`` (s, at the base point), ``rows``,
      ``solves``, ``integrations``. Each row: ``input``, ``output``, ``input_value`` and
      ``output_value`` (in their units), ``derivative`` and its ``error`` (in
      ``derivative_unit``, the output's unit per the input's), ``elasticity`` and
      ``elasticity_error`` (dimensionless; absent where the input or output is 0),
      ``derivation`` (``variational``, ``kink`` or ``differences``).
    - ``sobol`` (for ``"sobol"``, else None): ``samples``, ``seed``, ``evaluations``,
      ``failed_evaluations``, ``rows_used``, ``rows_left_out``, ``outputs`` (each output's
      ``mean``, ``variance`` in its unit squared, ``constant``) and ``rows``: ``first`` and
      ``total`` indices with their 95 % bootstrap intervals (``first_low`` … ``total_high``).
    - ``rows``: the rows of either; ``to_pandas()``: them as a tidy table, one row per
      input × output.
    - ``units``, ``warnings`` (of ``params``) and ``inputs`` (the complete request, every
      default filled in but a normal range's truncation, which stays as given).
    """

    __slots__ = ()

    @property
    def method(self) -> str:
        """``"local"`` or ``"sobol"``."""
        return self._raw()["method"]

    @property
    def local(self) -> Optional[Dict[str, Any]]:
        """The local answer (``duration``, ``rows``, ``solves``, ``integrations``), or None."""
        return self._raw().get("local")

    @property
    def sobol(self) -> Optional[Dict[str, Any]]:
        """The Sobol answer (counts, ``outputs``, ``rows``), or None."""
        return self._raw().get("sobol")

    @property
    def rows(self) -> List[Dict[str, Any]]:
        """One dict per input × output, input-major (Sobol: the outputs that vary)."""
        part = self.local if self.method == "local" else self.sobol
        return list(part["rows"])  # type: ignore[index]

    def to_pandas(self) -> Any:
        """The rows as a DataFrame, one row per input × output, in the answer's order, with the
        columns of its CSV form: local ``input, output, input_value, output_value, derivative,
        error, derivative_unit, elasticity, elasticity_error, derivation`` (NaN where an
        elasticity is absent); Sobol ``input, output, first, first_low, first_high, total,
        total_low, total_high``. ``df.attrs["units"]`` has the fixed units. Needs pandas."""
        pd = _pandas()
        names = LOCAL_COLUMNS if self.method == "local" else SOBOL_COLUMNS
        rows = self.rows
        frame = pd.DataFrame({n: [r.get(n) for r in rows] for n in names}, columns=list(names))
        if self.method == "local":
            for n in ("elasticity", "elasticity_error"):
                frame[n] = frame[n].astype("float64")
            frame.attrs["units"] = {"elasticity": "1", "elasticity_error": "1"}
        else:
            frame.attrs["units"] = {n: "1" for n in SOBOL_COLUMNS[2:]}
        return frame

    def to_dict(self) -> Dict[str, Any]:
        """The answer as the HTTP API writes it, without ``units``, ``warnings``, ``inputs`` and
        ``meta`` (each a property of its own)."""
        return {
            k: v
            for k, v in self._raw().items()
            if k not in ("meta", "units", "warnings", "inputs")
        }

    def __repr__(self) -> str:
        return f"<Sensitivity method={self.method!r} rows={len(self.rows)}>"


class Optimization(_Study):
    """An optimum: the answer to ``optimize()`` (``POST /optimize``).

    - ``outcome``: ``"optimal"`` or ``"infeasible"``; ``infeasible``: for the latter, the
      ``constraint`` no point met and its best ``margin`` (negative), else None.
    - ``goal``; ``objective``: ``{output, value, unit}`` at the answer.
    - ``optimum``: the varied inputs at the answer, each ``{parameter, value, at_bound}`` (in
      its unit, ``units["optimum.<name>"]``).
    - ``constraints``: each ``{name, value, margin, met}`` at the answer (``feasible`` as its two
      parts).
    - ``iterations`` (of the start that found the answer), ``evaluations`` (solves in all),
      ``stop`` (``{reason, description}``), ``starts`` (each ``from``, ``to``, ``objective``,
      ``feasible``, ``evaluations``, ``stop``), ``path`` (every evaluation, columnar).
    - ``solution``: the :class:`Solution` at the optimum (its ``inputs`` the ``solve()``
      request that gives it, its ``warnings`` the optimum's own).
    - ``diagnosis``: where the answer lies (``place``: ``interior``, ``constraint_edge``,
      ``bound`` or ``flat``), its ``active_constraints`` with their margins, the objective's
      ``slope`` and ``curvature`` along each input (``inputs``), its ``objective_range`` and
      ``objective_scale``, and the ``starts``' spread.
    - ``warnings`` (of the fixed ``params``, then ``optimum_on_constraint_edge``,
      ``optimum_on_bound``, ``objective_flat`` or ``starts_disagree`` from the diagnosis),
      ``units``, ``inputs`` (the complete request, every default filled in).
    - ``to_pandas(part)``: ``"starts"`` (default), ``"path"``, ``"optimum"`` or
      ``"constraints"`` as a DataFrame.
    """

    __slots__ = ()

    def _get(self, name: str) -> Any:
        return self._raw().get(name)

    @property
    def outcome(self) -> str:
        """``"optimal"`` or ``"infeasible"``."""
        return self._get("outcome")

    @property
    def infeasible(self) -> Optional[Dict[str, Any]]:
        """For ``"infeasible"``: ``constraint`` and its best ``margin``; else None."""
        return self._get("infeasible")

    @property
    def goal(self) -> str:
        """``"minimize"`` or ``"maximize"``."""
        return self._get("goal")

    @property
    def objective(self) -> Dict[str, Any]:
        """``output``, its ``value`` at the answer and its ``unit``."""
        return self._get("objective")

    @property
    def optimum(self) -> List[Dict[str, Any]]:
        """The varied inputs at the answer: ``parameter``, ``value`` (in its unit),
        ``at_bound``."""
        return self._get("optimum")

    @property
    def diagnosis(self) -> Dict[str, Any]:
        """Where the answer lies and what was measured there: ``place`` (``interior``,
        ``constraint_edge``, ``bound``, ``flat``), ``active_constraints`` (``name``, ``margin``,
        ``scaled_margin``), ``inputs`` (per input: ``step``, ``slope``, ``curvature``,
        ``at_bound``, ``below_feasible``, ``above_feasible``), ``objective_range``,
        ``objective_scale``, ``starts`` (``feasible``, ``total``, ``objective_spread``,
        ``input_spread``, ``agree``)."""
        return self._get("diagnosis")

    @property
    def constraints(self) -> List[Dict[str, Any]]:
        """Every constraint at the answer: ``name``, ``value``, ``margin`` (in the value's unit;
        negative by how much it is missed), ``met``."""
        return self._get("constraints")

    @property
    def iterations(self) -> int:
        """COBYLA's iterations of the start that found the answer (one solve each)."""
        return self._get("iterations")

    @property
    def evaluations(self) -> int:
        """Solves over every start."""
        return self._get("evaluations")

    @property
    def stop(self) -> Dict[str, str]:
        """Why that start stopped: ``reason`` and ``description``."""
        return self._get("stop")

    @property
    def starts(self) -> List[Dict[str, Any]]:
        """Every start: ``from``, ``to`` (inputs in order), ``objective`` (absent without a
        DSP), ``feasible``, ``evaluations``, ``stop``."""
        return self._get("starts")

    @property
    def path(self) -> Dict[str, List[Any]]:
        """Every evaluation in order, columnar: ``start``, ``inputs`` (one list per evaluation),
        ``objective`` (None without a DSP), ``feasible``."""
        return self._get("path")

    @property
    def solution(self) -> Solution:
        """The :class:`Solution` at the optimum."""
        if "solution" not in self._cache:
            if self._native is not None:
                self._cache["solution"] = Solution(native=self._native.solution())
            else:
                wire = self._wire["solution"]  # type: ignore[index]
                self._cache["solution"] = Solution(wire=wire, inputs=wire.get("inputs"))
        return self._cache["solution"]

    def _names(self) -> List[str]:
        return [i["parameter"] for i in self.optimum]

    def to_pandas(self, part: str = "starts") -> Any:
        """A part of the answer as a DataFrame (``df.attrs["units"]`` has the units). Needs
        pandas.

        - ``"starts"``: one row per start: ``start``, ``from.<input>`` and ``to.<input>`` for
          each input (in its unit), ``objective`` (NaN without a DSP), ``feasible``,
          ``evaluations``, ``stop`` (its reason).
        - ``"path"``: one row per evaluation: ``evaluation``, ``start``, each input by name,
          ``objective``, ``feasible``.
        - ``"optimum"``: one row per input at the answer: ``parameter``, ``value``, ``unit``,
          ``at_bound``.
        - ``"constraints"``: one row per constraint at the answer: ``name``, ``value``,
          ``margin``, ``met``.
        """
        pd = _pandas()
        names = self._names()
        units = self.units
        input_units = {n: units.get(f"optimum.{n}") for n in names}
        objective_unit = units.get("objective.value")
        if part == "starts":
            starts = self.starts
            columns: Dict[str, List[Any]] = {"start": list(range(len(starts)))}
            for k, n in enumerate(names):
                columns[f"from.{n}"] = [s["from"][k] for s in starts]
            for k, n in enumerate(names):
                columns[f"to.{n}"] = [s["to"][k] for s in starts]
            columns["objective"] = [s.get("objective", math.nan) for s in starts]
            columns["feasible"] = [s["feasible"] for s in starts]
            columns["evaluations"] = [s["evaluations"] for s in starts]
            columns["stop"] = [s["stop"]["reason"] for s in starts]
            frame = pd.DataFrame(columns)
            frame.attrs["units"] = {
                **{f"from.{n}": u for n, u in input_units.items()},
                **{f"to.{n}": u for n, u in input_units.items()},
                "objective": objective_unit,
            }
        elif part == "path":
            path = self.path
            columns = {"evaluation": list(range(len(path["start"]))), "start": list(path["start"])}
            for k, n in enumerate(names):
                columns[n] = [x[k] for x in path["inputs"]]
            columns["objective"] = [math.nan if v is None else v for v in path["objective"]]
            columns["feasible"] = list(path["feasible"])
            frame = pd.DataFrame(columns)
            frame.attrs["units"] = {**input_units, "objective": objective_unit}
        elif part == "optimum":
            frame = pd.DataFrame(
                {
                    "parameter": names,
                    "value": [i["value"] for i in self.optimum],
                    "unit": [input_units[n] for n in names],
                    "at_bound": [i["at_bound"] for i in self.optimum],
                }
            )
            frame.attrs["units"] = dict(input_units)
        elif part == "constraints":
            frame = pd.DataFrame(
                {k: [c[k] for c in self.constraints] for k in ("name", "value", "margin", "met")},
                columns=["name", "value", "margin", "met"],
            )
            frame.attrs["units"] = {}
        else:
            raise ValueError(
                f"part must be 'starts', 'path', 'optimum' or 'constraints', got {part!r}"
            )
        return frame

    def to_dict(self) -> Dict[str, Any]:
        """The answer as the HTTP API writes it, without ``solution`` (see ``solution``),
        ``units``, ``warnings``, ``inputs`` and ``meta``."""
        return {
            k: v
            for k, v in self._raw().items()
            if k not in ("meta", "units", "warnings", "inputs", "solution")
        }

    def __repr__(self) -> str:
        o = self.objective
        return f"<Optimization {self.outcome} {o['output']}={o['value']!r} {o['unit']}>"


class Gait(_Study):
    """The whole step: the answer to ``gait()`` (``POST /gait``, docs/gait.md).

    - ``form``: ``"step"``, ``"periodic"``, ``"subject"`` or ``"sweep"``.
    - ``step``: ``summary`` (``dsp_duration``, ``ssp_duration``, ``step_duration`` in s;
      ``speed_start``, ``speed_lift_off``, ``speed_next``, ``ssp_speed_min``,
      ``step_speed_mean`` — the walking speed — and ``dsp_speed_mean`` in m/s; ``cadence`` in
      steps/min; ``dsp_fraction``), ``work`` (per leg and phase, J; ``positive_per_metre``,
      J/m; ``cost_of_transport``), ``hand_overs``, ``constraints`` and ``trajectory`` (lists
      per column); None for a sweep.
    - ``periodic``: ``method``, ``unknowns``, ``targets``, ``residuals``, ``iterations``,
      ``evaluations`` (periodic and subject forms).
    - ``stride``: two steps, 0-100 % (periodic and subject forms); ``step_inputs``: every input
      of the step with its ``origin`` (``given``, ``default``, ``derived``, ``solved``);
      ``sweep``: the points of a sweep and ``work_exponent``.
    - ``to_pandas()``: the stride, the step's trajectory or the sweep's points as a DataFrame
      (the columns of the CSV form).
    - ``units``, ``warnings``, ``inputs``.
    """

    __slots__ = ()

    @property
    def form(self) -> str:
        """``"step"``, ``"periodic"``, ``"subject"`` or ``"sweep"``."""
        return self._raw()["form"]

    @property
    def step(self) -> Optional[Dict[str, Any]]:
        """The step, or None for a sweep."""
        return self._raw().get("step")

    @property
    def summary(self) -> Optional[Dict[str, Any]]:
        """The step's figures, or None for a sweep."""
        step = self.step
        return None if step is None else step["summary"]

    @property
    def periodic(self) -> Optional[Dict[str, Any]]:
        """How the periodic gait was found, or None for one step or a sweep."""
        return self._raw().get("periodic")

    @property
    def stride(self) -> Optional[Dict[str, np.ndarray]]:
        """The stride's columns (numbers as numpy arrays), or None."""
        stride = self._raw().get("stride")
        if stride is None:
            return None
        return {k: (v if k == "phase" else np.asarray(v)) for k, v in stride.items()}

    @property
    def step_inputs(self) -> Optional[List[Dict[str, Any]]]:
        """Every input of the step with its origin, or None for a sweep."""
        return self._raw().get("step_inputs")

    @property
    def sweep(self) -> Optional[Dict[str, Any]]:
        """The sweep (``curve``, ``varied``, ``points``, ``work_exponent``), or None."""
        return self._raw().get("sweep")

    def to_pandas(self) -> Any:
        """The answer's table as a DataFrame, with the columns of its CSV form: the stride for
        a periodic or a subject's gait, the step's trajectory for one step, the points of a
        sweep. ``df.attrs["units"]`` has each column's unit. Needs pandas."""
        pd = _pandas()
        raw = self._raw()
        units = raw["units"]
        if raw.get("sweep") is not None:
            names = _TABLES["gait_sweep"]
            points = raw["sweep"]["points"]
            frame = pd.DataFrame({n: [p.get(n) for p in points] for n in names}, columns=list(names))
            for n in names[2:13]:
                frame[n] = frame[n].astype("float64")
            prefix = "sweep.points."
        elif raw.get("stride") is not None:
            names = _TABLES["stride"]
            frame = pd.DataFrame({n: raw["stride"][n] for n in names}, columns=list(names))
            prefix = "stride."
        else:
            names = _TABLES["step"]
            trajectory = raw["step"]["trajectory"]
            frame = pd.DataFrame({n: trajectory[n] for n in names}, columns=list(names))
            prefix = "step.trajectory."
        frame.attrs["units"] = {n: units[prefix + n] for n in names if prefix + n in units}
        return frame

    def to_dict(self) -> Dict[str, Any]:
        """The answer as the HTTP API writes it, without ``units``, ``warnings``, ``inputs`` and
        ``meta``."""
        return {
            k: v
            for k, v in self._raw().items()
            if k not in ("meta", "units", "warnings", "inputs")
        }

    def __repr__(self) -> str:
        return f"<Gait form={self.form!r}>"


class Fit(_Study):
    """A force-plate trace against the model: the answer to ``fit()`` (``POST /fit``,
    docs/fit.md).

    - ``trace`` (samples, duration, median step, one foot or two, its ``note``), ``detection``
      (the threshold and where it came from, the hysteresis, the shortest stance and swing).
    - ``events``: each foot's ``heel_strikes`` and ``toe_offs`` (s) and complete ``stances``.
    - ``stance``, ``swing``, ``stride``, ``dsp``: each ``{mean, sd, count, values}`` (s);
      ``dsp_share``: the mean DSP over the mean stride.
    - ``body_weight`` (``value`` N, ``origin`` ``given`` or ``trace``, ``trace_estimate``),
      ``subject`` (mass, hip height, step length, gravity and where each came from).
    - ``linearity``: the straight-line test over the DSPs (``vertical``, ``front_force``,
      ``resultant``: each ``r_squared``, ``max_deviation`` in body weights, ``max_deviation_at``
      and ``rms`` as ``{mean, sd, min, max}``), the model's residual, the swing's ``noise`` and
      the ``verdict``.
    - ``fit``: the inputs ``fitted``, ``held`` and ``tied``, each input's spread over the DSPs,
      the mean singular values, residuals, and the model's DSP beside the measured one.
    - ``periodic_gait``: with ``speed_mean``, the subject's periodic gait at the measured stride
      and DSP share (``subject``, the solved step ``inputs``, the step's ``summary``,
      ``feasible``, ``iterations``, and the ``measured`` stride and DSP beside the gait's); None
      without ``speed_mean``, or where no such gait is found (then ``warnings`` has
      ``no_periodic_gait_for_trace``).
    - ``dsps``: every DSP with its samples, its line and its fit.
    - ``to_pandas(part)``: ``"dsps"`` (default; one row per DSP) or ``"events"`` (one row per
      heel strike or toe-off).
    """

    __slots__ = ()

    @property
    def periodic_gait(self) -> Optional[Dict[str, Any]]:
        """The subject's periodic gait at the measured stride (``/gait``'s subject form with the
        fit's subject, ``speed_mean`` and ``dsp_fraction = 2 × dsp_share``), or None."""
        return self._raw().get("periodic_gait")

    def _get(self, name: str) -> Any:
        return self._raw().get(name)

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        raw = self._raw()
        if name in raw:
            return raw[name]
        raise AttributeError(name)

    def to_pandas(self, part: str = "dsps") -> Any:
        """``"dsps"``: one row per DSP (its start, duration, samples, the line's ``r_squared``,
        ``max_deviation`` and ``max_deviation_at``, the fitted inputs, the model's ``duration``
        and ``vertical_rms``); ``"events"``: one row per event (``foot``, ``event``, ``t``)."""
        import pandas as pd

        if part == "events":
            rows = [
                {"foot": e["foot"], "event": kind, "t": t}
                for e in self._get("events")
                for kind, key in (("heel_strike", "heel_strikes"), ("toe_off", "toe_offs"))
                for t in e[key]
            ]
            return pd.DataFrame(rows, columns=["foot", "event", "t"]).sort_values(
                "t", kind="stable", ignore_index=True
            )
        if part != "dsps":
            raise ValueError(f"part must be 'dsps' or 'events', got {part!r}")
        rows = []
        for d in self._get("dsps"):
            line = d["vertical_line"]
            row = {
                "rising_foot": d["rising_foot"],
                "start": d["start"],
                "duration": d["duration"],
                "samples": len(d["t"]),
                "r_squared": line["r_squared"],
                "max_deviation": line["max_deviation"],
                "max_deviation_at": line["max_deviation_at"],
            }
            f = d.get("fit")
            for name in ("theta_rear_start", "speed_start", "theta_front_end", "front_force_end"):
                row[name] = f["inputs"][name] if f else float("nan")
            row["model_duration"] = f["duration"] if f else float("nan")
            row["vertical_rms"] = f["vertical_rms"] if f else float("nan")
            rows.append(row)
        return pd.DataFrame(rows)
