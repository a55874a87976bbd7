"""The service's Arrow IPC answers (`Accept: application/vnd.apache.arrow.stream`) as pyarrow
reads them: the real binary on a loopback port (conftest's `server`), each stream opened with
`pyarrow.ipc.open_stream`, turned into a pandas DataFrame and compared, column by column and bit for
bit, with the JSON answer to the same request; the schema's metadata with the JSON's other
members, each field's `unit` with the JSON's `units`."""

from __future__ import annotations

import json
from typing import Any, Dict, List, Optional, Tuple

import httpx
import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.ipc
import pytest

from conftest import bits

ARROW = "application/vnd.apache.arrow.stream"


@pytest.fixture(scope="module")
def http(server: str) -> httpx.Client:
    with httpx.Client(base_url=server, timeout=120) as c:
        yield c


def both(http: httpx.Client, path: str, body: Dict[str, Any]) -> Tuple[Dict[str, Any], pa.Table]:
    """The JSON answer and the Arrow one, read with pyarrow."""
    as_json = http.post(path, json=body)
    assert as_json.status_code == 200, as_json.text
    as_arrow = http.post(path, json=body, headers={"accept": ARROW})
    assert as_arrow.status_code == 200, as_arrow.text
    assert as_arrow.headers["content-type"] == ARROW
    # The same request's tag, with `-arrow` (and the coding httpx asked for, if any).
    hash_of = lambda tag: tag.strip('"').split("-")[0]  # noqa: E731
    assert hash_of(as_arrow.headers["etag"]) == hash_of(as_json.headers["etag"])
    assert "-arrow" in as_arrow.headers["etag"]
    with pyarrow.ipc.open_stream(as_arrow.content) as reader:
        table = reader.read_all()
    return as_json.json(), table


def assert_floats(frame: pd.DataFrame, name: str, expected: List[Optional[float]]) -> None:
    """A float64 column equals `expected` to the bit; None is a null (NaN in pandas)."""
    column = frame[name]
    assert column.dtype == np.float64, f"{name}: {column.dtype}"
    assert len(column) == len(expected), name
    for row, (got, want) in enumerate(zip(column.tolist(), expected)):
        if want is None:
            assert np.isnan(got), f"{name}[{row}]: {got!r} for a null"
        else:
            assert bits(got) == bits(float(want)), f"{name}[{row}]: {got!r} vs {want!r}"


def assert_metadata(table: pa.Table, answer: Dict[str, Any], rows: str) -> None:
    """The schema's metadata is every member of the JSON answer but its table, as JSON."""
    metadata = {k.decode(): json.loads(v) for k, v in (table.schema.metadata or {}).items()}
    assert set(metadata) == set(answer) - {rows}
    for key, value in metadata.items():
        assert value == answer[key], key


def unit(table: pa.Table, name: str) -> Optional[str]:
    metadata = table.schema.field(name).metadata or {}
    found = metadata.get(b"unit")
    return found.decode() if found is not None else None


def test_a_solve_read_with_pyarrow_is_the_json_trajectory_bit_for_bit(http: httpx.Client) -> None:
    answer, table = both(http, "/solve", {"params": {"foot_separation": 0.83}, "samples": 41})
    frame = table.to_pandas()
    trajectory = answer["trajectory"]
    assert list(frame.columns) == list(trajectory)
    for name, values in trajectory.items():
        assert_floats(frame, name, values)
        assert unit(table, name) == answer["units"][f"trajectory.{name}"]
    assert_metadata(table, answer, "trajectory")
    summary = json.loads(table.schema.metadata[b"summary"])
    assert bits(summary["force_rear_max"]) == bits(answer["summary"]["force_rear_max"])


def test_a_sweep_read_with_pyarrow_has_nulls_where_a_point_has_no_dsp(http: httpx.Client) -> None:
    body = {"vary": [{"parameter": "foot_separation", "values": [0.6, 0.8, 0.95]}]}
    answer, table = both(http, "/sweep", body)
    frame = table.to_pandas()
    points = answer["points"]
    assert frame["point"].tolist() == list(range(len(points)))
    assert frame["status"].tolist() == [p["status"] for p in points]
    assert_floats(frame, "foot_separation", [p["values"]["foot_separation"] for p in points])
    assert unit(table, "foot_separation") == "m"
    columns = [c for c in frame.columns if "." in c or c == "duration"]
    assert len(columns) == 45
    for name in columns:
        values = []
        for p in points:
            value: Any = p
            for key in name.split("."):
                value = value.get(key) if isinstance(value, dict) else None
            values.append(value)
        arrow_type = table.schema.field(name).type
        if arrow_type == pa.float64():
            assert_floats(frame, name, values)
            assert unit(table, name) == answer["units"][f"points.{name}"], name
        else:
            # bool and utf8 columns: nulls where the point has no DSP
            assert table.column(name).to_pylist() == values, name
    assert frame["duration"].isna().tolist() == [True, False, False]
    assert table.column("error").to_pylist() == [p.get("error") for p in points]
    assert_metadata(table, answer, "points")


def test_a_sweeps_trajectories_read_with_pyarrow_are_in_long_format(http: httpx.Client) -> None:
    body = {
        "vary": [{"parameter": "mass", "values": [70, 90]}],
        "include_trajectories": True,
        "samples": 7,
    }
    answer, table = both(http, "/sweep", body)
    frame = table.to_pandas()
    points = answer["points"]
    assert len(frame) == 14
    assert frame["point"].tolist() == [0] * 7 + [1] * 7
    for name in points[0]["trajectory"]:
        assert_floats(frame, name, points[0]["trajectory"][name] + points[1]["trajectory"][name])
    per_point = frame.groupby("point")["force_rear"].max().tolist()
    assert per_point == [max(p["trajectory"]["force_rear"]) for p in points]


def test_a_portrait_read_with_pyarrow_is_its_trajectories_in_long_format(http: httpx.Client) -> None:
    body = {
        "theta": {"min": -0.3, "max": 0.1, "steps": 2},
        "theta_dot": {"min": -1.0, "max": 1.0, "steps": 2},
        "samples": 5,
    }
    answer, table = both(http, "/phase-plane", body)
    frame = table.to_pandas()
    trajectories = answer["trajectories"]
    for name in ("t", "theta", "theta_dot"):
        assert_floats(frame, name, [v for t in trajectories for v in t[name]])
    for name in ("theta_start", "end_time"):
        assert_floats(frame, name, [t[name] for t in trajectories for _ in t["t"]])
    assert frame["outcome"].tolist() == [t["outcome"] for t in trajectories for _ in t["t"]]
    assert frame["trajectory"].tolist() == [i for i, t in enumerate(trajectories) for _ in t["t"]]
    assert_metadata(table, answer, "trajectories")


def test_arrow_errors_are_problem_json_and_the_studies_refuse_it(http: httpx.Client) -> None:
    invalid = http.post("/solve", json={"params": {"mass": -1}}, headers={"accept": ARROW})
    assert invalid.status_code == 422
    assert invalid.headers["content-type"] == "application/problem+json"
    assert invalid.json()["errors"][0]["field"] == "params.mass"
    for path in ("/sensitivity", "/optimize"):
        refused = http.post(path, json={}, headers={"accept": ARROW})
        assert refused.status_code == 406, path
        assert refused.headers["content-type"] == "application/problem+json"
