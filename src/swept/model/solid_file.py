"""A solid given as a closed triangle mesh in a file (STL, OBJ, PLY, OFF, GLB): read by
trimesh, and refused in one line unless it bounds a volume (every edge shared by exactly
two faces, consistently oriented, a positive volume)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from swept.errors import SpecError

FORMATS = (".stl", ".obj", ".ply", ".off", ".glb", ".gltf")
MAX_BYTES = 512 << 20


def read_solid_mesh(path: Path, key: str, scale: float = 1.0):
    """The closed, outward mesh in ``path`` (a trimesh.Trimesh) times ``scale``; ``key``
    names the spec entry in errors."""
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
    open_edges = int(len(trimesh.grouping.group_rows(mesh.edges_sorted, require_count=1)))
    if open_edges or not mesh.is_watertight:
        raise SpecError(f"{key}: {path}: not closed ({open_edges} edges bound only one face)")
    if not mesh.is_winding_consistent:
        raise SpecError(f"{key}: {path}: its faces are not consistently oriented")
    if mesh.volume < 0:
        mesh.invert()
    if not mesh.volume > 0:
        raise SpecError(f"{key}: {path}: encloses no volume")
    if scale != 1.0:
        mesh.apply_scale(scale)
    return mesh
