"""swept.singular.roots on its own: every root substituted back gives 0, and none is missed
(a fine scan of the factor along the parameter finds the same zeros)."""

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from swept.singular.polyform import PolyForm
from swept.singular.roots import Root, Unresolved, constant_roots, function_roots, solve_factor

a, b, d = sp.symbols("a b d", real=True)
pi = sp.pi
FORM = PolyForm.of([sp.cos(a) * sp.cos(2 * b)], (a, b, d))  # a: factor 1, b: factor 2
A, B = FORM.angle_of[a], FORM.angle_of[b]


def values(roots: list[Root], parameter: sp.Symbol) -> list[float]:
    assert all(r.parameter == parameter for r in roots)
    return sorted(float(r.value) for r in roots)


def scanned_zeros(y: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Sign changes of the samples y at x, and samples that are 0: the zeros a root finder
    must find."""
    i = np.flatnonzero(np.sign(y[:-1]) * np.sign(y[1:]) < 0)
    return np.sort(np.concatenate([(x[i] + x[i + 1]) / 2, x[y == 0]]))


def test_polynomial_roots_in_a_plain_parameter_are_those_inside_the_bounds():
    factor = sp.expand((d - 1) * (d + 2) * (d - 5))
    assert values(constant_roots(factor, d, FORM, (-3, 3)), d) == [-2, 1]
    assert constant_roots(d**2 + 1, d, FORM, (-3, 3)) == []  # no real root
    assert constant_roots(factor, d, FORM, (6, 7)) == []  # none inside


def test_a_root_without_radicals_is_found_numerically():
    """d^5 - d - 1 is not solvable by radicals; its one real root is 1.1673039782614187."""
    (root,) = constant_roots(d**5 - d - 1, d, FORM, (0, 2))
    assert float(root.value) == pytest.approx(1.1673039782614187, rel=1e-12)


def test_a_root_next_to_a_bound_is_the_bound_itself():
    """pi/3 + 1e-12 in [-3, pi/3] is pi/3 to within SNAP of the range: the bound's exact
    value comes back, not the root's, and a root as far inside is kept as it is."""
    (root,) = constant_roots(d - pi / 3 - sp.Rational(1, 10**12), d, FORM, (-3, pi / 3))
    assert root.value == pi / 3
    (root,) = constant_roots(d - pi / 3 + sp.Rational(1, 10**6), d, FORM, (-3, pi / 3))
    assert sp.simplify(root.value - pi / 3 + sp.Rational(1, 10**6)) == 0


@pytest.mark.parametrize(
    "bound, expected",
    [
        ((0, 2 * pi), [pi / 4, 5 * pi / 4]),
        ((0, 4 * pi), [pi / 4, 5 * pi / 4, 9 * pi / 4, 13 * pi / 4]),  # past a full turn
        ((-3 * pi, -pi / 2), [-11 * pi / 4, -7 * pi / 4, -3 * pi / 4]),
        ((pi / 4, 5 * pi / 4), [pi / 4, 5 * pi / 4]),  # on the bounds
        ((1, 3), []),
    ],
)
def test_angle_roots_repeat_every_turn_inside_the_bounds(bound, expected):
    """cos a = sin a: a = pi/4 + k pi."""
    found = constant_roots(A.c - A.s, a, FORM, bound)
    assert values(found, a) == pytest.approx([float(e) for e in expected])
    assert all(sp.simplify(sp.cos(r.value) - sp.sin(r.value)) == 0 for r in found)


def test_angle_roots_of_a_multiple_angle():
    """b has theta = 2 b: cos(2 b) = 1/2 at b = +-pi/6 + k pi."""
    found = constant_roots(B.c - sp.Rational(1, 2), b, FORM, (0, 2 * pi))
    assert values(found, b) == pytest.approx(
        [np.pi / 6, 5 * np.pi / 6, 7 * np.pi / 6, 11 * np.pi / 6]
    )
    assert all(sp.cos(2 * r.value) == sp.Rational(1, 2) for r in found)


def test_angle_roots_that_do_not_exist_and_of_a_product():
    assert constant_roots(A.c - 2, a, FORM, (0, 2 * pi)) == []
    # (4 s^2 - 1) c: s = +-1/2 and c = 0, on (-pi, pi)
    found = constant_roots(sp.expand((4 * A.s**2 - 1) * A.c), a, FORM, (-pi, pi))
    expected = [-5 * np.pi / 6, -np.pi / 2, -np.pi / 6, np.pi / 6, np.pi / 2, 5 * np.pi / 6]
    assert values(found, a) == pytest.approx(expected)


def test_a_root_in_c_and_s_together_lies_on_the_circle():
    """3 c + 4 s = 2 (a resultant in s, then the sign of c checked on the factor): each
    root substituted back gives 0, and a scan finds no other."""
    factor = 3 * A.c + 4 * A.s - 2
    found = constant_roots(factor, a, FORM, (-pi, pi))
    got = values(found, a)
    assert [3 * np.cos(x) + 4 * np.sin(x) - 2 for x in got] == pytest.approx([0, 0], abs=1e-12)
    x = np.linspace(-np.pi, np.pi, 20001)
    zeros = scanned_zeros(3 * np.cos(x) + 4 * np.sin(x) - 2, x)
    assert got == pytest.approx(list(zeros), abs=1e-4)


line = st.tuples(st.integers(-4, 4), st.integers(-4, 4), st.integers(-4, 4))


@settings(max_examples=8, deadline=None)
@given(st.lists(line, min_size=1, max_size=2))
def test_angle_roots_of_products_are_every_zero_of_the_factor(lines):
    """prod (p c + r s + t) for b (theta = 2 b) on [-5, 7], past a full turn, reduced modulo
    c^2 + s^2 = 1 (so the product mixes c and s: the resultant path): every root gives 0,
    and a scan of the factor along b finds no zero that the roots miss."""
    factor = FORM.reduce(sp.expand(sp.Mul(*(p * B.c + r * B.s + t for p, r, t in lines))))
    if not factor.free_symbols:
        return
    found = np.array(values(constant_roots(factor, b, FORM, (sp.Integer(-5), sp.Integer(7))), b))
    fn = sp.lambdify((B.c, B.s), factor)
    x = np.linspace(-5, 7, 40001)
    zeros = scanned_zeros(np.broadcast_to(fn(np.cos(2 * x), np.sin(2 * x)), x.shape), x)
    assert np.abs(fn(np.cos(2 * found), np.sin(2 * found))) == pytest.approx(0 * found, abs=1e-9)
    inner = zeros[(zeros > -5 + 1e-3) & (zeros < 7 - 1e-3)]
    assert all(np.min(np.abs(found - z), initial=1.0) < 1e-3 for z in inner)


def test_transcendental_and_non_polynomial_factors_are_bracketed():
    """theta = 2 c (a appears outside its trig: q = 2 cos q) and exp(d) = 2."""
    (root,) = constant_roots(A.theta - 2 * A.c, a, FORM, (0, 2 * pi))
    x = float(root.value)
    assert x - 2 * np.cos(x) == pytest.approx(0, abs=1e-12)
    (root,) = constant_roots(sp.exp(d) - 2, d, FORM, (-1, 1))
    assert float(root.value) == pytest.approx(np.log(2), abs=1e-12)


def test_a_factor_linear_in_a_plain_parameter_gives_it_as_a_function():
    bounds = {a: (-pi, pi), b: (0, 1), d: (-1, 1)}
    (root,) = function_roots(d * A.c + 1, d, FORM, bounds)
    assert root.parameter == d and sp.simplify(root.value + 1 / sp.cos(a)) == 0
    (root,) = function_roots(A.theta * d - 3, a, FORM, bounds)  # theta_a = a
    assert sp.simplify(root.value - 3 / d) == 0
    assert function_roots(d**2 * A.c + 1, d, FORM, bounds) is None  # quadratic in d
    assert function_roots(d * A.c**2 + 1, a, FORM, bounds) is None  # quadratic in c
    assert function_roots(A.theta * A.c + d, a, FORM, bounds) is None  # theta and c: no form


linear = st.tuples(st.integers(-3, 3), st.integers(-3, 3))  # p0 + p1 d


@settings(max_examples=12, deadline=None)
@given(linear, linear, linear, st.sampled_from([(-np.pi, np.pi), (-1.0, 5.0), (-7.0, 9.0)]))
def test_angle_as_a_function_finds_every_zero(ca, sa, one, bound):
    """(p0 + p1 d) cos a + (r0 + r1 d) sin a + (t0 + t1 d) = 0 for a in bounds past a full
    turn: at random d the roots' values (those defined and inside the bounds) are exactly the
    zeros that a scan of the factor along a finds."""
    (p0, p1), (r0, r1), (t0, t1) = ca, sa, one
    factor = (p0 + p1 * d) * A.c + (r0 + r1 * d) * A.s + (t0 + t1 * d)
    bounds = {a: tuple(sp.Float(v) for v in bound), b: (0, 1), d: (-2, 2)}
    roots = function_roots(factor, a, FORM, bounds)
    if not factor.free_symbols & {A.c, A.s}:
        assert roots is None  # no cos a, sin a: not solved for a
        return
    assert roots is not None and all(r.parameter == a for r in roots)
    functions = [sp.lambdify(d, r.value, "numpy") for r in roots]
    for dv in np.random.default_rng(7).uniform(-2, 2, 4):
        p, r, t = p0 + p1 * dv, r0 + r1 * dv, t0 + t1 * dv
        if abs(abs(t) - np.hypot(p, r)) < 1e-3:
            continue  # a double zero, which a sign scan cannot see
        with np.errstate(all="ignore"):
            got = np.array([complex(fn(dv)) for fn in functions])
        got = got.real[(np.abs(got.imag) < 1e-12) & np.isfinite(got)]
        got = got[(got > bound[0] + 1e-9) & (got < bound[1] - 1e-9)]
        assert p * np.cos(got) + r * np.sin(got) + t == pytest.approx(np.zeros(len(got)), abs=1e-9)
        x = np.linspace(*bound, 20001)
        zeros = scanned_zeros(p * np.cos(x) + r * np.sin(x) + t, x)
        inner = zeros[(zeros > bound[0] + 2e-3) & (zeros < bound[1] - 2e-3)]
        assert all(np.min(np.abs(got - z), initial=1.0) < 1e-3 for z in inner)  # none missed
        assert all(np.min(np.abs(zeros - g), initial=1.0) < 1e-3 for g in got)  # none extra


def test_an_angle_function_does_not_jump_on_its_branch_cut():
    """-(2 + d) cos a + d sin a + 1/2: the cos coefficient is negative over d in [-1, 1], so
    atan2(d, -(2 + d)) would jump by 2 pi at d = 0; the roots are continuous in d."""
    bounds = {a: (-4 * pi, 4 * pi), b: (0, 1), d: (-1, 1)}
    roots = function_roots(-(2 + d) * A.c + d * A.s + sp.Rational(1, 2), a, FORM, bounds)
    grid = np.linspace(-1, 1, 4001)
    for root in roots:
        curve = np.broadcast_to(sp.lambdify(d, root.value, "numpy")(grid), grid.shape)
        assert np.max(np.abs(np.diff(curve))) < 0.01


def test_solve_factor_in_one_unknown_gives_constant_roots():
    bounds = {a: (-pi, pi), b: (0, 1), d: (-2, 2)}
    found = solve_factor(sp.expand(A.c * (d - 1)), [d], FORM, bounds)  # a is not unknown
    assert found == [Root(d, sp.Integer(1))]


def test_solve_factor_keeps_the_piece_where_every_coefficient_vanishes():
    """cos(q2 + q3) - sin(q2) = c2 c3 - s2 (s3 + 1): solved for q2 = atan2(...) +- pi/2 it
    misses the line q3 = -pi/2 (a PUMA elbow), where it vanishes for every q2."""
    q2, q3 = sp.symbols("q2 q3", real=True)
    form = PolyForm.of([sp.cos(q2 + q3) - sp.sin(q2)], (q2, q3))
    factor = form.reduce(form.to_poly(sp.cos(q2 + q3) - sp.sin(q2)))
    bounds = {q2: (-pi / 4, 5 * pi / 4), q3: (-5 * pi / 4, pi / 4)}
    found = solve_factor(factor, [q2, q3], form, bounds)
    assert Root(q3, -pi / 2) in found
    rng = np.random.default_rng(2)
    for root in found:
        expr = (sp.cos(q2 + q3) - sp.sin(q2)).xreplace({root.parameter: root.value})
        (other,) = expr.free_symbols or {q2}
        lo, hi = bounds[other]
        fn = sp.lambdify(other, expr, "numpy")
        with np.errstate(all="ignore"):
            residual = np.broadcast_to(fn(rng.uniform(float(lo), float(hi), 50)), (50,))
        assert np.nanmax(np.abs(residual)) < 1e-12


def test_a_shared_factor_of_two_parameters_is_a_degenerate_piece():
    """(d - e) cos a + (d - e) d sin a: solved for a, its coefficients (d - e, (d - e) d, 0)
    share the factor d - e, so d = e is the piece where it vanishes for every a; with the
    constant coefficient 1 of (d - e) cos a + (d + e) sin a + 1 there is none."""
    from swept.singular.roots import _degenerate_roots

    e = sp.Symbol("e", real=True)
    form = PolyForm.of([sp.cos(a)], (a, d, e))
    c, s = form.angle_of[a].c, form.angle_of[a].s
    bounds = {a: (-pi, pi), d: (-1, 1), e: (-1, 1)}
    factor = sp.expand((d - e) * c + (d - e) * d * s)
    (piece,) = _degenerate_roots(factor, a, [a, d, e], form, bounds)
    assert sp.expand(factor.xreplace({piece.parameter: piece.value})) == 0
    assert Root(d, e) in solve_factor(factor, [a, d, e], form, bounds)
    other = sp.expand((d - e) * c + (d + e) * s + 1)
    assert _degenerate_roots(other, a, [a, d, e], form, bounds) == []


def test_solve_factor_raises_unresolved_without_a_closed_form():
    bounds = {a: (-pi, pi), b: (0, 1), d: (-2, 2)}
    with pytest.raises(Unresolved):
        solve_factor(A.c + d, [b], FORM, bounds)  # no unknown in the factor
    with pytest.raises(Unresolved):
        solve_factor(d**2 + A.c * A.s + B.c * B.s - 1, [a, b, d], FORM, bounds)  # linear in none
