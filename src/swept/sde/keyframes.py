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

A keyframe CSV names its columns in a header row, read by name in any order: ``t``, the
position ``x y z`` and one rotation form, the quaternion ``qx qy qz qw`` (which of its
columns is the scalar is then never a guess), the rotation vector ``rx ry rz`` (axis times
angle, radians) or the matrix ``r11 ... r33``; in the plane ``t x y`` with ``angle`` or
``r11 r12 r21 r22``.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicSpline, make_interp_spline
from scipy.spatial.transform import Rotation, RotationSpline, Slerp

from swept.errors import ArgumentError, MotionError
from swept.expr import MAX_MAGNITUDE
from swept.sde.motion import TimeMotion, check_rigid, rebased
from swept.sde.rotations import embed_planar, hat, nearest_rotation
from swept.sde.table import read_named_table

QUATERNION_ORDER = "scalar-last (x, y, z, w), as scipy.spatial.transform.Rotation"
WARN_TOL = 1e-6
ERROR_TOL = 1e-2
INTERPOLATIONS = ("spline", "quaternion", "slerp")
ROTATIONS: dict[int, dict[str, tuple[str, ...]]] = {
    3: {
        "quaternions": ("qx", "qy", "qz", "qw"),
        "rotvec": ("rx", "ry", "rz"),
        "rotations": tuple(f"r{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)),
    },
    2: {"angles": ("angle",), "rotations": ("r11", "r12", "r21", "r22")},
}
HEADERS = (
    " | ".join(
        ",".join(("t", "x", "y", *(("z",) if n == 3 else ()), *columns))
        for n in (3, 2)
        for columns in ROTATIONS[n].values()
    )
    + " (any column order)"
)


def checked_times(times: np.ndarray, label: str, what: str = "keyframes") -> np.ndarray:
    """At least two strictly increasing finite times."""
    times = np.asarray(times, dtype=float).ravel()
    if len(times) < 2:
        raise MotionError(f"{label}: {len(times)} {what}; at least two are needed")
    if not np.isfinite(times).all():
        raise MotionError(f"{label}: the times are not all finite")
    bad = np.flatnonzero(np.diff(times) <= 0)
    if bad.size:
        k = bad[0] + 1
        raise MotionError(
            f"{label}: times not increasing: t = {times[k]:g} at row {k + 1} after {times[k - 1]:g}"
        )
    return times


def _projected(
    matrices: np.ndarray, distance: np.ndarray, label: str, norms: np.ndarray | None = None
) -> np.ndarray:
    """Enforce the SO(n) tolerances on keyframe rotations already projected (``norms``: of
    the quaternions they came from, whose distance is |norm - 1|)."""
    k = int(distance.argmax())
    if norms is not None:
        off, fix = f"quaternion norm {norms[k]:.6g}, not 1", "normalised"
    else:
        off, fix = f"{distance[k]:.3g} from SO(n)", "projected onto the nearest rotation"
    if distance[k] > ERROR_TOL:
        raise MotionError(
            f"{label}: keyframe {k + 1} is not a rotation ({off}; more than {ERROR_TOL:g} off)"
        )
    if distance[k] > WARN_TOL:
        warnings.warn(f"{label}: keyframe {k + 1}: {off}; {fix}", stacklevel=3)
    return matrices


def _rotations(n, count, rotations, quaternions, angles, label) -> np.ndarray:
    given = [x is not None for x in (rotations, quaternions, angles)]
    if sum(given) != 1:
        raise MotionError(f"{label}: give exactly one of rotations, quaternions or angles")
    if quaternions is not None:
        q = np.asarray(quaternions, dtype=float)
        if n != 3 or q.shape != (count, 4):
            raise MotionError(f"{label}: quaternions need 3-D positions and shape ({count}, 4)")
        norm = np.linalg.norm(q, axis=1)
        if (norm == 0).any():
            raise MotionError(f"{label}: keyframe {int(np.argmin(norm)) + 1}: zero quaternion")
        matrices = Rotation.from_quat(q / norm[:, None]).as_matrix()
        return _projected(matrices, np.abs(norm - 1.0), label, norm)
    if angles is not None:
        theta = np.asarray(angles, dtype=float)
        if n != 2 or theta.shape != (count,):
            raise MotionError(f"{label}: angles need 2-D positions and shape ({count},)")
        c, s = np.cos(theta), np.sin(theta)
        return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)
    m = np.asarray(rotations, dtype=float)
    if m.shape != (count, n, n):
        raise MotionError(f"{label}: rotations must have shape ({count}, {n}, {n}), got {m.shape}")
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
    """The motion through the keyframes (xi_k, A_k) at times t_k, re-based to sigma_0 = id.

    Parameters
    ----------
    times : (k,) float array
        Strictly increasing, k >= 2; mapped affinely onto [0, 1].
    positions : (k, n) float array
        xi_k, n = 2 or 3.
    rotations : (k, n, n) float array, optional
        A_k (projected onto the nearest rotations); give this or one of the next two.
    quaternions : (k, 4) float array, optional
        Scalar last (x, y, z, w), 3-D only.
    angles : (k,) float array, optional
        Planar angles in radians, 2-D only.
    interpolation : {"spline", "quaternion", "slerp"}
        A rotation spline (C^2), cubic splines of the quaternions, or piecewise geodesics
        with a linear path.
    label : str, default "<keyframes>"
        The motion's name in messages and reports.
    tolerance : float, default 1e-7
        The size below which a derived quantity counts as zero.

    Returns
    -------
    TimeMotion
        Re-based to sigma_0 = identity (``start`` keeps the first keyframe's pose).

    Raises
    ------
    ArgumentError
        ``interpolation`` is not one of the three.
    MotionError
        Fewer than two times, times not increasing or not finite, arrays of the wrong shape,
        not exactly one of rotations, quaternions and angles, or a keyframe more than 1e-2
        from a rotation.

    Examples
    --------
    >>> import numpy as np
    >>> from swept.sde import keyframe_motion
    >>> motion = keyframe_motion(
    ...     np.array([0.0, 1.0, 2.0]),
    ...     np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]),
    ...     angles=np.zeros(3),
    ... )
    >>> motion.notes
    ('times [0, 2] mapped onto [0, 1]',)
    >>> motion.apply(np.array([[0.0, 1.0]]), 0.5).round(12) + 0.0
    array([[1., 1.]])
    >>> keyframe_motion(np.array([0.0, 0.0]), np.zeros((2, 2)), angles=np.zeros(2))
    Traceback (most recent call last):
        ...
    swept.errors.MotionError: <keyframes>: times not increasing: t = 0 at row 2 after 0
    """
    if interpolation not in INTERPOLATIONS:
        raise ArgumentError(f"interpolation must be one of {INTERPOLATIONS}, got {interpolation!r}")
    times = checked_times(times, label)
    positions = np.asarray(positions, dtype=float)
    if positions.ndim != 2 or positions.shape[0] != len(times) or positions.shape[1] not in (2, 3):
        raise MotionError(f"{label}: positions must have shape ({len(times)}, 2 or 3)")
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


