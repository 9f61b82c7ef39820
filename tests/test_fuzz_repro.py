"""Every spec the fuzzer found (tests/fuzz_repro, copied from its report): bad ones are one
SpecError line naming file, key and problem, fast; valid ones run to exit status 0.

found-*.toml are what benchmarks/fuzz_specs.py found later. The shell and CSV reproducers
are tests elsewhere: cli-args.sh and the pt-*.txt files in test_cli_input.py,
motion-partial.sh and sigint-exit0.sh in test_cli_output.py,
concurrent-atomic-race.py in output/test_atomic.py, the kf-*.csv files in
sde/test_keyframes.py and test_cli_input.py.
"""

import json
import time
from pathlib import Path

import numpy as np
import pytest

import swept
from swept.cli import main
from swept.errors import SpecError
from swept.singular.analysis import analyze

REPRO = Path(__file__).parent / "fuzz_repro"

BAD = {
    "complex-axis": "motions[0].axis[2]: asin(2) is not a real number",
    "complex-exponent": "entity.point[0]: sqrt(-1) is not a real number",
    "complex-point": "entity.point[0]: sqrt(-1) is not a real number",
    "exp-tower": "entity.point[2]: the point is infinite at",
    "found-underflow-acos": "entity.point[2]: exp(-9.303438424667505e+18) is not 0 but underflows",
    "found-tiny-imaginary-axis": "motions[0].axis[0]: sqrt(-(1e-200 / 0.5)) is not a real number",
    "found-complex-term-bound": "entity.point[0]: the point is not a real number at",
    "homoglyph-constant": "constants.\uff45: '\uff45' is not a valid name",
    "huge-bounds": "parameters.v: -1e+308 is larger than 1e+100 in magnitude",
    "huge-int-bounds": "parameters.v: 1e+300 is larger than 1e+100",
    "huge-tool-constant": "robot.tool[0]: (-7.63463009110616) ** 64 needs more than 330 digits",
    "implicit-eq-negative": "entity.constraints[0]: no point within the bounds satisfies it",
    "int-4300-digits-robot": "robot.dh[2].d: 1000000000",
    "int64-min-bound": "parameters.q2: 1e+308 is larger than 1e+100",
    "invalid-utf8": "not UTF-8 text (byte 0xff at offset 13)",
    "log-zero-on-face": "entity.point[2]: the point is infinite at u1 = 0",
    "long-integer": "entity.point[2]: 1000000000",
    "multiline-type": "motions[0]: Input tag 'rotation\\nsecond line'",
    "name-dot": "name: '.' cannot name the output folder",
    "name-dotdot": "name: '..' cannot name the output folder",
    "param-named-debug": "parameters.__debug__: '__debug__' is reserved",
    "power-tower": "entity.point[0]: (9 ** 64) ** 64 needs more than 330 digits",
    "screw-huge-pitch": "motions[0].pitch: 1e+300 is larger than 1e+100",
    "zoo-in-matrix": "motions[0].rotation[0][0]: 0 ** (-1) is undefined",
    "zoo-in-point": "entity.point[2]: log(0) is undefined",
}

VALID = [
    "many-rotations-24",
    "tiny-dh-offset",
    "zoo-atan2-log",
    "zoo-on-face-atan2-log",
    "tiny-d-rrprr",
    "overflow-int-to-float-robot",
    "found-atan2-nan-on-face",
]


def test_every_reproducer_is_covered():
    specs = {p.stem for p in REPRO.glob("*.toml")}
    geometry = {"cut-ball-shifted-x", "found-polification-constant-minor"}
    assert specs == set(BAD) | set(VALID) | geometry | {"many-dh-rows"}


