"""View-only decimation: fewer triangles, the same surface, no holes torn open."""

from __future__ import annotations

import numpy as np
import trimesh

from swept.output.decimate import decimate


def test_small_meshes_are_left_alone() -> None:
    sphere = trimesh.creation.icosphere(subdivisions=2)
    vertices, faces = decimate(sphere.vertices, sphere.faces, len(sphere.faces))
    np.testing.assert_array_equal(vertices, sphere.vertices)
    np.testing.assert_array_equal(faces, sphere.faces)


def test_big_mesh_meets_the_budget_and_keeps_its_shape() -> None:
    sphere = trimesh.creation.icosphere(subdivisions=6)  # 81920 triangles
    vertices, faces = decimate(sphere.vertices, sphere.faces, 5000)
    coarse = trimesh.Trimesh(vertices, faces)
    assert 1000 < len(faces) <= 5000
    assert abs(coarse.area / sphere.area - 1) < 0.05
    radii = np.linalg.norm(vertices[np.unique(faces)], axis=1)
    assert np.all(np.abs(radii - 1) < 0.05)
    assert coarse.euler_number == 2  # still a closed sphere: no holes


def test_flat_and_degenerate_input() -> None:
    grid = trimesh.creation.box().subdivide().subdivide().subdivide()
    vertices, faces = decimate(grid.vertices, grid.faces, 100)
    assert len(faces) <= 100
    point = np.zeros((3, 3))
    vertices, faces = decimate(point, np.array([[0, 1, 2]] * 10), 4)
    assert len(faces) == 4
