"""double_support.dask on a real LocalCluster of two worker processes (one thread each): the
distributed table equals the in-process one bit for bit whatever the chunking, past the in-process
limit too (against in-process sweeps of its parts), a worker killed mid-study costs no row, an
invalid chunk fails with the package's error, and the Sobol study solved chunk by chunk equals
the in-process one bit for bit, a worker killed in the middle of it included."""

from __future__ import annotations

import os
import pickle
import signal
import subprocess
import sys
import threading
import time
from typing import Any, Iterator

import numpy as np
import pandas as pd
import pytest

import double_support as ds

distributed = pytest.importorskip("distributed")
dsd = pytest.importorskip("double_support.dask")


def _cluster() -> Any:
    # The solver's pool sized to the worker's one thread, as docs/distributed.md has it.
    return distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        dashboard_address=":0",
        env={"RAYON_NUM_THREADS": "1"},
    )


@pytest.fixture(scope="module")
def client() -> Iterator[Any]:
    with _cluster() as cluster, distributed.Client(cluster) as c:
        yield c


def assert_identical(got: pd.DataFrame, want: pd.DataFrame) -> None:
    """Same columns, dtypes, index and values; floats compared by their bits (NaN and -0.0
    included), the rest value by value (missing as missing)."""
    assert list(got.columns) == list(want.columns)
    assert got.dtypes.to_dict() == want.dtypes.to_dict()
    assert list(got.index) == list(want.index)
    for name in want.columns:
        a, b = got[name], want[name]
        if b.dtype == np.float64:
            assert np.array_equal(a.to_numpy().view(np.uint64), b.to_numpy().view(np.uint64)), name
        else:
            assert [None if pd.isna(x) else x for x in a] == [
                None if pd.isna(x) else x for x in b
            ], name


def test_every_chunking_gives_the_in_process_table_bit_for_bit(client: Any) -> None:
    # 12 x 25 = 300 points, some without a DSP (the short steps), the first axis spaced by the
    # solver, the second listed.
    vary = {
        "foot_separation": {"start": 0.3, "stop": 1.4, "steps": 12},
        "mass": [50.0 + 2 * k for k in range(25)],
    }
    want = ds.sweep(vary).to_pandas()
    assert set(want["status"]) == {"ok", "no_solution"}
    # Whole rows (25, 60, the default), a row cut into pieces (1, 7), a row and a bit (26).
    for chunk in (1, 7, 25, 26, 60, 10_000):
        frame = dsd.sweep(vary, chunk_points=chunk)
        assert frame.npartitions == {1: 300, 7: 48, 25: 12, 26: 12, 60: 6, 10_000: 1}[chunk]
        assert frame.dtypes.to_dict() == want.dtypes.to_dict()
        assert_identical(frame.compute(), want)


def test_one_axis_with_points_and_the_paper_inputs_held_other_ways(client: Any) -> None:
    kwargs = dict(theta_front_end=0.35, front_force_end="constant_height", numerics={"rtol": 1e-9})
    want = ds.sweep({"speed_start": (0.5, 2.5)}, points=101, **kwargs).to_pandas()
    for chunk in (10, 33, 101):
        frame = dsd.sweep({"speed_start": (0.5, 2.5)}, points=101, chunk_points=chunk, **kwargs)
        assert_identical(frame.compute(), want)
    # Started at once on the client's cluster, the table then held by its workers.
    held = dsd.sweep({"speed_start": (0.5, 2.5)}, points=101, chunk_points=10, client=client, **kwargs)
    distributed.wait(held)
    assert sum(len(keys) for keys in client.has_what().values()) >= held.npartitions == 11
    assert_identical(held.compute(), want)


# 120 x 100 = 12,000 points, over the in-process limit of 10,000.
GRID = {
    "foot_separation": [0.3 + 0.01 * k for k in range(120)],
    "mass": [40.0 + 0.5 * k for k in range(100)],
}


