"""The command line: outputs written, errors one line with exit status 2, nothing half-written."""

import json
import subprocess
import sys

import pytest

from swept.cli import main


def run(args, cwd):
    return subprocess.run(
        [sys.executable, "-m", "swept.cli", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_demo_writes_everything(tmp_path):
    done = run(["demo"], tmp_path)
    assert done.returncode == 0, done.stderr
    folder = tmp_path / "swept-out" / "paper-rotated-surface"
    names = {p.name for p in folder.iterdir()}
    assert names == {"report.json", "boundary.stl", "view.html", "view.png"}
    report = json.loads((folder / "report.json").read_text())
    assert report["name"] == "paper-rotated-surface"
    assert {s["kind"] for s in report["strata"]} == {"face", "interior"}
    assert set(report["timings"]) >= {"singular", "mesh", "output"}
    assert "interior" in done.stdout and "timings" in done.stdout


def test_run_named_example_with_formats(tmp_path):
    code = main(
        [
            "run",
            "torus",
            "--out",
            str(tmp_path / "t"),
            "--format",
            "stl,ply,obj,glb",
            "--resolution",
            "12",
            "--no-view",
        ]
    )
    assert code == 0
    names = {p.name for p in (tmp_path / "t").iterdir()}
    assert names == {"report.json", "boundary.stl", "boundary.ply", "boundary.obj", "boundary.glb"}


def test_examples_lists_builtins(capsys):
    assert main(["examples"]) == 0
    listing = capsys.readouterr().out
    for name in ("paper-rotated-surface", "paper-robot-rrprr", "torus", "capsule"):
        assert name in listing


BAD_SPEC = """
name = "bad"
[parameters]
u = [0, 1]
v = [0, 1]
w = [0, 1]
[entity]
type = "parametric"
point = ["u", "v", "os.system('true')"]
"""


@pytest.mark.parametrize(
    "args, problem",
    [
        (["run", "no-such-thing"], "no such spec file or built-in example"),
        (["run", "torus", "--format", "xyz"], "unknown mesh format"),
        (["run", "torus", "--resolution", "1"], "--resolution"),
        (["run"], "Missing argument"),
        (["frobnicate"], "No such command"),
        (["run", "SPEC"], "SPEC: entity.point[2]: unknown function 'os.system'"),
    ],
)
def test_bad_input_exit_2_one_line(tmp_path, args, problem):
    (tmp_path / "SPEC").write_text(BAD_SPEC)
    done = run(args, tmp_path)
    assert done.returncode == 2
    assert problem in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1
    assert "Traceback" not in done.stderr
    assert not (tmp_path / "swept-out").exists()
