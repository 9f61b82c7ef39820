"""A triangulated stratum: vertices in space with the parameters they came from."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import trimesh


@dataclass(frozen=True, eq=False)
class Patch:
    """Triangles of one stratum; ``parameters[i]`` is the full q that maps to ``vertices[i]``."""

    stratum_id: str
    vertices: np.ndarray  # (n, 3)
    faces: np.ndarray  # (m, 3) int
    parameters: np.ndarray  # (n, N)

    @cached_property
    def mesh(self) -> trimesh.Trimesh:
        return trimesh.Trimesh(self.vertices, self.faces, process=False)

    @cached_property
    def area(self) -> float:
        if len(self.faces) == 0:
            return 0.0
        a, b, c = (self.vertices[self.faces[:, i]] for i in range(3))
        return float(0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum())
