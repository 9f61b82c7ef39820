"""swept.singular.polyform on its own: each rewriting checked against the trigonometric
expression it came from, evaluated at random angles (not through the module's own maps)."""

import math
from fractions import Fraction

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from swept.singular.polyform import PolyForm, on_constant_circles

a, b, d = sp.symbols("a b d", real=True)
RNG = np.random.default_rng(13)


def generator_values(form: PolyForm, point: dict) -> dict:
    """The generators at parameter values, by hand: c = cos(k q), s = sin(k q), theta = k q."""
    out = {}
    for q, value in point.items():
        angle = form.angle_of.get(q)
        if angle is None:
            out[q] = value
        else:
            k = float(angle.factor)
            out[angle.c], out[angle.s], out[angle.theta] = (
                math.cos(k * value),
                math.sin(k * value),
                k * value,
            )
    return out


def at(expr: sp.Expr, values: dict) -> float:
    return complex(expr.xreplace({s: sp.Float(v, 30) for s, v in values.items()}).evalf(30)).real


def random_point() -> dict:
    return {a: RNG.uniform(-7, 7), b: RNG.uniform(-7, 7), d: RNG.uniform(-2, 2)}


terms = st.tuples(
    st.integers(-3, 3),  # coefficient
    st.sampled_from([sp.sin, sp.cos]),
    st.integers(-3, 3),  # multiple of a
    st.integers(-2, 2),  # multiple of b
    st.integers(0, 2),  # power of d
)


def trig_sum(draw: list, offset: sp.Expr = sp.S.Zero) -> sp.Expr:
    """sum k f(m a + n b + offset) d^p over the drawn terms."""
    return sum((k * f(m * a + n * b + offset) * d**p for k, f, m, n, p in draw), sp.Integer(0))


@settings(max_examples=15, deadline=None)
@given(st.lists(st.integers(1, 12), min_size=1, max_size=4, unique=True), st.integers(1, 5))
def test_the_angle_is_the_largest_common_factor_of_the_multiples(multiples, denominator):
    """sum cos(m_i a / r): theta = g a / r with g = gcd(m_i), so every m_i / g is an integer
    and together they have no common divisor."""
    expr = sum(sp.cos(sp.Rational(m, denominator) * a) for m in multiples)
    (angle,) = PolyForm.of([expr], (a,)).angles
    quotients = [Fraction(m, denominator) / Fraction(str(angle.factor)) for m in multiples]
    assert all(q.denominator == 1 for q in quotients)
    assert math.gcd(*(abs(q.numerator) for q in quotients)) == 1


def test_parameters_outside_trig_keep_their_own_generators():
    """a appears in sin(2a) and also bare: it gets c, s and theta; d appears only bare and
    stays itself; b, which the map does not depend on, is a plain generator too."""
    form = PolyForm.of([sp.sin(2 * a) + a * d], (a, b, d))
    (angle,) = form.angles
    assert (angle.parameter, angle.factor) == (a, 2)
    assert form.generators == (angle.c, angle.s, angle.theta, b, d)
    assert form.ideal == [angle.c**2 + angle.s**2 - 1]
    assert form.parameter_of == {angle.c: a, angle.s: a, angle.theta: a, b: b, d: d}
    assert form.to_poly(sp.sin(2 * a) + a * d) == angle.s + angle.theta * d / 2
    assert form.parameters_in(angle.s * d + 1) == {a, d}
    assert form.parameters_in(sp.Integer(1)) == set()


def test_a_nonlinear_argument_gives_no_angle():
    """sin(a^2) has no angle linear in a: a stays a plain generator."""
    form = PolyForm.of([sp.sin(a**2), sp.cos(d)], (a, d))
    assert [x.parameter for x in form.angles] == [d]
    assert form.generators[0] == a


@settings(max_examples=10, deadline=None)
@given(st.lists(terms, min_size=1, max_size=3))
def test_the_polynomial_form_agrees_with_the_trig_expression(draw):
    """to_poly is polynomial in the generators (no sin or cos left) and, at c = cos(k q),
    s = sin(k q), equals the expression; to_expr brings it back to the same values."""
    expr = trig_sum(draw, sp.Rational(1, 3))  # cos(1/3), sin(1/3) are coefficients
    form = PolyForm.of([expr], (a, b, d))
    poly = form.to_poly(expr)
    assert not [f for f in poly.atoms(sp.sin, sp.cos) if f.free_symbols]
    assert poly.is_polynomial(*form.generators)
    for _ in range(3):
        point = random_point()
        truth = at(expr, point)
        assert at(poly, generator_values(form, point)) == pytest.approx(truth, abs=1e-9)
        assert at(form.to_expr(poly), point) == pytest.approx(truth, abs=1e-9)


