"""Which strata are on the true boundary: all of them, part, or none (internal).

A point of a stratum is on the boundary when the solid's surface passes through it: its
distance to the solid's triangles is within the chordal tolerance (the solid's triangles
are chords of the same exact surfaces). Only the inner vertices of a stratum's grid are
counted (a random subset of at most ``SAMPLES``): every stratum meets others along its
rim, on the boundary or not, and an internal stratum would otherwise look partly on it.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from swept.mesh.patch import Patch
from swept.mesh.proximity import within
from swept.mesh.solid import Solid
from swept.singular.stratum import Stratum

ALL, NONE = 0.98, 0.02  # shares of a stratum's inner vertices on the boundary
SAMPLES = 400


def boundary_shares(
    solid: Solid, strata, patches: Sequence[Patch], tolerance: float
) -> dict[str, float]:
    """stratum id -> the share of its inner vertices that lie on the solid's boundary."""
    mesh = solid.mesh
    if not len(mesh.faces):
        return {p.stratum_id: 0.0 for p in patches}
    rng = np.random.default_rng(0)
    chosen, owners = [], []
    for i, (stratum, patch) in enumerate(zip(strata, patches)):
        points = patch.vertices[_inner(stratum, patch)]
        if not len(points):
            points = patch.vertices
        if len(points) > SAMPLES:
            points = points[rng.choice(len(points), SAMPLES, replace=False)]
        chosen.append(points)
        owners.append(np.full(len(points), i))
    points, owner = np.concatenate(chosen), np.concatenate(owners)
    near = within(mesh, points, tolerance)
    hits = np.bincount(owner, weights=near, minlength=len(strata))
    counts = np.bincount(owner, minlength=len(strata))
    return {s.id: float(hits[i] / counts[i]) if counts[i] else 0.0 for i, s in enumerate(strata)}


def on_boundary(shares: dict[str, float]) -> dict[str, str]:
    """stratum id -> "all" | "part" | "none" from its share on the boundary."""
    return {k: "all" if v >= ALL else "none" if v <= NONE else "part" for k, v in shares.items()}


def _inner(stratum: Stratum, patch: Patch) -> np.ndarray:
    """Vertices off the rim of the stratum's parameter domain."""
    if stratum.samples is not None:
        return np.ones(len(patch.vertices), dtype=bool)
    symbols = stratum.sweep.symbols
    keep = np.ones(len(patch.vertices), dtype=bool)
    for symbol, (lo, hi) in zip(stratum.free, stratum.domain):
        values = patch.parameters[:, symbols.index(symbol)]
        span = 1e-9 * max(hi - lo, 1.0)
        keep &= (values > lo + span) & (values < hi - span)
    return keep
