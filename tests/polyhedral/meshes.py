"""Meshes and specs for the mesh-sweep tests, written into each test's folder."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh

CUBE = trimesh.creation.box(bounds=[[0, 0, 0], [1, 1, 1]])


def l_block() -> trimesh.Trimesh:
    """The L of [0, 2] x [0, 1] and [0, 1] x [0, 2] in the plane, 1 high (volume 3)."""
    import manifold3d

    solid = manifold3d.Manifold.cube((2.0, 1.0, 1.0)) + manifold3d.Manifold.cube((1.0, 2.0, 1.0))
    mesh = solid.to_mesh()
    return trimesh.Trimesh(np.asarray(mesh.vert_properties)[:, :3], mesh.tri_verts)


def write_spec(folder: Path, motions: str, mesh: trimesh.Trimesh = CUBE, extra: str = "") -> Path:
    """part.stl and spec.toml in ``folder``: the mesh moved by ``motions`` (TOML text of
    [parameters] and [[motions]])."""
    mesh.export(folder / "part.stl")
    path = folder / "spec.toml"
    path.write_text(
        f'name = "part"\n{motions}\n[entity]\ntype = "mesh"\nfile = "part.stl"\n{extra}',
        encoding="utf-8",
    )
    return path
