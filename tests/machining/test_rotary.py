"""5-axis moves (A, B, C turning, tool-centre-point) against truths derived here: a flat
and a ball mill turned about the tip (quadrature of the turned sections), a tilt while the
tip moves (a Monte Carlo of very dense true poses), turning arcs (a full circle whose
region is a solid of revolution in closed form, a tilting helix against a Monte Carlo of
dense true poses), the membership against those poses, and bad input in one line."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

import swept
from machining.test_machining_cli import CUTTER, GCODE, spec
from swept.errors import SpecError
from swept.machining.cutter import Cutter
from swept.machining.gcode import Segment, parse_gcode
from swept.machining.job import Machining, Stock
from swept.machining.removal import inside_program, machine, move_solid
from swept.machining.rotary import orientation, rotary_path
from swept.mesh.manifold import trimesh_of
from test_cli import run as swept_cli

FLAT = Cutter("flat", 6.0, 20.0)
BALL = Cutter("ball", 6.0, 12.0)
TILT = Segment("line", (0.0, 0.0, 0.0), (10.0, 0.0, 0.0), 1, rotary_end=(30.0, 20.0, 0.0))


def job(text: str, cutter: Cutter, stock: Stock | None = None) -> Machining:
    return Machining("rotary", cutter, parse_gcode(text, start=(0.0, 0.0, 0.0)), stock)


def _union_length(intervals: list[tuple[float, float]], turn: float) -> float:
    """The measure of the union of the angle intervals, each swept over [0, turn]."""
    spans = sorted((lo, hi + turn) for lo, hi in intervals if lo <= hi)
    total, current = 0.0, None
    for lo, hi in spans:
        if current and lo <= current[1]:
            current = (current[0], max(current[1], hi))
        else:
            total += current[1] - current[0] if current else 0.0
            current = (lo, hi)
    return total + (current[1] - current[0] if current else 0.0)


def _turned_volume(cutter: Cutter, turn: float) -> float:
    """The volume a cutter turned by ``turn`` about an axis through its tip normal to its
    own axis sweeps. The section at distance x along the turning axis is, in polar
    coordinates (rho, alpha from the tool axis), a disc of radius w = sqrt(r^2 - x^2)
    about (0, r) (a ball's end; r = 0 for a flat mill) and the rectangle [-w, w] x [r, L]:
    at radius rho the disc holds |alpha| <= acos((rho^2 + r^2 - w^2) / (2 rho r)), the
    rectangle acos(L / rho) <= |alpha| <= min(acos(r / rho), asin(w / rho)). Turned, each
    interval grows by the turn; area = int rho |union| drho, volume = int area dx."""
    R, L = cutter.R, cutter.length
    ball = R if cutter.shape == "ball" else 0.0

    def intervals(w: float, rho: float) -> list[tuple[float, float]]:
        out = []
        if ball:
            c = (rho * rho + ball * ball - w * w) / (2 * rho * ball)
            if c <= 1:
                d = math.acos(max(c, -1.0))
                out.append((-d, d))
        if rho >= ball:
            a1 = math.acos(min(1.0, L / rho))
            a2 = min(math.acos(min(1.0, ball / rho)), math.asin(min(1.0, w / rho)))
            out += [(-a2, -a1), (a1, a2)]
        return out

    def area(x: float) -> float:
        w = math.sqrt(max(R * R - x * x, 0.0))
        knots = sorted({0.0, w, ball, ball - w, ball + w, L, math.hypot(w, L)})
        knots = [k for k in knots if k >= 0]
        return sum(
            quad(lambda rho: rho * _union_length(intervals(w, rho), turn), a, b, limit=200)[0]
            for a, b in zip(knots[:-1], knots[1:])
        )

    return 2 * quad(area, 0.0, R, limit=200, epsabs=1e-9)[0]


def test_the_quadrature_gives_the_cutter_unturned():
    assert _turned_volume(FLAT, 0.0) == pytest.approx(FLAT.volume, rel=1e-9)
    assert _turned_volume(BALL, 0.0) == pytest.approx(BALL.volume, rel=1e-7)


def test_a_flat_mill_turned_by_a_about_its_tip_is_one_screw_and_its_quadrature():
    truth = _turned_volume(FLAT, math.pi / 2)  # 2481.886 mm^3
    removal = machine(job("G1 A90\n", FLAT), tolerance=3e-3)
    assert removal.certified
    assert abs(removal.volume - truth) <= removal.volume_error
    assert 0 < truth - removal.volume <= 3e-3 * truth  # inscribed: -1.3e-3
    rotary = removal.report["rotary"]
    assert rotary["moves"] == 1 and rotary["screws"] == 1 and rotary["exact_screws"] == 1
    assert rotary["bound"] == 0.0
    assert any("1 moves turn the cutter's axis" in note for note in removal.notes)


def test_a_ball_mill_turned_by_b_about_its_tip_is_its_quadrature():
    truth = _turned_volume(BALL, math.radians(60))
    removal = machine(job("G1 B-60\n", BALL), tolerance=3e-3)
    assert removal.certified
    assert abs(removal.volume - truth) <= removal.volume_error
    assert 0 < truth - removal.volume <= 3e-3 * truth


def _dense_poses(move: Segment, count: int) -> tuple[np.ndarray, np.ndarray]:
    """The true poses of a move at ``count`` times, written out here: R = Rz Ry Rx of
    the linear angles (matrices by hand), the tip linear."""
    u = np.linspace(0.0, 1.0, count)
    a, b, c = (np.radians(s + u * (e - s)) for s, e in zip(move.rotary_start, move.rotary_end))
    one, nil = np.ones_like(u), np.zeros_like(u)
    rx = np.array([[one, nil, nil], [nil, np.cos(a), -np.sin(a)], [nil, np.sin(a), np.cos(a)]])
    ry = np.array([[np.cos(b), nil, np.sin(b)], [nil, one, nil], [-np.sin(b), nil, np.cos(b)]])
    rz = np.array([[np.cos(c), -np.sin(c), nil], [np.sin(c), np.cos(c), nil], [nil, nil, one]])
    rotation = np.einsum("ijn,jkn,kln->nil", rz, ry, rx)
    tip = np.array(move.start) + u[:, None] * (np.array(move.end) - np.array(move.start))
    return rotation, tip


def test_the_orientation_is_rz_ry_rx():
    rotation, _ = _dense_poses(TILT, 7)
    u = np.linspace(0, 1, 7)[:, None]
    assert np.allclose(orientation(u * np.array(TILT.rotary_end)), rotation, atol=1e-14)


def _sampled_volume(mesh, poses, seed: int) -> tuple[float, float]:
    """The flat cutter's sweep through ``poses``, measured by Monte Carlo in the mesh's box
    grown by 0.5 (20 000 points): (volume, its standard error)."""
    lower, upper = mesh.bounds[0] - 0.5, mesh.bounds[1] + 0.5
    points = np.random.default_rng(seed).uniform(lower, upper, (20_000, 3))
    share = (_min_distance(points, FLAT, poses) <= 0).mean()
    box = float(np.prod(upper - lower))
    return share * box, box * math.sqrt(share * (1 - share) / len(points))


def _min_distance(points: np.ndarray, cutter: Cutter, poses) -> np.ndarray:
    rotation, tip = poses
    best = np.full(len(points), np.inf)
    for r, x in zip(rotation, tip):
        best = np.minimum(best, cutter.signed_distance((points - x) @ r))
    return best


def test_a_tilt_while_the_tip_moves_against_a_monte_carlo_of_dense_true_poses():
    tolerance = 0.06  # mm (1e-2 of the diameter)
    path = rotary_path(FLAT, TILT, tolerance)
    assert not path.exact and len(path.screws) > 1 and path.bound <= tolerance / 4
    mesh = trimesh_of(move_solid(FLAT, TILT, tolerance))
    assert mesh.is_watertight
    estimate, error = _sampled_volume(mesh, _dense_poses(TILT, 2001), seed=7)
    assert error < 0.015 * estimate  # the standard error: about 27 mm^3 of 2300
    assert abs(mesh.volume - estimate) <= 4 * error


def test_membership_of_a_turning_move_against_the_true_poses():
    rng = np.random.default_rng(3)
    rotation, tip = _dense_poses(TILT, 2001)
    local = rng.uniform([-3, -3, 0], [3, 3, 20], (6000, 3))
    local = local[FLAT.signed_distance(local) < -1e-4][:1500]  # strictly in the cutter
    pick = rng.integers(0, len(tip), len(local))  # random times of the true motion
    swept = np.einsum("nij,nj->ni", rotation[pick], local) + tip[pick]
    assert inside_program(swept, FLAT, (TILT,)).all()
    near = rng.uniform([-4, -14, -3], [20, 4, 21], (20_000, 3))
    gap = _min_distance(near, FLAT, (rotation, tip))
    # between dense poses a point moves at most spin |p - P| + |P'| times half their step
    reach = np.linalg.norm(near, axis=1) + 10.0
    slack = (math.radians(50) * reach + 10.0) / (2 * 2000)
    outside = near[(gap > slack + 1e-6) & (gap < slack + 0.3)]
    assert len(outside) > 200
    assert not inside_program(outside, FLAT, (TILT,)).any()


def test_a_tilted_cutter_cuts_its_tilted_slot():
    """Placed at A = 90 (the first move sweeps nothing), the flat mill lies along -y; a
    line along x sweeps the hull of two copies: V(K) + 30 A_perp, the shadow along x of a
    cylinder across it 2 R L."""
    tilted = Machining("tilt", FLAT, parse_gcode("G0 X0 Y0 Z0 A90\nG1 X30\n"))
    removal = machine(tilted, tolerance=1e-3)
    truth = FLAT.volume + 30 * 2 * FLAT.R * FLAT.length
    assert removal.certified and "rotary" not in removal.report
    assert abs(removal.volume - truth) <= removal.volume_error
    assert 0 < truth - removal.volume <= 2e-3 * truth
    assert removal.swept.bounds[0][1] == pytest.approx(-20.0) and removal.swept.bounds[1][2] <= 3


def test_a_three_axis_program_with_c_words_is_three_axis():
    plain = machine(job("G1 X10\nG1 Y5\n", FLAT), tolerance=1e-3)
    spun = machine(job("G1 X10 C45\nG1 Y5 C-30\n", FLAT), tolerance=1e-3)
    assert spun.volume == plain.volume and "rotary" not in spun.report


def test_a_rotary_move_that_cannot_be_swept_is_one_line_naming_the_line(tmp_path):
    path = spec(tmp_path, CUTTER + GCODE, "G0 X0 Y0 Z0\nG1 A30\nG3 X2 I1 A330 B100\n")
    done = swept_cli(["run", str(path), "--out", "out"], tmp_path)
    assert done.returncode == 2 and "line 3: a rotary move that turns by 400" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1 and not (tmp_path / "out").exists()
    path = spec(tmp_path, CUTTER + GCODE, "G0 X0 Y0 Z0\nG1 A2000000\n")
    done = swept_cli(["run", str(path), "--out", "out"], tmp_path)
    assert done.returncode == 2 and "line 2: A = 2e+06 degrees" in done.stderr
    path = spec(tmp_path, CUTTER + GCODE, "G0 X0 Y0 Z0\nG1 X10 A300 B100\n")
    done = swept_cli(["run", str(path), "--out", "out"], tmp_path)
    assert done.returncode == 2 and "line 2: a rotary move that turns by 400" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1 and not (tmp_path / "out").exists()


def _arc_poses(
    move: Segment, count: int, radius: float, theta0: float, turn: float, drop: float
) -> tuple[np.ndarray, np.ndarray]:
    """The true poses of a G17 turning arc about (0, 0) written out here: the rotations
    of :func:`_dense_poses`, the tip radius (cos, sin)(theta0 + u turn) + u drop e_z."""
    rotation, _ = _dense_poses(move, count)
    theta = theta0 + np.linspace(0.0, 1.0, count) * turn
    tip = np.column_stack(
        [radius * np.cos(theta), radius * np.sin(theta), np.linspace(0.0, drop, count)]
    )
    return rotation, tip + [0.0, 0.0, move.start[2]]


SHORT = Cutter("flat", 6.0, 8.0)
HELIX = "G0 X10 Y0 Z0\nG3 X0 Y10 Z-2 I-10 J0 B30\n"  # a quarter helix, tilting by B 30


@pytest.mark.parametrize("tolerance", [5e-3, 2e-3])  # 2e-3 was once not certified
def test_a_full_turning_circle_is_its_solid_of_revolution(tolerance):
    """At A = 90 the flat mill lies along -y from its tip at (r0, 0, 0); a full G3 circle
    about the origin with C turning 360 with it is the rotation of that pose about z, so
    its region is a solid of revolution. The section at height z is the rectangle
    [r0 - w, r0 + w] x [-L, 0], w = sqrt(R^2 - z^2): the circle of radius rho meets it iff
    r0 - w <= rho <= hypot(r0 + w, L), so V = pi int (hypot^2 - (r0 - w)^2) dz
    = 2 pi^2 r0 R^2 + 2 pi R L^2 (r0 > R)."""
    r0, R, L = 10.0, SHORT.R, SHORT.length
    truth = 2 * math.pi**2 * r0 * R**2 + 2 * math.pi * R * L**2  # 2982.900 mm^3
    text = f"G0 X{r0} Y0 Z0 A90 C0\nG3 X{r0} Y0 I{-r0} J0 C360\n"
    removal = machine(Machining("circle", SHORT, parse_gcode(text)), tolerance=tolerance)
    assert removal.certified and removal.swept.is_watertight
    rotary = removal.report["rotary"]
    assert rotary["moves"] == 1 and rotary["bound"] <= rotary["budget"]
    assert abs(removal.volume - truth) <= removal.volume_error
    assert 0 < truth - removal.volume <= 4e-3 * truth  # inscribed


def test_a_tilting_helix_against_a_monte_carlo_of_dense_true_poses():
    tolerance = 0.06  # mm (1e-2 of the diameter)
    (move,) = parse_gcode(HELIX).segments
    assert move.kind == "arc" and move.rotary_end == (0.0, 30.0, 0.0)
    path = rotary_path(FLAT, move, tolerance)
    assert not path.exact and len(path.screws) > 1 and path.bound <= tolerance / 4
    mesh = trimesh_of(move_solid(FLAT, move, tolerance))
    assert mesh.is_watertight
    poses = _arc_poses(move, 2001, 10.0, 0.0, math.pi / 2, -2.0)
    estimate, error = _sampled_volume(mesh, poses, seed=11)
    assert error < 0.02 * estimate  # the standard error: about 32 mm^3 of 2180
    assert abs(mesh.volume - estimate) <= 4 * error


def test_membership_of_a_turning_arc_against_the_true_poses():
    (move,) = parse_gcode(HELIX).segments
    rng = np.random.default_rng(5)
    rotation, tip = _arc_poses(move, 2001, 10.0, 0.0, math.pi / 2, -2.0)
    local = rng.uniform([-3, -3, 0], [3, 3, 8], (6000, 3))
    local = local[SHORT.signed_distance(local) < -1e-4][:1500]  # strictly in the cutter
    pick = rng.integers(0, len(tip), len(local))  # random times of the true motion
    swept = np.einsum("nij,nj->ni", rotation[pick], local) + tip[pick]
    assert inside_program(swept, SHORT, (move,)).all()
    near = rng.uniform([-6, -4, -6], [16, 16, 10], (20_000, 3))
    gap = _min_distance(near, SHORT, (rotation, tip))
    # between dense poses a point moves at most spin |p - P| + |P'| times half their
    # step, |p - P| <= |p| + 10 + 2, |P'| <= hypot(10 pi / 2, 2)
    speed = math.radians(30) * (np.linalg.norm(near, axis=1) + 12.0) + math.hypot(5 * math.pi, 2)
    outside = near[(gap > speed / (2 * 2000) + 1e-6) & (gap < speed / 4000 + 0.3)]
    assert len(outside) > 200
    assert not inside_program(outside, SHORT, (move,)).any()


def test_a_head_turning_about_its_pivot_is_the_tip_turn_mirrored():
    """pivot_length L: X Y Z are the untilted tip, the head turns about the pivot L above
    it. With L the flat mill's length, G1 A90 turns the cylinder about the centre of its
    top; the reflection h -> L - h maps the cylinder to itself and that turn to the turn
    by -90 about the tip, so the volume is the tip-turn's quadrature (2481.886 mm^3) and
    the region reaches the far rim's distance hypot(R, L) from the pivot (0, 0, 20)."""
    program = parse_gcode("G1 A90\n", start=(0.0, 0.0, 0.0), pivot=FLAT.length)
    (move,) = program.segments
    assert move.pivot == 20.0 and program.pivot == 20.0
    truth = _turned_volume(FLAT, math.pi / 2)
    removal = machine(Machining("pivot", FLAT, program), tolerance=3e-3)
    assert removal.certified and removal.report["program"]["pivot_length"] == 20.0
    assert abs(removal.volume - truth) <= removal.volume_error
    assert 0 < truth - removal.volume <= 3e-3 * truth
    far = math.hypot(FLAT.R, FLAT.length)
    lower, upper = removal.swept.bounds
    assert upper[1] == pytest.approx(far, abs=1e-2) and lower[2] == pytest.approx(
        20 - far, abs=1e-2
    )
    assert upper[2] == pytest.approx(23.0, abs=1e-2) and lower[1] == pytest.approx(-3.0, abs=1e-2)
    # the end pose's tip is X + L e_z - L R e_z = (0, 20, 20); (0, -19, 1) is in the
    # tool-centre-point model's end pose (the mill along -y from the origin), not here
    assert inside_program(np.array([[0.0, 19.9, 20.0]]), FLAT, (move,)).all()
    assert not inside_program(np.array([[0.0, -19.0, 1.0]]), FLAT, (move,)).any()


def test_a_tilted_head_with_a_pivot_cuts_the_slot_moved_by_its_offset():
    """At A = 90 the tip is X + L (e_z - R e_z) = X + (0, L, L): the tilted slot of the
    tool-centre-point model, moved by (0, 20, 20), the same volume."""
    text = "G0 X0 Y0 Z0 A90\nG1 X30\n"
    plain = machine(Machining("tcp", FLAT, parse_gcode(text)), tolerance=1e-3)
    pivoted = machine(Machining("head", FLAT, parse_gcode(text, pivot=20.0)), tolerance=1e-3)
    assert pivoted.certified and pivoted.volume == pytest.approx(plain.volume, rel=1e-12)
    assert np.allclose(pivoted.swept.bounds, plain.swept.bounds + [0, 20, 20], atol=1e-9)


def test_a_pivot_length_is_a_spec_key_and_bad_ones_are_one_line(tmp_path):
    motion = GCODE.replace('file = "part.nc"', 'file = "part.nc"\npivot_length = 150')
    assert motion != GCODE
    path = spec(tmp_path, CUTTER + motion, "G0 X0 Y0 Z0\nG1 X10 A10\n")
    job = swept.load(path)
    assert job.program.pivot == 150.0 and job.program.segments[0].pivot == 150.0
    for bad in ("-1", '"nan"', "true"):
        path = spec(tmp_path, CUTTER + motion.replace("150", bad), "G0 X0 Y0 Z0\nG1 A10\n")
        done = swept_cli(["run", str(path), "--out", "out"], tmp_path)
        assert done.returncode == 2 and "motions[0].pivot_length" in done.stderr
        assert len(done.stderr.strip().splitlines()) == 1 and not (tmp_path / "out").exists()
    with pytest.raises(SpecError, match="pivot length -2"):
        parse_gcode("G1 X1\n", pivot=-2.0)