@pytest.fixture(scope="module")
def halves() -> pd.DataFrame:
    """GRID's table from two in-process sweeps of 60 rows each, one after the other."""
    rows, masses = GRID["foot_separation"], GRID["mass"]
    return pd.concat(
        [
            ds.sweep({"foot_separation": rows[:60], "mass": masses}).to_pandas(),
            ds.sweep({"foot_separation": rows[60:], "mass": masses}).to_pandas(),
        ],
        ignore_index=True,
    )


def test_past_the_in_process_limit_the_table_is_its_parts_in_order(client: Any, halves: pd.DataFrame) -> None:
    with pytest.raises(ds.InvalidInput) as refused:
        ds.sweep(GRID)
    assert refused.value.errors == [
        {"field": "vary", "message": "the grid has 12000 points, more than the limit of 10000"}
    ]
    frame = dsd.sweep(GRID, chunk_points=3_000)
    assert frame.npartitions == 4 and frame.divisions == (0, 3000, 6000, 9000, 11999)
    assert_identical(frame.compute(), halves)
    # A lazy reduction on the cluster, chunk by chunk, is the in-process one's.
    assert frame["duration"].count().compute() == halves["duration"].count()


def test_a_worker_killed_mid_study_costs_time_not_rows(halves: pd.DataFrame) -> None:
    with _cluster() as cluster, distributed.Client(cluster) as client:
        frame = dsd.sweep(GRID, chunk_points=200)
        parts = client.compute(frame.to_delayed())
        distributed.wait(parts, return_when="FIRST_COMPLETED")
        pids = client.run(os.getpid)
        victim = sorted(pids.values())[0]
        os.kill(victim, signal.SIGKILL)
        assert sum(p.done() for p in parts) < len(parts), "the study ended before the kill"
        got = pd.concat(client.gather(parts))
        assert victim not in client.run(os.getpid).values()
    assert len(got) == 12_000 and got.index.is_unique
    assert_identical(got, halves)


def test_an_invalid_chunk_fails_with_the_packages_error_naming_the_value(client: Any) -> None:
    masses = [70.0] * 600 + [-3.0] + [70.0] * 99
    with pytest.raises(ds.InvalidInput) as local:
        ds.sweep({"mass": masses})
    # Up front, before anything runs: the in-process sweep's errors.
    with pytest.raises(ds.InvalidInput) as up_front:
        dsd.sweep({"mass": masses}, chunk_points=100)
    assert up_front.value.errors == local.value.errors == [
        {"field": "vary[0].values[600]", "message": "mass must be >= 0.001 kg and <= 100000 kg, got -3"}
    ]
    # A chunk solved on a worker (the seventh of 100 points) raises the same, not a traceback
    # of its own: the value's index counted from the grid's start.
    chunk = {
        "body": {},
        "axes": [{"parameter": "mass", "values": masses[600:]}],
        "start": 600,
        "offsets": [600],
    }
    with pytest.raises(ds.InvalidInput) as remote:
        client.submit(dsd.solve_chunk, chunk).result()
    assert remote.value.errors == local.value.errors
    assert str(remote.value) == "vary[0].values[600]: mass must be >= 0.001 kg and <= 100000 kg, got -3"


def test_an_empty_grid_is_refused_and_a_one_point_grid_is_one_row(client: Any) -> None:
    for empty in ({"mass": []}, {"mass": [], "foot_separation": [0.8]}):
        with pytest.raises(ds.InvalidInput) as local:
            ds.sweep(empty)
        with pytest.raises(ds.InvalidInput) as distributed_:
            dsd.sweep(empty)
        assert distributed_.value.errors == local.value.errors
    frame = dsd.sweep({"mass": [80]})
    assert frame.npartitions == 1
    assert_identical(frame.compute(), ds.sweep({"mass": [80]}).to_pandas())


