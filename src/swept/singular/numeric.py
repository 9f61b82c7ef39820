"""Numeric strata: the zero set of the Jacobian determinant over a 3-D face, by marching cubes.

The fallback when no closed form comes out in time (docs/method.md §3, numeric zero sets):
det x_q(d) = 0 over the face's three free parameters is a surface in parameter space;
marching cubes on a grid of the face triangulates it, and x maps it into space.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import sympy as sp
from skimage.measure import marching_cubes

from swept.model import Sweep

RESOLUTION = 48


def determinant_zero_set(
    sweep: Sweep,
    fixed: dict[sp.Symbol, sp.Expr],
    free: tuple[sp.Symbol, ...],
    function: Callable[[np.ndarray], np.ndarray] | None = None,
    resolution: int = RESOLUTION,
    curved: dict[int, Callable[[np.ndarray], np.ndarray]] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """(parameters (n, N), triangles (m, 3)) of {f = 0} on the face ``fixed``.

    ``f`` maps an (..., N) array of parameters to values; by default det x_q in ``free``.
    ``curved`` gives the other parameters that are functions of the free ones (index ->
    a :func:`~swept.lambdified.vectorise` of one value in the free ones), on a branch solved
    in closed form.
    """
    curved = curved or {}
    symbols = sweep.symbols
    columns = [symbols.index(q) for q in free]
    axes = [np.linspace(*sweep.parameters[i].bounds, resolution) for i in columns]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), -1)
    q = np.empty(grid.shape[:-1] + (len(symbols),))
    for symbol, value in fixed.items():
        q[..., symbols.index(symbol)] = float(value)
    q[..., columns] = grid
    _fill(q, curved, columns)
    if function is None:
        det = np.linalg.det(sweep.evaluate_jacobian(q)[..., columns])
    else:
        det = np.asarray(function(q), dtype=float)
    if not (np.nanmin(det) < 0 < np.nanmax(det)):
        return np.empty((0, len(symbols))), np.empty((0, 3), dtype=int)
    spacing = tuple(float(a[1] - a[0]) for a in axes)
    finite = np.isfinite(det)
    verts, tris, _, _ = marching_cubes(
        np.where(finite, det, 0.0), level=0.0, spacing=spacing, mask=finite
    )
    params = np.empty((len(verts), len(symbols)))
    for symbol, value in fixed.items():
        params[:, symbols.index(symbol)] = float(value)
    params[:, columns] = verts + np.array([a[0] for a in axes])
    _fill(params, curved, columns)
    slack = 1e-9 * (sweep.upper - sweep.lower)
    keep = np.isfinite(params).all(1)
    with np.errstate(invalid="ignore"):
        keep &= ((params >= sweep.lower - slack) & (params <= sweep.upper + slack)).all(1)
    tris = tris[keep[tris].all(1)]
    return params, tris.astype(int)


def _fill(
    q: np.ndarray, curved: dict[int, Callable[[np.ndarray], np.ndarray]], columns: list[int]
) -> None:
    """Set the curved parameters of ``q`` (in place) from its free columns."""
    with np.errstate(all="ignore"):
        for index, fn in curved.items():
            q[..., index] = fn(q[..., columns])[..., 0]
