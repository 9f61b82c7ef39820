"""Sweep.point: terms no float evaluation can see are dropped, the rest kept exactly."""

import sympy as sp

import swept

SPEC = """
name = "tilted"
[parameters]
u = [1, 1.5]
w = [0, 0.5]
v = [0, 2]
[entity]
type = "parametric"
point = ["u + {c}*w", "w", "0"]
[[motions]]
type = "rotation"
axis = [0, 0, 1]
angle = "v"
"""


def test_a_term_below_double_precision_is_dropped():
    """1e-300 * w beside u of size 1: a rational of 300 digits that made SymPy's factoring
    of the minors run for minutes (the hypothesis test of tilted axes found it)."""
    sweep = swept.load(SPEC.format(c="9.8e-301"))
    assert sweep.point == swept.load(SPEC.format(c="0")).point
    assert not any(a.is_Rational and a.q > 10**20 for c in sweep.point for a in c.atoms())


def test_a_small_term_that_floats_see_is_kept():
    sweep = swept.load(SPEC.format(c="1e-12"))
    coefficients = {a for c in sweep.point for a in c.atoms(sp.Rational)}
    assert sp.Rational(1, 10**12) in coefficients


def test_an_axis_component_no_float_can_see_is_zero():
    """A subnormal 2.2e-311 beside 0.65 (a hypothesis draw): as an exact rational it put
    a 2000-digit number into every rotation entry, and the analysis took 108 s."""
    from swept.model.motions import unit

    n = unit((sp.Rational(-2.225073858507e-311), sp.Rational(0.042), sp.Rational(0.65)))
    assert n[0] == 0
    assert abs(float(n.norm()) - 1) < 1e-15
