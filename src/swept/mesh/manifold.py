"""The round trip to manifold3d, in one place: a closed mesh in, its status checked (a
mesh manifold3d cannot read becomes an empty solid, which a union would take silently);
vertex and face arrays, or a trimesh, out.
"""

from __future__ import annotations

import manifold3d
import numpy as np
import trimesh
from scipy.sparse import coo_array
from scipy.sparse.csgraph import connected_components

from swept.errors import BuildError
from swept.mesh.shell_measures import shell_measures


def solid_of(vertices: np.ndarray, faces: np.ndarray, what: str) -> manifold3d.Manifold:
    """The manifold3d solid of (n, 3 + k) vertices (x, y, z then k properties carried
    through booleans) and (m, 3) outward faces; ``what`` names it in the error."""
    solid = manifold3d.Manifold(
        manifold3d.Mesh64(
            vert_properties=np.array(vertices, dtype=np.float64, order="C"),  # writable copies
            tri_verts=np.array(faces, dtype=np.uint64, order="C"),
        )
    )
    if solid.status() != manifold3d.Error.NoError:
        raise BuildError(f"{what} is not a closed manifold mesh ({solid.status().name})")
    return solid


def unite(solids: list[manifold3d.Manifold]) -> manifold3d.Manifold:
    """Their union, as one batch (manifold3d orders the pairs)."""
    return manifold3d.Manifold.batch_boolean(solids, manifold3d.OpType.Add)


def unite_in_turn(solids: list[manifold3d.Manifold]) -> manifold3d.Manifold:
    """Their union, one solid at a time in the order given, each step evaluated.

    The batch unites the smallest pairs first, which is right for pieces that meet along
    curves; pieces on the same surfaces (a stage's sweeps of a wrist's strata all lie on
    the same shells) were paired with each other and cut into slivers, the RRPRR's last
    union took 279 s (coarse grid). Begun from the two moved solids of the stage, which
    hold most of each sweep, it took 49 s (22 s with the wrist's flipped strata swept
    once, swept.singular.twins). A manifold3d sum is lazy: without evaluating each step,
    the tree of sums is flattened into a batch again.
    """
    union = solids[0]
    for solid in solids[1:]:
        union = union + solid
        union.num_tri()
    return union


def unite_in_turn_leaving_out(
    solids: list[manifold3d.Manifold], budget: float, share: float, thin: float | None
) -> tuple[manifold3d.Manifold, list[int], float]:
    """As :func:`unite_in_turn`, but a solid after the first that adds at most ``share``
    of its own volume to the union so far, in parts each thinner than ``thin`` on
    average (twice its volume over its area; not judged where ``thin`` is None: one
    more union of the same size), is left out (the union taken without it) while the
    volumes such solids add stay within ``budget`` in all.

    Returns the union, the indices of the solids in it, and the volume the others added.
    Pieces on the same surfaces as the union (a wrist's mirror strata swept alike) add
    slivers only, yet each such union cost seconds and multiplied the triangles: the
    RRPRR's last fine union went from 1.3 to 6.5 million triangles for 0.006 of volume
    (its slivers 0.0016 thick, against a ``thin`` of 0.0034). A small share can still be
    a lump: a ball's front quarter along a rail of 100 adds its cap, 1.3 % of its volume,
    in one part 0.38 thick; left out, the membership test found points of x(Q) outside
    the mesh.
    """
    union, kept, left = solids[0], [0], 0.0
    volume = union.volume()
    for i, solid in enumerate(solids[1:], start=1):
        trial = union + solid
        added = trial.volume() - volume
        if (
            added <= share * solid.volume()
            and left + max(added, 0.0) <= budget
            and (thin is None or _slivers(solid - union, thin))
        ):
            left += max(added, 0.0)
            continue
        union, volume = trial, volume + added
        kept.append(i)
    return union, kept, left


def _slivers(solid: manifold3d.Manifold, thin: float) -> bool:
    """Whether every part of ``solid`` is thinner than ``thin`` on average (2 V / A).

    The parts are the triangles' connected components, their volumes and areas summed
    per component in NumPy (:func:`swept.mesh.shell_measures.shell_measures`):
    ``Manifold.decompose`` made a solid of each of the thousands of slivers that a
    shell-covering region adds to a large union, 10 to 80 s for one of the RRPRR's
    (measured on its last union; its per-sweep unions, 1.3 s less in all).
    """
    vertices, faces = arrays_of(solid)
    if not len(faces):
        return True
    _, label = connected_components(
        coo_array(
            (np.ones(2 * len(faces)), (faces[:, [0, 1]].ravel(), faces[:, [1, 2]].ravel())),
            shape=(len(vertices), len(vertices)),
        ),
        directed=False,
    )
    volume, area = shell_measures(vertices[faces, :3], label[faces[:, 0]])
    return bool((2 * volume <= thin * area).all())


def arrays_of(solid: manifold3d.Manifold) -> tuple[np.ndarray, np.ndarray]:
    """(n, 3 + k) vertices with their properties, (m, 3) int64 faces. Where properties
    differ across an edge manifold3d splits the vertex; the faces use the first copy (its
    merge vectors), so the surface stays closed (the other copies go unused)."""
    out = solid.to_mesh64()
    vertices = np.array(out.vert_properties, dtype=np.float64)
    merged = np.arange(len(vertices))
    merged[np.asarray(out.merge_from_vert, dtype=np.int64)] = np.asarray(
        out.merge_to_vert, dtype=np.int64
    )
    return vertices, merged[np.asarray(out.tri_verts, dtype=np.int64)]


def trimesh_of(solid: manifold3d.Manifold) -> trimesh.Trimesh:
    """The solid as a trimesh (its x, y, z only)."""
    vertices, faces = arrays_of(solid)
    return trimesh.Trimesh(vertices[:, :3], faces, process=False)
