"""The membership test: its tolerance, and its rate of wrong "outside" answers.

A True is certified (a q within the tolerance was found), so the error to measure is a
point of x(Q) called outside. Measured here on 2 * 10^4 points per sweep, and offline on
5 * 10^5 points per sweep of ``FOLDED``, ``ARM`` and ``ARM_FOLDED`` (0 wrong each).
"""

import numpy as np
import pytest

from cases import CASES, DIRECTORY, constants
from swept.mesh.contains import RELATIVE_TOLERANCE, axis_symmetry, contains, membership
from swept.spec import load

FOLDED = """
name = "folded"
description = "a sphere's surface turned about an oblique axis and lifted: self-overlapping"
[parameters]
a = [0, "pi"]
b = [0, "2*pi"]
v = [0, "pi"]
s = [0, "1/2"]
[entity]
type = "parametric"
point = ["1 + sin(a)*cos(b)", "sin(a)*sin(b)", "cos(a)"]
[[motions]]
type = "rotation"
axis = [1, 1, 0]
angle = "v"
[[motions]]
type = "translation"
offset = ["s*cos(v)", "s", "s**2"]
"""

ARM = """
name = "arm"
description = "tool point of a 3R elbow arm with joint limits (base joint: a partial turn)"
[parameters]
q1 = ["-3*pi/4", "3*pi/4"]
q2 = ["-pi/3", "2*pi/3"]
q3 = ["-2*pi/3", "2*pi/3"]
[robot]
dh = [
  { theta = "q1", d = "1/2", a = 0, alpha = "pi/2" },
  { theta = "q2", d = 0, a = 1, alpha = 0 },
  { theta = "q3", d = 0, a = "3/4", alpha = 0 },
]
"""

ARM_FOLDED = """
name = "arm_folded"
description = "3R arm whose elbow folds back past the base axis, then a translation"
[parameters]
q1 = ["-pi/2", "pi/2"]
q2 = ["-pi/3", "2*pi/3"]
q3 = ["-pi", "pi/2"]
w = [0, "1/4"]
[robot]
dh = [
  { theta = "q1", d = "1/2", a = 0, alpha = "pi/2" },
  { theta = "q2", d = 0, a = 1, alpha = 0 },
  { theta = "q3", d = 0, a = "3/4", alpha = 0 },
]
[[motions]]
type = "translation"
offset = ["w", "w", 0]
"""

SWEEPS = {
    "capsule": lambda: CASES["capsule"].sweep(),
    "torus": lambda: CASES["torus"].sweep(),
    "partial_revolution": lambda: CASES["partial_revolution"].sweep(),
    "helix": lambda: CASES["helix"].sweep(),
    "folded": lambda: load(FOLDED),
    "arm": lambda: load(ARM),
    "arm_folded": lambda: load(ARM_FOLDED),
}


@pytest.mark.parametrize("name", sorted(SWEEPS))
def test_points_of_the_image_are_inside(name):
    """x(q) for uniform random q in Q: no wrong "outside" in 2 * 10^4 (rate < 1.5e-4, 95 %)."""
    sweep = SWEEPS[name]()
    points = sweep.evaluate(sweep.sample(20_000, seed=42))
    assert contains(sweep, points).all()


