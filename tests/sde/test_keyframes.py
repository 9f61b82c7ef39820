"""Keyframes: known motions recovered, quaternion order, and bad keyframes."""

from __future__ import annotations

import warnings
from pathlib import Path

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
    with pytest.raises(SpecError, match=f"{path}: the header has no rotation columns"):
        load_keyframes(path)


def keyframe_file(tmp_path, header: str, rows: np.ndarray, prefix: bytes = b""):
    path = tmp_path / "keys.csv"
    body = header + "\n" + "\n".join(",".join(f"{v:.17g}" for v in row) for row in rows)
    path.write_bytes(prefix + body.encode() + b"\n")
    return path


def test_columns_are_read_by_name_in_any_order(tmp_path, truth):
    """qx qy qz qw or qw qx qy qz by their names; a rotation vector; a BOM before the header."""
    times = np.linspace(0, 1, 17)
    a, xi = frames_of(truth, times)
    rotation = Rotation.from_matrix(a)
    q = rotation.as_quat()  # x, y, z, w
    tables = {
        "t,x,y,z,qx,qy,qz,qw": np.column_stack([times, xi, q]),
        "qw,qx,qy,qz,t,x,y,z": np.column_stack([q[:, 3], q[:, :3], times, xi]),
        "T, Z, Y, X, QZ, QW, QY, QX": np.column_stack(
            [times, xi[:, ::-1], q[:, 2], q[:, 3], q[:, 1], q[:, 0]]
        ),
        "t,x,y,z,rx,ry,rz": np.column_stack([times, xi, rotation.as_rotvec()]),
    }
    for header, rows in tables.items():
        for prefix in (b"", b"\xef\xbb\xbf"):
            motion = load_keyframes(keyframe_file(tmp_path, header, rows, prefix))
            got_a, got_xi = motion.frame(times)
            assert np.allclose(got_xi, xi) and np.allclose(got_a, a), header


def test_planar_headers(tmp_path):
    times = np.linspace(0, 1, 9)
    theta = 2 * times
    xy = np.column_stack([times, 0 * times])
    c, s = np.cos(theta), np.sin(theta)
    for header, rows in (
        ("t,x,y,angle", np.column_stack([times, xy, theta])),
        ("t,x,y,r11,r12,r21,r22", np.column_stack([times, xy, c, -s, s, c])),
    ):
        motion = load_keyframes(keyframe_file(tmp_path, header, rows))
        assert np.allclose(motion.frame(times)[0][:, 1, 0], s)


@pytest.mark.parametrize(
    "text, problem",
    [
        ("0,0,0,0,0,0,0,1\n1,1,0,0,0,0,0,1\n", "no header row naming the columns"),
        ("t,x,y,z,qx,qy,qz,qw,r11\n", "unknown column 'r11'"),
        ("t,x,y,z,qx,qy,qz\n", "no rotation columns"),
        ("t,x,y,qx,qy,qz,qw\n", "no rotation columns"),
        ("t,x,y,z,qx,qy,qz,qw,rx,ry,rz\n", "two rotation forms"),
        ("x,y,z,qx,qy,qz,qw\n", "missing column 't'"),
        ("t,x,x,z,qx,qy,qz,qw\n", "column 'x' twice"),
        ("t,x,y,z,qx,qy,qz,qw\n", "no data rows"),
    ],
)
def test_headers_are_required_and_checked(tmp_path, text, problem):
    path = tmp_path / "k.csv"
    path.write_text(text + ("" if "no data" in problem or "\n0" in text else "0,0,0,0,0,0,0,1\n"))
    with pytest.raises(SpecError) as info:
        load_keyframes(path)
    message = str(info.value)
    assert message.startswith(f"{path}: ") and problem in message
    assert "\n" not in message
    if "twice" not in problem and "no data" not in problem:
        assert "accepted headers: t,x,y,z,qx,qy,qz,qw | t,x,y,z,rx,ry,rz |" in message


def test_quaternion_norm_off_one_is_one_warning(tmp_path):
    """tests/fuzz_repro/kf-quat-norm-1.005.csv with its header added."""
    rows = (Path(__file__).parents[1] / "fuzz_repro" / "kf-quat-norm-1.005.csv").read_text()
    path = tmp_path / "k.csv"
    path.write_text("t,x,y,z,qx,qy,qz,qw\n" + rows)
    with pytest.warns(UserWarning) as caught:
        load_keyframes(path)
    assert [str(w.message) for w in caught] == [
        f"{path}: keyframe 1: quaternion norm 1.005, not 1; normalised"
    ]


@pytest.mark.parametrize("header", ["", "t,x,y,angle\n"])
def test_huge_keyframes_are_one_line(tmp_path, header):
    """tests/fuzz_repro/kf-huge.csv, as given (no header) and with one."""
    rows = (Path(__file__).parents[1] / "fuzz_repro" / "kf-huge.csv").read_text()
    path = tmp_path / "k.csv"
    path.write_text(header + rows)
    problem = "column 'x': beyond 1e" if header else "no header row"
    with pytest.raises(SpecError, match=problem):
        load_keyframes(path)
