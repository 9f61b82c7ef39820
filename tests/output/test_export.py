"""Mesh files: every format writes, and re-loads with the same vertices and faces."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh

from swept.output.export import MESH_FORMATS, concatenate_patches, export_mesh


@pytest.fixture(scope="module")
def mesh(patches) -> trimesh.Trimesh:
    return concatenate_patches(patches)


def test_concatenate_keeps_every_triangle(patches, mesh: trimesh.Trimesh) -> None:
    assert len(mesh.vertices) == sum(len(p.vertices) for p in patches)
    assert len(mesh.faces) == sum(len(p.faces) for p in patches)
    expected = np.concatenate([p.vertices[p.faces] for p in patches])
    np.testing.assert_array_equal(mesh.vertices[mesh.faces], expected)
    assert mesh.area == pytest.approx(sum(p.area for p in patches))


def test_concatenate_nothing_is_an_empty_mesh() -> None:
    empty = concatenate_patches([])
    assert empty.vertices.shape == (0, 3) and empty.faces.shape == (0, 3)


@pytest.mark.parametrize("fmt", MESH_FORMATS)
def test_format_round_trip(tmp_path: Path, mesh: trimesh.Trimesh, fmt: str) -> None:
    path = export_mesh(mesh, tmp_path / f"boundary.{fmt}")
    assert path == tmp_path / f"boundary.{fmt}"
    assert [p.name for p in tmp_path.iterdir()] == [path.name]  # no temp file left
    # STL stores only triangle corners: merged on load they are the distinct vertices again
    # (the band's seam at t = 0 and 2 pi included).
    stl = fmt == "stl"
    loaded = trimesh.load(path, force="mesh", process=stl)
    expected = trimesh.Trimesh(mesh.vertices, mesh.faces) if stl else mesh
    assert len(loaded.faces) == len(mesh.faces)
    assert len(loaded.vertices) == len(expected.vertices)
    assert loaded.area == pytest.approx(mesh.area, rel=1e-5)
    if not stl:
        np.testing.assert_allclose(loaded.vertices, mesh.vertices, atol=1e-6)
        np.testing.assert_array_equal(loaded.faces, mesh.faces)


def test_suffix_case_does_not_matter(tmp_path: Path, mesh: trimesh.Trimesh) -> None:
    path = export_mesh(mesh, tmp_path / "BOUNDARY.STL")
    assert len(trimesh.load(path, force="mesh").faces) == len(mesh.faces)


@pytest.mark.parametrize("name", ["boundary.3ds", "boundary", "boundary.stl.gz"])
def test_unknown_format_is_a_clear_error(tmp_path: Path, mesh: trimesh.Trimesh, name: str) -> None:
    with pytest.raises(ValueError, match=r"unknown mesh format .*stl, ply, obj, glb"):
        export_mesh(mesh, tmp_path / name)
    assert list(tmp_path.iterdir()) == []
