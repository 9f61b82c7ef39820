"""Solving one polynomial factor = 0 for one parameter, exactly where possible.

A factor in the generators of one parameter gives constant values of it (its real roots
inside the bounds); a factor in several parameters is solved for the one it is linear in,
giving that parameter as a closed-form function of the others. What no closed form can be
found for raises :class:`Unresolved`, and the caller falls back to numbers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp
from scipy.optimize import brentq

from swept.lambdified import vectorise
from swept.singular.polyform import PolyForm

SNAP = 1e-10  # a root this close to a bound (relative to the range) is the bound


class Unresolved(Exception):
    """No closed-form solution for this factor; the message says why, of the factor ("no
    parameter enters it linearly"), which the caller names in its note."""


@dataclass(frozen=True)
class Root:
    """``parameter = value``; ``value`` is a constant, or an expression in other parameters."""

    parameter: sp.Symbol
    value: sp.Expr


def solve_factor(
    factor: sp.Expr,
    unknowns: list[sp.Symbol],
    form: PolyForm,
    bounds: dict[sp.Symbol, tuple[sp.Expr, sp.Expr]],
) -> list[Root]:
    """All solutions of ``factor = 0`` (in generators) among ``unknowns``, values in bounds."""
    involved = [q for q in unknowns if q in form.parameters_in(factor)]
    if not involved:
        raise Unresolved("it involves none of the parameters left free")
    if len(involved) == 1:
        return constant_roots(factor, involved[0], form, bounds[involved[0]])
    found = []
    for q in involved:
        roots = function_roots(factor, q, form, bounds)
        if roots is not None:
            found.append(roots + _degenerate_roots(factor, q, unknowns, form, bounds))
    if not found:
        raise Unresolved("no parameter enters it linearly")
    # a solution defined for every value of the others first: acos(g) of a varying g
    # exists only where |g| <= 1, and its slope is infinite at that edge; and one that
    # needs no degenerate pieces (see _degenerate_roots)
    return min(found, key=lambda roots: (_partial(roots), len({r.parameter for r in roots})))


def _degenerate_roots(
    factor: sp.Expr,
    q: sp.Symbol,
    unknowns: list[sp.Symbol],
    form: PolyForm,
    bounds: dict[sp.Symbol, tuple[sp.Expr, sp.Expr]],
) -> list[Root]:
    """Where ``factor`` vanishes for every q: its coefficients as a function linear in q
    (in (c_q, s_q, 1), or in (q, 1)) share a zero. q = g(others) misses that piece: in
    cos(q2 + q3) - sin(q2) = c2 c3 - s2 (s3 + 1), solved for q2, the line q3 = -pi/2
    (a PUMA elbow) where both coefficients vanish."""
    coefficients = _linear_coefficients(factor, q, form)
    others = [u for u in unknowns if u != q]
    involved = set().union(*(form.parameters_in(c) for c in coefficients)) & set(others)
    if len(involved) == 1:  # the roots of one coefficient, kept where all vanish
        (p,) = involved
        simplest = min((c for c in coefficients if c != 0), key=sp.count_ops)
        found = [constant_roots(simplest, p, form, bounds[p])]
    else:  # a shared factor: the gcd of their half-angle forms (rational coefficients)
        found = []
        for common in form.common_factors(coefficients):
            if form.parameters_in(common) & set(others):
                try:
                    found.append(solve_factor(common, others, form, bounds))
                except Unresolved:
                    continue
    return [r for roots in found for r in roots if _kills(coefficients, r, form, bounds)]


def _linear_coefficients(factor: sp.Expr, q: sp.Symbol, form: PolyForm) -> list[sp.Expr]:
    """The coefficients of ``factor`` as a function linear in q's generators."""
    angle = form.angle_of.get(q)
    if angle is not None and factor.free_symbols & {angle.c, angle.s}:
        poly = sp.Poly(factor, angle.c, angle.s)
        return [poly.coeff_monomial(m) for m in (angle.c, angle.s, 1)]
    poly = sp.Poly(factor, angle.theta if angle else q)
    return list(poly.all_coeffs())


def _kills(
    coefficients: list[sp.Expr],
    root: Root,
    form: PolyForm,
    bounds: dict[sp.Symbol, tuple[sp.Expr, sp.Expr]],
) -> bool:
    """Whether every coefficient vanishes on ``root`` (sampled over the other parameters):
    the half-angle gcd can add theta = pi, which need not be a common zero.

    The root's value is computed first and put in by number: substituted into the
    coefficients, a constant root made each a large exact number near zero, which SymPy
    evaluated with ever more digits (half a second a root on the RRPRR)."""
    exprs = [form.to_expr(c) for c in coefficients]
    p = root.parameter
    others = sorted(
        set().union(root.value.free_symbols, *(e.free_symbols for e in exprs)) - {p}, key=str
    )
    rng = np.random.default_rng(6)
    samples = np.empty((64, len(others)))  # no columns where the root leaves no parameter
    for i, x in enumerate(others):
        samples[:, i] = rng.uniform(float(bounds[x][0]), float(bounds[x][1]), 64)
    scale = sum(sp.Abs(t) for e in exprs for t in sp.Add.make_args(sp.expand(e)))
    with np.errstate(all="ignore"):
        at = vectorise([root.value], tuple(others))(samples)
        values = vectorise([*exprs, scale], (p, *others))(np.hstack([at, samples])).T
    size = np.maximum(values[-1], 1.0)
    return all(bool(np.all(np.abs(v) <= 1e-9 * size)) for v in values[:-1])


def _partial(roots: list[Root]) -> bool:
    return any(a.args[0].free_symbols for root in roots for a in root.value.atoms(sp.acos, sp.asin))


def constant_roots(
    factor: sp.Expr, q: sp.Symbol, form: PolyForm, bound: tuple[sp.Expr, sp.Expr]
) -> list[Root]:
    """Roots of a factor in one parameter's generators, inside ``bound``."""
    angle = form.angle_of.get(q)
    gens = factor.free_symbols
    if not factor.is_polynomial(*gens):
        return [Root(q, v) for v in _numeric_roots(factor, q, form, bound)]
    if angle is None or gens <= {angle.theta}:
        variable = angle.theta if angle else q
        scale = angle.factor if angle else sp.Integer(1)
        values = [r / scale for r in _real_roots(factor, variable)]
        return [Root(q, v) for v in _in_bounds(values, bound)]
    if angle.theta in gens or not gens <= {angle.c, angle.s}:
        return [Root(q, v) for v in _numeric_roots(factor, q, form, bound)]
    thetas = [sp.atan2(s, c) for c, s in _circle_points(factor, angle.c, angle.s)]
    return [Root(q, v) for v in _in_bounds(_periodic(thetas, angle.factor, bound), bound)]


def function_roots(
    factor: sp.Expr,
    q: sp.Symbol,
    form: PolyForm,
    bounds: dict[sp.Symbol, tuple[sp.Expr, sp.Expr]],
) -> list[Root] | None:
    """``q`` as closed-form functions of the other parameters, if ``factor`` is linear in it."""
    bound = bounds[q]
    angle = form.angle_of.get(q)
    if angle is None or not (factor.free_symbols & {angle.c, angle.s}):
        variable = angle.theta if angle else q
        if not factor.is_polynomial(variable):
            return None
        poly = sp.Poly(factor, variable)
        if poly.degree() != 1 or (angle and factor.free_symbols & {angle.c, angle.s}):
            return None
        f1, f0 = poly.all_coeffs()
        value = -f0 / f1 / (angle.factor if angle else 1)
        return [Root(q, form.to_expr(value))]
    if angle.theta in factor.free_symbols or not factor.is_polynomial(angle.c, angle.s):
        return None
    poly = sp.Poly(factor, angle.c, angle.s)
    if poly.total_degree() != 1:
        return None
    a, b, c = (poly.coeff_monomial(m) for m in (angle.c, angle.s, 1))
    if _mostly_negative(form.to_expr(a), bounds):
        a, b, c = -a, -b, -c  # the same zeros; atan2(b, a) then keeps off its branch cut
    # a cos(theta) + b sin(theta) + c = 0  <=>  theta = atan2(b, a) +- acos(-c / |(a, b)|)
    base = sp.atan2(b, a)
    spread = sp.acos(-c / sp.sqrt(a**2 + b**2))
    # base +- spread lies in (-2 pi, 2 pi]: shift it by every 2 pi k that can reach the bounds
    lo, hi = sorted(float(v) * float(angle.factor) for v in bound)
    shifts = range(int(np.floor(lo / (2 * np.pi))) - 1, int(np.ceil(hi / (2 * np.pi))) + 1)
    roots = []
    for sign in (1, -1):
        for k in shifts:
            theta = base + sign * spread + 2 * sp.pi * k
            roots.append(Root(q, form.to_expr(theta / angle.factor)))
    return roots


def _mostly_negative(
    expr: sp.Expr, bounds: dict[sp.Symbol, tuple[sp.Expr, sp.Expr]], count: int = 512
) -> bool:
    """Whether ``expr`` is negative at most points of the box of its parameters."""
    symbols = sorted(expr.free_symbols, key=str)
    if not symbols:
        return bool(expr.is_negative)
    rng = np.random.default_rng(5)
    samples = [rng.uniform(float(bounds[s][0]), float(bounds[s][1]), count) for s in symbols]
    with np.errstate(all="ignore"):
        values = vectorise([expr], tuple(symbols))(np.column_stack(samples))[:, 0]
    return bool(np.mean(values < 0) > 0.5)


def _real_roots(factor: sp.Expr, variable: sp.Symbol) -> list[sp.Expr]:
    poly = sp.Poly(factor, variable)
    if poly.degree() <= 0:
        return []
    found = sp.roots(poly, multiple=True)
    if len(found) < poly.degree():
        try:
            found = list(sp.real_roots(poly))
        except (NotImplementedError, sp.PolynomialError):
            found = [
                sp.Float(complex(r).real) for r in poly.nroots() if abs(complex(r).imag) < 1e-12
            ]
    return _unique([r for r in found if _is_real(r)])


def _circle_points(factor: sp.Expr, c: sp.Symbol, s: sp.Symbol) -> list[tuple[sp.Expr, sp.Expr]]:
    """Real (c, s) with factor(c, s) = 0 and c^2 + s^2 = 1."""
    gens = factor.free_symbols
    if c not in gens:
        pairs = [(sign * sp.sqrt(1 - v**2), v) for v in _real_roots(factor, s) for sign in (1, -1)]
    elif s not in gens:
        pairs = [(v, sign * sp.sqrt(1 - v**2)) for v in _real_roots(factor, c) for sign in (1, -1)]
    else:
        eliminated = sp.resultant(factor, c**2 + s**2 - 1, c)
        pairs = [
            (sign * sp.sqrt(1 - v**2), v) for v in _real_roots(eliminated, s) for sign in (1, -1)
        ]
        pairs = [(cv, sv) for cv, sv in pairs if _vanishes(factor.xreplace({c: cv, s: sv}))]
    return _unique([(cv, sv) for cv, sv in pairs if _is_real(cv) and _is_real(sv)])


def _periodic(thetas: list[sp.Expr], factor: sp.Expr, bound) -> list[sp.Expr]:
    """q = (theta + 2 pi k) / factor for every k that can land in ``bound``."""
    lo, hi = sorted(float(v) * float(factor) for v in bound)
    values = []
    for theta in thetas:
        t = float(theta)
        for k in range(
            int(np.floor((lo - t) / (2 * np.pi))), int(np.ceil((hi - t) / (2 * np.pi))) + 1
        ):
            values.append(sp.expand((theta + 2 * sp.pi * k) / factor))
    return values


def _numeric_roots(factor: sp.Expr, q: sp.Symbol, form: PolyForm, bound) -> list[sp.Expr]:
    """Roots of a transcendental factor in one parameter, by bracketing on a fine grid."""
    expr = factor.xreplace(form.values({q: q}))
    fn = vectorise([expr], (q,))
    lo, hi = (float(v) for v in bound)
    grid = np.linspace(lo, hi, 4001)
    values = fn(grid[:, None])[:, 0]
    roots = [grid[i] for i in np.flatnonzero(values == 0)]
    for i in np.flatnonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0):
        roots.append(
            brentq(lambda t: float(fn(np.array([t]))[0]), grid[i], grid[i + 1], xtol=1e-14)
        )
    return [sp.Float(r, 15) for r in sorted(set(roots))]


def _in_bounds(values: list[sp.Expr], bound) -> list[sp.Expr]:
    lo, hi = (float(v) for v in bound)
    tol = SNAP * max(hi - lo, 1.0)
    kept = []
    for v in values:
        x = float(v)
        if abs(x - lo) <= tol:
            kept.append(bound[0])
        elif abs(x - hi) <= tol:
            kept.append(bound[1])
        elif lo < x < hi:
            kept.append(v)
    return _unique(kept)


def _is_real(value: sp.Expr) -> bool:
    return abs(complex(sp.N(value)).imag) < 1e-12


def _vanishes(value: sp.Expr) -> bool:
    return abs(complex(sp.N(value))) < 1e-10


def _unique(items: list) -> list:
    seen, out = [], []
    for item in items:
        key = tuple(np.round(np.atleast_1d(np.array(item, dtype=complex)).real, 12))
        if key not in seen:
            seen.append(key)
            out.append(item)
    return out
