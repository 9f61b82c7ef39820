"""The reach shell of a sweep: ``inner <= |x(q) - c| <= outer`` for every q in Q, proven.

A point y with ``|y - c| > outer + tol`` or ``|y - c| < inner - tol`` is farther than ``tol``
from every x(q): outside x(Q), certainly, with no solve. For a robot this is its reach
from the shoulder, and the membership test (:mod:`swept.mesh.contains`) rejects most of a
bounding box's outside with it.

1. **The centre** (peeling). The motions act last to first, x -> R x + t, and
   ``|R x + t - c| = |x - R^T (c - t)|``. Wherever ``R^T (c - t)`` is constant on Q the
   motion drops out of the distance: a base turn about the z axis, for c on that axis; then
   a shoulder turn whose axis meets it, for c at the crossing. c starts as three unknowns;
   each motion, from the last, adds the linear equations that make it drop out: written
   as a polynomial in the parameters and their sines and cosines, reduced by
   sin^2 + cos^2 = 1, every non-constant coefficient vanishes (exact, in SymPy; sufficient,
   as sines of related arguments count as independent). Peeling stops at the first motion
   whose equations have no solution, or whose rotation is not orthogonal. Unknowns still
   free at the end are 0. The distance is then that of the
   entity's point carried by the motions left, which depends on fewer parameters (the
   elbow and wrist of an arm).
2. **The bounds** (branch and bound). Interval arithmetic on the components of
   ``x_left(q') - c_left`` over sub-boxes of the remaining parameters' box encloses the
   distance on each; sub-boxes that could still move the lowest or highest value by more
   than ``PRECISION`` of the diagonal are bisected (along their widest side, relative to Q),
   until none is left or ``BOXES`` are reached. ``outer`` is the largest upper end of an
   enclosure that was not ruled out (or the best point value plus the precision), ``inner``
   the smallest lower end: bounds of the whole range, however loose the last round left
   them. Each interval operation is widened outward by a few units in the last place, and
   the shell by ``PAD`` of its size, which also covers the terms below 1e-17 that
   :attr:`swept.model.sweep.Sweep.point` drops.

A map the interval arithmetic does not cover (a function other than sin, cos, a positive
integer power or a square root) has no shell (None), nor has one that leaves more than
``MOST_LEFT`` parameters after peeling (15 DH rows: 13 left; 16 s gave radii 0 and 30.7
about reaches sampled from 0.03 to 4.8): the membership test then solves every point, as
before.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import reduce

import numpy as np
import sympy as sp

from swept.model.motions import carried
from swept.model.sweep import Sweep

PRECISION = 1e-3  # of the diagonal: how close the shell comes to the true extreme distances
BOXES = 1 << 12  # most sub-boxes per round of the branch and bound
ROUNDS = 64
PAD = 1e-12  # relative widening of the shell's radii
MOST_LEFT = 4  # parameters left after peeling: past this, no shell (loose, and seconds)
ULP = 4 * np.finfo(float).eps  # relative outward widening of every interval operation

Interval = tuple[np.ndarray, np.ndarray]


class Unsupported(Exception):
    """The expression has a node the interval arithmetic here does not enclose."""


@dataclass(frozen=True)
class Shell:
    """``inner <= |x(q) - centre| <= outer`` on all of Q."""

    centre: np.ndarray
    inner: float
    outer: float
    peeled: int  # how many of the last motions drop out of the distance
    converged: bool  # within PRECISION of the extremes (else looser: the budget ran out)

    def outside(self, points: np.ndarray, tolerance: float) -> np.ndarray:
        """Where a point is farther than ``tolerance`` from every x(q): certainly outside."""
        r = np.linalg.norm(points - self.centre, axis=1)
        return (r > self.outer + tolerance) | (r < self.inner - tolerance)


def reach_shell(sweep: Sweep) -> Shell | None:
    """The proven reach shell of ``sweep`` about its peeling centre; None where the map has
    a function the interval arithmetic does not cover, or more than ``MOST_LEFT``
    parameters are left after peeling."""
    world, local, peeled = peel(sweep)
    kept = sweep.motions[: len(sweep.motions) - peeled]
    point = sp.Matrix(sweep.entity_point)
    left = set(point.free_symbols).union(
        *(m.free_symbols for motion in kept for m in motion.rigid())
    )
    if len(left) > MOST_LEFT:
        return None
    offset = carried(point, kept) - local
    if sweep.domain is not None:
        offset = offset.xreplace(sweep.domain.substitution)
    symbols = [s for s in sweep.symbols if s in offset.free_symbols]
    index = [sweep.symbols.index(s) for s in symbols]
    try:
        enclose = _compiled(list(offset), symbols)
        inner, outer, converged = _distance_range(
            enclose, sweep.lower[index], sweep.upper[index], PRECISION * sweep.diagonal
        )
    except Unsupported:
        return None
    centre = np.array([float(c) for c in world])
    return Shell(centre, inner * (1 - PAD), outer * (1 + PAD), peeled, converged)


def peel(sweep: Sweep) -> tuple[sp.Matrix, sp.Matrix, int]:
    """(c in the world, c in the frame of the motions left, how many were peeled):
    ``|x(q) - c| = |x_left - c_left|``, x_left the entity's point carried by the motions
    left."""
    unknowns = tuple(sp.Dummy(f"c{i}", real=True) for i in range(3))
    world = sp.Matrix(unknowns)
    local = sp.Matrix(unknowns)
    parameters = set(sweep.entity.position.free_symbols) | set(sweep.symbols)
    for motion in sweep.motions:
        parameters |= set().union(*(m.free_symbols for m in motion.rigid()))
    peeled = 0
    for motion in reversed(sweep.motions):
        rotation, translation = motion.rigid()
        if not _orthogonal(rotation, parameters):
            break  # |R x + t - c| = |x - R^T (c - t)| needs R^T R = I
        moved = (rotation.T * (local - translation)).applyfunc(sp.expand)
        solution = _constant_on_q(moved, parameters, unknowns)
        if solution is None:
            break
        normal = [_normal(c, parameters) for c in moved.xreplace(solution)]
        constant = [p.as_expr() for p in normal if p is not None and p.is_ground]
        if len(constant) < 3:
            break  # cannot happen once the equations hold; checked, not assumed
        world, local = world.xreplace(solution), sp.Matrix(constant)
        peeled += 1
    rest = {u: 0 for u in unknowns}
    return world.xreplace(rest), local.xreplace(rest), peeled


def _normal(expr: sp.Expr, parameters: set[sp.Symbol]) -> sp.Poly | None:
    """``expr`` as a polynomial in the parameters and the sines and cosines of them, with
    ``sin(a)^2`` replaced by ``1 - cos(a)^2`` (a unique normal form: the identities of
    distinct arguments have coprime leading terms); None where a parameter sits elsewhere
    (a square root, a function other than sin and cos)."""
    trig = {f.args[0] for f in expr.atoms(sp.sin, sp.cos) if f.free_symbols & parameters}
    ordered = sorted(trig, key=sp.default_sort_key)
    generators = [sp.sin(a) for a in ordered] + [sp.cos(a) for a in ordered]
    generators += sorted(expr.free_symbols & parameters, key=sp.default_sort_key)
    if not generators:
        return sp.Poly(expr, sp.Dummy())
    identities = [sp.sin(a) ** 2 + sp.cos(a) ** 2 - 1 for a in ordered]
    try:
        remainder = sp.reduced(expr, identities, *generators)[1] if identities else expr
        poly = sp.Poly(remainder, *generators)
    except sp.PolynomialError:
        return None
    if any(c.free_symbols & parameters for c in poly.coeffs()):
        return None
    return poly


def _orthogonal(rotation: sp.Matrix, parameters: set[sp.Symbol]) -> bool:
    """R^T R = I identically (a matrix motion's rotation is the user's)."""
    product = (rotation.T * rotation - sp.eye(3)).applyfunc(sp.expand)
    normal = [_normal(c, parameters) for c in product]
    return all(p is not None and p.is_zero for p in normal)


def _constant_on_q(
    moved: sp.Matrix, parameters: set[sp.Symbol], unknowns: tuple[sp.Symbol, ...]
) -> dict[sp.Symbol, sp.Expr] | None:
    """Values of (some of) the unknowns that make every parameter-dependent coefficient of
    ``moved``'s normal form vanish, or None where no values do."""
    equations = []
    for component in moved:
        poly = _normal(component, parameters)
        if poly is None:
            return None
        equations += [c for m, c in poly.terms() if any(m)]
    if not equations:
        return {}
    solutions = sp.linsolve(equations, *unknowns)
    if not solutions:
        return None
    (solution,) = solutions
    return {u: v for u, v in zip(unknowns, solution) if v != u}


