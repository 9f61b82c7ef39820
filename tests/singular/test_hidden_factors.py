"""Rank conditions that reduction modulo c^2 + s^2 = 1 hides: factors and degenerate pieces."""

import numpy as np
import pytest
import sympy as sp

from swept import examples, load
from swept.model import ParametricEntity, Sweep
from swept.singular import analyze
from swept.singular.polyform import PolyForm, on_constant_circles

PUMA = """
name = "puma"
[parameters]
q1 = ["deg(-160)", "deg(160)"]
q2 = ["deg(-45)", "deg(225)"]
q3 = ["deg(-225)", "deg(45)"]
[robot]
dh = [
  {{ theta = "q1", d = 0, a = 0, alpha = "pi/2" }},
  {{ theta = "q2", d = 0, a = 0.4318, alpha = 0 }},
  {{ theta = "q3", d = 0.15005, a = {a3}, alpha = "-pi/2" }},
]
tool = [0, 0, 0.4318]
"""


def minor_factors(text: str):
    sweep = load(text)
    form = PolyForm.of(list(sweep.point), sweep.symbols)
    columns = list(zip(*form.jacobian(list(sweep.point))))
    minor = form.reduce(sp.Matrix(columns).T.det(method="berkowitz"))
    return sweep, form, form.factors(minor)


def q3_only(form, factors):
    c, s = form.angle_of[sp.Symbol("q3", real=True)].c, form.angle_of[sp.Symbol("q3", real=True)].s
    return [f for f in factors if f.free_symbols <= {c, s}], c, s


def test_the_puma_elbow_factor_is_split_off():
    """det x_q = a2 (d4 c3 - a3 s3) (the wrist's reach from the base axis): reduced modulo
    c3^2 + s3^2 = 1 the product looked irreducible and the elbow singularity was lost."""
    _, form, factors = minor_factors(PUMA.format(a3=0.0203))
    (elbow,), c, s = q3_only(form, factors)
    ratio = sp.Poly(elbow, c, s)
    assert ratio.coeff_monomial(c) / ratio.coeff_monomial(s) == pytest.approx(4318 / 203)
    assert len(factors) == 2


def test_a_cosine_elbow_keeps_both_of_its_halves():
    """With a3 = 0 the elbow condition is c3 = 0; q3 = -pi/2 is inside the limits and must be
    a stratum (it came back as s3 - 1 = 0 alone, outside them). On the circle the minor is
    (1 - s3)(c2 c3 - s2 (s3 + 1)): the second factor, solved for q2, misses the line where
    both of its coefficients vanish, q3 = -pi/2."""
    _, form, factors = minor_factors(PUMA.format(a3=0))
    (elbow,), c, _ = q3_only(form, factors)
    assert elbow == c
    sweep = load(PUMA.format(a3=0))
    q3 = sp.Symbol("q3", real=True)
    strata = analyze(sweep).strata
    elbows = [s for s in strata if s.kind == "interior" and set(s.fixed) == {q3}]
    assert [sp.simplify(s.fixed[q3] + sp.pi / 2) for s in elbows] == [0]


@pytest.mark.parametrize("a3", [0, 0.0203, -0.3])
def test_the_factors_vanish_exactly_where_the_determinant_does(a3):
    """The product of the factors and det x_q have the same zeros on a grid of Q."""
    sweep, form, factors = minor_factors(PUMA.format(a3=a3))
    q = sweep.sample(4000, seed=3)
    det = np.linalg.det(sweep.evaluate_jacobian(q))
    product = sp.Mul(*(form.to_expr(f) for f in factors))
    values = sp.lambdify(sweep.symbols, product)(*q.T)
    ratio = det / values
    assert np.all(np.isfinite(ratio))
    assert np.allclose(ratio, ratio[0], rtol=1e-6)  # det is a constant times the product


def test_factors_of_a_product_of_many_angles():
    """Each factor of a reduced product comes back, up to a constant."""
    symbols = tuple(sp.symbols("a b c", real=True))
    form = PolyForm.of([sp.cos(q) for q in symbols], symbols)
    (ca, sa), (cb, sb), (cc, sc) = ((x.c, x.s) for x in form.angles)
    expected = [ca + 2 * sb, cb - sa * sb + 1, cc + sc, cc]
    found = form.factors(form.reduce(sp.expand(sp.Mul(*expected))))
    assert len(found) == len(expected), found
    for g in expected:
        assert any(sp.cancel(f / g).is_number for f in found), (g, found)


