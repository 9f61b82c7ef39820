"""Mesh files: one exporter per suffix, always written atomically."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Final

import numpy as np
import trimesh

from swept.errors import ArgumentError
from swept.mesh.patch import Patch
from swept.output.atomic import write_bytes_atomic

MESH_FORMATS: Final = ("stl", "ply", "obj", "glb")


def check_format(fmt: str) -> str:
    """The lower-case format name, or an :class:`ArgumentError` naming the supported ones."""
    name = fmt.lower().lstrip(".")
    if name not in MESH_FORMATS:
        raise ArgumentError(
            f"unknown mesh format {fmt!r}: supported formats are {', '.join(MESH_FORMATS)}"
        )
    return name


def export_mesh(mesh: trimesh.Trimesh, path: str | os.PathLike[str]) -> Path:
    """Write ``mesh`` in the format named by the suffix of ``path`` (stl, ply, obj, glb)."""
    path = Path(path)
    fmt = check_format(path.suffix)
    data = mesh.export(file_type=fmt)
    assert not isinstance(data, dict)  # a dict only for file_type "dict": not a file format
    return write_bytes_atomic(path, data.encode("utf-8") if isinstance(data, str) else data)


def concatenate_patches(patches: Sequence[Patch]) -> trimesh.Trimesh:
    """All patches as one mesh, vertices kept as they are (seams between strata not merged)."""
    if not patches:
        return trimesh.Trimesh(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64), process=False)
    offsets = np.cumsum([0] + [len(p.vertices) for p in patches[:-1]])
    vertices = np.concatenate([np.asarray(p.vertices, dtype=float).reshape(-1, 3) for p in patches])
    faces = np.concatenate(
        [
            np.asarray(p.faces, dtype=np.int64).reshape(-1, 3) + offset
            for p, offset in zip(patches, offsets, strict=True)
        ]
    )
    return trimesh.Trimesh(vertices, faces, process=False)
