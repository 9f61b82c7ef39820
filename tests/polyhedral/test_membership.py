"""The membership test of a mesh sweep: against the exact Minkowski sum of a translated
box, and against a dense search of the time for a screw."""

from __future__ import annotations

import numpy as np
import trimesh
from scipy.spatial.transform import Rotation

from swept.mesh.winding import winding_numbers
from swept.polyhedral.assembly import swept_bounds
from swept.polyhedral.membership import MeshMembership
from swept.polyhedral.screw import ScrewSegment, screw_between

CUBE = trimesh.creation.box(bounds=[[0, 0, 0], [1, 1, 1]])


def test_a_translated_cube_is_the_box_sweep():
    """y is in K + [0, 1] d iff some t in [0, 1] has y - t d in [0, 1]^3: per axis an
    interval of t, and they must meet."""
    d = np.array([0.7, -0.4, 0.2])
    segment = ScrewSegment(np.eye(3), np.zeros(3), np.zeros(3), d)
    y = np.random.default_rng(0).uniform(-0.6, 1.8, (4000, 3))
    with np.errstate(divide="ignore", invalid="ignore"):
        a, b = (y - 1) / d, y / d
    lo = np.maximum(np.minimum(a, b).max(axis=1), 0)
    hi = np.minimum(np.maximum(a, b).min(axis=1), 1)
    exact = lo <= hi
    found = MeshMembership(CUBE, [segment]).contains(y, 1e-9)
    assert (found == exact).mean() > 0.999 and exact.any() and (~exact).any()


def test_a_screw_agrees_with_a_dense_search_of_the_time():
    segment = ScrewSegment(
        np.eye(3), np.array([0.2, 0.0, 0.0]), np.array([0.3, 0.5, 2.0]), np.array([0.2, 0.1, 0.5])
    )
    lower, upper = swept_bounds(CUBE, [segment])
    y = np.random.default_rng(1).uniform(lower, upper, (400, 3))
    found = MeshMembership(CUBE, [segment]).contains(y, 1e-6)
    times = np.linspace(0, 1, 2001)
    z = segment.start_frame(y)
    dense = np.zeros(len(y), dtype=bool)
    for t in times:
        dense |= (
            winding_numbers(CUBE.vertices, CUBE.faces, segment.back(z, np.full(len(z), t))) > 0.5
        )
    assert (found >= dense).all()  # nothing the dense search finds is missed
    assert (found != dense).sum() <= 2  # found between the samples: grazing paths only
    assert 100 < dense.sum() < 350


def test_several_segments_are_a_union():
    right = ScrewSegment(np.eye(3), np.zeros(3), np.zeros(3), np.array([1.0, 0, 0]))
    up = ScrewSegment(np.eye(3), np.array([1.0, 0, 0]), np.zeros(3), np.array([0, 1.0, 0]))
    membership = MeshMembership(CUBE, [right, up])
    points = np.array([[1.5, 0.5, 0.5], [1.5, 1.5, 0.5], [0.5, 1.5, 0.5], [2.5, 0.5, 0.5]])
    assert membership.contains(points).tolist() == [True, True, False, False]


def test_a_segments_box_holds_the_mesh_at_every_time():
    """The box a segment's search is limited to holds every vertex of a sphere at 4001
    times along a screw that turns by 2.5 rad about a tilted axis while rising: a point
    outside it cannot be in the sweep."""
    ball = trimesh.creation.icosphere(2)
    turns = Rotation.from_rotvec([[0, 0, 0], [1.2, -0.8, 2.0]]).as_matrix()
    segment = screw_between(turns[0], np.zeros(3), turns[1], np.array([0.5, 2.0, -1.0]))
    lower, upper = MeshMembership(ball, [segment])._swept_box(segment)
    rotation, shift = segment.pose(np.linspace(0, 1, 4001))
    placed = np.einsum("nij,kj->nki", rotation, ball.vertices) + shift[:, None]
    assert (placed >= lower).all() and (placed <= upper).all()
