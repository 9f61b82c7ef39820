"""A convex swept region as the convex hull of its strata, where no union can be built.

The boundary of x(Q) lies in the union of its strata (docs/method.md §3), and every stratum lies
in x(Q). So where x(Q) is convex, hull(strata) = x(Q): the hull is inside the convex x(Q),
which holds every stratum, and it holds x(Q) = hull(boundary of x(Q)). The strata's
tessellations are inscribed within the chordal tolerance, so the hull of their vertices
is x(Q) within it, from inside; built at a quarter of the tolerance and at the tolerance
(twice the spacing), its volume extrapolates as a union's does (a ball of radius 0.1 over
a triangle of legs 1.45 and 1.8: -0.42 % at the tolerance alone, -2e-5 extrapolated from
a quarter of it, where extrapolating from the tolerance and four times it left -0.33 %).

This is for sweeps the union of 3-face regions cannot take: with five parameters and a
coupled domain, a point's preimage can miss every 3-face (a ball carried over a triangle
of translations, K + T: a Minkowski sum of convex sets). Convexity is tested, not
assumed: the midpoints of random pairs of points x(q), x(q') must all be found in x(Q)
by the membership test (whose True is certified). A convex set holds every such
midpoint; a set that misses one is not convex, and is left without a solid.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import trimesh

from swept.mesh.patch import Patch
from swept.mesh.solid import Pair, Solid, extrapolated
from swept.mesh.tessellate import tessellate
from swept.model.sweep import Sweep
from swept.singular.stratum import Stratum

MIDPOINTS = 512  # pairs of random points whose midpoints must lie in x(Q)
FINER = 4.0  # the fine hull's tolerance is the strata's over this (half the spacing)


def convex_image(sweep: Sweep, pairs: int = MIDPOINTS) -> bool:
    """Whether every midpoint of ``pairs`` random pairs of points of x(Q) lies in x(Q)."""
    from swept.mesh.contains import contains

    points = sweep.evaluate(sweep.sample(2 * pairs, seed=13))
    points = points[np.isfinite(points).all(axis=1)]
    middle = (points[0 : len(points) // 2 * 2 : 2] + points[1 : len(points) // 2 * 2 : 2]) / 2
    return len(middle) > pairs // 2 and bool(contains(sweep, middle).all())


def hull_solid(
    sweep: Sweep,
    strata: Sequence[Stratum],
    patches: Sequence[Patch],
    tolerance: float,
    refinement: float = 1.5,
) -> Solid | None:
    """x(Q) as the hull of its strata where x(Q) is convex (:func:`convex_image`), else
    None; ``patches`` are the strata meshed at the absolute ``tolerance``."""
    if not convex_image(sweep):
        return None
    finer = [tessellate(s, tolerance / FINER) for s in strata]
    fine, rough = _hull(finer), _hull(patches)
    if fine is None or rough is None:
        return None
    note = (
        "x(Q) is convex (the midpoints of 512 random pairs of its points all lie in it): "
        "the solid is the convex hull of its strata"
    )
    return extrapolated(Pair(fine, rough, (note,)), tolerance / refinement)


def _hull(patches: Sequence[Patch]) -> trimesh.Trimesh | None:
    """The convex hull of the patches' finite vertices (None where they span no volume)."""
    points = np.concatenate([np.asarray(p.vertices, dtype=float) for p in patches] or [np.empty(0)])
    points = points.reshape(-1, 3)
    points = points[np.isfinite(points).all(axis=1)]
    if len(points) < 4:
        return None
    try:
        hull = trimesh.convex.convex_hull(points)
    except Exception:  # qhull refuses flat or degenerate input with its own error types
        return None
    return hull if hull.volume > 0 else None
