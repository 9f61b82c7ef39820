"""Which points lie within a distance of a triangle mesh's surface, for many points.

Triangles are hashed into a uniform grid of cells about the size of a triangle's bounding
box grown by ``distance`` (each into every cell that box overlaps), so a point meets only
the few triangles of its own cell; their exact closest points (trimesh.triangles) decide. The
work follows the mesh and the points, not their distance apart: trimesh's closest_point
sizes each point's search by its nearest vertex and exceeded its memory limit on points
deep inside a robot's workspace.

A KD-tree of points on the surface decides most points first: a point within
``distance`` of one is near, and one farther than ``distance + L`` from every one is not
(L: every point of the surface lies within it of one). They are the vertices, and on each
triangle longer than an eighth of ``distance`` a barycentric grid that fine (so L is at
most that eighth, where their count allows). Only the band left goes to the grid, whose
cells at a coarse distance hold thousands of triangles each: the classification of an
arm's coarse solid at a tenth of its diagonal ran past 600 s there, and the RRPRR's at a
tolerance of 0.03 took 113 s with the vertices alone (a band of 4372 of its 9971 points:
L was its longest sliver's 0.47, against a distance of 0.15), 28 s with 918 654 points.
"""

from __future__ import annotations

import numpy as np
import trimesh
from scipy.spatial import cKDTree

PAIRS = 2_000_000  # (point, triangle) candidates handled at once
SITES = 1_000_000  # most points on the surface for the KD-tree's first pass
SPACING = 1 / 8  # of the distance: the grid of points on a long triangle
CELLS = 1 << 22  # (triangle, cell) pairs allowed, or 8 per triangle: the side grows to fit


def within(mesh: trimesh.Trimesh, points: np.ndarray, distance: float) -> np.ndarray:
    """(M,) bool: the distance from each of the (M, 3) points to the mesh is <= distance."""
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    near = np.zeros(len(points), dtype=bool)
    if not len(mesh.faces) or not len(points) or not distance > 0:
        return near
    faces = np.asarray(mesh.faces, dtype=np.int64)
    vertices = np.asarray(mesh.vertices, dtype=float)
    triangles = vertices[faces]
    sites, spread = surface_sites(vertices[np.unique(faces)], triangles, SPACING * distance)
    reach = distance + spread
    gap, _ = cKDTree(sites).query(points, distance_upper_bound=reach)
    near[:] = gap <= distance
    band = np.flatnonzero(~near & (gap <= reach))
    if len(band):
        near[band] = _grid_within(triangles, points[band], distance)
    return near


def surface_sites(
    vertices: np.ndarray, triangles: np.ndarray, spacing: float, most: int = SITES
) -> tuple[np.ndarray, float]:
    """Points of the surface of the (T, 3, 3) ``triangles`` (their ``vertices`` first)
    and how near one every point of it lies: on each triangle whose longest edge L
    passes ``spacing``, the barycentric grid of n = ceil(L / spacing) steps (its cells are
    the triangle scaled by 1 / n, so every point lies within L / n of a node). Where that
    would pass ``most`` points, the vertices alone, within the longest edge.

    Examples
    --------
    >>> import numpy as np
    >>> triangle = np.array([[[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]])
    >>> sites, spread = surface_sites(triangle[0], triangle, 0.5)
    >>> len(sites), round(spread, 3)  # the vertices, then the 10 nodes of 3 steps
    (13, 0.471)
    """
    longest = np.linalg.norm(triangles - np.roll(triangles, 1, axis=1), axis=2).max(1)
    with np.errstate(divide="ignore", over="ignore"):
        steps = np.maximum(np.ceil(longest / spacing), 1.0)  # floats: no int64 overflow
    if len(vertices) + float(((steps + 1) * (steps + 2) / 2)[steps > 1].sum()) > most:
        return vertices, float(longest.max())
    steps = steps.astype(np.int64)
    out = [vertices]
    for n in np.unique(steps[steps > 1]):  # a few distinct step counts, not the triangles
        i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
        node = i + j <= n
        a, b = i[node][None, :, None] / n, j[node][None, :, None] / n
        t = triangles[steps == n][:, None]
        out.append(
            (
                t[..., 0, :] + a * (t[..., 1, :] - t[..., 0, :]) + b * (t[..., 2, :] - t[..., 0, :])
            ).reshape(-1, 3)
        )
    return np.concatenate(out), float((longest / steps).max())


def _grid_within(triangles: np.ndarray, points: np.ndarray, distance: float) -> np.ndarray:
    """(M,) bool, as :func:`within`, for the (T, 3, 3) triangles by the grid of cells."""
    near = np.zeros(len(points), dtype=bool)
    lo, hi = triangles.min(1) - distance, triangles.max(1) + distance
    origin = lo.min(0)
    side = float(np.median((hi - lo).max(1)))  # about 8 cells a triangle, a few per cell
    while True:  # ends: once the side passes every triangle, each spans 8 cells at most
        first = np.floor((lo - origin) / side).astype(np.int64)
        last = np.floor((hi - origin) / side).astype(np.int64)
        spans = last - first + 1
        if spans.prod(1).sum() <= max(CELLS, 8 * len(triangles)):
            break
        side *= 2
    counts = spans.prod(1)
    owner = np.repeat(np.arange(len(triangles)), counts)
    offset = np.arange(len(owner)) - np.repeat(np.cumsum(counts) - counts, counts)
    cell = first[owner] + np.stack(
        [
            offset % spans[owner, 0],
            (offset // spans[owner, 0]) % spans[owner, 1],
            offset // (spans[owner, 0] * spans[owner, 1]),
        ],
        1,
    )
    keys, owner = _keys(cell), owner
    order = np.argsort(keys, kind="stable")
    keys, owner = keys[order], owner[order]
    pkeys = _keys(np.floor((points - origin) / side).astype(np.int64))
    starts = np.searchsorted(keys, pkeys)
    n = np.searchsorted(keys, pkeys, side="right") - starts
    done = 0
    while done < len(points):
        stop = done + max(1, int(np.searchsorted(np.cumsum(n[done:]), PAIRS)))
        rows = np.arange(done, min(stop, len(points)))
        point = np.repeat(rows, n[rows])
        slot = np.arange(len(point)) - np.repeat(np.cumsum(n[rows]) - n[rows], n[rows])
        t = owner[starts[point] + slot]
        if len(t):
            gap = np.linalg.norm(
                trimesh.triangles.closest_point(triangles[t], points[point]) - points[point], axis=1
            )
            np.logical_or.at(near, point, gap <= distance)
        done = rows[-1] + 1
    return near


def _keys(cells: np.ndarray) -> np.ndarray:
    """One integer per grid cell (coordinates may be negative for points off the mesh)."""
    c = cells + (1 << 20)
    return (c[:, 0] << 42) | (c[:, 1] << 21) | c[:, 2]
