"""The solid as the views draw it: its faces by role, and a cut-away that opens its voids.

A watertight solid's mesh is a set of closed shells, each oriented outward from the
material: the outer boundary encloses positive volume, a void's boundary negative (its
normals point into the hole). So a face's role is the sign of its shell's volume. Drawn
whole, a solid hides its voids; with voids, the quarter facing the camera is cut away
(manifold3d, which caps the cut) and the caps are drawn as the section.

>>> import trimesh
>>> outer = trimesh.creation.icosphere(subdivisions=1, radius=2.0)
>>> hole = trimesh.creation.icosphere(subdivisions=1, radius=1.0)
>>> _ = hole.invert()
>>> drawn = solid_parts(trimesh.util.concatenate([outer, hole]), azimuth=-60.0)
>>> sorted(drawn)
['outer', 'section', 'void']
"""

from __future__ import annotations

import numpy as np
import trimesh

ROLES = ("outer", "void", "section")


def void_faces(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(m,) bool: whether each face lies on a shell of negative volume (a void's)."""
    mesh = trimesh.Trimesh(vertices, faces, process=False)
    labels = trimesh.graph.connected_component_labels(mesh.face_adjacency, len(faces))
    corners = vertices[faces] - vertices.mean(axis=0)  # about a central point: less rounding
    signed = np.einsum("ij,ij->i", corners[:, 0], np.cross(corners[:, 1], corners[:, 2])) / 6
    return (np.bincount(labels, weights=signed) < 0)[labels]


def solid_parts(mesh: trimesh.Trimesh, azimuth: float) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """role -> (vertices, faces) of the solid as drawn from ``azimuth`` (matplotlib's, in
    degrees): the outer boundary and the voids' boundaries, and where there are voids the
    section left by cutting away the quarter (about the centre of the bounding box, all
    heights) that faces the camera."""
    vertices = np.asarray(mesh.vertices, dtype=float)
    faces = np.asarray(mesh.faces, dtype=np.int64)
    void = void_faces(vertices, faces)
    if void.any():
        vertices, faces, role = _cut_away(vertices, faces, void, azimuth)
    else:
        role = np.zeros(len(faces), dtype=np.int64)
    return {
        name: compact(vertices, faces[role == k])
        for k, name in enumerate(ROLES)
        if (role == k).any()
    }


def _cut_away(vertices: np.ndarray, faces: np.ndarray, void: np.ndarray, azimuth: float):
    """The solid less the camera's quarter: (vertices, faces, role index per face)."""
    import manifold3d
    from scipy.spatial import cKDTree

    from swept.mesh.manifold import arrays_of, solid_of

    low, high = vertices.min(axis=0), vertices.max(axis=0)
    centre, size = (low + high) / 2, float((high - low).max()) + 1.0
    a = np.radians(azimuth)
    toward = np.sign([np.cos(a), np.sin(a)])  # the camera's side of x and y
    corner = np.array([*(centre[:2] + np.where(toward > 0, 0.0, -size)), low[2] - size / 2])
    box = manifold3d.Manifold.cube([size, size, high[2] - low[2] + size]).translate(corner)
    cut = solid_of(vertices, faces, "the solid") - box
    cut_vertices, cut_faces = arrays_of(cut)
    cut_vertices = cut_vertices[:, :3]
    if not len(cut_faces):
        return vertices, faces, np.where(void, 1, 0)
    corners = cut_vertices[cut_faces]
    scale = 1e-9 * size
    on_plane = [np.abs(corners[..., d] - centre[d]).max(axis=1) <= scale for d in range(2)]
    section = on_plane[0] | on_plane[1]
    _, nearest = cKDTree(vertices[faces].mean(axis=1)).query(corners.mean(axis=1))
    role = np.where(section, 2, np.where(void[nearest], 1, 0))
    return cut_vertices, cut_faces, role


def compact(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Only the vertices ``faces`` use, renumbered."""
    used, renumbered = np.unique(faces, return_inverse=True)
    return vertices[used], renumbered.reshape(faces.shape)
