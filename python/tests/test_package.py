"""The package as installed: the issue's one-liner, the names it exports, the docstrings and
stubs that an editor shows (each input named with its unit and default, from the solver's own
table)."""

from __future__ import annotations

import ast
import inspect
import os
import subprocess
import sys
from pathlib import Path

import double_support as ds
from double_support import _native

PACKAGE = Path(ds.__file__).parent


def test_the_one_liner_prints_the_papers_duration() -> None:
    out = subprocess.run(
        [sys.executable, "-c", "import double_support as ds; print(ds.solve().duration)"],
        capture_output=True,
        text=True,
        check=True,
    )
    assert out.stdout == "0.11816375169717605\n"


def _number(v: float) -> str:
    return repr(v) if v != int(v) else str(int(v))


def test_every_call_documents_every_input_with_its_unit_range_and_default() -> None:
    calls = (
        ds.solve,
        ds.sweep,
        ds.phase_plane,
        ds.sensitivity,
        ds.optimize,
        ds.Client.solve,
        ds.Client.sweep,
        ds.Client.sensitivity,
        ds.Client.optimize,
    )
    for call in calls:
        doc = inspect.getdoc(call) or ""
        names = inspect.signature(call).parameters
        for name, unit, paper, described, _ in _native.parameters():
            assert name in names, (call, name)
            line = next(l for l in doc.splitlines() if l.lstrip().startswith(f"- ``{name}``"))
            text = " ".join(
                l.strip() for l in doc.split(f"- ``{name}``", 1)[1].split("\n- ")[0].splitlines()
            )
            if unit:
                assert unit in text, (call.__qualname__, name, text)
            if paper is not None and name not in ("theta_rear_start", "theta_front_end"):
                assert f"Default {_number(paper)}" in text, (call.__qualname__, name, text)
            assert line


def test_every_study_argument_is_documented_in_the_wire_contracts_words() -> None:
    """The studies' own keywords are the request bodies' fields, each with a line of its own."""
    for call, fields in (
        (
            ds.sensitivity,
            ("method", "outputs", "inputs", "derivatives", "ranges", "samples", "seed", "resamples"),
        ),
        (
            ds.optimize,
            ("objective", "inputs", "goal", "constraints", "starts", "max_evaluations", "xtol",
             "samples"),
        ),
    ):
        doc = inspect.getdoc(call) or ""
        names = inspect.signature(call).parameters
        for name in (*fields, "numerics"):
            assert name in names, (call, name)
            assert f"- ``{name}``" in doc, (call.__qualname__, name)
    defaults = inspect.signature(ds.optimize).parameters
    assert defaults["starts"].default == 4 and defaults["samples"].default == 201
    assert defaults["max_evaluations"].default == 2000 and defaults["xtol"].default == 1e-8
    assert inspect.signature(ds.sensitivity).parameters["method"].default == "local"


def test_the_stub_lists_what_the_extension_exports() -> None:
    stub = ast.parse((PACKAGE / "_native.pyi").read_text())
    declared = {
        node.name
        for node in stub.body
        if isinstance(node, (ast.FunctionDef, ast.ClassDef))
    } | {
        t.id
        for node in stub.body
        if isinstance(node, (ast.AnnAssign,)) and isinstance((t := node.target), ast.Name)
    }
    exported = {n for n in dir(_native) if not n.startswith("_")} | {"__version__"}
    assert declared == exported
    assert (PACKAGE / "py.typed").exists()


def test_the_tests_run_the_installed_package() -> None:
    source = Path(__file__).resolve().parents[1] / "double_support"
    installed = os.environ.get("DOUBLE_SUPPORT_BIN") is not None  # set by run-tests.sh
    if installed:
        assert PACKAGE.resolve() != source.resolve(), PACKAGE


def test_the_package_exports_its_names() -> None:
    for name in ds.__all__:
        assert hasattr(ds, name), name
    assert ds.PARAMETERS[0] == "gravity" and len(ds.PARAMETERS) == 11
    assert ds.__version__ == _native.__version__