def test_a_stratum_where_the_map_is_undefined_takes_its_limit_from_inside():
    """atan2(u, atan2(u, u)) is NaN in SymPy at u = 0 (atan2(0, NaN) raises); the face u = 0
    is where it tends to from u > 0."""
    sweep = swept.load(REPRO / "found-atan2-nan-on-face.toml")
    u = sweep.symbols[0]
    strata = analyze(sweep).strata
    (face,) = [s for s in strata if s.fixed == {u: 0}]
    assert [str(c) for c in face.point] == ["0", "v", "w"]


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_spec_is_one_line_naming_file_key_problem(name):
    path = REPRO / f"{name}.toml"
    started = time.perf_counter()
    with pytest.raises(SpecError) as info:
        swept.load(path)
    assert time.perf_counter() - started < 10
    message = str(info.value)
    assert message.startswith(f"{path}: ") and BAD[name] in message
    assert "\n" not in message


# At a tolerance of 0.1 the RRPRR arm's first stage (its wrist's tool sphere along d) is
# thinner on average (2 V / A) than the layer that tolerance leaves, so it is built as a
# surface whose strata are all swept on: 2.5 times the work of 1e-2 (120 s against 48 s
# under load). These two were bugs in the spec's numbers, not in the grids.
TOLERANCE = {"tiny-d-rrprr": "0.01", "overflow-int-to-float-robot": "0.01"}


@pytest.mark.parametrize("name", VALID)
def test_valid_spec_runs_to_exit_0(tmp_path, name):
    args = ["run", str(REPRO / f"{name}.toml"), "--out", str(tmp_path / "o"), "--no-view"]
    assert main([*args, "--tolerance", TOLERANCE.get(name, "0.1"), "--budget", "0.5"]) == 0
    report = json.loads((tmp_path / "o" / "report.json").read_text())
    assert report["strata"]


def test_many_dh_rows_load_in_seconds():
    """The 15-row arm loads (its solve is stopped by --time-limit: test_cli_input.py)."""
    started = time.perf_counter()
    assert len(swept.load(REPRO / "many-dh-rows.toml").motions) == 15
    assert time.perf_counter() - started < 30


def _cut_ball_shifted_volume(n: int = 1000) -> float:
    """The truth by quadrature: K = {x >= 1/2, |p| <= 1, x + y + z <= 1/2} carried up z by
    [0, 1]; over each (x, y) its section is [z_lo, z_hi] (the ball's bottom, the plane or
    the ball's top), and the sweep's is [z_lo, z_hi + 1] where that is not empty."""
    x = 0.5 + (np.arange(n) + 0.5) * 0.5 / n
    y = -1 + (np.arange(4 * n) + 0.5) * 2 / (4 * n)
    x, y = np.meshgrid(x, y, indexing="ij")
    half = np.sqrt(np.clip(1 - x**2 - y**2, 0, None))
    lo, hi = -half, np.minimum(half, 0.5 - x - y)
    inside = (x**2 + y**2 <= 1) & (hi >= lo)
    return float(np.where(inside, hi - lo + 1, 0).sum() * (0.5 / n) * (2 / (4 * n)))


def test_cut_ball_shifted_x_runs(tmp_path):
    """Its gradients are NaN at some of a stratum's points (an SVD of them failed), a sliver
    beside a branch point once asked for 8.4e9 grid points, and its hull, about as thin
    as the coarse tolerance, was dropped from the coarse grid (0.91 extrapolated, NOT
    CERTIFIED): now the hull's volume, certified, within its error of the truth."""
    args = ["run", str(REPRO / "cut-ball-shifted-x.toml"), "--out", str(tmp_path / "o")]
    assert main([*args, "--no-view", "--tolerance", "0.1", "--budget", "0.5"]) == 0
    boundary = json.loads((tmp_path / "o" / "report.json").read_text())["boundary"]
    assert boundary["certified"]
    truth = _cut_ball_shifted_volume()
    assert abs(truth - 0.686522) < 1e-4  # the quadrature converged (n = 2000: 0.6865219)
    assert abs(boundary["volume"] - truth) <= boundary["volume_error"]


def test_found_polification_constant_minor_runs(tmp_path):
    spec = REPRO / "found-polification-constant-minor.toml"
    args = ["run", str(spec), "--out", str(tmp_path / "o"), "--no-view", "--tolerance", "0.2"]
    assert main([*args, "--budget", "3", "--resolution", "6"]) == 0  # factoring has time
