"""Threads: solves from many threads at once give the answers of the same solves one by one,
and the solver runs without the GIL, so other Python threads go on meanwhile."""

from __future__ import annotations

import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import pytest

import double_support as ds


def test_concurrent_solves_equal_sequential_ones() -> None:
    separations = [0.7 + 0.01 * i for i in range(40)]
    sequential = [ds.solve(foot_separation=L).summary for L in separations]
    with ThreadPoolExecutor(max_workers=4) as pool:
        concurrent = list(pool.map(lambda L: ds.solve(foot_separation=L).summary, separations))
    assert concurrent == sequential


def test_sweeps_and_solves_share_threads_safely() -> None:
    with ThreadPoolExecutor(max_workers=3) as pool:
        sweeps = [pool.submit(ds.sweep, {"mass": [60, 70, 80]}) for _ in range(3)]
        solves = [pool.submit(ds.solve, mass=m) for m in (60, 70, 80)]
        points = [s.result().points for s in sweeps]
        durations = [s.result().duration for s in solves]
    for p in points:
        assert [q["duration"] for q in p] == durations


CALLS = {
    # Each call runs for tens of milliseconds, so that the main thread's 1 ms naps see it under
    # way even on a busy machine (a 400-point sweep, 1 ms, was sometimes over between two naps).
    "sweep": lambda: [ds.sweep({"foot_separation": (0.7, 1.4)}, points=2000) for _ in range(5)],
    "sensitivity": lambda: ds.sensitivity(
        method="sobol", ranges={"foot_separation": (0.7, 1.0)}, samples=4096, resamples=10
    ),
    # Ten optimisations of 2–3 ms each.
    "optimize": lambda: [
        ds.optimize(
            "work_total_positive_per_metre",
            {"foot_separation": (0.7, 1.2), "theta_dot_rear_start": (-1.3, -0.9)},
            starts=16,
            samples=2001,
        )
        for _ in range(10)
    ],
}


@pytest.mark.parametrize("name", list(CALLS))
def test_the_gil_is_released_while_the_solver_runs(name: str) -> None:
    """With a switch interval far longer than the test, a thread that kept the GIL through the
    call would let the main thread run only once it was over; the main thread sees it under way."""
    state = {"in_call": False, "done": False}
    seen_during = 0

    def work() -> None:
        state["in_call"] = True
        CALLS[name]()
        state["done"] = True

    old = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    try:
        worker = threading.Thread(target=work)
        worker.start()
        while worker.is_alive():
            if state["in_call"] and not state["done"]:
                seen_during += 1
            time.sleep(0.001)
        worker.join()
    finally:
        sys.setswitchinterval(old)
    assert state["done"]
    assert seen_during > 0