def test_values_are_exact_generator_values():
    form = PolyForm.of([sp.cos(3 * a / 2)], (a, d))
    (angle,) = form.angles
    values = form.values({a: sp.pi / 3, d: sp.Rational(5, 7)})
    assert values == {
        angle.c: 0,  # cos(pi / 2)
        angle.s: 1,
        angle.theta: sp.pi / 2,
        d: sp.Rational(5, 7),
    }


@settings(max_examples=8, deadline=None)
@given(st.lists(terms, min_size=1, max_size=3))
def test_the_derivative_in_generators_is_the_derivative_of_the_expression(draw):
    """d/dq by the chain rule on (c, s, theta) equals SymPy's d/dq of the original
    trigonometric expression, for every parameter (b and d included)."""
    expr = trig_sum(draw) + a * sp.sin(b) * d
    form = PolyForm.of([expr], (a, b, d))
    (row,) = form.jacobian([expr])
    for _ in range(2):
        point = random_point()
        values = generator_values(form, point)
        for q, entry in zip((a, b, d), row):
            assert at(entry, values) == pytest.approx(at(sp.diff(expr, q), point), abs=1e-8)


def test_the_jacobian_against_finite_differences():
    """x = (d cos a, d sin a, b): x_q by central differences at a random point."""
    exprs = [d * sp.cos(a), d * sp.sin(a), b]
    form = PolyForm.of(exprs, (a, b, d))
    jac = form.jacobian(exprs)
    point = random_point()
    h = 1e-6
    for j, q in enumerate((a, b, d)):
        up, down = dict(point), dict(point)
        up[q] += h
        down[q] -= h
        for i, e in enumerate(exprs):
            fd = (at(e, up) - at(e, down)) / (2 * h)
            assert at(jac[i][j], generator_values(form, point)) == pytest.approx(fd, abs=1e-7)


@settings(max_examples=10, deadline=None)
@given(st.lists(terms, min_size=1, max_size=2), st.lists(terms, min_size=1, max_size=2))
def test_reduction_keeps_the_values_on_the_circles(first, second):
    """The product of two trig sums, reduced modulo c^2 + s^2 - 1: degree at most 1 in each
    c and the same values at every angle."""
    form = PolyForm.of([trig_sum(first), trig_sum(second)], (a, b, d))
    product = sp.expand(form.to_poly(trig_sum(first)) * form.to_poly(trig_sum(second)))
    reduced = form.reduce(product)
    for angle in form.angles:
        assert sp.degree(reduced, angle.c) <= 1
    point = random_point()
    values = generator_values(form, point)
    assert at(reduced, values) == pytest.approx(at(product, values), abs=1e-8)


def test_reduction_of_a_multiple_of_the_circle_is_zero_and_drops_denominators():
    form = PolyForm.of([sp.cos(a)], (a, d))
    (angle,) = form.angles
    c, s = angle.c, angle.s
    assert form.reduce((c**2 + s**2 - 1) * (d * s + c**3)) == 0
    assert form.reduce(c / (1 + d**2)) == c
    assert form.reduce(s**2 / d + c**2 / d) == 1  # numerator s^2 + c^2 on the circle


def test_reduction_sees_the_circle_outside_a_root():
    """c^2 + s^2 = 1 where it multiplies a root of the generators (a stage's stratum
    through atan2 has cos q = X / sqrt(X^2 + Y^2)): the root is a generator of its own."""
    form = PolyForm.of([sp.cos(a) * sp.sqrt(2 + sp.cos(b))], (a, b))
    ca, sa = form.angle_of[a].c, form.angle_of[a].s
    root = sp.sqrt(2 + form.angle_of[b].c)
    assert form.reduce(root * (ca**2 + sa**2) - root) == 0
    assert form.reduce(sp.expand(root * (ca**2 + sa**2) * ca + d)) == sp.expand(root * ca + d)


def zero_angles(expr: sp.Expr, c: sp.Symbol, s: sp.Symbol) -> np.ndarray:
    """The angles in [-pi, pi) where a polynomial in (c, s) vanishes, from a fine scan."""
    theta = np.linspace(-np.pi, np.pi, 20001)[:-1]
    values = sp.lambdify((c, s), expr)(np.cos(theta), np.sin(theta))
    values = np.broadcast_to(values, theta.shape)
    change = np.flatnonzero(np.sign(values) != np.sign(np.roll(values, -1)))
    near = np.abs(values) < 1e-12
    return np.union1d(theta[change], theta[near])


def same_zeros(found: list, expected: list, c, s) -> bool:
    def zeros(exprs):
        points = np.concatenate([zero_angles(e, c, s) for e in exprs]) if exprs else np.array([])
        return np.unique(np.round(points, 3))

    got, want = zeros(found), zeros(expected)
    return len(got) == len(want) and np.allclose(got, want, atol=2e-3)


