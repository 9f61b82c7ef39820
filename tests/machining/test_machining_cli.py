"""``swept run`` on a machining spec: the folder it writes, and bad input in one line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import swept
from swept.errors import SpecError
from test_cli import run as swept_cli

CUTTER = '[entity]\ntype = "cutter"\nshape = "flat"\ndiameter = 6\nlength = 20\n'
GCODE = '[[motions]]\ntype = "gcode"\nfile = "part.nc"\n'
STOCK = "[stock]\nbox = [[-10, -10, -5], [40, 10, 0]]\n"
PROGRAM = "G21 G90\nG0 X0 Y0 Z5\nG1 Z-2 F100\nG1 X30\nG0 Z5\nM30\n"


def spec(folder: Path, body: str, program: str | None = PROGRAM) -> Path:
    if program is not None:
        (folder / "part.nc").write_text(program, encoding="utf-8")
    path = folder / "job.toml"
    path.write_text('name = "slot"\n' + body, encoding="utf-8")
    return path


def test_run_writes_the_part_the_removed_material_and_the_report(tmp_path):
    path = spec(tmp_path, CUTTER + GCODE + STOCK)
    done = swept_cli(["run", str(path), "--out", "out", "--tolerance", "1e-4"], tmp_path)
    assert done.returncode == 0, done.stderr
    files = {p.name for p in (tmp_path / "out").iterdir()}
    views = {"view.html", "plotly.min.js", "view.png"}
    assert {"part.stl", "removed.stl", "swept.stl", "report.json"} | views <= files
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    stock = report["stock"]
    assert stock["volume"] == pytest.approx(50 * 20 * 5)
    assert stock["removed_volume"] == pytest.approx((30 * 6 + 9 * 3.141592653589793) * 2, rel=1e-4)
    assert stock["part_volume"] == pytest.approx(stock["volume"] - stock["removed_volume"])
    assert stock["collisions"] == [] and len(stock["removed_by_segment"]) == 3
    assert report["certified"] is True and report["program"]["moves"] == 3
    assert "removed:" in done.stdout and "no rapid move cuts material" in done.stdout


def test_the_spec_loads_into_a_machining_job(tmp_path):
    job = swept.load(spec(tmp_path, CUTTER + GCODE + STOCK))
    assert job.cutter.diameter == 6 and len(job.program.segments) == 3
    assert job.stock.lower == (-10, -10, -5)


@pytest.mark.parametrize(
    "body, program, problem",
    [
        (CUTTER.replace("6", "-6") + GCODE, PROGRAM, "entity.diameter: must be positive"),
        (CUTTER + GCODE.replace("part.nc", "missing.nc"), None, "motions[0].file: "),
        (CUTTER + GCODE, "G1 X1\nG2 X10 Y0 I3 J0\n", "line 2"),
        (CUTTER + GCODE, "G1 X1\nG1 Q5 W3\n", "line 2"),
        (CUTTER + GCODE, "", "empty"),
        (CUTTER + GCODE, "G1 X1\nG2 X2 I0.5 A2000000\n", "line 2: A = 2e+06 degrees"),
        (CUTTER + GCODE + STOCK.replace("40", "-40"), PROGRAM, "stock.box: the lower corner"),
        (CUTTER + GCODE + "[stock]\n", PROGRAM, "stock: give exactly one of"),
        (CUTTER + GCODE + '[stock]\nfile = "none.stl"\n', PROGRAM, "stock.file: "),
        (CUTTER, PROGRAM, 'exactly one type = "gcode" motion'),
        (CUTTER + GCODE + "[parameters]\nt = [0, 1]\n", PROGRAM, "parameters: a machining job"),
        (
            '[entity]\ntype = "parametric"\npoint = ["u", "v", "w"]\n' + GCODE,
            PROGRAM,
            'needs type = "cutter"',
        ),
        (CUTTER.replace('"flat"', '"drill"') + GCODE, PROGRAM, "entity.shape"),
    ],
)
def test_bad_machining_input_is_one_line_naming_the_key(tmp_path, body, program, problem):
    path = spec(tmp_path, body, program)
    with pytest.raises(SpecError, match="^" + str(path).replace("\\", "\\\\")) as caught:
        swept.load(path)
    assert problem in str(caught.value) and "\n" not in str(caught.value)
    done = swept_cli(["run", str(path), "--out", "out"], tmp_path)
    assert done.returncode == 2 and problem in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1 and not (tmp_path / "out").exists()
