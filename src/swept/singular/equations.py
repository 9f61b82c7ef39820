"""A stratum of a constrained sweep as a system of equations in the user's parameters.

docs/method.md §3 (the paper's eqs. 7, 9): with the inequalities l_i <= f_i(q) <= h_i made
equations by slacks, a slack's column vanishes where its f_i sits at a limit, and the implicit sweep
Jacobian loses rank on the manifold {f_i = limit, i active} exactly where

    rank [ x_q ; grad f_active ] < 3 + (number active)

(its (3+k)-minors vanish). The strata are found on the box of the domain's map phi; this
module writes each back as that system: the active constraint equations, and for interior
and mixed strata the factors of the minors that vanish on it (checked on its points).
"""

from __future__ import annotations

import itertools

import numpy as np
import sympy as sp

from swept.lambdified import vectorise
from swept.model.domain import Limit
from swept.singular.budget import OutOfTime, time_limit
from swept.singular.polyform import PolyForm
from swept.singular.stratum import Stratum

ZERO = 1e-7


def stratum_equations(stratum: Stratum, budget: float = 3.0) -> tuple[str, ...]:
    """``"f = value"`` lines whose common solutions (with the bounds) give the stratum."""
    domain = stratum.sweep.domain
    if domain is None:
        return ()
    original = stratum.sweep.unconstrained
    q = _original_points(stratum)
    active = _active_limits(stratum)
    lines = [str(limit) for limit in active]
    if stratum.kind == "face" or len(q) == 0:
        return tuple(lines)
    independent = _independent(active, original.symbols, q)
    try:
        with time_limit(budget):
            lines += _rank_factors(original.point, independent, original.symbols, q)
    except OutOfTime:
        lines.append("rank [x_q; grad f] < 3 + k (minors too large to write out in time)")
    return tuple(lines)


def _active_limits(stratum: Stratum) -> list[Limit]:
    """The domain's equations, and those that hold where the stratum's fixed box
    parameters sit at limits."""
    domain = stratum.sweep.domain
    assert domain is not None  # stratum_equations returns () before, without a domain
    bounds = {p.symbol: (p.lower, p.upper) for p in stratum.sweep.parameters}
    active = [Limit(c.f, c.lower) for c in domain.constraints if c.is_equation]
    for symbol, value in stratum.fixed.items():
        lower, upper = bounds[symbol]
        at = domain.limits[symbol]
        for limit_value, sources in ((lower, at[0]), (upper, at[1])):
            if sp.simplify(value - limit_value) == 0:
                active += sorted(set(sources) - set(active), key=str)
    return active


def _original_points(stratum: Stratum, n: int = 9) -> np.ndarray:
    """The stratum's valid grid points, as values of the user's parameters."""
    if stratum.samples is not None:
        q = stratum.samples[0]
    else:
        _, q, valid = stratum.evaluate(stratum.grid(n, n))
        q = q[valid]
    domain = stratum.sweep.domain
    assert domain is not None  # stratum_equations returns () before, without a domain
    return domain.original_values(q) if len(q) else q


def _gradient(limit: Limit, symbols: tuple[sp.Symbol, ...]) -> list[sp.Expr]:
    return [sp.diff(limit.f, s) for s in symbols]


def _independent(limits: list[Limit], symbols: tuple[sp.Symbol, ...], q: np.ndarray) -> list[Limit]:
    """A subset of the active equations with independent gradients on the stratum: the k of
    the rank condition (a limit tangent to another adds no row).

    Only points where every gradient is finite count (LAPACK's SVD of a NaN matrix may
    fail or, in some builds, crash); a limit with no such point adds no row, which leaves
    the rank condition weaker, so it finds a superset of the candidate surfaces."""
    if not len(q):
        return limits
    chosen: list[Limit] = []
    rows = np.zeros((len(q), 0, len(symbols)))
    for limit in limits:
        g = vectorise(_gradient(limit, symbols), symbols)(q)
        trial = np.concatenate([rows, g[:, None, :]], 1)
        finite = trial[np.isfinite(trial).all(axis=(1, 2))]
        if len(finite) and np.median(np.linalg.matrix_rank(finite, tol=1e-8)) == trial.shape[1]:
            chosen.append(limit)
            rows = trial
    return chosen


def _rank_factors(
    point: sp.Matrix, active: list[Limit], symbols: tuple[sp.Symbol, ...], q: np.ndarray
) -> list[str]:
    """``factor = 0`` for the factors of the (3+k)-minors of [x_q; grad f_active] that
    vanish on the stratum's points (a minor vanishes where one of its factors does).

    The minors are taken in the (c_i, s_i) generators and reduced modulo c^2 + s^2 = 1, as
    the box analysis does, so trigonometric identities cancel before factoring.
    """
    exprs = list(point) + [a.f for a in active]
    form = PolyForm.of(exprs, symbols)
    matrix = sp.Matrix(form.jacobian(exprs))
    lines: list[str] = []
    for columns in itertools.combinations(range(len(symbols)), matrix.rows):
        minor = form.reduce(matrix[:, list(columns)].det(method="berkowitz"))
        if minor == 0:
            continue
        for factor in form.factors(minor):
            f = form.to_expr(factor)
            line = f"{f} = 0"
            if line not in lines and _vanishes(f, symbols, q):
                lines.append(line)
    return lines


def _vanishes(factor: sp.Expr, symbols: tuple[sp.Symbol, ...], q: np.ndarray) -> bool:
    terms = sp.Add.make_args(sp.expand(factor))
    with np.errstate(all="ignore"):
        value, scale = vectorise([factor, sum(sp.Abs(t) for t in terms)], symbols)(q).T
    return bool(np.all(np.abs(value) <= ZERO * np.maximum(scale, 1.0)))
