"""Implicit entities and constrained domains against their parametric forms (issue 4)."""

import numpy as np
import pytest

import swept
from cases import CASES
from swept import examples
from swept.expr import parse_expression

IMPLICIT = [
    "implicit-capsule",
    "implicit-paper-surface",
    "implicit-cylinder-rotated",
    "implicit-half-ball-screw",
    "triangle-revolved",
    "implicit-hollow-ball",
    "implicit-cone-slide",
    "implicit-cut-ball",
]


def residual(line: str, names: dict, q: np.ndarray) -> np.ndarray:
    """|lhs - rhs| of an equation line of report.json at (n, N) original parameters."""
    import sympy as sp

    lhs, rhs = line.split(" = ")
    expr = parse_expression(lhs, names, "test") - parse_expression(rhs, names, "test")
    symbols = list(names.values())
    value = sp.lambdify(symbols, expr, "numpy")(*q.T)
    return np.abs(np.broadcast_to(value, len(q)))


@pytest.mark.parametrize("name", IMPLICIT)
def test_each_stratum_solves_its_own_equations(solve_example, name):
    """The system written in the user's variables (eq. 9) holds on the stratum found on
    the box: the two formulations agree point by point."""
    result = solve_example(name)
    domain = result.sweep.domain
    names = {p.name: p.symbol for p in domain.original}
    # only seams of the box map (a shell's pole axis, its phi = 0 cut) lie on no constraint
    seams = {"theta_xyz", "phi_xyz"}
    assert all(s.equations or {str(k) for k in s.fixed} <= seams for s in result.strata)
    for stratum in result.strata:
        _, q, valid = stratum.evaluate(stratum.grid(7, 7))
        original = domain.original_values(q[valid])
        assert domain.violation(original).max() < 1e-9
        for line in stratum.equations:
            assert residual(line, names, original).max() < 1e-9, (stratum, line)


def test_the_envelope_of_a_ball_is_its_great_circle_in_closed_form(solve_example):
    result = solve_example("implicit-capsule")
    mixed = [s for s in result.strata if s.kind == "mixed"]
    assert len(mixed) == 2
    for stratum in mixed:
        assert stratum.equations == ("x**2 + y**2 + z**2 = 1", "x = 0")
        assert stratum.closed_form
    entry = result.report["strata"][result.strata.index(mixed[0])]
    assert entry["equations"] == ["x**2 + y**2 + z**2 = 1", "x = 0"]
    assert result.report["domain"]["constraints"] == ["x**2 + y**2 + z**2 <= 1"]


def test_paper_example_implicit_and_parametric_give_the_same_strata(solve_example):
    """z^2 = g(x, y) with z >= 0, eliminated: the same map as the built-in parametric form,
    hence stratum for stratum the same surfaces."""
    implicit, parametric = (
        solve_example("implicit-paper-surface"),
        solve_example("paper-rotated-surface"),
    )
    assert [s.kind for s in implicit.strata] == [s.kind for s in parametric.strata]
    for a, b in zip(implicit.strata, parametric.strata, strict=True):
        pa, _, va = a.evaluate(a.grid(9, 9))
        pb, _, vb = b.evaluate(b.grid(9, 9))
        assert (va == vb).all()
        assert np.allclose(pa[va], pb[vb], atol=1e-12)
    assert implicit.strata[-1].equations == ("x**2/2 + y**2 + z**2 = 30", "y = 0")


def test_paper_example_implicit_and_parametric_give_the_same_solid():
    implicit = swept.solve(swept.load(examples.path("implicit-paper-surface")))
    parametric = swept.solve(swept.load(examples.path("paper-rotated-surface")))
    assert implicit.volume == pytest.approx(parametric.volume, rel=1e-9)
    assert implicit.solid.area == pytest.approx(parametric.solid.area, rel=1e-9)


def test_implicit_and_parametric_capsules_agree():
    implicit = swept.solve(CASES["implicit_capsule"].sweep())
    parametric = swept.solve(CASES["capsule"].sweep())
    assert implicit.volume == pytest.approx(parametric.volume, rel=1e-4)
    assert implicit.solid.area == pytest.approx(parametric.solid.area, rel=1e-4)
    assert implicit.solid.watertight and implicit.solid.components == 1