def test_the_sweeps_keywords_and_checks_are_the_packages() -> None:
    for bad in (0, 10_001, 2.5, True):
        with pytest.raises(ds.InvalidInput) as e:
            dsd.sweep({"mass": [80]}, chunk_points=bad)
        assert e.value.errors[0]["field"] == "chunk_points" and "10000" in e.value.errors[0]["message"]
    with pytest.raises(TypeError, match="weight"):
        dsd.sweep({"mass": [80]}, weight=3)
    with pytest.raises(TypeError, match="include_trajectories"):
        dsd.sweep({"mass": [80]}, include_trajectories=True)
    with pytest.raises(ds.InvalidInput) as local:
        ds.sweep({"mass": (50, 90), "foot_separation": [0.8, 30]}, points=3, gravity=0)
    with pytest.raises(ds.InvalidInput) as distributed_:
        dsd.sweep({"mass": (50, 90), "foot_separation": [0.8, 30]}, points=3, gravity=0)
    assert distributed_.value.errors == local.value.errors and len(local.value.errors) == 2


SOBOL = dict(
    # Rows without a DSP (a foot separation below 0.65 m): rows left out in some chunks only.
    ranges={
        "foot_separation": (0.6, 0.9),
        "front_force_end": {"distribution": "normal", "mean": 720, "sd": 20},
    },
    outputs=["duration", "work_total_positive"],
    samples=96,
    seed=7,
    resamples=50,
)


def test_the_sobol_study_chunk_by_chunk_equals_the_in_process_one_bit_for_bit(client: Any) -> None:
    want = ds.sensitivity(method="sobol", **SOBOL)
    assert 0 < want.sobol["rows_left_out"] < 96
    # A row a chunk, uneven chunks (96 = 3 x 25 + 21), the default (2,500 rows of 4 points: one
    # chunk here).
    for rows, tasks in ((1, 96), (25, 4), (None, 1)):
        with distributed.get_task_stream(client) as stream:
            got = dsd.sensitivity(chunk_rows=rows, **SOBOL)
        assert got.sobol == want.sobol and got.inputs == want.inputs and got.warnings == want.warnings
        assert_identical(got.to_pandas(), want.to_pandas())
        keys = [str(t["key"]) for t in stream.data]
        assert sum(k.startswith("double-support-sobol-rows-") for k in keys) == tasks, (rows, keys)
        assert sum(k.startswith("sobol_answer-") for k in keys) == 1, keys
    other = dsd.sensitivity(**{**SOBOL, "seed": 8}, chunk_rows=30)
    assert other.sobol["rows"] != want.sobol["rows"]


def test_the_sobol_study_has_no_solve_limit_but_the_in_process_checks(client: Any) -> None:
    big = dict(ranges={"foot_separation": (0.7, 0.9), "mass": (60, 80), "gravity": (9.7, 9.9)}, samples=65536)
    with pytest.raises(ds.InvalidInput) as local:
        ds.sensitivity(method="sobol", **big)
    assert [e["field"] for e in local.value.errors] == ["samples"]
    assert "327680 solves, more than the limit of 300000" in local.value.errors[0]["message"]
    # Accepted here (not run: 327,680 solves): 65,536 rows of 5 points, 10 outputs each.
    from double_support import _native

    assert _native.sobol_shape(dsd._BODIES.sensitivity(method="sobol", **big)) == (65536, 5, 10)
    with pytest.raises(ds.InvalidInput) as local:
        ds.sensitivity(method="sobol", ranges={"mass": (1, 2)}, samples=4)
    with pytest.raises(ds.InvalidInput) as distributed_:
        dsd.sensitivity(ranges={"mass": (1, 2)}, samples=4)
    assert distributed_.value.errors == local.value.errors
    assert [e["field"] for e in local.value.errors] == ["samples"]
    with pytest.raises(ds.InvalidInput, match="method"):
        dsd.sensitivity(method="local")
    for bad in (0, -3, 2.5, True):
        with pytest.raises(ds.InvalidInput) as e:
            dsd.sensitivity(chunk_rows=bad, **SOBOL)
        assert e.value.errors[0]["field"] == "chunk_rows"


