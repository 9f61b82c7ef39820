"""A mesh swept by a motion given only as a Python function (swept.polyhedral.sampled)."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from scipy.spatial.transform import Rotation

from swept.errors import ArgumentError
from swept.polyhedral.sampled import sweep_motion
from swept.polyhedral.sampling import sampled_screws

CUBE = trimesh.creation.box(bounds=[[0, 0, 0], [1, 1, 1]])


def about_z(angle: np.ndarray) -> np.ndarray:
    return Rotation.from_rotvec(np.outer(angle, [0, 0, 1])).as_matrix()


def test_a_turn_at_uneven_speed_is_the_turn() -> None:
    """The same quarter turn about the cube's edge, slow then fast: the solid depends on
    the path only, 1 + pi / 2 (the unit square about its corner: itself and a sector)."""

    def motion(u):
        return about_z(np.pi / 2 * u**2), np.zeros((len(u), 3))

    result = sweep_motion(CUBE, motion, tolerance=1e-3, points=4096)
    assert result.certified and result.solid.check.points == 4096
    assert result.volume == pytest.approx(1 + np.pi / 2, rel=1e-3)
    assert abs(result.volume - (1 + np.pi / 2)) <= result.solid.volume_bound
    assert any("sampled into" in note for note in result.notes)


def test_a_slide_while_turning_against_dense_poses() -> None:
    """The unit cube slides 2 along x while turning a quarter about its own vertical axis:
    no constant twist. Truth: a Monte Carlo over the box, a point inside when it is in the
    cube at one of 2001 true poses (a point moves at most 0.0018 between poses)."""
    centre = np.array([0.5, 0.5, 0.5])

    def motion(u):
        rotation = about_z(np.pi / 2 * u)
        shift = centre + np.outer(u, [2.0, 0.0, 0.0]) - rotation @ centre
        return rotation, shift

    result = sweep_motion(CUBE, motion, tolerance=2e-3)
    rng = np.random.default_rng(7)
    lower, upper = np.array([-0.25, -0.25, 0.0]), np.array([3.25, 1.25, 1.0])
    points = rng.uniform(lower, upper, (20_000, 3))
    rotation, shift = motion(np.linspace(0, 1, 2001))
    inside = np.zeros(len(points), dtype=bool)
    for r, x in zip(rotation, shift):
        body = (points - x) @ r  # r^T (p - x), row by row
        inside |= ((body >= 0) & (body <= 1)).all(axis=1)
    box = float(np.prod(upper - lower))
    share = inside.mean()
    truth, stderr = box * share, box * np.sqrt(share * (1 - share) / len(points))
    assert result.certified
    assert abs(result.volume - truth) <= 4 * stderr + result.solid.volume_bound
    assert len(result.job.segments) > 1  # not one screw


def wobble(u):
    """The cube sliding 2 along x while turning about a tilted axis at a wavering rate and
    rising along a sine: no constant twist anywhere."""
    axis = np.array([0.3, -0.2, 1.0]) / np.linalg.norm([0.3, -0.2, 1.0])
    rotation = Rotation.from_rotvec(np.outer(1.5 * u + 0.2 * np.sin(7 * u), axis)).as_matrix()
    shift = np.column_stack([2 * u, 0.3 * np.sin(5 * u), 0.1 * u**2])
    return rotation, shift


@pytest.mark.parametrize("body", ["hull", "ball"])
def test_the_screws_stay_within_their_bounds_at_dense_times(body) -> None:
    """At 20 000 random times the cube's vertices on their screw are within that screw's
    bound of the same vertices placed by the true motion (the difference of two rigid maps
    is affine, so its largest norm over the cube is at a vertex), for the bound over the
    hull's vertices and for the looser one over the ball that holds them."""
    vertices = np.asarray(CUBE.vertices, dtype=float)
    reach = vertices if body == "hull" else float(np.linalg.norm(vertices, axis=1).max())
    budget = 2e-3
    found = sampled_screws(wobble, reach, budget, lambda a, b: AssertionError((a, b)))
    starts = np.array([a for a, _, _ in found] + [1.0])
    assert len(found) > 4 and np.all(np.diff(starts) > 0) and starts[0] == 0
    u = np.random.default_rng(5).uniform(0, 1, 20_000)
    k = np.minimum(np.searchsorted(starts, u, side="right") - 1, len(found) - 1)
    rotation, shift = wobble(u)
    for index, (start, screw, bound) in enumerate(found):
        rows = k == index
        s = (u[rows] - start) / (starts[index + 1] - start)
        screwed, moved = screw.pose(s)
        placed = np.einsum("nij,kj->nki", rotation[rows] - screwed, vertices)
        worst = np.linalg.norm(placed + (shift[rows] - moved)[:, None], axis=2).max(initial=0)
        assert worst <= bound <= budget


def test_bad_meshes_and_motions_are_refused_in_one_line() -> None:
    still = lambda u: (np.broadcast_to(np.eye(3), (len(u), 3, 3)), np.zeros((len(u), 3)))  # noqa: E731
    open_box = trimesh.Trimesh(CUBE.vertices, CUBE.faces[1:], process=False)
    with pytest.raises(ArgumentError, match="mesh: not closed: 3 open edges"):
        sweep_motion(open_box, still)
    with pytest.raises(ArgumentError, match=r"not \(5, 3, 3\) and \(5, 3\)"):
        sweep_motion(CUBE, lambda u: (np.eye(3), np.zeros(3)))
    with pytest.raises(ArgumentError, match="R is not a rotation"):
        sweep_motion(CUBE, lambda u: (2 * still(u)[0], still(u)[1]))
