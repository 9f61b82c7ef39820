"""The command line's output folder: only swept's own folders are replaced, nothing is left
behind, Ctrl-C is status 130, nothing is written outside --out."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from swept.output.atomic import MARKER

REPRO = Path(__file__).parent / "fuzz_repro"


def swept(args, cwd, env=None):
    done = subprocess.run(
        [sys.executable, "-m", "swept.cli", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=300,
        env=env,
    )
    return done


def one_line_exit_2(done, problem):
    assert done.returncode == 2, done.stderr
    assert len(done.stderr.splitlines()) == 1 and "Traceback" not in done.stderr
    assert problem in done.stderr


def test_a_users_folder_keeps_its_files(tmp_path):
    mydocs = tmp_path / "mydocs"
    mydocs.mkdir()
    (mydocs / "thesis.txt").write_text("years of work")
    done = swept(["run", "torus", "--out", "mydocs", "--no-view"], tmp_path)
    one_line_exit_2(done, "mydocs: exists and is not a swept output")
    assert [p.name for p in mydocs.iterdir()] == ["thesis.txt"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mydocs"]


def test_a_previous_output_is_replaced(tmp_path):
    args = ["run", "torus", "--out", "t", "--no-view", "--tolerance", "0.05"]
    first = swept(args, tmp_path)
    assert first.returncode == 0 and first.stderr == ""  # no lone blank line
    before = json.loads((tmp_path / "t" / MARKER).read_text())
    second = swept([*args[:-2], "--tolerance", "0.04", "--format", "ply"], tmp_path)
    assert second.returncode == 0, second.stderr
    after = json.loads((tmp_path / "t" / MARKER).read_text())
    assert after["id"] != before["id"] and after["kind"] == "run"
    assert sorted(p.name for p in (tmp_path / "t").iterdir()) == [
        MARKER,
        "boundary.ply",
        "report.json",
    ]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t"]


@pytest.mark.parametrize(
    "out, problem",
    [
        (".", "not a folder name"),
        ("..", "not a folder name"),
        ("afile", "exists and is not a folder"),
        ("afile/sub", "cannot create its parent folder"),
    ],
)
def test_bad_out_is_exit_2_before_any_work(tmp_path, out, problem):
    """Refused before the solve: with a time limit of 60 s on a spec whose solve takes
    minutes, a refusal after it would be the time limit's line (a wall-clock bound on the
    test itself failed on a loaded machine, where starting Python took seconds)."""
    (tmp_path / "afile").write_text("x")
    args = ["run", "paper-robot-rrprr", "--out", out, "--no-view", "--time-limit", "60"]
    done = swept(args, tmp_path)
    one_line_exit_2(done, problem)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile"]


def test_out_holding_the_working_folder_is_refused(tmp_path):
    inner = tmp_path / "a" / "b"
    inner.mkdir(parents=True)
    done = swept(["run", "torus", "--out", "..", "--no-view"], inner)
    one_line_exit_2(done, "not a folder name")
    done = swept(["run", "torus", "--out", str(tmp_path / "a"), "--no-view"], inner)
    one_line_exit_2(done, "must not be or hold the working folder")


@pytest.mark.parametrize("spec", ["name-dot.toml", "name-dotdot.toml"])
def test_dot_names_cannot_escape(tmp_path, spec):
    (tmp_path / "swept-out").mkdir()
    (tmp_path / "swept-out" / "other").mkdir()
    done = swept(["run", str(REPRO / spec), "--no-view"], tmp_path)
    one_line_exit_2(done, "cannot name the output folder")
    assert [p.name for p in (tmp_path / "swept-out").iterdir()] == ["other"]


def test_motion_writes_one_atomic_folder(tmp_path):
    done = swept(["motion", "sde-disk-helix-type2", "--out", "m"], tmp_path)
    assert done.returncode == 0, done.stderr
    folder = tmp_path / "m"
    assert sorted(p.name for p in folder.iterdir()) == [MARKER, "motion.png", "report.json"]
    assert json.loads((folder / MARKER).read_text())["kind"] == "motion"
    old = (folder / "motion.png").read_bytes()
    # a failure on the way (here: the picture's file size limit) leaves the old folder whole
    limited = [
        sys.executable,
        "-c",
        "import resource, sys; resource.setrlimit(resource.RLIMIT_FSIZE, (20000, 20000));"
        "from swept.cli import main; sys.exit(main())",
        "motion",
        "torus",
        "--out",
        "m",
    ]
    done = subprocess.run(limited, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    one_line_exit_2(done, "m: cannot write the output (File too large)")
    assert (folder / "motion.png").read_bytes() == old
    assert "twist" in (folder / "report.json").read_text()  # the old report: helix type 2
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m"]


def test_nothing_is_written_outside_out(tmp_path):
    home, work = tmp_path / "home", tmp_path / "work"
    home.mkdir()
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("MPLCONFIGDIR", "XDG_CACHE_HOME")}
    env.update(HOME=str(home), XDG_CONFIG_HOME=str(home / ".config"))
    for args in (["motion", "sde-disk-helix-type1", "--out", "m"], ["run", "torus", "--out", "r"]):
        done = swept([*args], work, env)
        assert done.returncode == 0, done.stderr
    assert list(home.iterdir()) == []
    assert sorted(p.name for p in work.iterdir()) == ["m", "r"]


def test_ctrl_c_is_status_130_and_leaves_nothing(tmp_path):
    process = subprocess.Popen(
        [sys.executable, "-m", "swept.cli", "run", "paper-robot-rrprr", "--out", "o"],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    time.sleep(6)
    process.send_signal(signal.SIGINT)
    stdout, stderr = process.communicate(timeout=120)
    assert process.returncode == 130
    assert stderr == "swept: interrupted\n"
    assert list(tmp_path.iterdir()) == []