def test_a_worker_killed_mid_sobol_study_costs_time_not_the_answer() -> None:
    study = {**SOBOL, "samples": 4096}
    want = ds.sensitivity(method="sobol", **study)
    prefix = "double-support-sobol-rows-"

    def rows_in_memory(dask_scheduler: Any) -> int:
        return sum(
            1
            for key, task in dask_scheduler.tasks.items()
            if str(key).startswith(prefix) and task.state == "memory"
        )

    with _cluster() as cluster, distributed.Client(cluster) as client:
        answer: dict = {}

        def study_on_the_cluster() -> None:
            answer["got"] = dsd.sensitivity(client=client, chunk_rows=64, **study)

        thread = threading.Thread(target=study_on_the_cluster)
        thread.start()
        # Some chunks solved and kept, the study not over: kill a worker then.
        give_up = time.monotonic() + 60
        while client.run_on_scheduler(rows_in_memory) == 0:
            assert time.monotonic() < give_up, "no chunk of the study was solved"
            time.sleep(0.01)
        victim = sorted(client.run(os.getpid).values())[0]
        os.kill(victim, signal.SIGKILL)
        assert thread.is_alive(), "the study ended before the kill"
        thread.join(120)
        assert not thread.is_alive()
        assert victim not in client.run(os.getpid).values()
    got = answer["got"]
    assert got.sobol == want.sobol and got.inputs == want.inputs and got.warnings == want.warnings
    assert_identical(got.to_pandas(), want.to_pandas())


def test_a_sobol_chunk_with_invalid_inputs_fails_with_the_packages_error(client: Any) -> None:
    body = dsd._BODIES.sensitivity(method="sobol", **SOBOL)
    # A chunk whose body holds a range outside the input's valid range: the wire error naming
    # the range and its values, raised from the worker as the package's InvalidInput.
    bad = {**body, "ranges": [{**body["ranges"][0], "low": -0.5}, body["ranges"][1]]}
    with pytest.raises(ds.InvalidInput) as local:
        ds.sensitivity(method="sobol", **{**SOBOL, "ranges": {"foot_separation": (-0.5, 0.9), **{k: v for k, v in SOBOL["ranges"].items() if k != "foot_separation"}}})
    with pytest.raises(ds.InvalidInput) as remote:
        client.submit(dsd.sobol_rows, bad, 0, 10).result()
    assert remote.value.errors == local.value.errors
    assert remote.value.errors[0]["field"] == "ranges[0]" and "-0.5" in remote.value.errors[0]["message"]
    # Rows outside the study's design, and a reduction missing a chunk: named, not a traceback.
    with pytest.raises(ds.InvalidInput) as rows:
        client.submit(dsd.sobol_rows, body, 90, 100).result()
    assert rows.value.errors == [
        {"field": "rows", "message": "must be rows start..stop with 0 <= start < stop <= 96 (the study's samples), got 90..100"}
    ]
    pieces = [client.submit(dsd.sobol_rows, body, lo, lo + 32) for lo in (0, 64)]
    with pytest.raises(ds.InvalidInput) as gap:
        client.submit(dsd.sobol_answer, body, pieces).result()
    assert gap.value.errors[0]["field"] == "pieces[1]"
    assert "rows 32..stop" in gap.value.errors[0]["message"]


GAIT = dict(
    speed_start=1.2,
    foot_separation=0.8,
    hip_height=0.9,
    gravity=9.81,
    mass=70,
    theta_rear_start=-0.3141592653589793,
    theta_front_end=0.3141592653589793,
    samples_per_phase=2,
)


