"""Are the closed-form folds complete? Rank-deficient points found by numbers must lie on them.

The symbolic analysis can lose a piece of a rank condition (a factor hidden by reduction
modulo c^2 + s^2 = 1 did, for a PUMA's elbow: its volume came out negative). So on every
3-face of Q, random starts are pushed by Newton's method onto det x_q = 0 (in the face's
three free parameters, box-normalised); each point reached inside the face must satisfy
one of the face's folds ``p = value`` found in closed form. A face with points that none
explains has lost a piece: it gets the numeric zero set of its determinant, and a note.
"""

from __future__ import annotations

import numpy as np
import sympy as sp

from swept.lambdified import vectorise
from swept.model import Sweep

STARTS = 192
STEPS = 16
FD = 1e-6  # finite-difference step in box-normalised coordinates
ON = 1e-6  # a point explained by a fold: within this share of the solved parameter's range


def rank_drop_points(sweep: Sweep, fixed: dict, free: tuple, seed: int = 0) -> np.ndarray:
    """Points of the face (full q, (n, N)) where det x_q in ``free`` vanishes, by Newton's
    method from random starts: q <- q - det grad(det) / |grad(det)|^2 in unit coordinates.
    Points that end on the face's rim are left out: the rim is a lower face, whose image is
    a face stratum (where a parametrisation degenerates, a sphere's pole, det vanishes)."""
    symbols = sweep.symbols
    columns = [symbols.index(s) for s in free]
    base = (sweep.lower + sweep.upper) / 2
    for s, value in fixed.items():
        base[symbols.index(s)] = float(value)
    lower, span = sweep.lower[columns], sweep.upper[columns] - sweep.lower[columns]
    unit = np.random.default_rng(seed).uniform(0, 1, (STARTS, 3))

    def det(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        q = np.tile(base, (len(u), 1))
        q[:, columns] = lower + span * u
        jac = sweep.evaluate_jacobian(q)[..., columns]
        scale = np.prod(np.linalg.norm(jac, axis=-2), axis=-1)
        return np.linalg.det(jac), scale

    with np.errstate(all="ignore"):
        for _ in range(STEPS):  # the point and its six neighbours in one evaluation
            near = [unit] + [unit + sign * FD * e for e in np.eye(3) for sign in (1, -1)]
            values = det(np.concatenate(near))[0].reshape(7, len(unit))
            value = values[0]
            grad = ((values[1::2] - values[2::2]) / (2 * FD)).T
            norm = np.einsum("ij,ij->i", grad, grad)
            step = np.where(norm[:, None] > 0, value[:, None] * grad / norm[:, None], 0.0)
            unit = np.clip(unit - step, 0, 1)
        value, scale = det(unit)
    ok = np.isfinite(value) & (np.abs(value) <= 1e-9 * np.maximum(scale, 1e-300)) & (scale > 0)
    ok &= ((unit > 1e-9) & (unit < 1 - 1e-9)).all(1)  # the face's rim: lower faces' strata
    q = np.tile(base, (int(ok.sum()), 1))
    q[:, columns] = lower + span * unit[ok]
    return q


def unexplained(sweep: Sweep, q: np.ndarray, folds) -> np.ndarray:
    """Which rank-deficient points ``q`` satisfy none of ``folds`` (p = value)."""
    symbols = sweep.symbols
    explained = np.zeros(len(q), dtype=bool)
    for fold in folds:
        p = symbols.index(fold.parameter)
        values = _evaluate(fold.value, symbols, q)
        span = sweep.upper[p] - sweep.lower[p]
        with np.errstate(invalid="ignore"):
            explained |= np.abs(q[:, p] - values) <= ON * max(span, 1.0)
    return ~explained


def _evaluate(value: sp.Expr, symbols, q: np.ndarray) -> np.ndarray:
    if not value.free_symbols:
        return np.full(len(q), float(value))
    with np.errstate(all="ignore"):
        return vectorise([value], tuple(symbols))(q)[:, 0]
