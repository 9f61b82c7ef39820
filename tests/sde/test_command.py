"""``run_motion_command``: report.json with the keys of docs/report.md, the picture, bad input."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import swept
from swept.errors import SpecError
from swept.output.motion import run_motion_command
from swept.output.motion_report import analysis_report
from swept.sde import analyze_motion, markers_of

EXAMPLES = Path(swept.__file__).parent / "examples"
KEYS = {"autonomous", "B", "b", "kind"}
SCREW_KEYS = {"omega", "axis_point", "axis_direction", "pitch"}


def test_spec_report(tmp_path):
    text, paths = run_motion_command(
        str(EXAMPLES / "sde-disk-helix-type1.toml"), None, None, tmp_path
    )
    assert paths == [tmp_path / "report.json", tmp_path / "motion.png"]
    assert "twist" in text and "type 1" in text
    report = json.loads((tmp_path / "report.json").read_text())
    (entry,) = report["motions"]
    assert entry.keys() >= KEYS | SCREW_KEYS
    assert entry["kind"] == "twist" and entry["autonomous"] is True
    assert np.isclose(entry["pitch"], 0.5) and np.isclose(entry["omega"], 4 * np.pi)
    assert entry["sweep_type"]["type"] == 1
    assert (tmp_path / "motion.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(tmp_path.glob(".*tmp*"))


def test_composed_motion_reported():
    spec = (EXAMPLES / "sde-square-rotation-type1.toml").read_text()
    spec += '\n[[motions]]\ntype = "translation"\noffset = [0, 0, "v"]\n'
    report = analysis_report(analyze_motion(swept.load(spec)))
    assert [m["kind"] for m in report["motions"]] == ["rotation", "translation"]
    composed = report["composed"]
    assert composed["kind"] == "twist" and np.isclose(composed["pitch"], 1.0)
    assert "sweep_type" in composed and "sweep_type" not in report["motions"][0]


def test_translation_report_has_null_pitch():
    spec = (
        (EXAMPLES / "sde-square-rotation-type1.toml")
        .read_text()
        .replace(
            'type = "rotation"\naxis = [0, 0, 1]\nangle = "v"',
            'type = "translation"\noffset = ["v", 0, 0]',
        )
    )
    entry = analysis_report(analyze_motion(swept.load(spec)))["motions"][0]
    assert entry["kind"] == "translation" and entry["pitch"] is None
    json.dumps(entry, allow_nan=False)


def test_keyframes_report(tmp_path, make_screw):
    motion = make_screw(np.array([0.0, 0.0, np.pi]), np.zeros(3), 0.0)
    times = np.linspace(0, 1, 9)
    a, xi = motion.frame(times)
    path = tmp_path / "keys.csv"
    rows = np.column_stack([times, xi, a.reshape(9, 9)])
    header = "t,x,y,z," + ",".join(f"r{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3))
    np.savetxt(path, rows, delimiter=",", fmt="%.17g", header=header, comments="")
    text, _ = run_motion_command(None, str(path), None, tmp_path / "out")
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    assert report["motions"][0]["kind"] == "rotation"
    assert report["source"]["columns"] == header.split(",")


def test_markers_report(tmp_path, general):
    times = np.linspace(0, 1, 21)
    base, markers = markers_of(general, times, np.zeros(3), np.eye(3)[:2])
    path = tmp_path / "markers.csv"
    np.savetxt(path, np.column_stack([times, base, markers.reshape(21, 6)]), delimiter=",")
    run_motion_command(None, None, str(path), tmp_path / "out")
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    entry = report["motions"][0]
    assert entry["kind"] == "general" and entry["autonomous"] is False
    assert len(entry["instantaneous"]) == 11 and report["inverse"]["samples"] == 21


@pytest.mark.parametrize(
    "args, message",
    [
        ((None, None, None), "exactly one"),
        (("a.toml", "k.csv", None), "exactly one"),
        (("missing.toml", None, None), "missing.toml: cannot read"),
        ((None, "missing.csv", None), "missing.csv: cannot read"),
    ],
)
def test_bad_arguments(tmp_path, args, message):
    with pytest.raises(SpecError, match=message):
        run_motion_command(*args, tmp_path)
    assert not (tmp_path / "report.json").exists()


def test_bad_keyframe_rotation_names_the_file(tmp_path):
    path = tmp_path / "bad.csv"
    quats = Rotation.identity(2).as_quat()
    quats[1] *= 1.5
    table = np.column_stack([[0, 1], np.zeros((2, 3)), quats])
    np.savetxt(path, table, delimiter=",", header="t,x,y,z,qx,qy,qz,qw", comments="")
    with pytest.raises(SpecError, match=f"^{path}: keyframe 2 is not a rotation"):
        run_motion_command(None, str(path), None, tmp_path / "out")
