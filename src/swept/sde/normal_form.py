"""Normal form and classification of x' = Bx + b (docs/method.md §10; the paper's eqs. 3, 4).

n = 3: B = [w]x with w = (B32, B13, B21), omega = |w| = (B12^2 + B13^2 + B23^2)^(1/2). The
orthogonal R = [e1 e2 u], u = w / omega, gives R^T B R = Delta = [[0, -omega, 0], [omega, 0, 0],
[0, 0, 0]] and, with x = R y, y' = Delta y + c, c = R^T b. The axis L = {y1 = -c2/omega,
y2 = c1/omega} is, in world coordinates, the line through p = (w x b) / omega^2 (its point
nearest the origin) along u; the pitch is c3 / omega = u . b / omega.
n = 2: B = [[0, -beta], [beta, 0]]; beta = 0 is a translation along b, beta != 0 a rotation
about x* = (-b2, b1) / beta.
A non-autonomous motion has at each t the screw of the field X_sigma(., t) = B(t) x + d(t):
its instantaneous screw axis. In the plane, A(t) = Rot(alpha(t)) and the change of time
dtau/dt = alpha' makes y = x - xi autonomous, dy/dtau = J y, where alpha' != 0.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from swept.errors import MotionError
from swept.frame import complete_frame
from swept.sde.field import SweepField
from swept.sde.rotations import vee

KINDS = ("identity", "translation", "rotation", "twist", "general")


@dataclass(frozen=True, eq=False)
class ScrewForm:
    """The classification of x' = Bx + b; pitch is inf for a translation, nan for identity."""

    dim: int
    kind: str
    omega: float
    R: np.ndarray
    c: np.ndarray
    axis_point: np.ndarray | None
    axis_direction: np.ndarray | None
    pitch: float

    def __str__(self) -> str:
        if self.kind == "identity":
            return "identity (X_sigma = 0)"
        # screw_form gives every form but the identity its axis point and direction
        assert self.axis_point is not None and self.axis_direction is not None
        if self.kind == "translation":
            return f"translation along {np.round(self.axis_direction, 6).tolist()}"
        where = f"through {np.round(self.axis_point, 6).tolist()}"
        if self.dim == 2:
            centre = np.round(self.axis_point, 6).tolist()
            return f"rotation about x* = {centre}, omega = {self.omega:.6g}"
        along = f"along {np.round(self.axis_direction, 6).tolist()}"
        if self.kind == "rotation":
            return f"rotation about L {where} {along}, omega = {self.omega:.6g}"
        return f"twist along L {where} {along}, omega = {self.omega:.6g}, pitch = {self.pitch:.6g}"


def screw_form(big_b: np.ndarray, b: np.ndarray, tol: float = 1e-9) -> ScrewForm:
    """Classify x' = Bx + b (B skew, n = 2 or 3); sizes below tol * (1 + |B| + |b|) are 0.

    Parameters
    ----------
    big_b : (n, n) float array
        The skew-symmetric B.
    b : (n,) float array
        The constant term.
    tol : float, default 1e-9
        Relative size below which the angular velocity, or the advance along the axis,
        is zero.

    Returns
    -------
    ScrewForm
        ``kind`` ("identity", "translation", "rotation" or "twist"), the angular speed
        ``omega``, the (n,) ``axis_point`` and unit ``axis_direction`` (None for the
        identity), the ``pitch`` (advance per radian: 0 for a rotation, inf for a
        translation), and the frame ``R`` with ``c = R^T b``.

    Examples
    --------
    >>> import numpy as np
    >>> from swept.sde import screw_form
    >>> turn = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    >>> print(screw_form(turn, np.array([0.0, 2.0, 0.5])))
    twist along L through [-2.0, 0.0, 0.0] along [0.0, 0.0, 1.0], omega = 1, pitch = 0.5
    >>> screw_form(np.zeros((3, 3)), np.array([0.0, 0.0, 2.0])).kind
    'translation'
    """
    big_b, b = np.asarray(big_b, dtype=float), np.asarray(b, dtype=float)
    n = len(b)
    zero = tol * (1.0 + np.abs(big_b).max() + np.abs(b).max())
    speed = float(np.linalg.norm(b))
    w = vee(big_b) if n == 3 else np.array([0.0, 0.0, big_b[1, 0]])
    omega = float(np.linalg.norm(w))
    if omega <= zero:
        if speed <= zero:
            return ScrewForm(n, "identity", 0.0, np.eye(n), b, None, None, math.nan)
        return ScrewForm(n, "translation", 0.0, np.eye(n), b, np.zeros(n), b / speed, math.inf)
    if n == 2:
        beta = big_b[1, 0]
        point = np.array([-b[1], b[0]]) / beta
        return ScrewForm(2, "rotation", omega, np.eye(2), b, point, np.sign(w), 0.0)
    u = w / omega
    rotation = complete_frame(u)
    c = rotation.T @ b
    point = np.cross(w, b) / omega**2
    kind = "rotation" if abs(c[2]) <= zero else "twist"
    pitch = 0.0 if kind == "rotation" else float(c[2] / omega)
    return ScrewForm(3, kind, omega, rotation, c, point, u, pitch)


