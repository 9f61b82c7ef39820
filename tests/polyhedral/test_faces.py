"""The outward parts of the faces: on the fold's right side, conforming across edges, and
together with the inward parts the whole surface."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from swept.polyhedral.faces import outward_parts


def polygon_area(points: np.ndarray, loops: np.ndarray) -> np.ndarray:
    xyz = points[loops]
    fan = np.cross(xyz[:, 1:-1] - xyz[:, :1], xyz[:, 2:] - xyz[:, :1])
    return np.linalg.norm(fan.sum(axis=1), axis=1) / 2


def twist(seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.normal(size=3), rng.normal(size=3)


@pytest.mark.parametrize("seed", range(4))
def test_the_parts_lie_where_the_faces_move_out(seed):
    mesh = trimesh.creation.icosphere(1)
    omega, velocity = twist(seed)
    parts = outward_parts(mesh.vertices, mesh.faces, omega, velocity)
    for k, loops in parts.polygons.items():
        n = parts.normals[parts.face[k]]
        g = np.einsum("pkj,pj->pk", np.cross(omega, parts.points[loops]) + velocity, n)
        assert (g >= -1e-9).all()


@pytest.mark.parametrize("seed", range(4))
def test_outward_and_inward_parts_tile_the_surface(seed):
    """The parts for the twist and for its reverse (where the faces move in) cover every
    face once: their areas add up to the mesh's."""
    mesh = trimesh.creation.icosphere(1)
    omega, velocity = twist(seed)
    area = 0.0
    for sign in (1, -1):
        parts = outward_parts(mesh.vertices, mesh.faces, sign * omega, sign * velocity)
        area += sum(polygon_area(parts.points, p).sum() for p in parts.polygons.values())
    assert area == pytest.approx(mesh.area, rel=1e-9)


@pytest.mark.parametrize("seed", range(4))
def test_a_side_inside_the_outward_region_is_run_both_ways(seed):
    """Conformity: a side shared by two polygons is the same pair of points in both (in
    opposite directions), so the two pieces have one wall; a side used once lies on the
    fold or on an edge whose other face does not move out there."""
    mesh = trimesh.creation.icosphere(2)
    omega, velocity = twist(seed)
    parts = outward_parts(mesh.vertices, mesh.faces, omega, velocity, 0.05, 1e-3)
    sides = np.concatenate(
        [np.stack([p, np.roll(p, -1, axis=1)], -1).reshape(-1, 2) for p in parts.polygons.values()]
    )
    forward = {tuple(s) for s in sides}
    assert len(forward) == len(sides)  # no side twice in one direction
    single = [s for s in forward if (s[1], s[0]) not in forward]
    assert 0 < len(single) < len(sides)
    # points on single sides lie where g = 0 (the fold) or on the mesh's edges
    normals = mesh.face_normals
    edges = mesh.vertices[mesh.edges_unique]
    for a, b in single[:200]:
        mid = (parts.points[a] + parts.points[b]) / 2
        g = normals @ (np.cross(omega, mid) + velocity)
        on_edge = np.min(_segment_distance(mid, edges)) < 1e-9
        assert on_edge or np.min(np.abs(g)) < 1e-6


def _segment_distance(point: np.ndarray, edges: np.ndarray) -> np.ndarray:
    a, b = edges[:, 0], edges[:, 1]
    u = np.clip(np.einsum("ij,ij->i", point - a, b - a) / np.einsum("ij,ij->i", b - a, b - a), 0, 1)
    return np.linalg.norm(a + u[:, None] * (b - a) - point, axis=1)


def test_a_rotation_about_an_edge_moves_out_two_faces_of_the_cube():
    """About the z axis through the edge x = y = 0: the faces x = 0 and y = 1 move out,
    x = 1 and y = 0 in, the top and bottom slide in their planes (no part)."""
    cube = trimesh.creation.box(bounds=[[0, 0, 0], [1, 1, 1]])
    parts = outward_parts(cube.vertices, cube.faces, np.array([0.0, 0.0, 1.0]), np.zeros(3))
    faces = np.concatenate(list(parts.face.values()))
    normals = np.round(parts.normals[faces]).astype(int)
    assert sorted(map(tuple, normals)) == sorted([(-1, 0, 0)] * 2 + [(0, 1, 0)] * 2)
