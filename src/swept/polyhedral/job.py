"""A mesh sweep: a closed triangle mesh and the constant-twist segments that move it.

What a spec with ``[entity] type = "mesh"`` loads into (:mod:`swept.spec`);
:func:`swept.polyhedral.solve.sweep_mesh` builds and certifies its solid.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import trimesh

from swept.polyhedral.screw import ScrewSegment

KINDS = ("rotation", "translation", "screw", "keyframes")


@dataclass(frozen=True, eq=False)
class MeshSweep:
    """``mesh`` (closed, outward, in its file's frame times ``scale``) moved along
    ``segments``: one for a motion of the spec (``parameter`` its name and range), one per
    pair of consecutive rows of a ``keyframes`` file."""

    name: str
    mesh: trimesh.Trimesh = field(repr=False)
    file: str
    segments: tuple[ScrewSegment, ...] = field(repr=False)
    motion: str  # one of KINDS
    description: str = ""
    source: str = "<python>"
    scale: float = 1.0
    repaired: bool = False
    parameter: tuple[str, float, float] | None = None
    keyframes: str | None = None
    notes: tuple[str, ...] = ()

    @cached_property
    def bounds(self) -> np.ndarray:
        """(2, 3) the swept solid's bounding box (estimated: :func:`swept_bounds`)."""
        from swept.polyhedral.assembly import swept_bounds

        return swept_bounds(self.mesh, self.segments)

    @property
    def diagonal(self) -> float:
        lower, upper = self.bounds
        return float(np.linalg.norm(upper - lower))

    def membership(self):
        """The independent membership test of the swept solid."""
        from swept.polyhedral.membership import MeshMembership

        return MeshMembership(self.mesh, self.segments)

    def contains(self, points, tolerance: float | None = None) -> np.ndarray:
        """Which (n, 3) points lie in the swept solid, to ``tolerance`` (absolute; default
        1e-6 of the swept solid's diagonal)."""
        tolerance = 1e-6 * self.diagonal if tolerance is None else tolerance
        return self.membership().contains(np.asarray(points, dtype=float), tolerance)

    def describe_entity(self) -> dict:
        """report.json's ``entity``."""
        return {
            "type": "mesh",
            "file": self.file,
            "faces": len(self.mesh.faces),
            "vertices": len(self.mesh.vertices),
            "volume": float(self.mesh.volume),
            "bbox": np.asarray(self.mesh.bounds, dtype=float).tolist(),
            "scale": self.scale,
            "repaired": self.repaired,
        }
