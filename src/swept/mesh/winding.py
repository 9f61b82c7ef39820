"""Winding numbers of closed triangle meshes at many points, by signed ray crossings.

For a closed, oriented surface the winding number at y is the signed count of its
crossings with any ray from y: +1 where the ray leaves through a triangle facing along it,
-1 where it enters. It is the number of times the surface wraps y, so it is 1 inside a
solid, 0 outside, 2 where a self-intersecting surface covers y twice (the degree of the
map whose boundary image it is). Rays go up the z axis of a randomly turned frame (no ray
runs along an edge but by measure-zero chance); the triangles are binned by their shadow
in a grid of columns, so each point meets only the triangles above or below its column.
Everything is vectorised; memory is bounded by working in chunks of (point, triangle)
pairs. trimesh's ray test took 96 s for 10^4 points in a 26 000-triangle arm workspace,
this takes a fraction of a second.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

PAIRS = 4_000_000  # (point, triangle) candidates handled at once


def winding_numbers(
    vertices: np.ndarray, faces: np.ndarray, points: np.ndarray, seed: int = 7
) -> np.ndarray:
    """The winding number of the closed mesh (vertices (V, 3), faces (F, 3)) at each of the
    (M, 3) points, as integers (float array). Points on the surface get either side."""
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    total = np.zeros(len(points))
    if not len(faces) or not len(points):
        return total
    turn = Rotation.random(random_state=seed).as_matrix()
    v = np.asarray(vertices, dtype=float) @ turn.T
    p = points @ turn.T
    tri = v[np.asarray(faces)]  # (F, 3, 3)
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    area2 = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    keep = area2 != 0  # a triangle seen edge-on from above is crossed by no ray
    tri, area2 = tri[keep], area2[keep]
    if not len(tri):  # a flat surface, seen edge-on: it wraps no point
        return total
    lo = np.minimum(tri[:, :, :2].min(1).min(0), p[:, :2].min(0))
    hi = np.maximum(tri[:, :, :2].max(1).max(0), p[:, :2].max(0))
    cells = int(np.clip(np.sqrt(len(tri)), 1, 2048))
    step = np.maximum((hi - lo) / cells, 1e-300)

    def column(xy: np.ndarray) -> np.ndarray:
        return np.clip(((xy - lo) / step).astype(np.int64), 0, cells - 1)

    first, last = column(tri[:, :, :2].min(1)), column(tri[:, :, :2].max(1))
    spans = last - first + 1
    counts = spans[:, 0] * spans[:, 1]
    owner = np.repeat(np.arange(len(tri)), counts)
    offset = np.arange(len(owner)) - np.repeat(np.cumsum(counts) - counts, counts)
    ix = first[owner, 0] + offset % spans[owner, 0]
    iy = first[owner, 1] + offset // spans[owner, 0]
    key = ix * cells + iy
    order = np.argsort(key, kind="stable")
    key, owner = key[order], owner[order]
    starts = np.searchsorted(key, np.arange(cells * cells))
    ends = np.searchsorted(key, np.arange(cells * cells), side="right")

    pc = column(p[:, :2])
    pkey = pc[:, 0] * cells + pc[:, 1]
    n = ends[pkey] - starts[pkey]
    done = 0
    while done < len(p):
        # as many points as keep the chunk's candidate pairs under PAIRS
        stop = done + max(1, int(np.searchsorted(np.cumsum(n[done:]), PAIRS)))
        rows = np.arange(done, min(stop, len(p)))
        counts = n[rows]
        point = np.repeat(rows, counts)
        slot = np.arange(len(point)) - np.repeat(np.cumsum(counts) - counts, counts)
        t = owner[starts[pkey[point]] + slot]
        crossings = _crossings(tri[t], area2[t], p[point])
        total[rows] = np.bincount(point - done, weights=crossings, minlength=len(rows))
        done = rows[-1] + 1
    return np.round(total)


def _crossings(tri: np.ndarray, area2: np.ndarray, p: np.ndarray) -> np.ndarray:
    """+1 / -1 where the upward ray from p passes through the triangle (by the sign of its
    shadow's orientation, i.e. of its normal's z), 0 where it misses."""
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    x, y = p[:, 0], p[:, 1]
    w0 = (b[:, 0] - x) * (c[:, 1] - y) - (b[:, 1] - y) * (c[:, 0] - x)
    w1 = (c[:, 0] - x) * (a[:, 1] - y) - (c[:, 1] - y) * (a[:, 0] - x)
    w2 = area2 - w0 - w1
    sign = np.sign(area2)
    hit = (w0 * sign >= 0) & (w1 * sign >= 0) & (w2 * sign > 0)
    z = (w0 * a[:, 2] + w1 * b[:, 2] + w2 * c[:, 2]) / area2
    return np.where(hit & (z > p[:, 2]), sign, 0.0)
