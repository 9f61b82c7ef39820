"""swept.model.sweep on its own: the map x(q) against motions composed by hand in NumPy, its
Jacobian against finite differences, its bounds against closed forms, and its checks."""

import re

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

import swept
from swept.model import Parameter, ParametricEntity, Rotation, Screw, Sweep, Translation
from swept.model.sweep import MapError, _term_bound

u, v, t, s = sp.symbols("u v t s", real=True)


def rodrigues(axis: np.ndarray, angle: float) -> np.ndarray:
    """The rotation by ``angle`` about the unit ``axis``, as exp([n]x angle) (SciPy-free)."""
    n = axis / np.linalg.norm(axis)
    k = np.array([[0, -n[2], n[1]], [n[2], 0, -n[0]], [-n[1], n[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def sweep_of(point, parameters, motions=()) -> Sweep:
    """A sweep of the entity ``point`` (text in the parameters' names) by ``motions``."""
    real = {name: sp.Symbol(name, real=True) for name, _, _ in parameters}
    return Sweep(
        "test",
        tuple(Parameter(name, sp.sympify(lo), sp.sympify(hi)) for name, lo, hi in parameters),
        ParametricEntity(tuple(sp.sympify(c, locals=real) for c in point)),
        tuple(motions),
    )


AXIS, ORIGIN = np.array([1.0, -2.0, 0.5]), np.array([0.3, 0.0, -1.0])
PITCH = 0.25


def composed() -> Sweep:
    """(u, v^2, 0) turned by t about AXIS through ORIGIN, moved by (s, 0, 1), then screwed
    about z by v with pitch PITCH: three motions, applied in that order."""
    axis, origin = tuple(sp.nsimplify(c) for c in AXIS), tuple(sp.nsimplify(c) for c in ORIGIN)
    return sweep_of(
        ("u", "v**2", 0),
        [("u", 0, 1), ("v", -1, 2), ("t", 0, "2*pi"), ("s", -1, 1)],
        [
            Rotation(axis, t, origin),
            Translation((s, sp.Integer(0), sp.Integer(1))),
            Screw((sp.Integer(0), sp.Integer(0), sp.Integer(1)), v, sp.nsimplify(PITCH)),
        ],
    )


def by_hand(q: np.ndarray) -> np.ndarray:
    qu, qv, qt, qs = q
    x = np.array([qu, qv**2, 0.0])
    x = rodrigues(AXIS, qt) @ (x - ORIGIN) + ORIGIN
    x = x + np.array([qs, 0.0, 1.0])
    return rodrigues(np.array([0.0, 0.0, 1.0]), qv) @ x + PITCH * qv * np.array([0.0, 0.0, 1.0])


def test_the_map_composes_the_motions_in_order():
    sweep = composed()
    q = sweep.sample(50, seed=4)
    expected = np.array([by_hand(row) for row in q])
    assert sweep.evaluate(q) == pytest.approx(expected, abs=1e-12)
    # the symbolic map says the same at one exact point
    exact = {p: sp.Rational(k + 1, 7) for k, p in enumerate(sweep.symbols)}
    value = np.array([float(c.xreplace(exact)) for c in sweep.point])
    assert value == pytest.approx(by_hand(np.array([float(exact[p]) for p in sweep.symbols])))


def test_evaluate_keeps_the_batch_shape():
    sweep = composed()
    q = sweep.sample(12, seed=1).reshape(3, 4, 4)
    assert sweep.evaluate(q).shape == (3, 4, 3)
    assert sweep.evaluate(q[0, 0]).shape == (3,)
    assert sweep.evaluate_jacobian(q).shape == (3, 4, 3, 4)
    assert sweep.evaluate_jacobian(q[0, 0]).shape == (3, 4)


def test_the_jacobian_is_the_finite_difference_of_the_map():
    sweep = composed()
    h = 1e-6
    for q in sweep.sample(5, seed=2):
        steps = np.eye(4) * h
        fd = np.stack([(by_hand(q + e) - by_hand(q - e)) / (2 * h) for e in steps], -1)
        assert sweep.evaluate_jacobian(q) == pytest.approx(fd, abs=1e-7)


def test_a_parameter_the_map_does_not_depend_on():
    """w moves nothing: its Jacobian column is 0 everywhere, and the map is still checked
    and bounded."""
    sweep = sweep_of(("r*cos(t)", "r*sin(t)", 0), [("r", 1, 2), ("w", -5, 5), ("t", 0, "pi")])
    q = sweep.sample(20)
    assert np.all(sweep.evaluate_jacobian(q)[..., 1] == 0)
    sweep.check(200)
    assert sweep.bounds == pytest.approx(np.array([[-2, 0, 0], [2, 2, 0]]), abs=1e-9)


def test_a_map_that_does_not_move_has_a_unit_diagonal():
    """x(Q) is one point: its bounding box has no size, and lengths are relative to 1."""
    sweep = sweep_of((1, 2, 3), [("s", 0, 1)])
    assert sweep.bounds == pytest.approx(np.array([[1, 2, 3], [1, 2, 3]]))
    assert sweep.diagonal == 1.0


def test_bounds_reach_an_extreme_inside_the_box():
    """An annular sector r in [1, 2], u in [0.1, 3]: y is largest at u = pi/2, inside the
    range, where no corner lies; the other sides are at corners. The map is an arc of a
    circle in the xy-plane, so z is 0."""
    sweep = sweep_of(("r*cos(u)", "r*sin(u)", 0), [("r", 1, 2), ("u", "1/10", 3)])
    expected = np.array([[2 * np.cos(3), np.sin(0.1), 0], [2 * np.cos(0.1), 2, 0]])
    assert sweep.bounds == pytest.approx(expected, abs=1e-9)
    assert sweep.diagonal == pytest.approx(np.linalg.norm(expected[1] - expected[0]))
    with pytest.raises(ValueError):
        sweep.bounds[0, 0] = 0  # read-only: cached and shared


def test_a_torus_past_a_full_turn_has_its_closed_form_bounds():
    """A circle of radius 1 about (2, 0, 0) in the xz-plane, turned about z by t in
    [-pi, 3 pi] (two full turns): the box [-3, 3]^2 x [-1, 1]."""
    sweep = sweep_of(
        ("2 + cos(u)", 0, "sin(u)"),
        [("u", 0, "2*pi"), ("t", "-pi", "3*pi")],
        [Rotation((sp.Integer(0), sp.Integer(0), sp.Integer(1)), t)],
    )
    assert sweep.bounds == pytest.approx(np.array([[-3, -3, -1], [3, 3, 1]]), abs=1e-9)


def test_bounds_need_a_finite_point_and_a_finite_extent():
    """sqrt(-1 - s^2) is nowhere real; x = y = 1.5e308 s are floats, but the diagonal of
    their box, 2.1e308, is past the largest."""
    with pytest.raises(swept.SpecError, match="x\\(Q\\) has no finite point"):
        _ = sweep_of(("sqrt(-1 - s**2)", 0, 0), [("s", 0, 1)]).bounds
    huge = sweep_of(("1.5e308*s", "1.5e308*s", 0), [("s", 0, 1)])
    with pytest.raises(swept.SpecError, match="beyond the floating-point range"):
        _ = huge.bounds


def test_samples_are_uniform_in_the_box_and_reproducible():
    sweep = composed()
    q = sweep.sample(4000, seed=3)
    assert q.shape == (4000, 4)
    assert np.all((q >= sweep.lower) & (q <= sweep.upper))
    assert q.mean(0) == pytest.approx((sweep.lower + sweep.upper) / 2, abs=0.1)
    assert np.array_equal(q, sweep.sample(4000, seed=3))
    assert not np.array_equal(q, sweep.sample(4000, seed=4))
    assert sweep.sample(0).shape == (0, 4)
    assert list(sweep.lower) == [0, -1, 0, -1]
    assert sweep.upper[2] == pytest.approx(2 * np.pi)


@pytest.mark.parametrize(
    "point, bounds, problem",
    [
        (("sqrt(s - 1/2)", 0, 0), (0, 1), "is not a real number"),
        (("1/(s - 1/3)", 0, 0), ("1/3", 1), "is infinite"),  # at a corner
        (("10**120 * s", 0, 0), (0, 1), "is beyond 1e+100 in magnitude"),
    ],
)
def test_check_names_the_problem_and_where(point, bounds, problem):
    sweep = sweep_of(point, [("s", *bounds)])
    with pytest.raises(MapError, match=re.escape(problem)) as info:
        sweep.check(500)
    assert isinstance(info.value, swept.SpecError)
    (at,) = info.value.q
    assert str(info.value).endswith(f"at s = {at:.6g}")
    with np.errstate(all="ignore"):
        x = sweep.evaluate(info.value.q)
    assert not np.isfinite(x).all() or np.abs(x).max() > 1e100


def test_check_accepts_a_limit_that_is_only_undefined_at_the_corners():
    """s log s is 0 * -inf = nan at s = 0 in floats (its limit is 0): allowed at a corner,
    and at every corner where random samples show x finite inside; with no samples
    inside, a map undefined at every corner has no finite point and is refused."""
    sweep_of(("s*log(s)", 0, 0), [("s", 0, 1)]).check(500)
    both = sweep_of(("sqrt(s*(1 - s)) * log(s*(1 - s))", 0, 0), [("s", 0, 1)])
    both.check(500)
    with pytest.raises(MapError, match="is undefined at every corner at s = 1"):
        both.check(0)


TRIANGLE = swept.load("triangle-revolved")  # u2 in [0, 1 - u1], as u2 = t_u2 (1 - u1)


def test_a_domain_composes_its_map_phi():
    u1, tu2, angle = TRIANGLE.symbols
    assert [p.name for p in TRIANGLE.parameters] == ["u1", "t_u2", "t"]
    assert sp.expand(TRIANGLE.entity_point[2] - tu2 * (1 - u1)) == 0
    q = np.array([0.25, 0.5, 1.0])
    expected = [2.25 * np.cos(1.0), 2.25 * np.sin(1.0), 0.5 * 0.75]
    assert TRIANGLE.evaluate(q) == pytest.approx(expected)
    plain = TRIANGLE.unconstrained
    assert plain.domain is None and plain.entity == TRIANGLE.entity
    assert [p.name for p in plain.parameters] == ["u1", "u2", "t"]
    assert plain.evaluate(np.array([0.25, 0.375, 1.0])) == pytest.approx(expected)
    assert plain.unconstrained is plain


def test_a_map_error_names_the_users_parameters():
    """A sample of the box (u1, t_u2, t) is reported in (u1, u2, t): u2 = t_u2 (1 - u1)."""
    error = MapError(TRIANGLE, np.array([0.5, 0.5, 1.0]), "is odd")
    assert str(error).endswith("is odd at u1 = 0.5, u2 = 0.25, t = 1")


def test_text_and_html_name_every_parameter_and_the_domain():
    text = str(TRIANGLE)
    assert text.startswith("Sweep 'triangle-revolved': x(u1, t_u2, t)")
    assert "t in [0, 2*pi]" in text and "u1 + u2 <= 1" in text and "u2 = " in text
    html = TRIANGLE._repr_html_()
    assert html.count("<tr><td>") == 3 and "u1 + u2 <= 1" in html
    assert str(composed()).endswith("s in [-1, 1]")


@settings(max_examples=25, deadline=None)
@given(
    st.integers(-5, 5).filter(bool),
    st.integers(0, 3),
    st.integers(0, 2),
    st.sampled_from([sp.sin, sp.cos]),
    st.sampled_from([sp.Integer(1), sp.pi, sp.sqrt(2)]),
)
def test_a_term_bound_bounds_the_term_on_the_box(k, pu, pv, trig, constant):
    """|k constant u^a v^b trig(u v)| over u in [-2, 1], v in [0, 3] never exceeds the
    bound that drops negligible terms (and the bound is reached at a corner)."""
    term = k * constant * u**pu * v**pv * trig(u * v) ** 2
    bound = _term_bound(term, {u: 2.0, v: 3.0})
    grid = np.stack(np.meshgrid(np.linspace(-2, 1, 61), np.linspace(0, 3, 61)), -1).reshape(-1, 2)
    values = np.abs(sp.lambdify((u, v), term)(grid[:, 0], grid[:, 1]))
    assert np.all(values <= bound * (1 + 1e-12))
    assert bound == pytest.approx(abs(k * float(constant)) * 2.0**pu * 3.0**pv)
    assert _term_bound(sp.exp(u) * k, {u: 2.0}) == float("inf")  # no bound known for exp
