"""Safe parsing of spec expressions into SymPy.

A spec is untrusted input, so expressions are never evaluated: the text is parsed by
:func:`ast.parse` (which only builds a tree) and the tree is walked against a whitelist of
arithmetic nodes, names and functions. Decimal literals become exact rationals
(``0.412 -> 103/250``) so that the polynomial algebra downstream stays over QQ.

The text must be plain ASCII: Python's parser folds look-alike letters (NFKC), so a
fullwidth ``ｅ`` would silently become Euler's ``e``. ``^`` is refused, not read as a power:
Python gives it XOR's precedence, so ``2 + u^2`` would be ``(2 + u)^2``. Every constant part
is checked as it is built, so no number grows past what floats can hold: it must be real
and defined (not ``sqrt(-1)``, ``asin(2)``, ``log(0)``, ``0**-1``), at most
:data:`MAX_MAGNITUDE` in size, 0 or not 0 as a float (``exp(-9e18)`` underflows), and
with at most :data:`MAX_DIGITS` digits in its exact numerator and denominator (a tower
``9**64**64`` stops at its first step too big).
"""

from __future__ import annotations

import ast
import math
from collections.abc import Mapping
from typing import TypeAlias

import sympy as sp

from swept.errors import SpecError

FUNCTIONS: dict[str, sp.Function] = {
    "sin": sp.sin,
    "cos": sp.cos,
    "tan": sp.tan,
    "asin": sp.asin,
    "acos": sp.acos,
    "atan": sp.atan,
    "atan2": sp.atan2,
    "sinh": sp.sinh,
    "cosh": sp.cosh,
    "tanh": sp.tanh,
    "exp": sp.exp,
    "log": sp.log,
    "sqrt": sp.sqrt,
    "abs": sp.Abs,
    "deg": lambda x: x * sp.pi / 180,
}
ARITY = {"atan2": 2}
BUILTIN_NAMES: dict[str, sp.Expr] = {"pi": sp.pi, "e": sp.E}

MAX_LENGTH = 4000
MAX_EXPONENT = 64
MAX_ROOT = 1000  # the largest denominator of a constant's exact rational power
MAX_MAGNITUDE = 1e100  # cubes (volumes) of lengths this long still fit in a float
MAX_DIGITS = 330  # every float literal (1e-308 has 309 digits below the line) fits
_MAX_BITS = int(MAX_DIGITS * 3.3219280948873626)


def number(value: float | int | str) -> sp.Rational:
    """An exact rational for a TOML number (floats through their shortest repr)."""
    if isinstance(value, bool):
        raise ValueError("a boolean is not a number")
    if isinstance(value, int):
        return sp.Integer(value)
    if isinstance(value, float):
        if value != value or value in (float("inf"), float("-inf")):
            raise ValueError(f"{value} is not a finite number")
        return sp.Rational(repr(value))
    return sp.Rational(value)


def parse_expression(text: object, names: Mapping[str, sp.Expr], where: str) -> sp.Expr:
    """Parse ``text`` (a string or a TOML number) into a SymPy expression.

    ``names`` maps the allowed identifiers (parameters, constants) to their values;
    ``where`` (``"file: key"``) prefixes every error message.
    """
    if isinstance(text, bool) or not isinstance(text, (str, int, float)):
        raise SpecError(f"{where}: expected a number or an expression string, got {text!r}")
    if not isinstance(text, str):
        try:
            value = number(text)
        except ValueError as exc:
            raise SpecError(f"{where}: {exc}") from None
        return _Converter({}, where).checked(value, text)
    tree = _tree(text, where)
    if isinstance(tree, ast.Compare):
        raise SpecError(f"{where}: a comparison is not an expression: {text!r}")
    return _convert(tree, names, where)


Bound: TypeAlias = sp.Expr | None


