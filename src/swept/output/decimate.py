"""Coarser copies of big meshes for the views only; exported meshes are never decimated."""

from __future__ import annotations

import numpy as np
import trimesh

# Each retry grows the clustering cell by this factor until the budget is met.
_GROWTH = 1.3
_MAX_TRIES = 30


def cluster_vertices(
    vertices: np.ndarray, faces: np.ndarray, cell: float
) -> tuple[np.ndarray, np.ndarray]:
    """Merge the vertices in each cube of side ``cell`` to their mean; drop collapsed faces."""
    cells = np.floor((vertices - vertices.min(axis=0)) / cell).astype(np.int64)
    dims = cells.max(axis=0) + 1
    # One integer per cell makes np.unique several times faster than unique rows.
    keys = np.ravel_multi_index(cells.T, dims) if np.prod(dims, dtype=float) < 2**62 else cells
    _, inverse, counts = np.unique(
        keys, axis=0 if keys.ndim == 2 else None, return_inverse=True, return_counts=True
    )
    inverse = inverse.reshape(-1)
    merged = (
        np.stack([np.bincount(inverse, weights=vertices[:, d]) for d in range(3)], axis=1)
        / counts[:, None]
    )
    new = inverse[faces]
    keep = (new[:, 0] != new[:, 1]) & (new[:, 1] != new[:, 2]) & (new[:, 0] != new[:, 2])
    new = new[keep]
    _, first = np.unique(np.sort(new, axis=1), axis=0, return_index=True)
    return merged, new[np.sort(first)]


def decimate(
    vertices: np.ndarray, faces: np.ndarray, max_faces: int
) -> tuple[np.ndarray, np.ndarray]:
    """At most ``max_faces`` triangles of the same surface, by vertex clustering.

    ``vertices`` must be finite (see :func:`swept.output.scene.finite_part`).

    The first cell size is the one at which a surface of this area holds about ``max_faces``
    triangles; it grows until the budget is met. Holes are not opened the way dropping
    triangles would, which matters for a picture.
    """
    vertices = np.asarray(vertices, dtype=float)
    faces = np.asarray(faces, dtype=np.int64)
    if len(faces) <= max_faces:
        return vertices, faces
    a, b, c = (vertices[faces[:, i]] for i in range(3))
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum()
    extent = float(np.ptp(vertices, axis=0).max())
    if extent == 0.0:
        return vertices, faces[:max_faces]
    cell = np.sqrt(2.0 * area / max_faces) if area > 0 else extent / np.sqrt(max_faces)
    for _ in range(_MAX_TRIES):
        out_vertices, out_faces = cluster_vertices(vertices, faces, cell)
        if len(out_faces) <= max_faces:
            return out_vertices, out_faces
        cell *= _GROWTH
    return out_vertices, out_faces[:max_faces]


def drawable(mesh: trimesh.Trimesh, budget: int, pieces: int | None = None) -> trimesh.Trimesh:
    """``mesh`` within ``budget`` triangles for a view; with ``pieces``, long triangles split
    to 1 / pieces of the extent first (a painter's sort of a picture orders triangles by
    their centres, which long ones misplace)."""
    vertices: np.ndarray = mesh.vertices
    faces: np.ndarray = mesh.faces
    if pieces is not None:
        longest = float(np.ptp(vertices, axis=0).max()) / pieces
        vertices, faces = trimesh.remesh.subdivide_to_size(vertices, faces, longest)
    vertices, faces = decimate(vertices, faces, budget)
    return trimesh.Trimesh(vertices, faces, process=False)