def test_a_lost_factor_is_found_by_newton_and_left_to_numbers(monkeypatch):
    """With factoring blind to the circle (the old reduction) and no degenerate roots, the
    PUMA's elbow is lost: the completeness check finds rank-deficient points off every
    fold and the face gets the numeric zero set of its determinant, with a note."""
    import swept.singular.roots as roots

    def blind(self, expr):
        return tuple(f for f, _ in sp.factor_list(sp.expand(expr))[1] if f.free_symbols)

    monkeypatch.setattr(PolyForm, "factors", blind)
    monkeypatch.setattr(roots, "_degenerate_roots", lambda *args: [])
    analysis = analyze(load(PUMA.format(a3=0.0203)))
    assert any("lie on no closed-form fold" in note for note in analysis.notes)
    assert any(not s.closed_form for s in analysis.strata)
    assert analysis.unfolded  # the solid is not built on folds it does not have


def test_constant_angles_cancel_on_their_circle():
    """sin^3 a + sin a cos^2 a - sin a is 0 for a constant a (pi/18): exactly."""
    x = sp.Symbol("x")
    k, s = sp.cos(sp.pi / 18), sp.sin(sp.pi / 18)
    assert on_constant_circles(sp.expand(x * (s**3 + s * k**2 - s))) == 0
    assert on_constant_circles(sp.expand(x * k**3 + x * s**2 * k + s**2)) == x * k + s**2


def test_a_stratum_of_the_rrprr_swept_by_its_base_joint_stays_closed_form():
    """The stage of the paper's arm that sweeps the stratum d = 1.27, q2 = -170 deg by q1:
    its point carries cos(pi/18) and sin(pi/18), and the minor's factor looked quadratic
    (sin^2 + cos^2 - 1 not seen to vanish), so it was left to numbers and the staged build
    refused the arm."""
    arm = load(examples.path("paper-robot-rrprr"))
    by_name = {p.name: p for p in arm.parameters}
    a, b = sp.symbols("q4 q5", real=True)
    k, s = sp.cos(sp.pi / 18), sp.sin(sp.pi / 18)
    point = (
        -sp.sin(a) * sp.sin(b) * k / 5 - s * sp.cos(b) / 5 - sp.Rational(127, 100) * s,
        -s * sp.sin(a) * sp.sin(b) / 5 + k * sp.cos(b) / 5 + sp.Rational(127, 100) * k,
        -sp.sin(b) * sp.cos(a) / 5 + sp.Rational(1337, 10000),
    )
    stage = Sweep(
        name="stage",
        parameters=(by_name["q4"], by_name["q5"], by_name["q1"]),
        entity=ParametricEntity(point),
        motions=arm.motions[-1:],
    )
    analysis = analyze(stage)
    assert not analysis.notes and not analysis.unfolded
    assert all(stratum.closed_form for stratum in analysis.strata)


FOLDED_BACK = """
name = "equal_links"
[parameters]
q1 = ["-pi/2", "pi/2"]
q2 = ["-pi/2", "pi/2"]
q3 = ["-3*pi/2", "pi/4"]
[robot]
dh = [
  { theta = "q1", d = 0.5, a = 0, alpha = "pi/2" },
  { theta = "q2", d = 0.05, a = 0.7, alpha = 0 },
  { theta = "q3", d = 0, a = 0.7, alpha = 0 },
]
tool = [0, 0, 0]
"""


def test_an_arm_folded_back_onto_its_shoulder_is_a_rank_drop():
    """Two equal links reach 1.4 cos(q3 / 2): det x_q has the factor 1 + cos q3, which
    tan(q3 / 2) (infinite at q3 = pi) cannot see. It must be found, and q3 = -pi cut."""
    sweep, form, factors = minor_factors(FOLDED_BACK)
    mine, c, s = q3_only(form, factors)
    assert 1 + c in mine
    folds = analyze(sweep).folds
    assert any(f.parameter.name == "q3" and f.value == -sp.pi for f in folds)


def test_a_rank_drop_at_pi_is_not_added_twice():
    """sin q (1 + cos q) vanishes where sin q does: its factors are sin q alone."""
    q = sp.Symbol("q", real=True)
    form = PolyForm.of([sp.sin(q) * (1 + sp.cos(q))], (q,))
    angle = form.angle_of[q]
    assert form.factors(angle.s * (1 + angle.c)) == (angle.s,)
