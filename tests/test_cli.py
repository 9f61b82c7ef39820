"""The command line: outputs written, errors one line with exit status 2, nothing half-written."""

import json
import math
import re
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
    assert names == {
        ".swept-output",
        "report.json",
        "boundary.stl",
        "view.html",
        "plotly.min.js",
        "view.png",
    }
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
    assert names == {
        ".swept-output",
        "report.json",
        "boundary.stl",
        "boundary.ply",
        "boundary.obj",
        "boundary.glb",
    }


def test_examples_lists_builtins(capsys):
    assert main(["examples"]) == 0
    listing = capsys.readouterr().out
    for name in ("paper-rotated-surface", "paper-robot-rrprr", "torus", "capsule"):
        assert name in listing
    assert "seed" not in listing.lower()  # the papers by their authors, not by our label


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


def test_contains_points(tmp_path, capsys):
    assert main(["contains", "capsule", "0.4", "0", "0"]) == 0
    assert capsys.readouterr().out.split()[-1] == "inside"
    points = tmp_path / "p.txt"
    points.write_text("# x y z\n0 0 0\n1.1 0 0\n0.4 0 0.3\n")
    assert main(["contains", "capsule", "--points", str(points)]) == 0
    assert [line.split()[-1] for line in capsys.readouterr().out.splitlines()] == [
        "inside",
        "outside",
        "outside",
    ]


def test_contains_bad_arguments(tmp_path):
    done = run(["contains", "capsule", "1", "2"], tmp_path)
    assert done.returncode == 2 and "expected 3 coordinates" in done.stderr


def test_motion_writes_its_report(tmp_path):
    out = tmp_path / "m"
    assert main(["motion", "sde-disk-helix-type1", "--out", str(out)]) == 0
    report = json.loads((out / "report.json").read_text())
    text = json.dumps(report)
    assert "twist" in text and "pitch" in text
    assert (out / "motion.png").stat().st_size > 1000


def test_run_writes_the_solid(tmp_path):
    out = tmp_path / "c"
    assert main(["run", "capsule", "--out", str(out), "--no-view"]) == 0
    report = json.loads((out / "report.json").read_text())
    assert report["boundary"]["watertight"] is True
    assert abs(report["boundary"]["volume"] / 0.134041 - 1) < 1e-3
    import trimesh

    mesh = trimesh.load(out / "boundary.stl")
    assert mesh.is_watertight


def test_envelope_method_gives_the_same_solid(tmp_path):
    jacobian, envelope = tmp_path / "j", tmp_path / "e"
    assert main(["run", "capsule", "--out", str(jacobian), "--no-view"]) == 0
    assert (
        main(["run", "capsule", "--out", str(envelope), "--no-view", "--method", "envelope"]) == 0
    )
    volumes = [
        json.loads((d / "report.json").read_text())["boundary"]["volume"]
        for d in (jacobian, envelope)
    ]
    assert abs(volumes[0] / volumes[1] - 1) < 1e-3
    assert abs(volumes[1] / 0.134041 - 1) < 1e-3


def test_bad_method(tmp_path):
    done = run(["run", "capsule", "--method", "guess"], tmp_path)
    assert done.returncode == 2 and "--method" in done.stderr


EMPTY_K = """
name = "empty"
[parameters]
s = [0, 1]
[entity]
type = "implicit"
variables = { x = [-1, 1], y = [-1, 1], z = [-1, 1] }
constraints = ["x**2 + y**2 + z**2 <= 1", "z >= 2"]
[[motions]]
type = "translation"
offset = ["s", 0, 0]
"""


def test_an_empty_implicit_entity_is_exit_2_one_line(tmp_path):
    (tmp_path / "K.toml").write_text(EMPTY_K)
    done = run(["run", "K.toml"], tmp_path)
    assert done.returncode == 2
    assert done.stderr.startswith("swept: error: K.toml: entity.constraints[")
    assert "leave the domain empty" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "swept-out").exists()


def test_run_an_implicit_example(tmp_path):
    done = run(["run", "implicit-capsule", "--out", "out", "--no-view"], tmp_path)
    assert done.returncode == 0, done.stderr
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    assert report["domain"]["entity"] == "implicit"
    assert report["boundary"]["volume"] == pytest.approx(3 * math.pi + 4 * math.pi / 3, rel=3e-4)
    assert report["boundary"]["certified"]
    assert any(s.get("equations") == ["x**2 + y**2 + z**2 = 1", "x = 0"] for s in report["strata"])


def test_a_map_beyond_floating_point_is_exit_2_without_warnings(tmp_path):
    spec = EMPTY_K.replace('"z >= 2"', '"z >= 0"').replace('["s", 0, 0]', '["1e90*s*1e20", 0, 0]')
    (tmp_path / "huge.toml").write_text(spec)
    done = run(["run", "huge.toml"], tmp_path)
    assert done.returncode == 2
    assert re.fullmatch(
        r"swept: error: huge.toml: motions\[0\]: the motion is beyond 1e\+100 in magnitude at "
        r"x = \S+, y = \S+, z = \S+, s = \S+\n",
        done.stderr,
    )
