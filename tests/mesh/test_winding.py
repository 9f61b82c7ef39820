"""Winding numbers by signed ray crossings against the solid-angle sum and known solids."""

import numpy as np
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

from swept.mesh.winding import winding_numbers


def solid_angle_winding(mesh: trimesh.Trimesh, points: np.ndarray) -> np.ndarray:
    """The generalised winding number: signed solid angles over 4 pi (Van Oosterom)."""
    d = mesh.triangles[None] - points[:, None, None, :]
    a, b, c = d[..., 0, :], d[..., 1, :], d[..., 2, :]
    la, lb, lc = (np.linalg.norm(v, axis=-1) for v in (a, b, c))
    numerator = np.einsum("...i,...i", a, np.cross(b, c))
    denominator = (
        la * lb * lc
        + np.einsum("...i,...i", a, b) * lc
        + np.einsum("...i,...i", b, c) * la
        + np.einsum("...i,...i", c, a) * lb
    )
    return np.arctan2(numerator, denominator).sum(-1) / (2 * np.pi)


def test_inside_and_outside_a_sphere():
    sphere = trimesh.creation.icosphere(3)
    points = np.array([[0, 0, 0], [0.5, 0.2, 0.1], [2, 0, 0], [0, 0, -1.5]])
    assert winding_numbers(sphere.vertices, sphere.faces, points).tolist() == [1, 1, 0, 0]


def test_an_inward_shell_and_a_doubly_covered_region():
    """Flipped faces give -1; two overlapping spheres in one mesh give 2 where both are."""
    sphere = trimesh.creation.icosphere(2)
    points = np.array([[0.0, 0, 0], [0.9, 0, 0], [-0.9, 0, 0], [3, 0, 0]])
    assert winding_numbers(sphere.vertices, sphere.faces[:, ::-1], points[:1]).tolist() == [-1]
    shifted = sphere.vertices + [0.5, 0, 0]
    vertices = np.vstack([sphere.vertices, shifted])
    faces = np.vstack([sphere.faces, sphere.faces + len(sphere.vertices)])
    assert winding_numbers(vertices, faces, points).tolist() == [2, 2, 1, 0]


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_agrees_with_the_solid_angle_sum_on_random_points(seed):
    rng = np.random.default_rng(seed)
    mesh = trimesh.creation.torus(1.0, 0.4, major_sections=24, minor_sections=12)
    mesh.apply_transform(trimesh.transformations.random_rotation_matrix(rng.random(3)))
    points = rng.uniform(-1.6, 1.6, (300, 3))
    exact = solid_angle_winding(mesh, points)
    clear = np.abs(exact - np.round(exact)) < 1e-6  # not on the surface
    fast = winding_numbers(mesh.vertices, mesh.faces, points, seed=seed % 1000)
    assert np.array_equal(fast[clear], np.round(exact[clear]))
