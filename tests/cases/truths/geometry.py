"""Plain NumPy geometry for the truths, written without any of swept's code.

Rigid motions, standard Denavit-Hartenberg products, planar two-link inverse kinematics,
angle ranges taken modulo 2 pi, arcs on a circle and unions of intervals: the pieces the
membership tests and volume estimators of :mod:`cases.truths.models` are made of.
"""

from __future__ import annotations

import numpy as np

TAU = 2 * np.pi
ANGLE_SLACK = 1e-12  # radians: a joint exactly at its limit counts as inside


def rotation_matrices(axis, angle) -> np.ndarray:
    """Rodrigues: (N, 3, 3) rotations by ``angle`` (N,) about the unit ``axis``."""
    k = np.asarray(axis, dtype=float)
    k = k / np.linalg.norm(k)
    angle = np.atleast_1d(np.asarray(angle, dtype=float))
    c, s = np.cos(angle)[:, None, None], np.sin(angle)[:, None, None]
    cross = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return c * np.eye(3) + s * cross + (1 - c) * np.outer(k, k)


def rotate(points, axis, angle, origin=(0.0, 0.0, 0.0)) -> np.ndarray:
    """Each point (N, 3) turned by its own angle (N,) about the line ``origin + t axis``."""
    origin = np.asarray(origin, dtype=float)
    r = rotation_matrices(axis, angle)
    return np.einsum("nij,nj->ni", r, np.asarray(points, dtype=float) - origin) + origin


def dh_matrices(theta, d, a, alpha) -> np.ndarray:
    """(N, 4, 4) standard DH transforms Rot_z(theta) Trans_z(d) Trans_x(a) Rot_x(alpha)."""
    theta, d, a, alpha = np.broadcast_arrays(
        *(np.atleast_1d(np.asarray(v, float)) for v in (theta, d, a, alpha))
    )
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    m = np.zeros(theta.shape + (4, 4))
    m[..., 0, :] = np.stack([ct, -st * ca, st * sa, a * ct], -1)
    m[..., 1, :] = np.stack([st, ct * ca, -ct * sa, a * st], -1)
    m[..., 2, :] = np.stack([np.zeros_like(ct), sa, ca, d], -1)
    m[..., 3, 3] = 1.0
    return m


def in_range_mod(angle, lo: float, hi: float) -> np.ndarray:
    """Whether some ``angle + 2 pi k`` (k integer) lies in [lo, hi]."""
    angle = np.asarray(angle, dtype=float)
    k = np.ceil((lo - ANGLE_SLACK - angle) / TAU)
    return angle + TAU * k <= hi + ANGLE_SLACK


def closest_in_range_mod(angle, lo: float, hi: float) -> np.ndarray:
    """cos of the smallest rotation taking ``angle`` into [lo, hi] modulo 2 pi: the largest
    cos(angle - v) over v in [lo, hi]."""
    inside = in_range_mod(angle, lo, hi)
    best = np.maximum(np.cos(angle - lo), np.cos(angle - hi))
    return np.where(inside, 1.0, best)


def two_arcs_union(start1, start2, length: float) -> np.ndarray:
    """Measure of the union of the arcs [start_i, start_i + length] on the circle."""
    if length >= TAU:
        return np.full(np.shape(start1), TAU)
    delta = np.mod(np.asarray(start2) - np.asarray(start1), TAU)
    overlap = np.maximum(0.0, length - delta) + np.maximum(0.0, length + delta - TAU)
    return np.minimum(TAU, 2 * length - overlap)


def arc_coverage(starts, present, length: float) -> np.ndarray:
    """Measure of the union of the present ones of two arcs of the same ``length``.

    ``starts`` and ``present`` are pairs of (N,) arrays."""
    (s1, s2), (p1, p2) = starts, present
    one = min(length, TAU)
    both = two_arcs_union(s1, s2, length)
    return np.where(p1 & p2, both, np.where(p1 | p2, one, 0.0))


def union_length(lo: np.ndarray, hi: np.ndarray, valid: np.ndarray) -> np.ndarray:
    """Total length of the union of intervals [lo_k, hi_k] (arrays (K, N); ``valid`` marks
    the ones that exist), for each of the N columns."""
    lo = np.where(valid, lo, np.inf)
    hi = np.where(valid, hi, -np.inf)
    order = np.argsort(lo, axis=0)
    lo = np.take_along_axis(lo, order, 0)
    hi = np.take_along_axis(hi, order, 0)
    total = np.zeros(lo.shape[1])
    reach = np.full(lo.shape[1], -np.inf)
    for k in range(lo.shape[0]):
        ok = np.isfinite(lo[k])
        start = np.maximum(lo[k], reach)
        total += np.where(ok, np.maximum(0.0, hi[k] - start), 0.0)
        reach = np.where(ok, np.maximum(reach, hi[k]), reach)
    return total


def planar_two_link(px, py, a: float, b: float):
    """Both solutions of a e(t) + b e(t + g) = (px, py), a, b > 0.

    Returns ``reachable`` (N,) and the pairs (t, g) for g = +acos and g = -acos."""
    c = (px**2 + py**2 - a**2 - b**2) / (2 * a * b)
    reachable = np.abs(c) <= 1 + 1e-14
    gamma = np.arccos(np.clip(c, -1, 1))
    out = []
    for g in (gamma, -gamma):
        t = np.arctan2(py, px) - np.arctan2(b * np.sin(g), a + b * np.cos(g))
        out.append((t, g))
    return reachable, out


def point_segment_distance2(px, py, ax, ay, bx, by) -> np.ndarray:
    """Squared distance in the plane from points to the segment [A, B]."""
    dx, dy = bx - ax, by - ay
    t = np.clip(((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy), 0, 1)
    return (px - ax - t * dx) ** 2 + (py - ay - t * dy) ** 2


def maximise_concave(derivative, lo, hi, iterations: int = 80) -> np.ndarray:
    """argmax over [lo, hi] of a concave function given its (decreasing) derivative, by
    bisection (elementwise; ``derivative`` takes an array of points)."""
    lo, hi = np.array(lo, dtype=float), np.array(hi, dtype=float)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        rising = derivative(mid) > 0
        lo = np.where(rising, mid, lo)
        hi = np.where(rising, hi, mid)
    return 0.5 * (lo + hi)
