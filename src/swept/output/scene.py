"""What the views draw: each stratum's patch, coarsened to a shared triangle budget."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from swept.mesh.patch import Patch
from swept.output.decimate import decimate
from swept.output.shells import compact
from swept.singular.stratum import Stratum


@dataclass(frozen=True, eq=False)
class Piece:
    """One stratum as a view shows it; ``on_boundary`` is all | part | none, or None if unknown."""

    stratum: Stratum
    vertices: np.ndarray
    faces: np.ndarray
    on_boundary: str | None

    @property
    def internal(self) -> bool:
        """Whether the piece lies off the true boundary (the views dim it)."""
        return self.on_boundary == "none"


def finite_part(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The triangles with finite corners, and only the vertices they use (renumbered).

    A view cannot draw a corner at NaN or infinity, and one such vertex would spoil the
    bounds, the shading and the clustering grid of everything else.
    """
    vertices = np.asarray(vertices, dtype=float)
    faces = np.asarray(faces, dtype=np.int64)
    finite = np.isfinite(vertices).all(axis=1)
    if finite.all():
        return vertices, faces
    return compact(vertices, faces[finite[faces].all(axis=1)])


def face_budgets(counts: Sequence[int], max_triangles: int) -> list[int]:
    """Triangles each mesh may keep, ``max_triangles`` in all: small meshes keep all theirs,
    the big ones share what is left equally (so a big patch never coarsens a small one)."""
    budgets = list(counts)
    left = max_triangles
    for rank, index in enumerate(np.argsort(counts, kind="stable")):
        budgets[index] = max(1, min(int(counts[index]), left // (len(budgets) - rank)))
        left -= budgets[index]
    return budgets


def view_pieces(
    strata: Sequence[Stratum],
    patches: Sequence[Patch],
    max_triangles: int,
    on_boundary: Mapping[str, str] | None = None,
) -> list[Piece]:
    """The non-empty patches with their strata, in the order of ``strata``, within budget."""
    by_id = {s.id: s for s in strata}
    unknown = sorted({p.stratum_id for p in patches} - by_id.keys())
    if unknown:
        raise ValueError(f"patches for unknown strata: {', '.join(unknown)}")
    order = {s.id: i for i, s in enumerate(strata)}
    ordered = sorted(patches, key=lambda p: order[p.stratum_id])
    meshes = [(p.stratum_id, *finite_part(p.vertices, p.faces)) for p in ordered]
    meshes = [m for m in meshes if len(m[2])]
    labels = on_boundary or {}
    budgets = face_budgets([len(faces) for _, _, faces in meshes], max_triangles)
    return [
        Piece(by_id[sid], *decimate(vertices, faces, budget), labels.get(sid))
        for (sid, vertices, faces), budget in zip(meshes, budgets, strict=True)
    ]
