"""A rigid motion of constant twist: ``M(t) = P E(t)``, t in [0, 1], ``E(t) = exp(t xi)``.

``P`` is the pose at the start (x -> R0 x + x0) and ``xi = (omega, v0)`` the twist in P's
frame: the velocity of a point x of the body is ``omega × x + v0`` at every time (a
one-parameter subgroup), so the flow is a screw about the axis through
``c = omega × v0 / |omega|²`` along ``omega``, turning by ``|omega|`` and advancing
``v0 · omega / |omega|`` over the segment (a translation by v0 when omega = 0). That a
face's normal speed is the same affine function of the point at every time is what makes
the fold of each face a fixed straight line (:mod:`swept.polyhedral.faces`), and that
every point moves at a constant speed along its helix is what bounds the membership
test's search over the time (:mod:`swept.polyhedral.membership`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from swept.frame import rotate

STILL = 1e-12  # a turn (radians) below this is none: the segment is a translation
SAME = 1e-9  # twists and poses equal to this (of their size) continue one screw


def matrix(axis: np.ndarray, angle: float | np.ndarray) -> np.ndarray:
    """The 3x3 rotation about the unit ``axis`` by ``angle`` (exactly I at angle 0); (n, 3, 3)
    for n angles."""
    frames = np.broadcast_to(np.eye(3), (*np.shape(angle), 3, 3))
    return np.swapaxes(rotate(frames, axis, angle), -1, -2)


@dataclass(frozen=True, eq=False)
class ScrewSegment:
    """``M(t) = P E(t)`` for t in [0, 1]: start pose (``rotation``, ``translation``) and the
    twist (``omega``, ``velocity``) over the whole segment, in the start pose's frame."""

    rotation: np.ndarray  # (3, 3) R0
    translation: np.ndarray  # (3,) x0
    omega: np.ndarray  # (3,) the turn: axis times angle
    velocity: np.ndarray  # (3,) v0: the velocity of the body's origin

    @property
    def angle(self) -> float:
        """The turn over the segment, radians (0 for a translation)."""
        angle = float(np.linalg.norm(self.omega))
        return angle if angle > STILL else 0.0

    @property
    def axis(self) -> np.ndarray | None:
        """The unit axis (None for a translation)."""
        return self.omega / self.angle if self.angle else None

    @property
    def centre(self) -> np.ndarray:
        """The point of the axis nearest the body's origin (the origin for a translation)."""
        if not self.angle:
            return np.zeros(3)
        return np.cross(self.omega, self.velocity) / self.angle**2

    @property
    def advance(self) -> float:
        """How far the body moves along the axis over the segment (its translation's length
        for a translation)."""
        axis = self.axis
        return (
            float(self.velocity @ axis)
            if axis is not None
            else float(np.linalg.norm(self.velocity))
        )

    @property
    def still(self) -> bool:
        """No motion at all: the segment sweeps nothing."""
        return not self.angle and not np.any(self.velocity)

    def body(self, t: float | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """E(t) as (R, tau): x -> R x + tau in the start pose's frame; (n, 3, 3) and (n, 3)
        for n times (the arm's sub-sampling compares thousands of them)."""
        t = np.asarray(t, dtype=float)
        axis = self.axis
        if axis is None:
            return np.broadcast_to(np.eye(3), (*t.shape, 3, 3)), t[..., None] * self.velocity
        r = matrix(axis, t * self.angle)
        advance = (t * (self.velocity @ axis))[..., None] * axis
        return r, (np.eye(3) - r) @ self.centre + advance

    def pose(self, t: float | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """M(t) as (R, x): body point p -> R p + x in the world (stacked for n times)."""
        r, tau = self.body(t)
        return self.rotation @ r, tau @ self.rotation.T + self.translation

    def place(self, points: np.ndarray, t: float) -> np.ndarray:
        """(n, 3) body points at time t, in the world: P(E(t) p), E(0) the identity
        exactly (so that the start copy and the pieces' first layer agree to the bit)."""
        r, tau = self.body(t)
        moved = points @ r.T + tau if t else points
        return moved @ self.rotation.T + self.translation

    def start_frame(self, points: np.ndarray) -> np.ndarray:
        """World points in the start pose's frame: P^-1 y."""
        return (points - self.translation) @ self.rotation

    def back(self, points: np.ndarray, t: np.ndarray) -> np.ndarray:
        """E(t)^-1 z for (n, 3) points z of the start frame and (n,) times: where the body
        point is that M(t) carries to the world point P z."""
        axis = self.axis
        if axis is None:
            return points - t[:, None] * self.velocity
        c = self.centre
        shifted = points - c - (t * (self.velocity @ axis))[:, None] * axis
        return rotate(shifted, axis, -t * self.angle) + c

    def speed(self, points: np.ndarray) -> np.ndarray:
        """|d/dt E(t)^-1 z| for (n, 3) start-frame points: constant along each helix,
        sqrt(angle² r² + advance²), r the distance from the axis."""
        axis = self.axis
        if axis is None:
            return np.full(len(points), float(np.linalg.norm(self.velocity)))
        rel = points - self.centre
        radial = rel - (rel @ axis)[:, None] * axis
        return np.hypot(self.angle * np.linalg.norm(radial, axis=1), self.velocity @ axis)

    def describe(self) -> dict:
        """report.json's entry for the segment (axis and point in the start pose's frame)."""
        axis = self.axis
        return {
            "angle": self.angle,
            "axis": axis.tolist() if axis is not None else None,
            "point": self.centre.tolist() if axis is not None else None,
            "advance": self.advance,
        }


def screw_between(
    rotation: np.ndarray, translation: np.ndarray, rotation1: np.ndarray, translation1: np.ndarray
) -> ScrewSegment:
    """Chasles: the constant-twist motion from pose (R0, x0) to pose (R1, x1).

    The relative transform T = P0^-1 P1 = (R, d) turns by the angle of R's rotation vector
    (scipy, at most pi: the shorter turn) about its axis â and advances d·â along it; the
    axis passes through ``c = (d⊥ + cot(angle / 2) â × d⊥) / 2``, the solution in the plane
    normal to â of (I - R) c = d⊥.
    """
    r = rotation.T @ rotation1
    d = rotation.T @ (translation1 - translation)
    omega = Rotation.from_matrix(r).as_rotvec()
    angle = float(np.linalg.norm(omega))
    if angle <= STILL:
        return ScrewSegment(rotation, translation, np.zeros(3), d)
    axis = omega / angle
    along = (d @ axis) * axis
    across = d - along
    centre = (across + np.cross(axis, across) / math.tan(angle / 2)) / 2
    return ScrewSegment(rotation, translation, omega, np.cross(centre, omega) + along)


def joined(segments: Sequence[ScrewSegment]) -> tuple[ScrewSegment, ...]:
    """The segments, each run of consecutive ones that continue one screw made one: where
    a segment starts at the pose its predecessor ends at and has the same twist in its own
    start frame (the keyframes of a uniform screw), ``P E(1) E(t) = P exp((1 + t) xi)``, so
    a run of n is the first with n times its twist. Equal means to SAME of their size."""
    out: list[ScrewSegment] = []
    runs: list[int] = []
    for segment in segments:
        if out and _continues(out[-1], segment) and _same(out[-1], runs[-1], segment):
            first, count = out[-1], runs[-1]
            out[-1] = ScrewSegment(
                first.rotation,
                first.translation,
                first.omega / count * (count + 1),
                first.velocity / count * (count + 1),
            )
            runs[-1] = count + 1
            continue
        out.append(segment)
        runs.append(1)
    return tuple(out)


def _close(a: np.ndarray, b: np.ndarray, size: float) -> bool:
    return bool(np.abs(a - b).max() <= SAME * size)


def _continues(last: ScrewSegment, segment: ScrewSegment) -> bool:
    """``segment`` starts where ``last`` ends."""
    rotation, translation = last.pose(1.0)
    size = float(np.abs(translation).max() + np.abs(segment.translation).max())
    return _close(rotation, segment.rotation, 1.0) and _close(
        translation, segment.translation, size
    )


def _same(run: ScrewSegment, count: int, segment: ScrewSegment) -> bool:
    """``segment``'s twist is that of each of the ``count`` segments joined in ``run``."""
    omega, velocity = run.omega / count, run.velocity / count
    turn = float(np.abs(omega).max() + np.abs(segment.omega).max())
    speed = float(np.abs(velocity).max() + np.abs(segment.velocity).max())
    return _close(omega, segment.omega, turn) and _close(velocity, segment.velocity, speed)
