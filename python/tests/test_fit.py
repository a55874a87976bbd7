"""``double_support.fit``: the real trace of docs/fit.md in process and through the service, the
same answer as the command line's, a DataFrame in and out, the refusals of bad traces with
their column, sample and time, and with a walking speed the subject's periodic gait, the same as
``double_support.gait``'s."""

from __future__ import annotations

import json
import math
import subprocess
from pathlib import Path
from typing import Any, Dict, List

import pytest

import double_support as ds

ROOT = Path(__file__).resolve().parents[2]
TRACE = ROOT / "tests" / "data" / "example_vertical_grf.csv"
SUBJECT = {"hip_height": 0.92, "foot_separation": 0.6}


def columns() -> Dict[str, List[float]]:
    t, f = [], []
    for line in TRACE.read_text().splitlines():
        a, b = line.split(",")
        t.append(float(a))
        f.append(float(b))
    return {"t": t, "vertical": f}


def check(fit: ds.Fit) -> None:
    assert fit.detection["threshold"] == 50.0
    assert fit.detection["threshold_origin"] == "default"
    assert fit.stances == 46
    assert len(fit.events[0]["heel_strikes"]) == 46
    assert len(fit.dsps) == 45
    assert abs(fit.stride["mean"] - 1.2007) < 5e-5
    assert abs(fit.dsp["mean"] - 0.1501) < 5e-5
    assert abs(fit.body_weight["value"] - 959.6) < 0.05
    assert abs(fit.linearity["vertical"]["r_squared"]["mean"] - 0.972) < 5e-4
    assert fit.linearity["verdict"] == "not_linear_within_noise"
    assert fit.fit["duration_error_max"] < 0.02
    assert fit.fit["held"] == ["speed_start"]


def test_the_real_trace_in_process_gives_the_documented_figures() -> None:
    fit = ds.fit(columns(), **SUBJECT)
    check(fit)
    assert fit.inputs["threshold"] == 50.0
    assert fit.inputs["hip_height"] == 0.92


def test_a_dataframe_goes_in_and_tables_come_out() -> None:
    pd = pytest.importorskip("pandas")
    df = pd.read_csv(TRACE, header=None, names=["t", "vertical"])
    fit = ds.fit(df, **SUBJECT)
    check(fit)
    table = fit.to_pandas()
    assert len(table) == 45
    assert list(table.columns[:4]) == ["rising_foot", "start", "duration", "samples"]
    assert abs(table["duration"].mean() - fit.dsp["mean"]) < 1e-12
    assert (abs(table["model_duration"] / table["duration"] - 1) < 0.02).all()
    events = fit.to_pandas("events")
    assert (events["event"] == "heel_strike").sum() == 46
    assert events["t"].is_monotonic_increasing
    with pytest.raises(ValueError):
        fit.to_pandas("strides")


def test_the_client_and_the_command_line_give_the_same_answer(
    client: ds.Client, binary: Path
) -> None:
    local = ds.fit(columns(), **SUBJECT)
    remote = client.fit(columns(), **SUBJECT)
    check(remote)
    assert remote.dsps == local.dsps
    assert remote.fit == local.fit
    done = subprocess.run(
        [str(binary), "fit", "--input", str(TRACE), "--hip-height", "0.92", "--foot-separation", "0.6"],
        capture_output=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    cli: Dict[str, Any] = json.loads(done.stdout)
    assert cli["dsps"] == local.dsps
    assert cli["linearity"] == local.linearity


def short() -> Dict[str, List[Any]]:
    c = columns()
    return {"t": c["t"][:400], "vertical": c["vertical"][:400]}


def refusals() -> List[Any]:
    out = []
    c = short()
    out.append(("too short", {"t": c["t"][:10], "vertical": c["vertical"][:10]}, "trace.t", "has 10 samples"))
    t = list(c["t"])
    t[100], t[101] = t[101], t[100]
    out.append(("unsorted", {"t": t, "vertical": c["vertical"]}, "trace.t", "sample 101"))
    t = [s + (0.02 if i >= 200 else 0.0) for i, s in enumerate(c["t"])]
    out.append(("gap", {"t": t, "vertical": c["vertical"]}, "trace.t", "gap before sample 200"))
    f = list(c["vertical"])
    f[150] = math.nan
    out.append(("NaN", {"t": c["t"], "vertical": f}, "trace.vertical", "sample 150"))
    f = list(c["vertical"])
    f[60] = -80.0
    out.append(("negative", {"t": c["t"], "vertical": f}, "trace.vertical", "noise floor"))
    out.append(
        ("one stance", {"t": c["t"][:150], "vertical": c["vertical"][:150]}, "trace.vertical", "at least two")
    )
    out.append(
        ("coarse", {"t": c["t"][::3], "vertical": c["vertical"][::3]}, "trace.t", "median step")
    )
    out.append(("unequal", {"t": c["t"], "vertical": c["vertical"][:399]}, "trace.vertical", "has 399 samples"))
    return out


@pytest.mark.parametrize("name,data,field,words", refusals(), ids=[r[0] for r in refusals()])
def test_a_bad_trace_is_refused_in_process_and_by_the_service_alike(
    name: str, data: Dict[str, Any], field: str, words: str, client: ds.Client
) -> None:
    with pytest.raises(ds.InvalidInput) as local:
        ds.fit(data)
    assert local.value.errors[0]["field"] == field
    assert words in local.value.errors[0]["message"]
    with pytest.raises(ds.InvalidInput) as remote:
        client.fit(data)
    assert remote.value.errors == local.value.errors


def test_with_a_walking_speed_the_fit_has_the_subjects_periodic_gait(client: ds.Client) -> None:
    fit = ds.fit(columns(), hip_height=0.92, speed_mean=1.0)
    gait = fit.periodic_gait
    stride = fit.stride["mean"]
    # The fit's subject, the step length speed x stride / 2, the DSP's share of a step.
    assert gait["subject"] == {
        "mass": fit.subject["mass"],
        "hip_height": 0.92,
        "speed_mean": 1.0,
        "foot_separation": fit.subject["foot_separation"],
        "dsp_fraction": 2 * fit.dsp_share,
        "gravity": 9.81,
    }
    summary = gait["summary"]
    assert abs(summary["cadence"] / 60 - 2 / stride) < 1e-9
    assert abs(summary["dsp_fraction"] - 2 * fit.dsp_share) < 1e-10
    assert abs(summary["dsp_duration"] - fit.dsp["mean"]) < 1e-10
    assert gait["measured"]["stride_model"] == 2 * summary["step_duration"]
    assert gait["measured"]["stride_measured"] == stride
    assert abs(gait["inputs"]["theta_rear_start"] - -0.2258) < 5e-5
    assert fit.units["periodic_gait.summary.cadence"] == "steps/min"
    # The same numbers as double_support.gait's subject form.
    direct = ds.gait(subject=gait["subject"])
    assert direct.summary == summary
    solved = {i["name"]: i["value"] for i in direct.step_inputs}
    for name in ("theta_rear_start", "speed_start", "theta_front_end", "front_force_end"):
        assert solved[name] == gait["inputs"][name], name
    # Through the service, the same; without a speed, none.
    remote = client.fit(short(), hip_height=0.92, speed_mean=1.0)
    assert remote.periodic_gait == ds.fit(short(), hip_height=0.92, speed_mean=1.0).periodic_gait
    assert remote.periodic_gait is not None
    assert ds.fit(short(), hip_height=0.92).periodic_gait is None
