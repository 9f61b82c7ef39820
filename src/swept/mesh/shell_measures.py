"""The volume and area of each shell of a triangle mesh, labelled by the caller."""

from __future__ import annotations

import numpy as np


def shell_measures(corners: np.ndarray, shell: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The signed volume and the area of each shell of the (F, 3, 3) triangles
    ``corners``, whose shells are labelled 0 ... k - 1 by ``shell`` (F,).

    Each shell's volume is summed about a corner of its own, not the origin: about the
    origin, a speck of a shell 1.6 away kept 1e-16 of rounding per triangle against an
    area of 1e-14, and passed for a component and a void (a 5-joint arm's shell reported
    2 voids for 1).

    Examples
    --------
    >>> import trimesh
    >>> box = trimesh.creation.box().apply_translation([5.0, 0, 0])
    >>> volumes, areas = shell_measures(box.vertices[box.faces], np.zeros(12, dtype=int))
    >>> volumes.round(12), areas.round(12)
    (array([1.]), array([6.]))
    """
    first = np.full(shell.max() + 1, len(shell))
    np.minimum.at(first, shell, np.arange(len(shell)))
    a, b, c = (corners[:, i] - corners[first[shell], 0] for i in range(3))
    signed = np.einsum("ij,ij->i", a, np.cross(b, c)) / 6.0
    area = np.linalg.norm(np.cross(b - a, c - a), axis=1) / 2
    return np.bincount(shell, weights=signed), np.bincount(shell, weights=area)