def parse_inequality(
    text: str, names: Mapping[str, sp.Expr], where: str
) -> tuple[sp.Expr, Bound, Bound]:
    """``(f, lower, upper)`` for ``lower <= f <= upper``, from ``"f <= c"``, ``"f >= c"``,
    ``"c1 <= f <= c2"``, ``"f == c"`` or ``"g <= h"`` (then ``f = g - h <= 0``).

    A missing side is ``None``; the limits must be constant; ``<`` reads as ``<=`` (the
    solid is closed).
    """
    if not isinstance(text, str):
        raise SpecError(f"{where}: expected an inequality string such as 'x**2 + y**2 <= 1'")
    tree = _tree(text, where)
    if not isinstance(tree, ast.Compare):
        raise SpecError(f"{where}: {text!r} is not an inequality (use <=, >= or ==)")
    sides = [_convert(node, names, where) for node in [tree.left, *tree.comparators]]
    found = [_COMPARISONS.get(type(op)) for op in tree.ops]
    ops = [op for op in found if op is not None]
    if len(ops) != len(found):
        raise SpecError(f"{where}: only <=, >=, <, > and == compare in a constraint")
    if len(ops) == 2:
        if ops[0] != ops[1] or ops[0] == "==":
            raise SpecError(f"{where}: a chained constraint reads lower <= f <= upper")
        lower, f, upper = sides if ops[0] == "<=" else sides[::-1]
        for limit in (lower, upper):
            if limit.free_symbols:
                raise SpecError(f"{where}: the limits of a chained constraint must be constant")
        return f, lower, upper
    if len(ops) != 1:
        raise SpecError(f"{where}: a constraint has one comparison, or two (lower <= f <= upper)")
    (left, right), op = sides, ops[0]
    if not right.free_symbols:
        f, limit = left, right
    elif not left.free_symbols:
        f, limit, op = right, left, _FLIPPED[op]
    else:
        f, limit = left - right, sp.Integer(0)
    if not f.free_symbols:
        raise SpecError(f"{where}: {text!r} does not depend on any variable")
    if op == "==":
        return f, limit, limit
    return (f, None, limit) if op == "<=" else (f, limit, None)


_COMPARISONS = {ast.LtE: "<=", ast.Lt: "<=", ast.GtE: ">=", ast.Gt: ">=", ast.Eq: "=="}
_FLIPPED = {"<=": ">=", ">=": "<=", "==": "=="}


def _tree(text: str, where: str) -> ast.expr:
    """The AST of ``text`` (never evaluated), its size, characters and syntax checked."""
    if len(text) > MAX_LENGTH:
        raise SpecError(f"{where}: expression longer than {MAX_LENGTH} characters")
    if not text.isascii():
        char = next(c for c in text if not c.isascii())
        raise SpecError(
            f"{where}: character {char!r} (U+{ord(char):04X}) is not plain ASCII; names, "
            "numbers and operators are written in ASCII"
        )
    source = text.strip()
    if not source:
        raise SpecError(f"{where}: empty expression")
    try:
        return ast.parse(source, mode="eval").body
    except SyntaxError as exc:
        raise SpecError(f"{where}: cannot parse {text!r} ({exc.msg})") from None
    except (ValueError, RecursionError, MemoryError):
        raise SpecError(f"{where}: cannot parse {text!r}") from None


def _convert(tree: ast.expr, names: Mapping[str, sp.Expr], where: str) -> sp.Expr:
    converter = _Converter(names, where)
    try:
        result = converter.visit(tree)
    except RecursionError:
        raise SpecError(f"{where}: expression nested too deeply") from None
    for power in result.atoms(sp.Pow):  # products of powers combine: (u**64)**64 = u**4096
        if power.exp.is_number and abs(power.exp) > MAX_EXPONENT:
            raise converter.fail(f"exponent {power.exp} too large (at most {MAX_EXPONENT})")
    return result


def _power_digits(base: sp.Expr, exponent: sp.Expr) -> float:
    """About how many digits the exact constant ``base**exponent`` would have, found without
    computing it (``2**10**50`` would never finish): its magnitude's, or for a rational base
    those of its numerator and denominator raised."""
    if base == 0:
        return 0.0
    digits = abs(float((exponent * sp.log(abs(base), 10)).evalf(20)))
    if base.is_Rational:
        digits = max(digits, abs(float(exponent)) * math.log10(max(abs(base.p), base.q)))
    return digits


def _short(text: object) -> str:
    """``text`` for a message, at most 60 characters."""
    text = str(text)
    return text if len(text) <= 60 else text[:57] + "..."


