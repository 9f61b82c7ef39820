"""A machining job: a cutter, the program that moves it, the stock it cuts.

What a spec with ``[entity] type = "cutter"`` and ``[[motions]] type = "gcode"`` loads
into; :func:`swept.machining.removal.machine` computes what it removes.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from swept.machining.cutter import Cutter
from swept.machining.gcode import Program

if TYPE_CHECKING:
    import trimesh


@dataclass(frozen=True)
class Stock:
    """The raw material: a box (``lower``, ``upper`` corners, millimetres) or a closed mesh."""

    lower: tuple[float, float, float] | None = None
    upper: tuple[float, float, float] | None = None
    solid: trimesh.Trimesh | None = field(default=None, compare=False, repr=False)
    source: str = "box"

    @cached_property
    def mesh(self) -> trimesh.Trimesh:
        import trimesh

        if self.solid is not None:
            return self.solid
        return trimesh.creation.box(bounds=np.array([self.lower, self.upper], dtype=float))

    @property
    def bounds(self) -> np.ndarray:
        """(2, 3) lower and upper corners."""
        return np.asarray(self.mesh.bounds, dtype=float)

    def contains(self, points: np.ndarray) -> np.ndarray:
        """(n, 3) points -> (n,) bool: inside the stock (closed box, or the mesh's winding)."""
        if self.solid is None:
            lo, hi = np.asarray(self.lower), np.asarray(self.upper)
            return np.all((points >= lo) & (points <= hi), axis=1)
        from swept.mesh.winding import winding_numbers

        return winding_numbers(self.mesh.vertices, self.mesh.faces, points) > 0.5


@dataclass(frozen=True)
class Machining:
    """A cutter moved along a program through an optional stock."""

    name: str
    cutter: Cutter
    program: Program
    stock: Stock | None = None
    description: str = ""
    source: str = "<python>"