def test_a_gait_sweep_past_the_in_process_limit_is_its_in_process_parts(client: Any) -> None:
    # 230 step lengths (over the in-process limit of 200) at 110 steps/min, some infeasible.
    lengths = [0.3 + 0.0075 * k for k in range(230)]
    vary = {"curve": "step_length_at_cadence", "cadence": 110, "values": lengths}
    with pytest.raises(ds.InvalidInput) as refused:
        ds.gait(vary=vary, **GAIT)
    assert refused.value.errors == [{"field": "vary.values", "message": "must hold 1 to 200 values, got 230"}]
    halves = [ds.gait(vary={**vary, "values": part}, **GAIT) for part in (lengths[:115], lengths[115:])]
    want = pd.concat([h.to_pandas() for h in halves], ignore_index=True)
    assert set(want["feasible"]) == {True, False}
    for chunk in (115, 200, 37):
        frame = dsd.gait_sweep(vary, chunk_values=chunk, **GAIT)
        assert frame.npartitions == -(-230 // chunk)
        got = frame.compute()
        got.attrs = want.attrs = {}
        assert_identical(got, want)
    # The sweep's work exponent from the table, by the wire crate: the in-process one on a sweep
    # that fits in process, and on the whole table the least squares of its logs.
    small = {**vary, "values": lengths[:120]}
    inside = ds.gait(vary=small, **GAIT)
    assert dsd.work_exponent(dsd.gait_sweep(small, chunk_values=50, **GAIT)) == inside.sweep["work_exponent"]
    x, y = np.log(want["value"]), np.log(want["work_positive"])
    slope = float(np.polyfit(x, y, 1)[0])
    assert dsd.work_exponent(want) == pytest.approx(slope, rel=1e-9)


def test_a_gait_sweep_has_the_in_process_checks_and_names_a_chunks_value(client: Any) -> None:
    vary = {"curve": "step_length_at_cadence", "cadence": 110, "values": [0.6] * 250 + [-1.0]}
    with pytest.raises(ds.InvalidInput) as up_front:
        dsd.gait_sweep(vary, **GAIT)
    assert up_front.value.errors == [{"field": "vary.values[250]", "message": "must be a positive number, got -1"}]
    # The curve's own checks, which the in-process sweep makes once the count is right.
    bad = {"curve": "step_length_at_cadence", "values": [0.6] * 300}
    with pytest.raises(ds.InvalidInput) as local:
        ds.gait(vary={**bad, "values": [0.6]}, **GAIT)
    with pytest.raises(ds.InvalidInput) as distributed_:
        dsd.gait_sweep(bad, **GAIT)
    assert distributed_.value.errors == local.value.errors and local.value.errors[0]["field"] == "vary.cadence"
    for wrong in (0, 201, 1.5, True):
        with pytest.raises(ds.InvalidInput) as e:
            dsd.gait_sweep(vary, chunk_values=wrong, **GAIT)
        assert e.value.errors[0]["field"] == "chunk_values"
    chunk = {"body": dsd._BODIES.gait(vary={**vary, "values": vary["values"][200:]}, **GAIT), "start": 200}
    with pytest.raises(ds.InvalidInput) as remote:
        client.submit(dsd.solve_gait_chunk, chunk).result()
    assert remote.value.errors == up_front.value.errors


def test_the_package_works_without_dask_and_says_what_to_install() -> None:
    code = (
        "import sys; sys.modules['dask'] = None\n"
        "import double_support as ds\n"
        "assert ds.solve().duration > 0\n"
        "try:\n"
        "    import double_support.dask\n"
        "except ImportError as e:\n"
        "    print(e)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout == (
        "double_support.dask needs dask[distributed], pandas and pyarrow (dask is not installed): "
        "pip install 'double-support[dask]'\n"
    )
    plain = subprocess.run(
        [sys.executable, "-c", "import sys, double_support; print('dask' in sys.modules)"],
        capture_output=True,
        text=True,
        check=True,
    )
    assert plain.stdout == "False\n"


def test_a_huge_spaced_grid_is_a_small_graph_until_computed() -> None:
    # 10^8 points: 10,000 chunks of whole rows, each carrying its row's spacing, not its values.
    frame = dsd.sweep({"foot_separation": (0.7, 1.4), "mass": (50, 100)}, points=10_000)
    assert frame.npartitions == 10_000 and frame.divisions[-1] == 10**8 - 1
    chunks = list(dsd._chunks(dsd._axes(dsd._BODIES.sweep({"mass": (50, 100)}, 10_000)), 7))
    assert len(chunks) == 1429 and chunks[1][2] == [
        {"parameter": "mass", "spaced": {"start": 50, "stop": 100, "steps": 10_000}, "lo": 7, "hi": 14}
    ]
    assert len(pickle.dumps(chunks)) < 200_000