@dataclass(frozen=True, eq=False)
class KeyframeTable:
    """A keyframe CSV read by its column names: what :func:`keyframe_motion` takes."""

    label: str
    columns: tuple[str, ...]
    times: np.ndarray
    positions: np.ndarray
    rotation: dict[str, np.ndarray]  # one keyword of keyframe_motion: its values

    def motion(self, interpolation: str = "spline") -> TimeMotion:
        # the three forms by name (rotation holds one of them, the others are None): a
        # **dict[str, ndarray] would type every keyword of keyframe_motion as an array
        forms = self._forms()
        return keyframe_motion(
            self.times,
            self.positions,
            rotations=forms["rotations"],
            quaternions=forms["quaternions"],
            angles=forms["angles"],
            interpolation=interpolation,
            label=self.label,
        )

    def poses(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(times, (n, 3, 3) rotations, (n, 3) positions): the keyframes themselves, checked
        as :func:`keyframe_motion` checks them (times increasing, rotations within the SO(n)
        tolerances); planar ones as rotations about z in the plane z = 0."""
        times = checked_times(self.times, self.label)
        n = self.positions.shape[1]
        matrices = _rotations(n, len(times), label=self.label, **self._forms())
        if n == 3:
            return times, matrices, self.positions
        flat = np.column_stack([self.positions, np.zeros(len(times))])
        return times, embed_planar(matrices), flat

    def _forms(self) -> dict[str, np.ndarray | None]:
        forms: dict[str, np.ndarray | None] = dict.fromkeys(("rotations", "quaternions", "angles"))
        return {**forms, **self.rotation}


def rotation_form(names: Sequence[str], label: str) -> tuple[int, str, tuple[str, ...]]:
    """(dimension, keyword of :func:`keyframe_motion`, its columns) for a header's names;
    a SpecError listing :data:`HEADERS` for any other set of names."""
    given = set(names)
    n = 3 if "z" in given else 2
    forms = [(key, c) for key, c in ROTATIONS[n].items() if set(c) <= given]
    problem = None
    if len(forms) != 1:
        problem = "two rotation forms" if forms else "no rotation columns"
    else:
        expected = {"t", *("x", "y", "z")[:n], *forms[0][1]}
        unknown, missing = sorted(given - expected), sorted(expected - given)
        if unknown or missing:
            problem = (
                f"unknown column {unknown[0]!r}" if unknown else f"missing column {missing[0]!r}"
            )
    if problem is not None:
        raise MotionError(f"{label}: the header has {problem}; accepted headers: {HEADERS}")
    return n, *forms[0]


def read_keyframes(path: str | Path) -> KeyframeTable:
    """The keyframes of a CSV file with a header of :data:`HEADERS` (see the module)."""
    label = str(path)
    columns = read_named_table(path, HEADERS, lambda names: rotation_form(names, label))
    n, key, rotation_columns = rotation_form(list(columns), label)
    everything = np.column_stack(list(columns.values()))
    bad = ~(np.abs(everything) <= MAX_MAGNITUDE)
    if bad.any():
        row, column = np.argwhere(bad)[0]
        raise MotionError(
            f"{label}: data row {row + 1}, column {list(columns)[column]!r}: beyond "
            f"{MAX_MAGNITUDE:g} in magnitude"
        )
    values = np.column_stack([columns[c] for c in rotation_columns])
    if key == "rotvec":
        key, values = "rotations", Rotation.from_rotvec(values).as_matrix()
    elif key == "rotations":
        values = values.reshape(-1, n, n)
    elif key == "angles":
        values = values[:, 0]
    positions = np.column_stack([columns[a] for a in ("x", "y", "z")[:n]])
    return KeyframeTable(label, tuple(columns), columns["t"], positions, {key: values})


def load_keyframes(path: str | Path, interpolation: str = "spline") -> TimeMotion:
    """The motion of a keyframe CSV (see :func:`read_keyframes`)."""
    return read_keyframes(path).motion(interpolation)
