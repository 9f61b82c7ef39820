"""A solid given as a closed triangle mesh in a file (STL, OBJ, PLY, OFF, GLB): read by
trimesh, and refused in one line unless it bounds a volume (every edge shared by exactly
two faces, consistently oriented, a positive volume). The line says how far it is from
that: how many edges bound one face (or more than two), how many faces are oriented
against their neighbours. With ``repair``, trimesh first merges vertices, drops degenerate
and repeated faces, fills holes and makes the winding consistent; manifold3d then reads the
result (and refuses it unless it is a closed manifold) before the same checks.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from swept.errors import BuildError, SpecError

FORMATS = (".stl", ".obj", ".ply", ".off", ".glb", ".gltf")
MAX_BYTES = 512 << 20


def read_solid_mesh(path: Path, key: str, scale: float = 1.0, repair: bool | None = None):
    """The closed, outward mesh in ``path`` (a trimesh.Trimesh) times ``scale``; ``key``
    names the spec entry in errors; ``repair`` lets trimesh and manifold3d mend it first
    (False: the entry could ask for that, and its errors say so; None: it cannot)."""
    import trimesh

    if path.suffix.lower() not in FORMATS:
        raise SpecError(f"{key}: {path}: not a mesh file (one of {', '.join(FORMATS)})")
    if not path.is_file():
        raise SpecError(f"{key}: {path}: no such file")
    if path.stat().st_size > MAX_BYTES:
        raise SpecError(f"{key}: {path}: larger than {MAX_BYTES >> 20} MiB")
    try:
        mesh = trimesh.load(path, force="mesh", process=True)
    except Exception as exc:  # trimesh raises whatever its format readers raise
        raise SpecError(f"{key}: {path}: cannot read ({type(exc).__name__}: {exc})") from None
    if not isinstance(mesh, trimesh.Trimesh) or not len(mesh.faces):
        raise SpecError(f"{key}: {path}: no triangles")
    if not np.isfinite(mesh.vertices).all():
        raise SpecError(f"{key}: {path}: vertices that are not finite numbers")
    if repair:
        mesh = _repaired(mesh, key, path)
    problem = closure_problem(np.asarray(mesh.faces)) or shape_problem(mesh)
    if problem:
        mendable = repair is False and not problem.startswith("self-intersecting")
        fix = "; repair = true lets trimesh try to mend it" if mendable else ""
        raise SpecError(f"{key}: {path}: {problem}{fix}")
    if mesh.volume < 0:
        mesh.invert()
    if not mesh.volume > 0:
        raise SpecError(f"{key}: {path}: encloses no volume")
    if scale != 1.0:
        mesh.apply_scale(scale)
    return mesh


def shape_problem(mesh, points: int = 4096) -> str:
    """Why a closed, consistently oriented mesh still bounds no solid (empty when it does):
    degenerate faces (no normal for a sweep to cut along), or a surface that passes through
    itself, found where it wraps sample points twice or -1 times (points of its box and
    points a little inside each face: a valid mesh wraps each once or not at all)."""
    from swept.mesh.winding import winding_numbers

    vertices, faces = np.asarray(mesh.vertices, dtype=float), np.asarray(mesh.faces)
    size = float(np.linalg.norm(np.ptp(vertices, axis=0)))
    corners = vertices[faces]
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    areas = np.linalg.norm(normals, axis=1)
    degenerate = int((areas <= 1e-12 * size**2).sum())
    if degenerate:
        return f"{degenerate} degenerate face{'s' if degenerate != 1 else ''} (of zero area)"
    rng = np.random.default_rng(5)
    step = max(1, len(faces) // points)
    sign = 1.0 if float(mesh.volume) >= 0 else -1.0  # inward is -normal for an outward mesh
    inward = corners[::step].mean(axis=1) - sign * 1e-4 * size * (
        normals[::step] / areas[::step, None]
    )
    box = rng.uniform(vertices.min(axis=0), vertices.max(axis=0), (points, 3))
    samples = np.concatenate([box, inward])
    winding = sign * winding_numbers(vertices, faces, samples)
    odd = ~np.isin(winding, (0.0, 1.0))
    if odd.any():
        times = "/".join(str(int(v)) for v in np.unique(winding[odd])[:3])
        return (
            f"self-intersecting: the surface wraps {int(odd.sum())} of {len(samples)} sample "
            f"points {times} times (a solid's wraps each once or not at all)"
        )
    return ""


def closure_problem(faces: np.ndarray) -> str:
    """Why the triangles ``faces`` do not bound a solid (empty when they do): edges that
    bound one face, edges shared by more than two, or faces oriented against their
    neighbours (the fewest that would have to be flipped)."""
    faces = np.asarray(faces, dtype=np.int64)
    directed = np.stack([faces, np.roll(faces, -1, axis=1)], -1).reshape(-1, 2)
    undirected = np.sort(directed, axis=1)
    _, edge, uses = np.unique(undirected, axis=0, return_inverse=True, return_counts=True)
    edge = edge.reshape(-1)
    open_edges, crowded = int((uses == 1).sum()), int((uses > 2).sum())
    if open_edges or crowded:
        words = []
        if open_edges:
            words.append(
                f"{open_edges} open edge{'s' if open_edges != 1 else ''} (bounding one face)"
            )
        if crowded:
            words.append(
                f"{crowded} edge{'s' if crowded != 1 else ''} shared by more than two faces"
            )
        return "not closed: " + " and ".join(words)
    flipped = _flipped_faces(len(faces), directed, edge)
    if flipped is None:
        return "not orientable (no choice of face orientations is consistent)"
    if flipped:
        return (
            f"{flipped} of {len(faces)} faces are oriented against their neighbours "
            "(inconsistent winding)"
        )
    return ""


def _flipped_faces(count: int, directed: np.ndarray, edge: np.ndarray) -> int | None:
    """The fewest faces to flip for a consistent orientation (each edge run once each way),
    or None where none exists. Two faces that run their common edge the same way are
    oriented against each other: on the graph of (face, flipped?) pairs that this links,
    a face and its flip in one component means no orientation is consistent; otherwise
    each connected part of the mesh splits in two by the component of its faces, and the
    smaller side is what must be flipped."""
    order = np.argsort(edge, kind="stable")
    first, second = order[0::2], order[1::2]  # the two uses of each edge (closed mesh)
    same = (directed[first] == directed[second]).all(axis=1)  # inconsistent across it
    a, b = first // 3, second // 3
    rows = np.concatenate([a, a + count])
    cols = np.concatenate([np.where(same, b + count, b), np.where(same, b, b + count)])
    doubled = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(2 * count, 2 * count))
    label = connected_components(doubled, directed=False)[1]
    if (label[:count] == label[count:]).any():
        return None
    plain = coo_matrix((np.ones(len(a)), (a, b)), shape=(count, count))
    part = connected_components(plain, directed=False)[1]
    _, root = np.unique(part, return_index=True)  # one face of each part
    side = label[:count] == label[:count][root[part]]
    alike = np.bincount(part, weights=side)
    return int(np.minimum(alike, np.bincount(part) - alike).sum())


def _repaired(mesh, key: str, path: Path):
    """The mesh mended by trimesh (merged vertices, no degenerate or repeated faces, holes
    filled, winding made consistent), then read by manifold3d."""
    import trimesh

    from swept.mesh.manifold import solid_of, trimesh_of

    mesh = mesh.copy()
    mesh.merge_vertices()
    mesh.update_faces(mesh.nondegenerate_faces())
    mesh.update_faces(mesh.unique_faces())
    mesh.remove_unreferenced_vertices()
    trimesh.repair.fill_holes(mesh)
    trimesh.repair.fix_winding(mesh)
    trimesh.repair.fix_inversion(mesh)
    if closure_problem(np.asarray(mesh.faces)):
        return mesh  # the caller names what is still wrong
    try:
        return trimesh_of(solid_of(mesh.vertices, mesh.faces, f"{path} repaired"))
    except BuildError as exc:
        raise SpecError(f"{key}: {exc}") from None