def capsule_surface(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Signed distance to the exact capsule, nearest surface points and outward normals."""
    c = constants("capsule")
    foot = np.clip(points[:, 0], 0, c["L"])
    core = np.c_[foot, 0 * foot, 0 * foot]
    return surface(points, core, c["r"])


def torus_surface(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Signed distance to the exact torus, nearest surface points and outward normals."""
    c = constants("torus")
    rho = np.hypot(points[:, 0], points[:, 1])
    core = np.c_[c["R"] * points[:, :2] / rho[:, None], 0 * rho]
    return surface(points, core, c["a"])


def surface(points, core, radius):
    """The tube of ``radius`` about the nearest ``core`` points."""
    offset = points - core
    length = np.linalg.norm(offset, axis=1)
    normal = offset / length[:, None]
    return length - radius, core + radius * normal, normal


@pytest.mark.parametrize(
    ("name", "exact"), [("capsule", capsule_surface), ("torus", torus_surface)]
)
def test_known_inside_and_outside_sets(name, exact):
    """Every point 1e-3 (of the diagonal) inside is in, every point 1e-3 outside is out."""
    case = CASES[name]
    lo, hi = np.array(case.bbox)
    margin = 1e-3 * np.linalg.norm(hi - lo)
    points = np.random.default_rng(3).uniform(lo - margin, hi + margin, (20_000, 3))
    signed = exact(points)[0]
    keep = np.abs(signed) > margin
    assert (contains(case.sweep(), points[keep]) == (signed[keep] < 0)).all()


@pytest.mark.parametrize(
    ("name", "exact"), [("capsule", capsule_surface), ("torus", torus_surface)]
)
def test_the_tolerance_is_a_distance_to_the_solid(name, exact):
    """Points off the exact surface by 0.5 tolerance are in; by 2 tolerances, out."""
    case = CASES[name]
    sweep = case.sweep()
    tol = membership(sweep).default_tolerance
    lo, hi = np.array(case.bbox)
    diagonal = np.linalg.norm(hi - lo)
    assert tol == pytest.approx(RELATIVE_TOLERANCE * diagonal, rel=1e-3)
    _, points, normal = exact(np.random.default_rng(5).uniform(lo, hi, (4000, 3)))
    assert contains(sweep, points).all()
    assert contains(sweep, points + 0.5 * tol * normal).all()
    assert not contains(sweep, points + 2 * tol * normal).any()
    assert contains(sweep, points + 2 * tol * normal, tolerance=3 * tol).all()


def test_axis_symmetry_is_found_where_the_last_motion_turns_about_a_fixed_axis():
    torus = axis_symmetry(CASES["torus"].sweep())
    assert torus is not None and torus.full and torus.index == 2
    partial = axis_symmetry(CASES["partial_revolution"].sweep())
    assert partial is not None and not partial.full
    arm = axis_symmetry(load(ARM))  # the base DH joint: a turn about z
    assert arm is not None and arm.index == 0 and np.allclose(arm.axis, [0, 0, 1])
    for name in ("capsule", "helix"):  # a translation, a screw
        assert axis_symmetry(CASES[name].sweep()) is None
    assert axis_symmetry(load(FOLDED)) is None


@pytest.mark.parametrize("spec", [CASES["partial_revolution"].spec, ARM])
def test_turning_to_the_azimuth_moves_along_the_sweep(spec):
    """The closed-form turn is x at the new theta, and makes the point closer (or stays)."""
    sweep = load(spec)
    solver = membership(sweep)
    q = sweep.sample(500, seed=1)
    y = sweep.evaluate(sweep.sample(500, seed=2))
    x, jac = solver.evaluator(q)
    turned, turned_jac, moved = solver.symmetry.align(x, jac, q, y)
    assert (moved >= sweep.lower - 1e-12).all() and (moved <= sweep.upper + 1e-12).all()
    assert np.allclose(turned, sweep.evaluate(moved), atol=1e-12)
    assert np.allclose(turned_jac, sweep.evaluate_jacobian(moved), atol=1e-12)
    closer = np.linalg.norm(turned - y, axis=1) <= np.linalg.norm(x - y, axis=1) + 1e-12
    assert closer.all()


def test_a_solid_with_no_interior():
    sweep = load(DIRECTORY / "segment.toml")
    points = np.array([[0, 0, 0], [1.5, 0, 0], [3, 0, 0], [1.5, 1e-3, 0], [3.01, 0, 0]])
    assert contains(sweep, points).tolist() == [True, True, True, False, False]


def test_far_points_are_outside_without_a_solve():
    solver = membership(CASES["capsule"].sweep())
    far = np.array([[5.0, 0, 0], [0, -3, 0], [0.4, 0, 2]])
    assert (solver.tree.query(far)[0] > solver.cover).all()
    assert not solver.contains(far).any()


def test_input_shapes():
    sweep = CASES["capsule"].sweep()
    assert contains(sweep, np.empty((0, 3))).shape == (0,)
    with pytest.raises(ValueError, match="shape"):
        contains(sweep, np.zeros(3))
    with pytest.raises(ValueError, match="finite"):
        contains(sweep, np.array([[np.nan, 0, 0]]))
