"""The reach shell: proven bounds of |x(q) - c|, and the outside points they reject."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import swept
from cases import CASES
from swept.mesh import reach
from swept.mesh.contains import membership
from swept.spec import load

from .test_contains import ARM, ARM_FOLDED, FOLDED

REPRO = Path(__file__).parents[1] / "fuzz_repro"

SWEEPS = {
    "arm-3r": lambda: swept.load("arm-3r"),
    "paper-robot-rrprr": lambda: swept.load("paper-robot-rrprr"),
    "paper-arm-4r": lambda: swept.load("paper-arm-4r"),
    "arm": lambda: load(ARM),
    "arm_folded": lambda: load(ARM_FOLDED),
    "folded": lambda: load(FOLDED),
    "torus": lambda: CASES["torus"].sweep(),
    "helix": lambda: CASES["helix"].sweep(),
}


CONVERGED = {"arm-3r", "paper-robot-rrprr", "arm", "torus"}


@pytest.mark.parametrize("name", sorted(SWEEPS))
def test_the_shell_holds_every_sampled_point_and_is_tight(name):
    """Every x(q) of 10^5 random q lies in the shell, whose radii are within twice the
    precision of the sampled extremes where the branch and bound converged (on the 3R and
    RRPRR arms, whose shoulder leaves one and three joints; not on 4R's two, a minimum on
    a curve, nor on the unpeeled helix and folded sweeps)."""
    sweep = SWEEPS[name]()
    shell = reach.reach_shell(sweep)
    assert shell is not None
    r = np.linalg.norm(sweep.evaluate(sweep.sample(100_000, seed=7)) - shell.centre, axis=1)
    assert shell.inner <= r.min() and r.max() <= shell.outer
    assert shell.converged == (name in CONVERGED)
    if shell.converged:
        slack = 2 * reach.PRECISION * sweep.diagonal
        assert r.min() - shell.inner < slack and shell.outer - r.max() < slack


def test_an_arm_is_peeled_to_its_shoulder():
    """Base and shoulder turns about axes through the shoulder drop out of the distance."""
    shell = reach.reach_shell(swept.load("arm-3r"))  # d1 = 1/2: shoulder at (0, 0, 1/2)
    assert shell is not None and shell.peeled == 2
    assert np.allclose(shell.centre, [0, 0, 0.5])
    # links 1 and 4/5, the elbow turning over [-2 pi/3, 2 pi/3]: from
    # |1 + 4/5 e^{i 2 pi/3}| = sqrt(1 + 16/25 - 4/5) out to 9/5
    slack = 2 * reach.PRECISION * swept.load("arm-3r").diagonal
    assert shell.outer == pytest.approx(1.8, abs=slack)
    assert shell.inner == pytest.approx(np.sqrt(1 + 16 / 25 - 4 / 5), abs=slack)


def test_a_translation_by_a_parameter_is_not_peeled():
    sweep = CASES["capsule"].sweep()
    assert reach.peel(sweep)[2] == 0


def test_a_long_chain_left_after_peeling_has_no_shell():
    """15 DH rows: the shoulder leaves 13 joints, too many for the branch and bound."""
    sweep = load(REPRO / "many-dh-rows.toml")
    assert reach.peel(sweep)[2] == 2 and reach.reach_shell(sweep) is None


X, Y = sp.symbols("x y", real=True)
EXPRESSIONS = [
    sp.sin(X) * sp.cos(3 * Y) + X**2 - Y**3,
    sp.sqrt(1 + X**2) * sp.sin(X + Y) ** 2,
    (X - Y) ** 4 - 2 * sp.cos(X) * Y,
]


@pytest.mark.parametrize("expr", EXPRESSIONS, ids=str)
def test_interval_enclosures_hold_every_value_inside_the_box(expr):
    rng = np.random.default_rng(11)
    lo = rng.uniform(-4, 4, (500, 2))
    hi = lo + rng.uniform(0, 3, (500, 2)) * (rng.uniform(size=(500, 1)) < 0.9)
    enclose = reach._compiled([expr], [X, Y])
    ((low, high),) = enclose(lo, hi)
    f = sp.lambdify((X, Y), expr, "numpy")
    for t in rng.uniform(size=(200, 1, 2)):
        v = f(*(lo + t * (hi - lo)).T)
        assert (low <= v).all() and (v <= high).all()


def test_a_function_outside_the_interval_arithmetic_gives_no_shell():
    with pytest.raises(reach.Unsupported):
        reach._compiled([sp.exp(X)], [X])


def test_the_shell_rejects_only_points_out_of_reach():
    """Points just beyond the shell (by 2 tolerances) are outside; those of the solid at
    the extreme reach are inside; and over the bounding box, contains answers the same
    with the shell as without it."""
    sweep = swept.load("arm-3r")
    test = membership(sweep)
    assert test.shell is not None
    tol = test.default_tolerance
    rng = np.random.default_rng(2)
    directions = rng.normal(size=(2000, 3))
    directions /= np.linalg.norm(directions, axis=1)[:, None]
    beyond = test.shell.centre + (test.shell.outer + 2 * tol) * directions
    assert test.shell.outside(beyond, tol).all() and not test.contains(beyond).any()
    q = sweep.sample(2000, seed=3)
    q[:, 2] = 0  # the elbow straight: at the outer reach
    stretched = sweep.evaluate(q)
    assert not test.shell.outside(stretched, tol).any() and test.contains(stretched).all()
    lo, hi = sweep.bounds
    points = rng.uniform(lo, hi, (4000, 3))
    without = replace(test, shell=None)
    assert (test.contains(points) == without.contains(points)).all()