class _Converter:
    """Walks a whitelisted Python AST and builds the SymPy expression."""

    def __init__(self, names: Mapping[str, sp.Expr], where: str):
        self.names = names
        self.where = where

    def fail(self, problem: str) -> SpecError:
        return SpecError(f"{self.where}: {problem}")

    def visit(self, node: ast.AST) -> sp.Expr:
        value = self.build(node)
        if isinstance(node, ast.Name):
            return value  # a parameter, or a constant checked where it was defined
        return self.checked(value, ast.unparse(node))

    def too_many_digits(self, text: object) -> SpecError:
        return self.fail(
            f"{_short(text)} needs more than {MAX_DIGITS} digits exactly (too large, too small "
            "or too precise)"
        )

    def checked(self, value: sp.Expr, text: object) -> sp.Expr:
        """``value`` unless it is a constant swept cannot compute with (see the module)."""
        if value.free_symbols:
            return value
        if value.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
            raise self.fail(f"{_short(text)} is undefined (a division by zero, log(0) or the like)")
        for r in value.atoms(sp.Rational):
            if max(abs(r.p).bit_length(), r.q.bit_length()) > _MAX_BITS:
                raise self.too_many_digits(text)
        real, imaginary = value.evalf(30).as_real_imag()
        if not (real.is_Number and imaginary.is_Number):
            raise self.fail(f"{_short(text)} cannot be evaluated to a number")
        if imaginary and abs(imaginary) > 1e-20 * abs(real):  # relative: sqrt(-1e-200) too
            raise self.fail(f"{_short(text)} is not a real number (it is {value.evalf(6)})")
        if abs(real) > MAX_MAGNITUDE:
            raise self.fail(f"{_short(text)} is larger than {MAX_MAGNITUDE:g} in magnitude")
        if real and float(real) == 0.0:  # acos(cos(exp(-9e18))) took SymPy forever
            raise self.fail(f"{_short(text)} is not 0 but underflows to 0 as a float")
        return value

    def build(self, node: ast.AST) -> sp.Expr:
        if isinstance(node, ast.Constant):
            if isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
                try:
                    return number(node.value)
                except ValueError as exc:
                    raise self.fail(str(exc)) from None
            raise self.fail(f"{node.value!r} is not a number")
        if isinstance(node, ast.Name):
            if node.id in self.names:
                return self.names[node.id]
            if node.id in BUILTIN_NAMES:
                return BUILTIN_NAMES[node.id]
            if node.id in FUNCTIONS:
                raise self.fail(f"function {node.id!r} used without arguments")
            raise self.fail(f"unknown name {node.id!r}")
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.UAdd, ast.USub)):
            operand = self.visit(node.operand)
            return -operand if isinstance(node.op, ast.USub) else operand
        if isinstance(node, ast.BinOp):
            return self.binary(node)
        if isinstance(node, ast.Call):
            return self.call(node)
        raise self.fail(f"{type(node).__name__.lower()} is not allowed in an expression")

    def binary(self, node: ast.BinOp) -> sp.Expr:
        left, right = self.visit(node.left), self.visit(node.right)
        op = node.op
        if isinstance(op, ast.Add):
            return left + right
        if isinstance(op, ast.Sub):
            return left - right
        if isinstance(op, ast.Mult):
            return left * right
        if isinstance(op, ast.Div):
            if right == 0:
                raise self.fail("division by zero")
            return left / right
        if isinstance(op, ast.Pow):
            if not left.free_symbols and right.is_Rational and right.q > MAX_ROOT:
                raise self.fail(  # SymPy would look for an exact q-th root of the base
                    f"{_short(ast.unparse(node))}: a power of a constant with a denominator "
                    f"above {MAX_ROOT} is not computed exactly"
                )
            if right.is_number and abs(right) > MAX_EXPONENT:
                if left.free_symbols:
                    raise self.fail(f"exponent {right} too large (at most {MAX_EXPONENT})")
                if _power_digits(left, right) > MAX_DIGITS:
                    raise self.too_many_digits(ast.unparse(node))
            return left**right
        if isinstance(op, ast.BitXor):
            raise self.fail("'^' is not a power: use ** for powers")
        raise self.fail(f"operator {type(op).__name__} is not allowed")

    def call(self, node: ast.Call) -> sp.Expr:
        if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
            raise self.fail(f"unknown function {ast.unparse(node.func)!r}")
        if node.keywords:
            raise self.fail(f"keyword arguments are not allowed in {node.func.id}()")
        arity = ARITY.get(node.func.id, 1)
        if len(node.args) != arity:
            raise self.fail(f"{node.func.id}() takes {arity} argument(s), got {len(node.args)}")
        return FUNCTIONS[node.func.id](*(self.visit(arg) for arg in node.args))
