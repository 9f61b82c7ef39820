"""``swept run``, ``swept contains`` and ``swept motion`` on mesh specs; the built-in
mesh-bracket example, its STL and the report's schema."""

from __future__ import annotations

import json

import numpy as np
import pytest
import trimesh

from swept import examples
from swept.cli import main
from swept.examples.make_mesh_bracket import bracket
from swept.output.schema import json_schema, validate_report
from test_cli import run

SLIDE = '[parameters]\ns = [0, 1]\n[[motions]]\ntype = "translation"\noffset = ["2*s", 0, 0]\n'


def test_the_bracket_example_runs_from_any_folder(tmp_path):
    done = run(["run", "mesh-bracket", "--strict"], tmp_path)
    assert done.returncode == 0, done.stderr
    folder = tmp_path / "swept-out" / "mesh-bracket"
    assert {p.name for p in folder.iterdir()} == {
        ".swept-output",
        "boundary.stl",
        "view.html",
        "plotly.min.js",
        "view.png",
        "report.json",
    }
    report = json.loads((folder / "report.json").read_text())
    validate_report(report)
    boundary = report["boundary"]
    assert boundary["certified"] and boundary["watertight"] and boundary["components"] == 1
    assert report["entity"]["faces"] == 420 and report["motion"]["kind"] == "screw"
    assert boundary["volume"] > 5 * report["entity"]["volume"]
    assert abs(boundary["volume"] - boundary["check"]["estimate"]) <= boundary["volume_error"]
    written = trimesh.load(folder / "boundary.stl")
    assert written.volume == pytest.approx(boundary["mesh_volume"], rel=1e-6)
    assert "certified" in done.stdout and "screw" in done.stdout
    assert "in 1 segment," in done.stdout and "1 component, 0 voids;" in done.stdout


def test_the_committed_bracket_is_what_its_script_makes():
    committed = trimesh.load(examples.path("mesh-bracket").with_name("mesh-bracket.stl"))
    made = bracket()
    assert len(committed.faces) == len(made.faces) <= 2000
    assert committed.volume == pytest.approx(made.volume, rel=1e-9)
    assert np.allclose(committed.bounds, made.bounds)


def test_the_example_is_listed_as_a_mesh_sweep(capsys):
    assert examples.names("mesh") == ["arm-links-trajectory", "arm-links-workspace", "mesh-bracket"]
    assert not {"mesh-bracket", "arm-links-trajectory"} & set(examples.names("sweep"))
    assert main(["examples"]) == 0 and "mesh-bracket" in capsys.readouterr().out


def test_run_writes_the_formats_and_the_report_fits_its_schema(spec_in, tmp_path):
    path = spec_in(SLIDE)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out), "--format", "stl,ply", "--no-view"]) == 0
    assert {p.name for p in out.iterdir()} == {
        ".swept-output",
        "boundary.stl",
        "boundary.ply",
        "report.json",
    }
    report = json.loads((out / "report.json").read_text())
    validate_report(report)
    assert report["boundary"]["volume"] == pytest.approx(3.0, rel=1e-12)
    assert report["motion"]["exact"] and report["motion"]["screws"][0]["advance"] == 2.0
    with pytest.raises(ValueError, match="surprise"):
        validate_report({**report, "surprise": 1})


def test_contains_answers_with_the_membership(spec_in, capsys):
    path = spec_in(SLIDE)
    assert main(["contains", str(path), "2.5", "0.5", "0.5"]) == 0
    assert main(["contains", str(path), "--", "-0.1", "0.5", "0.5"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines == ["2.5 0.5 0.5 inside", "-0.1 0.5 0.5 outside"]


def test_swept_motion_refuses_a_mesh_spec_in_one_line(spec_in, capsys):
    path = spec_in(SLIDE)
    assert main(["motion", str(path), "--out", str(path.parent / "m")]) == 2
    line = capsys.readouterr().err.strip()
    assert len(line.splitlines()) == 1 and "a mesh sweep" in line and "--keyframes" in line


def test_swept_schema_holds_the_mesh_report(capsys):
    assert main(["schema"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert {"MeshSweepReport", "MeshEntity", "MeshMotion"} <= set(printed["$defs"])
    assert {"$ref": "#/$defs/MeshSweepReport"} in json_schema()["oneOf"]
