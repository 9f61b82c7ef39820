"""The expression parser: ordinary math in, SymPy out, and nothing ever evaluated."""

import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from swept.errors import SpecError
from swept.expr import parse_expression

u = sp.Symbol("u", real=True)
NAMES = {"u": u, "R": sp.Integer(3)}


def parse(text):
    return parse_expression(text, NAMES, "spec.toml: key")


@pytest.mark.parametrize(
    "text, expected",
    [
        ("3 + cos(pi*u)", 3 + sp.cos(sp.pi * u)),
        ("u**2", u**2),
        ("u^2", u**2),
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
        ("u < 1", "compare is not allowed"),
    ],
)
def test_rejects_code_and_nonsense(text, problem):
    with pytest.raises(SpecError, match="spec.toml: key") as info:
        parse(text)
    assert problem in str(info.value)
    assert "\n" not in str(info.value)


def test_rejects_non_strings():
    with pytest.raises(SpecError, match="expected a number"):
        parse([1, 2])
    with pytest.raises(SpecError, match="expected a number"):
        parse(True)


@given(st.floats(allow_nan=False, allow_infinity=False, min_value=-1e12, max_value=1e12))
def test_float_literals_round_trip(x):
    assert float(parse(repr(x))) == pytest.approx(x, rel=1e-15, abs=1e-300)
