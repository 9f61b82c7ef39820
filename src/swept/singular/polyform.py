"""Trigonometric expressions made polynomial (MATH.md A.7).

Each parameter q that appears inside sin/cos with arguments linear in it gets an angle
theta = k q (k the largest common factor of its coefficients) and two generators
c = cos(theta), s = sin(theta) tied by c^2 + s^2 = 1. A parameter that also appears outside
trig functions keeps the generator ``theta`` for those appearances (the relation between
theta and (c, s) is then transcendental and left to numeric solving).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, reduce

import sympy as sp


@dataclass(frozen=True)
class Angle:
    """theta = factor * parameter, with generators c = cos(theta), s = sin(theta)."""

    parameter: sp.Symbol
    factor: sp.Expr
    theta: sp.Symbol
    c: sp.Symbol
    s: sp.Symbol


@dataclass(frozen=True)
class PolyForm:
    """The change of variables of one map x(q): parameters -> polynomial generators."""

    parameters: tuple[sp.Symbol, ...]
    angles: tuple[Angle, ...]

    @staticmethod
    def of(exprs: list[sp.Expr], parameters: tuple[sp.Symbol, ...]) -> PolyForm:
        angles = []
        for q in parameters:
            factors = _trig_factors(exprs, q)
            if factors:
                factor = reduce(_rational_gcd, factors)
                angles.append(
                    Angle(
                        q,
                        factor,
                        sp.Symbol(f"theta_{q}", real=True),
                        sp.Symbol(f"c_{q}", real=True),
                        sp.Symbol(f"s_{q}", real=True),
                    )
                )
        return PolyForm(parameters, tuple(angles))

    @cached_property
    def angle_of(self) -> dict[sp.Symbol, Angle]:
        return {a.parameter: a for a in self.angles}

    @cached_property
    def generators(self) -> tuple[sp.Symbol, ...]:
        """Ordered generators: c before s (so reduction leaves c-degree <= 1), then plain q."""
        gens: list[sp.Symbol] = []
        for q in self.parameters:
            a = self.angle_of.get(q)
            gens += [a.c, a.s, a.theta] if a else [q]
        return tuple(gens)

    @cached_property
    def ideal(self) -> list[sp.Expr]:
        return [a.c**2 + a.s**2 - 1 for a in self.angles]

    @cached_property
    def parameter_of(self) -> dict[sp.Symbol, sp.Symbol]:
        """generator -> the parameter it belongs to."""
        owner: dict[sp.Symbol, sp.Symbol] = {}
        for q in self.parameters:
            a = self.angle_of.get(q)
            for g in (a.c, a.s, a.theta) if a else (q,):
                owner[g] = q
        return owner

    def to_poly(self, expr: sp.Expr) -> sp.Expr:
        """Rewrite ``expr`` in the generators (trig of linear arguments expanded)."""
        theta_sub = {a.parameter: a.theta / a.factor for a in self.angles}
        expr = sp.expand_trig(sp.expand(expr.xreplace(theta_sub)))
        trig_sub = {}
        for a in self.angles:
            trig_sub[sp.cos(a.theta)] = a.c
            trig_sub[sp.sin(a.theta)] = a.s
        return sp.expand(expr.xreplace(trig_sub))

    def to_expr(self, poly_expr: sp.Expr) -> sp.Expr:
        """Back from generators to an expression in the parameters."""
        return poly_expr.xreplace(self.values({a.parameter: a.parameter for a in self.angles}))

    def values(self, assignment: dict[sp.Symbol, sp.Expr]) -> dict[sp.Symbol, sp.Expr]:
        """Generator values for parameter values (exact where the values are)."""
        out: dict[sp.Symbol, sp.Expr] = {}
        for q, value in assignment.items():
            a = self.angle_of.get(q)
            if a is None:
                out[q] = value
            else:
                angle = a.factor * value
                out[a.c], out[a.s], out[a.theta] = sp.cos(angle), sp.sin(angle), angle
        return out

    def derivative(self, poly_expr: sp.Expr, q: sp.Symbol) -> sp.Expr:
        """d/dq of an expression in the generators (chain rule: c' = -k s, s' = k c)."""
        a = self.angle_of.get(q)
        if a is None:
            return sp.diff(poly_expr, q)
        return sp.expand(
            a.factor
            * (
                -a.s * sp.diff(poly_expr, a.c)
                + a.c * sp.diff(poly_expr, a.s)
                + sp.diff(poly_expr, a.theta)
            )
        )

    def jacobian(self, exprs: list[sp.Expr]) -> list[list[sp.Expr]]:
        """d expr / d q for each expression and parameter, in the generators."""
        polys = [self.to_poly(e) for e in exprs]
        return [[self.derivative(p, q) for q in self.parameters] for p in polys]

    def reduce(self, poly_expr: sp.Expr) -> sp.Expr:
        """The numerator of ``poly_expr``, reduced modulo c^2 + s^2 - 1 (0 if it vanishes)."""
        numerator, _ = sp.fraction(sp.together(sp.expand(poly_expr)))
        numerator = sp.expand(numerator)
        if numerator != 0 and self.ideal and numerator.is_polynomial(*self.generators):
            numerator = sp.reduced(numerator, self.ideal, *self.generators)[1]
        return numerator

    def factors(self, reduced: sp.Expr) -> tuple[sp.Expr, ...]:
        """The non-constant irreducible factors of a reduced numerator, with the factors
        c = cos(theta) that reduction hides split off (see :meth:`without_cosines`)."""
        out: list[sp.Expr] = []
        for f, _ in sp.factor_list(reduced)[1]:
            if not f.free_symbols:
                continue
            for g in self.without_cosines(f):
                parts = [g] if g in self.generators else [h for h, _ in sp.factor_list(g)[1]]
                out += [h for h in parts if h.free_symbols and h not in out]
        return tuple(out)

    def without_cosines(self, f: sp.Expr) -> list[sp.Expr]:
        """f = A(s) + c B(s) with A divisible by 1 - s^2 = c^2 is c (c A / (1 - s^2) + B) on
        the circle: reducing c^2 away hides the factor c, which is put back here."""
        for a in self.angles:
            if a.c not in f.free_symbols or a.theta in f.free_symbols:
                continue
            if not f.is_polynomial(a.c, a.s) or sp.Poly(f, a.c).degree() != 1:
                continue
            constant, linear = f.xreplace({a.c: 0}), sp.expand(sp.diff(f, a.c))
            quotient, remainder = sp.div(constant, 1 - a.s**2, a.s)
            if remainder == 0 and constant != 0:
                rest = sp.expand(a.c * quotient + linear)
                return [a.c, *self.without_cosines(rest)]
        return [f]

    def parameters_in(self, expr: sp.Expr) -> set[sp.Symbol]:
        return {self.parameter_of[g] for g in expr.free_symbols if g in self.parameter_of}


def _trig_factors(exprs: list[sp.Expr], q: sp.Symbol) -> list[sp.Expr]:
    """Coefficients of ``q`` in the arguments of sin/cos/tan that contain it."""
    factors = []
    for expr in exprs:
        for f in expr.atoms(sp.sin, sp.cos, sp.tan):
            arg = sp.expand(f.args[0])
            if q in arg.free_symbols:
                k = sp.diff(arg, q)
                if k.free_symbols:
                    continue  # not linear in q: the atom stays a generator of its own
                factors.append(k)
    return factors


def _rational_gcd(a: sp.Expr, b: sp.Expr) -> sp.Expr:
    """The largest k with a/k and b/k integers (for a/b rational), else a."""
    ratio = sp.simplify(b / a)
    return a / ratio.q if ratio.is_Rational else a
