"""Any rigid motion of one parameter as constant-twist segments, within a stated bound.

A motion that is not a screw (an arm's joints turning at once, a 5-axis tool tilting while
its tip moves) is cut until Chasles' screw between the poses at the ends of every
sub-interval stays within a ``budget`` of the true pose for every point of the body. The
distance at one time is ``max |(R_true - R_screw) p + (x_true - x_screw)|`` over the body's
points p: an affine map of p, so over a mesh its largest norm is at a vertex of the convex
hull, over a ball of radius R about the frame's origin at most ``|dx| + R |dR|`` (the
spectral norm). It is evaluated at check times, and between two of them it cannot exceed
their mean by more than half their spacing times the largest relative speed of a point,
``max |(dR_true - dR_screw) p + (dx_true - dx_screw)|`` per unit of the sub-interval (its
derivative, the difference of the two motions' sweep vector fields, Blackmore and Leu):
small where the screw follows the motion, where the sum of the two speeds would be twice
the speed. The speed is taken by central differences at the check times, which are
spaced so that its share of the bound is at most 1/SPACING of the budget. The sweep of
the screws is then within the bound of the true one (Hausdorff).

The sub-intervals are marched from the start, each tried at the length the last one's
distance asks for (a screw's distance from a smooth motion falls as the square of its
length), so that they land near the budget rather than, as halving does, anywhere
between a quarter of it and all of it.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from swept.polyhedral.screw import ScrewSegment, screw_between

FRACTION = 0.25  # of the chordal tolerance: the screws' distance from the true motion
COARSE = 16  # sub-intervals of the first estimate of a sub-interval's relative speed
SPACING = 8  # the relative speed's share of the bound: at most budget / SPACING
AIM = 0.8  # of the budget: where the next sub-interval's distance is aimed
GROWTH = 2.0  # the most one sub-interval is longer than the last
SHRINK = 0.7  # the most a missed sub-interval is kept of, tried again
MAX_CHECKS = 200_000  # check times in one sub-interval; a faster one is cut instead
MAX_DEPTH = 14  # a sub-interval shorter than 2^-MAX_DEPTH of the motion is refused
STEP = 1e-6  # of a sub-interval: the central differences of the speeds
CHUNK = 1 << 18  # (time, point) pairs placed at once

Poses = tuple[np.ndarray, np.ndarray]  # (n, 3, 3) rotations, (n, 3) translations
PoseFunction = Callable[[np.ndarray], Poses]
"""u (n,) -> the true poses (body point p -> R p + x) at those fractions of the motion; it
must accept fractions a little outside [0, 1] (the speed's central differences), continuing
the motion smoothly there."""
Reach = float | np.ndarray
"""The body: a radius about its frame's origin, or (m, 3) points whose convex hull holds it
(a mesh's hull vertices)."""


def sampled_screws(
    motion: PoseFunction,
    body: Reach,
    budget: float,
    refuse: Callable[[float, float], Exception],
) -> list[tuple[float, ScrewSegment, float]]:
    """(start fraction, screw, bound) covering [0, 1] in order, each screw within
    ``budget`` of ``motion`` for every point of ``body``; ``refuse(a, b)`` is raised for
    a sub-interval [a, b] still too far when shorter than 2^-MAX_DEPTH.

    The sub-intervals are marched from 0, each tried at a length from the last one's
    distance (it falls as the square of the length: aimed at AIM of the budget, at most
    twice the last length), shortened so on a miss."""
    found: list[tuple[float, ScrewSegment, float]] = []
    a, length = 0.0, 1.0
    while a < 1.0:
        b = 1.0 if a + length >= 1.0 - 2.0**-MAX_DEPTH else a + length
        segment, bound = _screw(motion, a, b, body, budget)
        scale = math.sqrt(AIM * budget / bound) if bound > 0 else GROWTH
        if bound <= budget:
            found.append((a, segment, bound))
            a, length = b, (b - a) * min(GROWTH, max(1.0, scale))
            continue
        if b - a < 2.0**-MAX_DEPTH:
            raise refuse(a, b)
        length = (b - a) * min(SHRINK, scale)
    return found


def _screw(
    motion: PoseFunction, a: float, b: float, body: Reach, budget: float
) -> tuple[ScrewSegment, float]:
    """Chasles' screw between the poses at a and b, and the largest distance of a point
    of the body from its true pose over [a, b], or where that is over the ``budget``, a
    lower bound of it that is (infinite where more than MAX_CHECKS check times would be
    needed)."""

    def true(s: np.ndarray) -> Poses:
        return motion(a + s * (b - a))

    (ra, rb), (xa, xb) = true(np.array([0.0, 1.0]))
    segment = screw_between(ra, xa, rb, xb)
    s = np.linspace(0, 1, COARSE + 1)
    error = _distance(true, segment, s, body)
    if error.max() > budget:
        return segment, float(error.max())
    speed = _relative_speed(true, segment, s, body).max()
    checks = max(COARSE, math.ceil(SPACING * speed / (2 * budget)))
    if checks > MAX_CHECKS:
        return segment, math.inf
    if checks > COARSE:
        s = np.linspace(0, 1, checks + 1)
        error = _distance(true, segment, s, body)
        speed = max(speed, _relative_speed(true, segment, s, body).max())
    return segment, float(((error[1:] + error[:-1]) / 2).max() + speed / (2 * checks))


def _distance(true: PoseFunction, segment: ScrewSegment, s: np.ndarray, body: Reach) -> np.ndarray:
    """The largest distance of a body point from its true pose on the screw, at ``s``."""
    rotation, shift = true(s)
    screwed, moved = segment.pose(s)
    return spread(rotation - screwed, shift - moved, body)


def _relative_speed(
    true: PoseFunction, segment: ScrewSegment, s: np.ndarray, body: Reach
) -> np.ndarray:
    """The largest speed of a body point on the true motion relative to the screw, per
    unit of the sub-interval, at its fractions ``s`` (central differences of both)."""
    (r0, x0), (r1, x1) = true(s - STEP), true(s + STEP)
    (q0, y0), (q1, y1) = segment.pose(s - STEP), segment.pose(s + STEP)
    return spread((r1 - r0) - (q1 - q0), (x1 - x0) - (y1 - y0), body) / (2 * STEP)


def spread(linear: np.ndarray, offset: np.ndarray, body: Reach) -> np.ndarray:
    """(n,) the largest ``|A p + d|`` over the body's points p, for (n, 3, 3) A and (n, 3)
    d: at a hull vertex for points (a convex function of p), at most ``|d| + R |A|`` (the
    spectral norm) for a ball of radius R."""
    if np.ndim(body) == 0:
        norm = np.linalg.norm(linear, ord=2, axis=(1, 2))
        return np.linalg.norm(offset, axis=1) + float(body) * norm
    points = np.asarray(body, dtype=float)
    rows = max(1, CHUNK // len(points))
    out = np.empty(len(offset))
    for start in range(0, len(offset), rows):
        part = slice(start, start + rows)
        moved = np.einsum("nij,kj->nki", linear[part], points) + offset[part, None]
        out[part] = np.linalg.norm(moved, axis=2).max(axis=1)
    return out
