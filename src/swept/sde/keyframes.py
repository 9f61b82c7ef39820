"""Motions from keyframes: times t_k with positions xi_k and rotations A_k.

Rotations come as matrices, as unit quaternions in scipy's **scalar-last** order
(x, y, z, w), or in the plane as angles. They are checked to be rotations: a matrix (or
quaternion) within 1e-6 of SO(n) is used as is, one within 1e-2 is projected onto SO(n)
(nearest rotation, with a warning), one further off is an error. Times must increase; they
are mapped affinely onto [0, 1]. Interpolation: ``"spline"`` is scipy's RotationSpline for
A (C^2, its body angular rate w gives A' = A [w]x; its natural end conditions make it second
order) with a CubicSpline for xi; ``"quaternion"`` is a not-a-knot CubicSpline of the
sign-aligned quaternions, normalised (fourth order; w = 2 vec(q* q')); ``"slerp"`` is scipy's
Slerp (constant angular rate between keyframes) with a piecewise linear xi. A planar motion is
interpolated as rotations about z.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicSpline, make_interp_spline
from scipy.spatial.transform import Rotation, RotationSpline, Slerp

from swept.errors import SpecError
from swept.sde.motion import TimeMotion, check_rigid, rebased
from swept.sde.rotations import embed_planar, hat, nearest_rotation
from swept.sde.table import read_table

QUATERNION_ORDER = "scalar-last (x, y, z, w), as scipy.spatial.transform.Rotation"
WARN_TOL = 1e-6
ERROR_TOL = 1e-2
INTERPOLATIONS = ("spline", "quaternion", "slerp")
LAYOUTS = {
    4: "t, x, y, angle",
    7: "t, x, y, r11, r12, r21, r22",
    8: "t, x, y, z, qx, qy, qz, qw (quaternion scalar-last)",
    13: "t, x, y, z, r11, r12, r13, r21, r22, r23, r31, r32, r33",
}


def checked_times(times: np.ndarray, label: str, what: str = "keyframes") -> np.ndarray:
    """At least two strictly increasing finite times."""
    times = np.asarray(times, dtype=float).ravel()
    if len(times) < 2:
        raise SpecError(f"{label}: {len(times)} {what}; at least two are needed")
    if not np.isfinite(times).all():
        raise SpecError(f"{label}: the times are not all finite")
    bad = np.flatnonzero(np.diff(times) <= 0)
    if bad.size:
        k = bad[0] + 1
        raise SpecError(
            f"{label}: times not increasing: t = {times[k]:g} at row {k + 1} after {times[k - 1]:g}"
        )
    return times


def _projected(matrices: np.ndarray, distance: np.ndarray, label: str) -> np.ndarray:
    """Enforce the SO(n) tolerances on keyframe rotations already projected."""
    k = int(distance.argmax())
    if distance[k] > ERROR_TOL:
        raise SpecError(
            f"{label}: keyframe {k + 1} is not a rotation (distance to SO(n) {distance[k]:.3g} "
            f"> {ERROR_TOL:g})"
        )
    if distance[k] > WARN_TOL:
        warnings.warn(
            f"{label}: keyframe {k + 1} is {distance[k]:.3g} from a rotation; projected onto "
            "the nearest rotation",
            stacklevel=3,
        )
    return matrices


def _rotations(n, count, rotations, quaternions, angles, label) -> np.ndarray:
    given = [x is not None for x in (rotations, quaternions, angles)]
    if sum(given) != 1:
        raise SpecError(f"{label}: give exactly one of rotations, quaternions or angles")
    if quaternions is not None:
        q = np.asarray(quaternions, dtype=float)
        if n != 3 or q.shape != (count, 4):
            raise SpecError(f"{label}: quaternions need 3-D positions and shape ({count}, 4)")
        norm = np.linalg.norm(q, axis=1)
        if (norm == 0).any():
            raise SpecError(f"{label}: keyframe {int(np.argmin(norm)) + 1}: zero quaternion")
        matrices = Rotation.from_quat(q / norm[:, None]).as_matrix()
        return _projected(matrices, np.abs(norm - 1.0), label)
    if angles is not None:
        theta = np.asarray(angles, dtype=float)
        if n != 2 or theta.shape != (count,):
            raise SpecError(f"{label}: angles need 2-D positions and shape ({count},)")
        c, s = np.cos(theta), np.sin(theta)
        return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)
    m = np.asarray(rotations, dtype=float)
    if m.shape != (count, n, n):
        raise SpecError(f"{label}: rotations must have shape ({count}, {n}, {n}), got {m.shape}")
    return _projected(*nearest_rotation(m), label)


def keyframe_motion(
    times: np.ndarray,
    positions: np.ndarray,
    rotations: np.ndarray | None = None,
    *,
    quaternions: np.ndarray | None = None,
    angles: np.ndarray | None = None,
    interpolation: str = "spline",
    label: str = "<keyframes>",
    tolerance: float = 1e-7,
) -> TimeMotion:
    """The motion through the keyframes (xi_k, A_k) at times t_k, re-based to sigma_0 = id."""
    if interpolation not in INTERPOLATIONS:
        raise ValueError(f"interpolation must be one of {INTERPOLATIONS}, got {interpolation!r}")
    times = checked_times(times, label)
    positions = np.asarray(positions, dtype=float)
    if positions.ndim != 2 or positions.shape[0] != len(times) or positions.shape[1] not in (2, 3):
        raise SpecError(f"{label}: positions must have shape ({len(times)}, 2 or 3)")
    n = positions.shape[1]
    matrices = _rotations(n, len(times), rotations, quaternions, angles, label)
    notes = []
    if times[0] != 0.0 or times[-1] != 1.0:
        notes.append(f"times [{times[0]:g}, {times[-1]:g}] mapped onto [0, 1]")
    s = (times - times[0]) / (times[-1] - times[0])
    frames = Rotation.from_matrix(embed_planar(matrices) if n == 2 else matrices)
    if interpolation == "spline":
        spline = RotationSpline(s, frames)
        path = CubicSpline(s, positions)

        def orientation(t):
            return spline(t).as_matrix(), spline(t, 1)

    elif interpolation == "quaternion":
        quats = frames.as_quat()
        for k in range(1, len(quats)):
            if quats[k] @ quats[k - 1] < 0:
                quats[k] = -quats[k]
        cubic = CubicSpline(s, quats)
        path = CubicSpline(s, positions)

        def orientation(t):
            c, dc = cubic(t), cubic(t, 1)
            norm = np.linalg.norm(c, axis=-1)[..., None]
            q = c / norm
            dq = (dc - q * np.sum(q * dc, axis=-1)[..., None]) / norm
            v, w, dv, dw = q[..., :3], q[..., 3:], dq[..., :3], dq[..., 3:]
            return Rotation.from_quat(q.reshape(-1, 4)).as_matrix().reshape(
                q.shape[:-1] + (3, 3)
            ), 2 * (w * dv - dw * v - np.cross(v, dv))

    else:
        slerp = Slerp(s, frames)
        rates = (frames[:-1].inv() * frames[1:]).as_rotvec() / np.diff(s)[:, None]
        path = make_interp_spline(s, positions, k=1)

        def orientation(t):
            segment = np.clip(np.searchsorted(s, t, side="right") - 1, 0, len(s) - 2)
            return slerp(t).as_matrix(), rates[segment]

    speed = path.derivative()

    def rotation(t):
        return orientation(np.clip(t, 0.0, 1.0))[0][..., :n, :n]

    def rotation_rate(t):
        a, w = orientation(np.clip(t, 0.0, 1.0))
        return (a @ hat(w))[..., :n, :n]

    motion = TimeMotion(
        n,
        rotation,
        lambda t: path(np.clip(t, 0.0, 1.0)),
        rotation_rate,
        lambda t: speed(np.clip(t, 0.0, 1.0)),
        label=label,
        notes=tuple(notes),
        tolerance=tolerance,
    )
    return rebased(check_rigid(motion))


def load_keyframes(path: str | Path, interpolation: str = "spline") -> TimeMotion:
    """A keyframe CSV (one layout of :data:`LAYOUTS`, inferred from the row width)."""
    data, _ = read_table(path, LAYOUTS)
    label = str(path)
    times, width = data[:, 0], data.shape[1]
    n = 2 if width in (4, 7) else 3
    positions, rest = data[:, 1 : 1 + n], data[:, 1 + n :]
    if width == 4:
        given = {"angles": rest[:, 0]}
    elif width == 8:
        given = {"quaternions": rest}
    else:
        given = {"rotations": rest.reshape(-1, n, n)}
    return keyframe_motion(times, positions, interpolation=interpolation, label=label, **given)
