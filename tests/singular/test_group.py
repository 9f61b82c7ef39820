"""A minor free of its last motion's parameter (swept.singular.group): taken at v = 0, it
must equal det x_q at every v, and the analysis must find the same strata as without."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import sympy as sp

import swept
from swept import examples
from swept.model.motions import DHJoint
from swept.singular import analysis as analysis_module
from swept.singular.analysis import analyze
from swept.singular.group import group_parameter

HEAD = """
name = "g"
[parameters]
u = [0, 1]
w = [0, 1]
v = [-1, 2]
[entity]
type = "parametric"
point = {point}
"""

MOTIONS = {
    "rotation": 'type = "rotation"\naxis = [1, 2, 2]\norigin = [0, 1, 0]\nangle = "2*v + 1"',
    "screw": 'type = "screw"\naxis = [0, 1, 1]\nangle = "v"\npitch = "3/10"',
    "translation": 'type = "translation"\noffset = ["v", "2*v - 1", "1/2"]',
    "dh-revolute": ("v", sp.Rational(1, 2), sp.Rational(3, 4), sp.pi / 3),
    "dh-prismatic": (sp.Rational(1, 5), "v", sp.Rational(1, 4), sp.pi / 2),
}
SURFACE = '["1 + u*cos(w)", "u*sin(w)", "u*w"]'
MATRIX = """type = "matrix"
rotation = [["cos(v)", "-sin(v)", 0], ["sin(v)", "cos(v)", 0], [0, 0, 1]]"""


def _sweep(motion, after: str = "", point: str = SURFACE) -> swept.Sweep:
    """The entity ``point`` under ``motion`` (a spec table, or a DH row's theta, d, a,
    alpha, "v" for the parameter: DH rows come in a robot's table), then ``after``."""
    table = motion if isinstance(motion, str) else 'type = "translation"\noffset = ["v", 0, 0]'
    text = HEAD.format(point=point) + "[[motions]]\n" + table
    if after:
        text += "\n[[motions]]\n" + after
    sweep = swept.loads(text)
    if isinstance(motion, str):
        return sweep
    row = (sweep.symbols[2] if value == "v" else value for value in motion)
    return replace(sweep, motions=(DHJoint(*row), *sweep.motions[1:]))


def _dets(sweep: swept.Sweep, q: np.ndarray) -> np.ndarray:
    return np.linalg.det(sweep.evaluate_jacobian(q))


@pytest.mark.parametrize("kind", sorted(MOTIONS))
def test_a_last_motion_that_is_a_one_parameter_group_leaves_the_minor_free_of_it(kind):
    """For each such motion, then a fixed rotation after it, det x_q does not change along
    v (the property the substitution v = 0 rests on), and the parameter is found."""
    fixed = 'type = "rotation"\naxis = [0, 0, 1]\nangle = "7/10"'
    for sweep in (_sweep(MOTIONS[kind]), _sweep(MOTIONS[kind], fixed)):
        assert group_parameter(sweep, sweep.symbols) == sweep.symbols[2]
        q = np.random.default_rng(1).uniform(0, 1, (50, 3))
        moved = q.copy()
        moved[:, 2] = np.random.default_rng(2).uniform(-1, 2, 50)
        assert np.allclose(_dets(sweep, q), _dets(sweep, moved), rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize(
    "sweep",
    [
        _sweep(MOTIONS["rotation"], point='["1 + u", "v", "w"]'),  # the entity moves with v
        _sweep('type = "rotation"\naxis = [0, 0, 1]\nangle = "v**2"'),  # not a group in v
        _sweep(MOTIONS["screw"], 'type = "rotation"\naxis = [1, 0, 0]\nangle = "u"'),
        _sweep(MOTIONS["translation"], 'type = "rotation"\naxis = [1, 0, 0]\nangle = "v"'),
        _sweep('type = "rotation"\naxis = [0, 0, 1]\nangle = "v*u"'),  # u in its group
        _sweep(MATRIX),
    ],
    ids=["entity", "square", "after", "twice", "coupled", "matrix"],
)
def test_no_parameter_is_claimed_where_the_structure_does_not_prove_it(sweep):
    assert group_parameter(sweep, sweep.symbols) is None


@pytest.mark.parametrize("name", ["paper-rotated-surface", "torus", "screw-disk"])
def test_the_strata_are_those_found_with_v_free(monkeypatch, name):
    """The analysis with the minor taken at v = 0 finds the strata it finds with v free:
    the same conditions, fixed values and points."""
    sweep = swept.load(examples.path(name))
    assert group_parameter(sweep, sweep.symbols) is not None
    fast = analyze(sweep, 3.0)
    monkeypatch.setattr(analysis_module, "group_parameter", lambda sweep, columns: None)
    slow = analyze(sweep, 3.0)
    assert [(s.condition, s.fixed) for s in fast.strata] == [
        (s.condition, s.fixed) for s in slow.strata
    ]
    q = np.random.default_rng(3).uniform(0, 1, (20, 2))
    for a, b in zip(fast.strata, slow.strata):
        (x, _, valid), (y, _, same) = a.evaluate(q), b.evaluate(q)
        assert (valid == same).all() and np.allclose(x[valid], y[valid])
