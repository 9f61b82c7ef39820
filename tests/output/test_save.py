"""save(): one output folder, all files or none."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import trimesh

from swept.errors import ArgumentError
from swept.output import save
from swept.output.atomic import MARKER
from swept.output.report import stratum_entries


@pytest.fixture
def report(strata, patches) -> dict:
    return {"name": "demo", "strata": stratum_entries(strata, patches), "timings": {"mesh": 0.5}}


def test_save_writes_the_whole_folder(tmp_path: Path, report, strata, patches) -> None:
    target = tmp_path / "swept-out" / "demo"
    paths = save(target, report, strata, patches, formats=("stl", "GLB", "stl"))
    # no solid: the candidate strata as strata.<fmt> (a soup is not a boundary)
    names = ["strata.stl", "strata.glb", "view.html", "plotly.min.js", "view.png", "report.json"]
    assert paths == [target / n for n in names]
    assert sorted(p.name for p in target.iterdir()) == sorted([MARKER, *names])
    assert [p.name for p in target.parent.iterdir()] == ["demo"]
    written = json.loads((target / "report.json").read_text())
    assert written["timings"]["mesh"] == 0.5 and written["timings"]["output"] > 0
    assert "output" not in report["timings"]  # the caller's report is not changed
    faces = sum(len(p.faces) for p in patches)
    assert len(trimesh.load(target / "strata.glb", force="mesh").faces) == faces


def test_save_without_view_and_with_a_solid(tmp_path: Path, report, strata, patches) -> None:
    solid = trimesh.creation.icosphere(subdivisions=1)
    paths = save(
        tmp_path / "run", report, strata, patches, formats=("ply",), view=False, solid=solid
    )
    assert [p.name for p in paths] == ["boundary.ply", "report.json"]
    assert len(trimesh.load(paths[0], process=False).faces) == len(solid.faces)


def test_rerun_replaces_the_old_folder(tmp_path: Path, report, strata, patches) -> None:
    target = tmp_path / "run"
    save(target, report, strata, patches, formats=("stl", "obj"), view=False)
    save(target, report, strata, patches, formats=("ply",), view=False)
    assert sorted(p.name for p in target.iterdir()) == [MARKER, "report.json", "strata.ply"]


def test_failure_leaves_no_folder(tmp_path: Path, report, strata, patches) -> None:
    bad = {**report, "boundary": {"volume": float("nan")}}  # report.json is written last
    with pytest.raises(ValueError, match="finite"):
        save(tmp_path / "run", bad, strata, patches)
    assert list(tmp_path.iterdir()) == []


def test_unknown_format_fails_before_any_work(tmp_path: Path, report, strata, patches) -> None:
    with pytest.raises(ArgumentError, match="unknown mesh format 'step'"):
        save(tmp_path / "run", report, strata, patches, formats=("stl", "step"))
    assert list(tmp_path.iterdir()) == []
