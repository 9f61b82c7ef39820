"""Keyframes: known motions recovered, quaternion order, and bad keyframes."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from swept.errors import SpecError
from swept.sde import analyze_time_motion, keyframe_motion, load_keyframes, sweep_field

W, P, H = np.array([0.0, 0.0, 2 * np.pi]), np.array([1.0, 0.0, 0.0]), 0.6
GRID = np.linspace(0, 1, 201)


@pytest.fixture
def truth(make_screw):
    return make_screw(W, P, H)


def frames_of(motion, times):
    a, xi = motion.frame(times)
    return a, xi


@pytest.mark.parametrize("interpolation, a_bound", [("spline", 1e-12), ("quaternion", 1e-6)])
def test_known_twist_recovered(truth, interpolation, a_bound):
    """RotationSpline is exact on a constant rate about a fixed axis; xi is a cubic spline."""
    times = np.linspace(0, 1, 33)
    a, xi = frames_of(truth, times)
    motion = keyframe_motion(times, xi, a, interpolation=interpolation)
    got_a, got_xi = motion.frame(GRID)
    want_a, want_xi = truth.frame(GRID)
    assert np.abs(got_a - want_a).max() < a_bound
    assert np.abs(got_xi - want_xi).max() < 2e-3
    entry = analyze_time_motion(motion, tol=1e-2)
    assert entry.kind == "twist" and np.isclose(entry.screw.pitch, H / (2 * np.pi), atol=1e-3)
    assert np.allclose(entry.screw.axis_point, P, atol=1e-3)


def test_quaternions_scalar_last_and_slerp(truth):
    times = np.linspace(0, 1, 9)
    a, xi = frames_of(truth, times)
    quats = Rotation.from_matrix(a).as_quat()  # (x, y, z, w)
    quats[3] *= -1  # the same rotation: sign must not matter
    motion = keyframe_motion(times, xi, quaternions=quats, interpolation="slerp")
    assert np.allclose(motion.frame(times)[0], a)
    field = sweep_field(motion)
    assert np.allclose(field.B(GRID), field.B(GRID[:1]), atol=1e-9)  # slerp: constant rate


def test_general_motion_keyframes_converge(general):
    errors = []
    for m in (8, 16, 32):
        times = np.linspace(0, 1, m + 1)
        a, xi = general.frame(times)
        motion = keyframe_motion(times, xi, a, interpolation="quaternion")
        errors.append(np.abs(motion.frame(GRID)[0] - general.frame(GRID)[0]).max())
    orders = np.log2(np.array(errors[:-1]) / errors[1:])
    assert (orders > 3.5).all()


def test_planar_keyframes_with_angles_and_rebasing():
    times = np.array([2.0, 3.0, 4.0, 5.0])
    angles = 0.3 + 0.5 * (times - 2)
    positions = np.column_stack([times, np.zeros(4)])
    motion = keyframe_motion(times, positions, angles=angles)
    assert motion.dim == 2
    assert any("mapped onto [0, 1]" in n for n in motion.notes)
    assert any("re-based" in n for n in motion.notes)
    assert np.allclose(motion.frame(0.0)[0], np.eye(2))
    entry = analyze_time_motion(motion, tol=1e-6)
    assert np.allclose(entry.field.B(GRID)[:, 1, 0], 1.5)


def test_nearly_rotations_are_projected_with_a_warning(truth):
    times = np.linspace(0, 1, 5)
    a, xi = frames_of(truth, times)
    noisy = a + 1e-4 * np.random.default_rng(0).normal(size=a.shape)
    with pytest.warns(UserWarning, match="projected"):
        motion = keyframe_motion(times, xi, noisy)
    got = motion.frame(times)[0]
    assert np.allclose(np.swapaxes(got, 1, 2) @ got, np.eye(3), atol=1e-12)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        keyframe_motion(times, xi, a + 1e-9)


@pytest.mark.parametrize(
    "times, rotations, message",
    [
        ([0, 1, 1, 2], np.tile(np.eye(3), (4, 1, 1)), "not increasing"),
        ([0], np.tile(np.eye(3), (1, 1, 1)), "at least two"),
        ([0, 1], np.array([np.eye(3), np.diag([1.0, 1.0, -1.0])]), "not a rotation"),
        ([0, 1], np.array([np.eye(3), 1.1 * np.eye(3)]), "not a rotation"),
    ],
)
def test_bad_keyframes(times, rotations, message):
    with pytest.raises(SpecError, match=message):
        keyframe_motion(times, np.zeros((len(times), 3)), rotations)


def test_keyframe_csv(tmp_path, truth):
    times = np.linspace(0, 1, 17)
    a, xi = frames_of(truth, times)
    quats = Rotation.from_matrix(a).as_quat()
    path = tmp_path / "keys.csv"
    table = np.column_stack([times, xi, quats])
    np.savetxt(path, table, delimiter=",", header="t,x,y,z,qx,qy,qz,qw", comments="", fmt="%.17g")
    motion = load_keyframes(path)
    assert np.allclose(motion.frame(times)[1], xi)
    path.write_text("t,x,y,z,w\n0,1,2,3,4\n")
    with pytest.raises(SpecError, match=f"{path}: rows have 5 values"):
        load_keyframes(path)
