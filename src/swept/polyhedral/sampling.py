"""Any rigid motion of one parameter as constant-twist segments, within a stated bound.

A motion that is not a screw (an arm's joints turning at once, a 5-axis tool tilting while
its tip moves) is bisected until Chasles' screw between the poses at the ends of every
sub-interval stays within a ``budget`` of the true pose for every point of the body: the
bound is ``|dx| + R angle(R_screw^T R_true)`` (R the body's radius about its frame origin),
taken at check times dense enough that a point moving at the speed bound
``(|v| + |omega| R)_true + (|v| + |omega| R)_screw`` (Blackmore and Leu's sweep vector
field, at those times) moves at most half the budget in half their spacing. The sweep of
the screws is then within that bound of the true one (Hausdorff).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from swept.polyhedral.screw import ScrewSegment, screw_between

FRACTION = 0.25  # of the chordal tolerance: the screws' distance from the true motion
COARSE = 16  # sub-intervals of the first estimate of a sub-interval's speed
MAX_CHECKS = 200_000  # check times in one sub-interval; a faster one is bisected instead
MAX_DEPTH = 14  # bisections of one interval before the motion is refused
STEP = 1e-6  # of a sub-interval: the central differences of the true speed

Poses = tuple[np.ndarray, np.ndarray]  # (n, 3, 3) rotations, (n, 3) translations
PoseFunction = Callable[[np.ndarray], Poses]
"""u (n,) -> the true poses (body point p -> R p + x) at those fractions of the motion; it
must accept fractions a little outside [0, 1] (the speed's central differences), continuing
the motion smoothly there."""


def sampled_screws(
    motion: PoseFunction,
    radius: float,
    budget: float,
    refuse: Callable[[float, float], Exception],
) -> list[tuple[float, ScrewSegment, float]]:
    """(start fraction, screw, bound) covering [0, 1] in order, each screw within
    ``budget`` of ``motion`` for every point within ``radius`` of the body's origin;
    ``refuse(a, b)`` is raised for a sub-interval [a, b] still too far after MAX_DEPTH
    bisections."""
    return _refined(motion, 0.0, 1.0, radius, budget, 0, refuse)


def _refined(
    motion: PoseFunction,
    a: float,
    b: float,
    radius: float,
    budget: float,
    depth: int,
    refuse: Callable[[float, float], Exception],
) -> list[tuple[float, ScrewSegment, float]]:
    segment, bound = _screw(motion, a, b, radius, budget)
    if bound <= budget:
        return [(a, segment, bound)]
    if depth >= MAX_DEPTH:
        raise refuse(a, b)
    middle = (a + b) / 2
    return _refined(motion, a, middle, radius, budget, depth + 1, refuse) + _refined(
        motion, middle, b, radius, budget, depth + 1, refuse
    )


def _screw(
    motion: PoseFunction, a: float, b: float, radius: float, budget: float
) -> tuple[ScrewSegment, float]:
    """Chasles' screw between the poses at a and b, and the largest distance of a point
    of the body from its true pose over [a, b] (infinite where more than MAX_CHECKS check
    times would be needed)."""

    def true(s: np.ndarray) -> Poses:
        return motion(a + s * (b - a))

    (ra, rb), (xa, xb) = true(np.array([0.0, 1.0]))
    segment = screw_between(ra, xa, rb, xb)
    screw_speed = float(segment.speed(np.zeros((1, 3)))[0]) + segment.angle * radius
    rough = _speed(true, np.linspace(0, 1, COARSE + 1), radius).max() + screw_speed
    checks = max(COARSE, math.ceil(rough / budget))
    if checks > MAX_CHECKS:
        return segment, math.inf
    s = np.linspace(0, 1, checks + 1)
    rotation, shift = true(s)
    screwed, moved = segment.pose(s)
    error = np.linalg.norm(shift - moved, axis=1) + radius * turn_between(rotation, screwed)
    speed = max(rough, _speed(true, s, radius).max() + screw_speed)
    return segment, float(error.max() + speed / (2 * checks))


def _speed(true: PoseFunction, s: np.ndarray, radius: float) -> np.ndarray:
    """|v| + |omega| R per unit of the sub-interval at its fractions ``s`` (central
    differences of the true motion)."""
    (r0, x0), (r1, x1) = true(s - STEP), true(s + STEP)
    return (np.linalg.norm(x1 - x0, axis=1) + radius * turn_between(r0, r1)) / (2 * STEP)


def turn_between(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """(n,) the angle of first^T second for (n, 3, 3) rotations, from the Frobenius
    distance ``|A - B| = 2 sqrt(2) sin(angle / 2)`` (well conditioned at small angles)."""
    distance = np.linalg.norm(first - second, axis=(1, 2)) / (2 * math.sqrt(2))
    return 2 * np.arcsin(np.clip(distance, 0.0, 1.0))
