"""Every report.json swept writes fits the published schema (swept.output.schema), checked
by the pydantic models and, where jsonschema is installed, by the JSON Schema itself."""

from __future__ import annotations

import json

import pytest

import swept
from swept import examples
from swept.output.schema import json_schema, validate_report
from test_cli import run


def fits(report: dict) -> None:
    plain = json.loads(json.dumps(report))  # what report.json holds
    validate_report(plain)
    try:
        import jsonschema
    except ImportError:
        return
    jsonschema.validate(plain, json_schema())


@pytest.mark.parametrize("name", examples.names("sweep"))
def test_the_strata_of_every_example_fit(solve_example, name):
    report = solve_example(name).report
    fits(report)
    assert all("on_boundary" in s for s in report["strata"])


@pytest.mark.parametrize("name", ["capsule", "implicit-hollow-ball"])
def test_a_solid_with_its_check_fits(name):
    report = swept.solve(swept.load(name)).report
    assert "boundary" in report
    fits(report)


def test_a_machining_job_fits():
    fits(swept.solve(swept.load("machining-pocket")).report)


def test_a_mesh_sweep_fits():
    fits(swept.solve(swept.load("mesh-bracket")).report)


def test_an_unknown_field_is_refused():
    report = json.loads(json.dumps(swept.solve(swept.load("capsule"), solid=False).report))
    report["surprise"] = 1
    with pytest.raises(ValueError, match="surprise"):
        validate_report(report)


def test_swept_schema_prints_it(tmp_path):
    done = run(["schema"], tmp_path)
    assert done.returncode == 0, done.stderr
    printed = json.loads(done.stdout)
    assert {"SweepReport", "MachiningReport", "MeshSweepReport", "Stratum", "Check"} <= set(
        printed["$defs"]
    )
