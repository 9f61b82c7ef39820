"""within(): points near a mesh, against trimesh's exact closest points."""

import numpy as np
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

from swept.mesh.proximity import within


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 2**31 - 1), st.floats(0.01, 0.5))
def test_agrees_with_trimesh_closest_point(seed, distance):
    rng = np.random.default_rng(seed)
    mesh = trimesh.creation.icosphere(2).apply_scale(rng.uniform(0.5, 2))
    points = rng.uniform(-2.5, 2.5, (400, 3))
    exact = trimesh.proximity.closest_point(mesh, points)[1]
    clear = np.abs(exact - distance) > 1e-9
    assert np.array_equal(within(mesh, points, distance)[clear], (exact <= distance)[clear])


def test_large_triangles_and_far_points():
    box = trimesh.creation.box((10, 10, 10))  # 12 triangles spanning many cells
    points = np.array([[0, 0, 5.0005], [0, 0, 0], [100, 0, 0], [5.0, 5.0, 5.0]])
    assert within(box, points, 1e-3).tolist() == [True, False, False, True]
    assert not within(trimesh.Trimesh(), points, 1.0).any()
