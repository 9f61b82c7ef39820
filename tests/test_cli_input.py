"""Bad command-line values and input files: exit status 2, one line on stderr, in time."""

import subprocess
import sys
import time
from pathlib import Path

import pytest

from swept.cli import main

REPRO = Path(__file__).parent / "fuzz_repro"


def swept(args, cwd, timeout=120):
    return subprocess.run(
        [sys.executable, "-m", "swept.cli", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


@pytest.mark.parametrize(
    "args, problem",
    [
        (["run", "torus", "--budget", "0"], "--budget: must be a number above 0"),
        (["run", "torus", "--budget", "-1"], "--budget"),
        (["run", "torus", "--budget", "nan"], "--budget"),
        (["run", "torus", "--budget", "inf"], "--budget"),
        (["run", "torus", "--resolution", "1000000"], "--resolution: must be between 2 and 1000"),
        (["run", "torus", "--resolution", "99999999999999999999999"], "--resolution"),
        (["run", "torus", "--time-limit", "0"], "--time-limit"),
        (["run", "torus", "--time-limit", "nan"], "--time-limit"),
        (["contains", "torus", "3", "0", "0", "--tolerance", "-1"], "--tolerance: must be"),
        (["contains", "torus", "3", "0", "0", "--tolerance", "1e300"], "--tolerance"),
        (["contains", "torus", "3", "0", "0", "--tolerance", "nan"], "--tolerance"),
        (["contains", "torus", "1e308", "1e308", "1e308"], "point 1 (1e+308 1e+308 1e+308)"),
        (["contains", "torus", "nan", "0", "0"], "is not finite"),
        (["contains", "torus", "--points", str(REPRO / "pt-nan.txt")], "point 1 (nan 0 0)"),
        (["contains", "torus", "--points", str(REPRO / "pt-inf.txt")], "point 1 (inf 0 0)"),
        (["contains", "torus", "--points", str(REPRO / "pt-empty.txt")], "no points in the file"),
        (["contains", "torus", "--points", "PTS"], "line 2 has 2 values, expected 3"),
        (["contains", "torus", "--points", "missing.txt"], "missing.txt: cannot read"),
    ],
)
def test_bad_values_are_exit_2_one_line(tmp_path, args, problem):
    (tmp_path / "PTS").write_text("1 2 3\n4 5\n")
    done = swept(args, tmp_path)
    assert done.returncode == 2, done.stderr
    assert len(done.stderr.splitlines()) == 1 and problem in done.stderr
    assert "Traceback" not in done.stderr and "Warning" not in done.stderr
    assert list(p.name for p in tmp_path.iterdir()) == ["PTS"]


def test_points_with_a_bom_and_commas(tmp_path, capsys):
    points = tmp_path / "p.txt"
    points.write_bytes("\ufeff# x y z\n0.4, 0, 0\n1.1 0 0  # outside\n".encode())
    assert main(["contains", "capsule", "--points", str(points)]) == 0
    assert [line.split()[-1] for line in capsys.readouterr().out.splitlines()] == [
        "inside",
        "outside",
    ]


def test_the_time_limit_stops_a_long_run_with_one_line(tmp_path):
    """tests/fuzz_repro/many-dh-rows.toml: 15 DH rows load in seconds, then solve for long."""
    done = swept(
        ["run", str(REPRO / "many-dh-rows.toml"), "--out", "o", "--time-limit", "8"], tmp_path
    )
    assert done.returncode == 2
    assert done.stderr == (
        f"swept: error: {REPRO / 'many-dh-rows.toml'}: stopped at the time limit of 8 s "
        "(--time-limit); nothing was written\n"
    )
    assert list(tmp_path.iterdir()) == []


STUCK = """
import time
import swept.deadline
from swept.cli import time_limited
swept.deadline.GRACE = 0.5
with time_limited(0.5, "spec.toml"):
    time.sleep(60)  # a kernel call that no interrupt reaches
"""


def test_a_run_stuck_in_a_kernel_call_still_ends_soon_after_the_limit(tmp_path):
    start = time.monotonic()
    done = subprocess.run(
        [sys.executable, "-c", STUCK], cwd=tmp_path, capture_output=True, text=True, timeout=50
    )
    assert time.monotonic() - start < 30
    assert done.returncode == 2
    assert done.stderr.strip() == (
        "swept: error: spec.toml: stopped at the time limit of 0.5 s (--time-limit); nothing "
        "was written (a geometry kernel call had not returned 0.5 s later)"
    )
    assert list(tmp_path.iterdir()) == []


HALF_BALL = """
name = "half"
[parameters]
s = [0, 1]
[entity]
type = "implicit"
variables = { x = [0, 1], y = [-1, 1], z = [-1, 1] }
constraints = ["x**2 + y**2 + z**2 <= 1"]
[[motions]]
type = "translation"
offset = [0, 0, "OFFSET"]
"""


def test_warnings_are_one_line_each_and_only_with_success(tmp_path):
    (tmp_path / "half.toml").write_text(HALF_BALL.replace("OFFSET", "s"))
    done = swept(["run", "half.toml", "--out", "o", "--no-view", "--tolerance", "0.05"], tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stderr == (
        "warning: half.toml: entity.variables.x: its lower bound 0 cuts K (the constraints hold "
        "beyond it); K is clipped to the variables' box\n"
    )
    (tmp_path / "bad.toml").write_text(HALF_BALL.replace("OFFSET", "log(s)"))
    done = swept(["run", "bad.toml", "--out", "p", "--no-view"], tmp_path)
    assert done.returncode == 2
    assert done.stderr.startswith("swept: error: bad.toml: motions[0]: the motion is infinite")
    assert len(done.stderr.splitlines()) == 1  # the warning before the error is not printed


def test_keyframes_without_a_header_and_a_quaternion_norm_warning(tmp_path):
    """tests/fuzz_repro/kf-quat-norm-1.005.csv: no header (exit 2), then with one (a warning)."""
    rows = REPRO / "kf-quat-norm-1.005.csv"
    done = swept(["motion", "--keyframes", str(rows), "--out", "m"], tmp_path)
    assert done.returncode == 2 and len(done.stderr.splitlines()) == 1
    assert "no header row naming the columns; accepted headers: t,x,y,z,qx,qy,qz,qw" in done.stderr
    (tmp_path / "k.csv").write_text("t,x,y,z,qx,qy,qz,qw\n" + rows.read_text())
    done = swept(["motion", "--keyframes", "k.csv", "--out", "m"], tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stderr == "warning: k.csv: keyframe 1: quaternion norm 1.005, not 1; normalised\n"
    done = swept(["motion", "--keyframes", str(REPRO / "kf-huge.csv"), "--out", "h"], tmp_path)
    assert done.returncode == 2 and len(done.stderr.splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["k.csv", "m"]
