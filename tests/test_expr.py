"""The expression parser: ordinary math in, SymPy out, and nothing ever evaluated."""

import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from swept.errors import SpecError
from swept.expr import parse_expression, parse_inequality

u = sp.Symbol("u", real=True)
NAMES = {"u": u, "R": sp.Integer(3)}


def parse(text):
    return parse_expression(text, NAMES, "spec.toml: key")


@pytest.mark.parametrize(
    "text, expected",
    [
        ("3 + cos(pi*u)", 3 + sp.cos(sp.pi * u)),
        ("u**2", u**2),
        ("R*sin(u)/2", sp.Rational(3, 2) * sp.sin(u)),
        ("deg(90)", sp.pi / 2),
        ("atan2(1, u)", sp.atan2(1, u)),
        ("-e", -sp.E),
        ("0.412", sp.Rational(103, 250)),
        ("sqrt(abs(u))", sp.sqrt(sp.Abs(u))),
    ],
)
def test_parses_math(text, expected):
    assert sp.simplify(parse(text) - expected) == 0


def test_numbers_are_exact():
    assert parse(0.1) == sp.Rational(1, 10)
    assert parse(7) == 7


@pytest.mark.parametrize(
    "text, problem",
    [
        ("__import__('os')", "unknown function '__import__'"),
        ("u.real", "attribute is not allowed"),
        ("(lambda: 1)()", "unknown function"),
        ("[x for x in u]", "listcomp is not allowed"),
        ("w + 1", "unknown name 'w'"),
        ("sin(u, u)", "takes 1 argument"),
        ("u if u else 1", "ifexp is not allowed"),
        ("'text'", "is not a number"),
        ("9**9**9", "too large"),
        ("1/0", "division by zero"),
        ("u +", "cannot parse"),
        ("", "empty expression"),
        ("sin", "without arguments"),
        ("u < 1", "a comparison is not an expression"),
        ("2 + u^2", "use ** for powers"),  # Python's ^ binds looser than +: (2 + u)^2
        ("u ^ 2", "use ** for powers"),
        ("\uff45*u", "'\uff45' (U+FF45) is not plain ASCII"),  # NFKC would make it e
        ("\uff50\uff49", "not plain ASCII"),
        ("sqrt(-1)", "sqrt(-1) is not a real number"),
        ("u + sqrt(-1)", "is not a real number"),
        ("u**sqrt(-1)", "is not a real number"),
        ("asin(2)*u", "asin(2) is not a real number"),
        ("log(-1)", "is not a real number"),
        ("log(0)", "log(0) is undefined"),
        ("u + log(0)", "is undefined"),
        ("0**-1", "is undefined"),
        ("(u - u)**-1", "is undefined"),
        ("atan2(0, 0)", "is undefined"),
        ("u + (((((9**64)**64)**64)**64)**64)", "(9 ** 64) ** 64 needs more than 330 digits"),
        ("2**10**50", "needs more than 330 digits"),
        ("sqrt(2)**100000", "needs more than 330 digits"),
        ("exp(exp(exp(exp(exp(1)))))", "larger than 1e+100"),
        ("1e308", "larger than 1e+100"),
        ("-((-7.63463009110616) ** (64))", "needs more than 330 digits"),
        ("1" + "0" * 400, "needs more than 330 digits"),
        ("1e-300**2", "needs more than 330 digits"),
        ("(u**64)**64", "exponent 4096 too large"),
        ("(u + 1)**64 * (u + 1)**64", "exponent 128 too large"),
        ("u**(10**99)", "too large"),
        ("0.412 ** 1e-200", "a power of a constant with a denominator above 1000"),  # q-th root
        ("2 ** (1/1001)", "denominator above 1000"),
    ],
)
def test_rejects_code_and_nonsense(text, problem):
    with pytest.raises(SpecError, match="spec.toml: key") as info:
        parse(text)
    assert problem in str(info.value)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(
    "text, expected",
    [
        ("1e-300", sp.Rational(1, 10**300)),
        ("10**-300", sp.Rational(1, 10**300)),
        ("sin(10**99)", sp.sin(sp.Integer(10) ** 99)),
        ("exp(exp(u))", sp.exp(sp.exp(u))),
        ("9**64", sp.Integer(9) ** 64),
        ("(1/3)**65", sp.Rational(1, 3**65)),
        ("0**1000", sp.Integer(0)),
        ("8**(1/3)", sp.Integer(2)),
        ("u**0.333", u ** sp.Rational(333, 1000)),
        ("2**(1/1000)", sp.Integer(2) ** sp.Rational(1, 1000)),
    ],
)
def test_small_and_large_within_the_limits(text, expected):
    assert parse(text) == expected


@pytest.mark.parametrize(
    "value, problem",
    [
        (1e308, "larger than 1e+100"),
        (10**400, "needs more than 330 digits"),
        (float("nan"), "not a finite number"),
    ],
)
def test_toml_numbers_are_checked_like_literals(value, problem):
    with pytest.raises(SpecError, match="spec.toml: key") as info:
        parse(value)
    assert problem in str(info.value)


def test_rejects_non_strings():
    with pytest.raises(SpecError, match="expected a number"):
        parse([1, 2])
    with pytest.raises(SpecError, match="expected a number"):
        parse(True)


@given(st.floats(allow_nan=False, allow_infinity=False, min_value=-1e12, max_value=1e12))
def test_float_literals_round_trip(x):
    assert float(parse(repr(x))) == pytest.approx(x, rel=1e-15, abs=1e-300)


@pytest.mark.parametrize(
    "text, expected",
    [
        ("u**2 <= 1", (u**2, None, 1)),
        ("u >= R", (u, 3, None)),
        ("1 >= u", (u, None, 1)),
        ("0 <= u + 1 <= R", (u + 1, 0, 3)),
        ("R >= u >= -1", (u, -1, 3)),
        ("u < 1", (u, None, 1)),
        ("u**2 == 2", (u**2, 2, 2)),
        ("u <= u**2", (u - u**2, None, 0)),
    ],
)
def test_inequalities(text, expected):
    assert parse_inequality(text, NAMES, "spec.toml: key") == expected


@pytest.mark.parametrize(
    "text, problem",
    [
        ("u + 1", "is not an inequality"),
        ("u != 1", "only <=, >="),
        ("u <= 1 >= 0", "lower <= f <= upper"),
        ("u <= u**2 <= 1", "must be constant"),
        ("1 <= 2", "does not depend on any variable"),
        ("u <= __import__('os')", "unknown function"),
        ("u <= q", "unknown name 'q'"),
    ],
)
def test_bad_inequalities(text, problem):
    with pytest.raises(SpecError, match=f"spec.toml: key: .*{problem}"):
        parse_inequality(text, NAMES, "spec.toml: key")
