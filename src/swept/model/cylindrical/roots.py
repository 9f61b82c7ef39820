"""The square roots of phi rewritten: square factors taken out by their sign over the box,
and a box parameter under a root that vanishes at its bounds replaced by tau with
p = lo + tau^2 (an infinite slope there would spoil the meshing)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace

import numpy as np
import sympy as sp

from swept.lambdified import vectorise
from swept.model.cylindrical.state import State
from swept.model.domain import Limit
from swept.model.parameter import Parameter


def unroot(
    rng: np.random.Generator, state: State, w: sp.Symbol, final: dict[sp.Symbol, sp.Expr]
) -> tuple[State, dict[sp.Symbol, sp.Expr]]:
    """A box parameter p under a square root that vanishes at its bounds (the paraboloid
    x = sqrt(z) sin a at z = 0) has an infinite slope there; p = lo + tau^2 (one end)
    or lo + (hi - lo) sin(tau)^2 (both) takes the root: sqrt(p - lo) = tau. The state with
    tau in p's place, and phi (``final``) with p substituted."""
    parameter = state.box[w]
    p, lo, hi = parameter.symbol, parameter.lower, parameter.upper
    ends = set()
    for expr in final.values():
        for root in expr.atoms(sp.Pow):
            if root.exp != sp.Rational(1, 2) or p not in root.base.free_symbols:
                continue
            for factor, power in sp.factor_list(root.base)[1]:
                if (
                    power % 2
                    and factor.free_symbols == {p}
                    and factor.is_polynomial(p)
                    and sp.degree(factor, p) == 1
                ):
                    ends |= {end for end in (lo, hi) if factor.xreplace({p: end}) == 0}
    if not ends:
        return state, final
    name, state = state.fresh(f"tau_{parameter.name}")
    tau = Parameter(name, sp.Integer(0), sp.sqrt(hi - lo))
    value = lo + tau.symbol**2
    angles = state.angles
    if ends == {hi}:
        value = hi - tau.symbol**2
    elif ends == {lo, hi}:
        tau = Parameter(tau.name, sp.Integer(0), sp.pi / 2)
        value = lo + (hi - lo) * sp.sin(tau.symbol) ** 2
        angles = angles | {tau.symbol}
    limits = dict(state.limits)
    at_ends = limits.pop(p, (frozenset({Limit(p, lo)}), frozenset({Limit(p, hi)})))
    limits[tau.symbol] = at_ends[::-1] if ends == {hi} else at_ends
    state = replace(state, box={**state.box, w: tau}, limits=limits, angles=angles)
    final = {
        v: simplify_roots(expr.xreplace({p: value}), state.angles, state.box, rng)
        for v, expr in final.items()
    }
    if w == p:
        final[w] = value
    return state, final


def simplify_roots(
    expr: sp.Expr,
    angles: frozenset[sp.Symbol],
    box: Mapping[sp.Symbol, Parameter],
    rng: np.random.Generator,
) -> sp.Expr:
    """sqrt(R) with R's square factors taken out: 1 - sin(phi)^2 is cos(phi)^2 and cos(phi) >= 0
    on [-pi/2, pi/2]; other squares leave the root with their sign over the box, and so
    does |f| (SymPy writes sqrt(z^2) so)."""

    def simplify(root: sp.Pow) -> sp.Expr:
        radicand = sp.expand(root.base)
        for a in angles & radicand.free_symbols:
            radicand = sp.expand(radicand.subs(sp.sin(a) ** 2, 1 - sp.cos(a) ** 2))
        coefficient, factors = sp.factor_list(radicand)
        outside, inside = sp.Integer(1), sp.sympify(coefficient)
        for factor, power in factors:
            inside *= factor ** (power % 2)
            if power // 2:
                symbols = sorted(factor.free_symbols, key=str)
                sign = 1 if factor.func == sp.cos and factor.args[0] in angles else 0
                sign = sign or sign_over_box(box, rng, factor, symbols)
                if sign == 0:
                    inside *= factor ** (2 * (power // 2))
                else:
                    outside *= (sign * factor) ** (power // 2)
        return outside * sp.sqrt(sp.expand(inside))

    def unsigned(value: sp.Abs) -> sp.Expr:
        inner = value.args[0]
        sign = sign_over_box(box, rng, inner, sorted(inner.free_symbols, key=str))
        return sign * inner if sign else value

    rooted = expr.replace(lambda e: e.is_Pow and e.exp == sp.Rational(1, 2), simplify)
    return sp.expand(rooted.replace(lambda e: isinstance(e, sp.Abs), unsigned))


def sign_over_box(
    box: Mapping[sp.Symbol, Parameter],
    rng: np.random.Generator,
    expr: sp.Expr,
    symbols: list[sp.Symbol],
) -> int:
    """+1 or -1 where ``expr`` keeps that sign over the box of the new parameters, else 0."""
    by_symbol = {p.symbol: p for p in box.values()}
    params = [by_symbol[s] for s in symbols if s in by_symbol]
    if len(params) != len(symbols):
        return 0
    lower = np.array([p.bounds[0] for p in params])
    upper = np.array([p.bounds[1] for p in params])
    points = rng.uniform(lower, upper, size=(2000, len(params)))
    with np.errstate(all="ignore"):
        at = vectorise([expr], tuple(symbols))(points)[:, 0]
    if np.all(at >= 0):
        return 1
    if np.all(at <= 0):
        return -1
    return 0