def test_factors_split_a_product_that_reduction_hid():
    """(c - 2 s)(3 c + s + 1/2) has a c^2 term; reduced modulo the circle it no longer factors
    over QQ, yet both factors come back, each with its own zeros on the circle."""
    form = PolyForm.of([sp.cos(a)], (a,))
    (angle,) = form.angles
    c, s = angle.c, angle.s
    first, second = c - 2 * s, 3 * c + s + sp.Rational(1, 2)
    reduced = form.reduce(sp.expand(first * second))
    assert sp.degree(reduced, c) == 1
    found = form.factors(reduced)
    assert len(found) == 2
    assert same_zeros(list(found), [first, second], c, s)
    for f in found:  # each found factor vanishes on exactly one of the originals' zero sets
        assert same_zeros([f], [first], c, s) or same_zeros([f], [second], c, s)


def test_factors_find_the_fold_at_theta_pi():
    """(1 + c)(s - d): theta = pi is where t = tan(theta / 2) is infinite, and 1 + c would
    leave no trace in the half-angle numerator; it is a factor all the same."""
    form = PolyForm.of([sp.cos(a)], (a, d))
    (angle,) = form.angles
    c, s = angle.c, angle.s
    found = set(form.factors(form.reduce(sp.expand((1 + c) ** 2 * (s - d)))))
    assert found in ({1 + c, d - s}, {1 + c, s - d})


def test_factors_with_pi_in_their_coefficients():
    """pi as a coefficient (a screw's pitch of 1/pi) is a generator of the polynomial ring,
    not an algebraic extension: the product (c - s / pi)(c + 2 s), reduced, splits back."""
    form = PolyForm.of([sp.cos(a)], (a,))
    (angle,) = form.angles
    c, s = angle.c, angle.s
    first, second = c - s / sp.pi, c + 2 * s
    found = form.factors(form.reduce(sp.expand(first * second)))
    assert len(found) == 2
    assert same_zeros(list(found), [first, second], c, s)


def test_factors_of_constants_and_of_non_polynomials():
    form = PolyForm.of([sp.cos(a)], (a, d))
    (angle,) = form.angles
    assert form.factors(sp.Integer(7)) == ()
    assert form.factors(sp.sqrt(2) + 1) == ()
    # sqrt(d) is no polynomial: factored over its atoms, its zero set is d = 0
    assert set(form.factors(sp.sqrt(d) * (angle.c - 1))) == {d, angle.c - 1}


def test_common_factors_are_the_shared_zeros():
    """(c - s)(1 + c) and (c - s) s share c = s and theta = pi (s = 0, c = -1); c and s
    share nothing on the circle; an empty or all-zero list shares nothing."""
    form = PolyForm.of([sp.cos(a), sp.cos(b)], (a, b))
    ca, sa = form.angle_of[a].c, form.angle_of[a].s
    sb = form.angle_of[b].s
    common = form.common_factors([sp.expand((ca - sa) * (1 + ca)), sp.expand((ca - sa) * sa)])
    assert same_zeros(list(common), [ca - sa, 1 + ca], ca, sa)
    assert form.common_factors([ca, sa]) == ()
    assert form.common_factors([ca * sb, sa * sb]) == (sb,)
    assert form.common_factors([]) == ()
    assert form.common_factors([sp.sqrt(d) * ca, ca]) == ()  # not polynomial: not attempted
    assert form.common_factors([sp.Integer(0), sp.expand((ca - sa) - (ca - sa))]) == ()


def test_on_constant_circles_is_exact():
    """sin^3 + sin cos^2 - sin of a constant angle is 0; other expressions keep their value
    and lose every even power of cos of that angle."""
    x = sp.pi / 18
    assert (
        on_constant_circles(sp.expand(sp.sin(x) ** 3 + sp.sin(x) * sp.cos(x) ** 2 - sp.sin(x))) == 0
    )
    expr = sp.expand(d * sp.cos(x) ** 4 + sp.cos(x) ** 3 * sp.sin(x) + d**2 * sp.cos(2 * x) ** 2)
    reduced = on_constant_circles(expr)
    assert all(p.exp < 2 for p in reduced.atoms(sp.Pow) if p.base == sp.cos(x))
    for value in (-1.5, 0.25, 2.0):
        assert at(reduced, {d: value}) == pytest.approx(at(expr, {d: value}), abs=1e-12)
    # cos alone (no sin of the same angle in the expression) is left as it is
    assert on_constant_circles(sp.cos(x) ** 2 * d) == sp.cos(x) ** 2 * d
    # cos of the angle under a root is no polynomial in it: left as it is, no error (a
    # stage of the KUKA iiwa put sqrt(... cos(pi/18)**2 ...) into a stratum's point)
    rooted = sp.expand(sp.sqrt(sp.cos(x) ** 2 * d**2 + 1) + sp.sin(x) * d)
    assert on_constant_circles(rooted) == rooted