def _distance_range(
    enclose: Callable[[np.ndarray, np.ndarray], list[Interval]],
    lower: np.ndarray,
    upper: np.ndarray,
    precision: float,
) -> tuple[float, float, bool]:
    """Proven bounds (inner, outer) of ``|offset(q')|`` over the box [lower, upper], and
    whether they are within ``precision`` of the extremes."""
    lo, hi = lower[None].astype(float), upper[None].astype(float)
    width = np.where(upper > lower, upper - lower, 1.0)
    low_point, high_point = np.inf, -np.inf
    for _ in range(ROUNDS):
        d_lo, d_hi = _norm(enclose(lo, hi))
        centre = (lo + hi) / 2
        p_lo, p_hi = _norm(enclose(centre, centre))
        low_point, high_point = min(low_point, p_lo.min()), max(high_point, p_hi.max())
        need = (d_hi > high_point + precision) | (d_lo < low_point - precision)
        if not need.any() or 2 * need.sum() > BOXES:
            break
        lo, hi = _bisect(lo[need], hi[need], width)
    inner = min(low_point - precision, float(d_lo[need].min(initial=np.inf)))
    outer = max(high_point + precision, float(d_hi[need].max(initial=-np.inf)))
    return max(inner, 0.0), outer, not need.any()


def _bisect(lo: np.ndarray, hi: np.ndarray, width: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each box cut in two across its widest side (relative to ``width``)."""
    axis = np.argmax((hi - lo) / width, axis=1)
    rows = np.arange(len(lo))
    middle = (lo[rows, axis] + hi[rows, axis]) / 2
    lo_right, hi_left = lo.copy(), hi.copy()
    lo_right[rows, axis] = middle
    hi_left[rows, axis] = middle
    return np.concatenate([lo, lo_right]), np.concatenate([hi_left, hi])


def _norm(components: list[Interval]) -> Interval:
    """The interval of the length of a vector with interval components."""
    squares = [_power(c, 2) for c in components]
    total = _widen(sum(s[0] for s in squares), sum(s[1] for s in squares))
    return np.sqrt(np.maximum(total[0], 0.0)), np.sqrt(total[1])


def _compiled(
    exprs: list[sp.Expr], symbols: list[sp.Symbol]
) -> Callable[[np.ndarray, np.ndarray], list[Interval]]:
    """An interval evaluator of ``exprs``: (lo, hi) arrays of boxes (B, len(symbols)) ->
    one (lo, hi) pair of (B,) arrays per expression. Raises Unsupported at build time."""
    for expr in exprs:  # fail now, not at the first call
        _check(expr, set(symbols))

    def enclose(lo: np.ndarray, hi: np.ndarray) -> list[Interval]:
        values = {s: (lo[:, i], hi[:, i]) for i, s in enumerate(symbols)}
        shape = lo.shape[:1]
        return [_broadcast(_interval(e, values), shape) for e in exprs]

    return enclose


def _check(expr: sp.Expr, symbols: set[sp.Symbol]) -> None:
    if expr.is_number:
        if not expr.is_real:
            raise Unsupported(str(expr))
        return
    if isinstance(expr, sp.Symbol):
        if expr not in symbols:
            raise Unsupported(str(expr))
        return
    if isinstance(expr, sp.Pow):
        if not (expr.exp.is_Integer and expr.exp > 0) and expr.exp != sp.Rational(1, 2):
            raise Unsupported(str(expr))
        _check(expr.base, symbols)
        return
    if not isinstance(expr, (sp.Add, sp.Mul, sp.sin, sp.cos)):
        raise Unsupported(str(expr))
    for arg in expr.args:
        _check(arg, symbols)


def _interval(expr: sp.Expr, values: dict[sp.Symbol, Interval]) -> Interval:
    if expr.is_number:
        v = np.float64(float(expr))
        return _widen(v, v)
    if isinstance(expr, sp.Symbol):
        return values[expr]
    args = [_interval(a, values) for a in expr.args]
    if isinstance(expr, sp.Add):
        size = sum(np.maximum(np.abs(a[0]), np.abs(a[1])) for a in args)
        return _widen(sum(a[0] for a in args), sum(a[1] for a in args), size)
    if isinstance(expr, sp.Mul):
        result = args[0]
        for other in args[1:]:
            products = [a * b for a in result for b in other]
            result = _widen(reduce(np.minimum, products), reduce(np.maximum, products))
        return result
    if isinstance(expr, sp.Pow):
        if expr.exp == sp.Rational(1, 2):
            return _widen(*(np.sqrt(np.maximum(a, 0.0)) for a in args[0]))
        return _power(args[0], int(expr.exp))
    if isinstance(expr, sp.sin):
        return _sine(*args[0])
    return _sine(args[0][0] + np.pi / 2, args[0][1] + np.pi / 2)  # cos x = sin(x + pi/2)


def _power(value: Interval, n: int) -> Interval:
    lo, hi = value
    a, b = lo**n, hi**n
    if n % 2:
        return _widen(a, b)
    low = np.where((lo <= 0) & (hi >= 0), 0.0, np.minimum(a, b))
    return _widen(low, np.maximum(a, b))


def _sine(lo: np.ndarray, hi: np.ndarray) -> Interval:
    """sin over [lo, hi]: the ends, or -1 / 1 where the interval holds a trough / crest
    (judged with a margin, so a crest at an end is counted: wider, never narrower)."""
    slack = 1e-9
    s_lo, s_hi = np.sin(lo), np.sin(hi)
    crest = np.ceil((lo - slack - np.pi / 2) / (2 * np.pi)) * 2 * np.pi + np.pi / 2
    trough = np.ceil((lo - slack + np.pi / 2) / (2 * np.pi)) * 2 * np.pi - np.pi / 2
    high = np.where(crest <= hi + slack, 1.0, np.maximum(s_lo, s_hi))
    low = np.where(trough <= hi + slack, -1.0, np.minimum(s_lo, s_hi))
    return _widen(low, high)


def _widen(lo, hi, size=None) -> Interval:
    """[lo, hi] grown outward by a few units in the last place of ``size`` (default: of
    the ends themselves), plus the smallest normal number."""
    size = np.maximum(np.abs(lo), np.abs(hi)) if size is None else size
    pad = ULP * size + np.finfo(float).tiny
    return lo - pad, hi + pad


def _broadcast(value: Interval, shape: tuple[int, ...]) -> Interval:
    return np.broadcast_to(value[0], shape), np.broadcast_to(value[1], shape)
