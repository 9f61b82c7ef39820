"""Constant-twist segments: Chasles' screw between two poses lands on the second, the flow
and its inverse agree, and the speed that bounds the membership search is the path's."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from swept.polyhedral.screw import ScrewSegment, joined, screw_between


@pytest.mark.parametrize("seed", range(6))
def test_the_screw_between_two_poses_ends_on_the_second(seed):
    rng = np.random.default_rng(seed)
    r0, r1 = Rotation.random(2, random_state=seed).as_matrix()
    x0, x1 = rng.normal(size=(2, 3)) * 3
    segment = screw_between(r0, x0, r1, x1)
    rotation, translation = segment.pose(1.0)
    assert np.allclose(rotation, r1, atol=1e-12) and np.allclose(translation, x1, atol=1e-12)
    assert 0 < segment.angle <= np.pi
    # a one-parameter subgroup: half the motion twice is the whole
    half = ScrewSegment(np.eye(3), np.zeros(3), segment.omega / 2, segment.velocity / 2)
    r, tau = half.body(1.0)
    r2, tau2 = segment.body(1.0)
    assert np.allclose(r @ r, r2) and np.allclose(r @ tau + tau, tau2)


def test_a_pure_translation_between_poses_has_no_turn():
    r = Rotation.from_rotvec([0.1, 0.2, 0.3]).as_matrix()
    segment = screw_between(r, np.zeros(3), r, np.array([1.0, 2.0, 2.0]))
    assert segment.angle == 0 and segment.axis is None
    assert segment.advance == pytest.approx(3.0)
    assert np.allclose(segment.pose(0.5)[1], [0.5, 1.0, 1.0])


def test_the_start_pose_is_the_identity_flow_exactly():
    segment = ScrewSegment(np.eye(3), np.zeros(3), np.array([0.0, 0.0, 1.3]), np.ones(3))
    points = np.random.default_rng(1).normal(size=(50, 3))
    assert np.array_equal(segment.place(points, 0.0), points)


def test_back_inverts_the_flow_and_speed_is_the_paths():
    rng = np.random.default_rng(3)
    segment = ScrewSegment(
        Rotation.random(random_state=4).as_matrix(),
        rng.normal(size=3),
        rng.normal(size=3),
        rng.normal(size=3),
    )
    body = rng.normal(size=(20, 3))
    t = rng.uniform(0, 1, 20)
    world = np.array([segment.place(p[None], s)[0] for p, s in zip(body, t)])
    assert np.allclose(segment.back(segment.start_frame(world), t), body, atol=1e-12)
    z = segment.start_frame(world)
    h = 1e-6
    numeric = np.linalg.norm(segment.back(z, t + h) - segment.back(z, t - h), axis=1) / (2 * h)
    assert np.allclose(segment.speed(z), numeric, rtol=1e-6)


def test_keyframes_of_one_screw_are_joined_and_others_are_not():
    """Poses every 45 degrees along a screw of 1.5 turns: twelve screws with one twist,
    joined into one that passes through every keyframe; a kink (the last keyframe moved)
    or a jump (a segment that starts elsewhere) keeps them apart."""
    axis_point, turn, rise = np.array([-1.0, 1.5, 0.0]), 3 * np.pi, 6.0
    u = np.linspace(0, 1, 13)
    rotation = Rotation.from_rotvec(np.outer(turn * u, [0, 0, 1])).as_matrix()
    shift = axis_point - rotation @ axis_point + np.outer(u, [0, 0, rise])
    screws = [
        screw_between(rotation[k], shift[k], rotation[k + 1], shift[k + 1]) for k in range(12)
    ]
    (one,) = joined(screws)
    assert one.angle == pytest.approx(turn) and one.advance == pytest.approx(rise)
    r, x = one.pose(u)
    assert np.allclose(r, rotation, atol=1e-12) and np.allclose(x, shift, atol=1e-12)
    kinked = screws[:-1] + [screw_between(rotation[11], shift[11], rotation[12], shift[12] + 0.1)]
    assert len(joined(kinked)) == 2
    second = screws[1]
    apart = ScrewSegment(second.rotation, second.translation + 0.1, second.omega, second.velocity)
    assert len(joined([screws[0], apart])) == 2