def instantaneous_screws(
    field: SweepField, times: np.ndarray, tol: float | None = None
) -> tuple[tuple[float, ScrewForm], ...]:
    """The screw of X_sigma(., t) = B(t) x + d(t) at each time: the instantaneous screw axis."""
    tol = field.motion.tolerance if tol is None else tol
    times = np.asarray(times, dtype=float)
    big_b, d = field.B(times), field.d(times)
    return tuple(
        (float(t), screw_form(bb, dd, tol)) for t, bb, dd in zip(times, big_b, d, strict=True)
    )


@dataclass(frozen=True, eq=False)
class TimeChange:
    """tau = alpha(t) - alpha(0), dtau/dt = alpha'(t), valid on the intervals where alpha' != 0."""

    rate: str
    alpha: Callable[[np.ndarray], np.ndarray]
    intervals: tuple[tuple[float, float], ...]
    total: float

    def __str__(self) -> str:
        spans = ", ".join(f"[{a:.4g}, {b:.4g}]" for a, b in self.intervals) or "none"
        return (
            f"dtau/dt = alpha'(t) = {self.rate}; alpha' != 0 on {spans}; tau(1) = {self.total:.6g}"
        )


def planar_time_change(
    field: SweepField, tol: float | None = None, count: int = 1025
) -> TimeChange:
    """The change of time of B.3 for a planar motion: alpha' = B21, alpha from A = Rot(alpha)."""
    if field.dim != 2:
        raise MotionError("the change of time of B.3 is for planar motions")
    tol = field.motion.tolerance if tol is None else tol
    grid = np.linspace(0.0, 1.0, count)
    a = field.motion.rotation(grid)
    angles = np.unwrap(np.arctan2(a[:, 1, 0], a[:, 0, 0]))
    angles -= angles[0]

    def alpha(t: np.ndarray) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        guess = np.interp(t, grid, angles)
        r = field.motion.rotation(np.atleast_1d(t)).reshape(t.shape + (2, 2))
        wrapped = np.arctan2(r[..., 1, 0], r[..., 0, 0]) - guess
        return guess + (wrapped + np.pi) % (2 * np.pi) - np.pi

    rate = field.B(grid)[:, 1, 0]
    sign = np.where(np.abs(rate) > tol * (1.0 + np.abs(rate).max()), np.sign(rate), 0.0)

    def crossing(i: int) -> float:
        """Where alpha' vanishes between grid[i] and grid[i + 1] (linear interpolation)."""
        if sign[i] == 0 or sign[i + 1] == 0:
            return float(grid[i + 1] if sign[i] == 0 else grid[i])
        return float(grid[i] + (grid[i + 1] - grid[i]) * rate[i] / (rate[i] - rate[i + 1]))

    intervals, k = [], 0
    while k < count:
        j = k
        while j + 1 < count and sign[j + 1] == sign[k]:
            j += 1
        if sign[k] != 0:
            lo = float(grid[0]) if k == 0 else crossing(k - 1)
            hi = float(grid[-1]) if j == count - 1 else crossing(j)
            intervals.append((lo, hi))
        k = j + 1
    text = str(field.symbolic[0][1, 0]) if field.symbolic is not None else "numeric"
    return TimeChange(text, alpha, tuple(intervals), float(alpha(np.array(1.0))))
