"""Tessellation of strata: a grid over the parameter domain, refined to a chordal tolerance.

A closed-form stratum x(u, v) is sampled on an n_u x n_v grid (one vectorised call); the
chordal error of each direction is measured at the midpoints of the grid edges, and that
direction is doubled until the error is under the tolerance. Cells whose corners leave the
valid domain (a solved parameter outside its bounds) are dropped; such partial domains
start from a finer grid.
"""

from __future__ import annotations

import numpy as np

from swept.mesh.patch import Patch
from swept.mesh.sagitta import sagittas
from swept.singular.stratum import Stratum

START = 9
PARTIAL_START = 65  # where a solved parameter leaves its bounds over part of the domain
MAX_POINTS = 400_000


def tessellate(stratum: Stratum, tolerance: float, resolution: int | None = None) -> Patch:
    """Triangles of ``stratum`` within ``tolerance`` (absolute), or on a fixed N x N grid."""
    if stratum.samples is not None:
        return _from_samples(stratum)
    nu = nv = resolution or START
    if resolution is None and not stratum.evaluate(stratum.grid(nu, nv))[2].all():
        nu = nv = PARTIAL_START
    while resolution is None and nu * nv < MAX_POINTS:
        error_u, error_v = chordal_errors(stratum, nu, nv)
        if max(error_u, error_v) <= tolerance:
            break
        if error_u >= error_v:
            nu = 2 * nu - 1
        else:
            nv = 2 * nv - 1
    return grid_patch(stratum, nu, nv)


def chordal_errors(stratum: Stratum, nu: int, nv: int) -> tuple[float, float]:
    """Largest distance between the surface and the grid's chords, along u and along v."""
    fine = stratum.grid(2 * nu - 1, 2 * nv - 1)
    points, _, valid = stratum.evaluate(fine)
    points = np.where(valid[..., None], points, np.nan)
    return _max(sagittas(points[:, ::2], 0)), _max(sagittas(points[::2], 1))


def grid_patch(stratum: Stratum, nu: int, nv: int) -> Patch:
    """Two triangles per grid cell whose four corners are valid."""
    points, q, valid = stratum.evaluate(stratum.grid(nu, nv))
    index = np.arange(nu * nv).reshape(nu, nv)
    a, b = index[:-1, :-1].ravel(), index[1:, :-1].ravel()
    c, d = index[1:, 1:].ravel(), index[:-1, 1:].ravel()
    flat_valid = valid.ravel()
    keep = flat_valid[a] & flat_valid[b] & flat_valid[c] & flat_valid[d]
    faces = np.concatenate([np.stack([a, b, c], 1)[keep], np.stack([a, c, d], 1)[keep]])
    return _compact(stratum.id, points.reshape(-1, 3), faces, q.reshape(-1, q.shape[-1]))


def _from_samples(stratum: Stratum) -> Patch:
    assert stratum.samples is not None  # tessellate calls this for sampled strata only
    params, faces = stratum.samples
    points = stratum.sweep.evaluate(params) if len(params) else np.empty((0, 3))
    return _compact(stratum.id, points, faces, params)


def _compact(stratum_id: str, vertices, faces, params) -> Patch:
    """Drop triangles with a vertex that is not a finite point (a sampled zero set's
    node where the map is undefined), then unreferenced vertices, so that every vertex
    belongs to a triangle."""
    faces = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    faces = faces[np.isfinite(vertices).all(1)[faces].all(1)] if len(faces) else faces
    used = np.unique(faces)
    remap = np.full(len(vertices), -1)
    remap[used] = np.arange(len(used))
    return Patch(stratum_id, vertices[used], remap[faces].reshape(-1, 3), params[used])


def _max(values: np.ndarray) -> float:
    finite = values[np.isfinite(values)]
    return float(finite.max()) if finite.size else 0.0
