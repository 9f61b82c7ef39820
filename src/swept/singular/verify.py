"""The numeric cross-check of a rank analysis: the SVD of the lambdified Jacobian.

Symbolic rank is not to be trusted (``Matrix.rank`` on symbolic matrices guesses), so
every claimed singular set is checked numbers-first: at random points of the stratum the
Jacobian in the free parameters of its face must have sigma_3 / sigma_1 ~ 0; moved off
the set (its solved parameters perturbed) it must not.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swept.singular.stratum import Stratum


@dataclass(frozen=True)
class RankCheck:
    on: float  # the largest sigma_3 / sigma_1 at points of the stratum
    off: float  # the median sigma_3 / sigma_1 at nearby points off it (nan if none)
    points: int


def rank_check(stratum: Stratum, count: int = 32, seed: int = 0) -> RankCheck:
    """sigma_3 / sigma_1 of x_q in ``stratum.face``, on the stratum and just off it."""
    sweep = stratum.sweep
    rng = np.random.default_rng(seed)
    lo, hi = np.array(stratum.domain).T
    _, q, valid = stratum.evaluate(rng.uniform(lo, hi, size=(count, len(stratum.free))))
    q = q[valid]
    columns = [sweep.symbols.index(s) for s in stratum.face]
    on = _ratio(sweep.evaluate_jacobian(q)[..., columns]) if len(q) else np.zeros(0)
    moved = [sweep.symbols.index(s) for s in stratum.solved]
    off = np.full(0, np.nan)
    if moved and len(q):
        shifted = q.copy()
        span = (sweep.upper - sweep.lower)[moved]
        shifted[:, moved] += rng.choice([-1, 1], size=(len(q), len(moved))) * 0.05 * span
        shifted = np.clip(shifted, sweep.lower, sweep.upper)
        off = _ratio(sweep.evaluate_jacobian(shifted)[..., columns])
    return RankCheck(
        on=float(on.max()) if on.size else 0.0,
        off=float(np.median(off)) if off.size else float("nan"),
        points=len(q),
    )


def _ratio(jacobians: np.ndarray) -> np.ndarray:
    s = np.linalg.svd(jacobians, compute_uv=False)
    return s[:, 2] / np.maximum(s[:, 0], 1e-300)
