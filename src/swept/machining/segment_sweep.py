"""The region one tool move sweeps: a cutter K translated along a segment, an arc or a helix.

A 3-axis cutter keeps its orientation, so one move sweeps the Minkowski sum K + P of the
cutter (tip at the origin, axis +z, convex: :mod:`swept.machining.cutter`) and the tip's
path P. That gives exact answers where a general sweep has none:

* a segment s -> e: K + [s, e] = hull(K + s, K + e), of volume V(K) + |e - s| A_perp(u)
  (Cavalieri: each line parallel to u = (e - s) / |e - s| through K's projection meets the
  sum in a chord |e - s| longer than it meets K);
* an arc about the tool axis (normal +-z, no advance), centre c, radius rho0, turn phi: at
  height h the section of K is a disc of radius r(h), the nearest point of an arc to p is
  the point at p's angle when that angle is on the arc, else an end, so the section of the
  sweep is {dist(p, arc) <= r(h)} = (the annular sector |rho - rho0| <= r(h) over the
  turn) + (the two end discs), and the sweep is the meridian region
  {max(0, rho0 - r(h)) <= rho <= rho0 + r(h)} revolved by phi, united with K at both ends;
* any other arc or helix: chords. The sum is 1-Lipschitz in the Hausdorff distance, so
  d_H(K + polyline, K + path) <= d_H(polyline, path): the sagitta rho0 (1 - cos(dtheta / 2))
  for a planar arc; for a helix p(theta) = c + rho0 (cos, sin) + (advance theta / phi) n the
  axial part is linear in theta and interpolated exactly, the linear interpolant's error
  is <= (dtheta^2 / 8) max |p''| = rho0 dtheta^2 / 8.

Membership tests are exact (to rounding) for segments and planar arcs; for other arcs a
branch and bound over the arc parameter uses that theta -> sd(p - p(theta)) (sd the
cutter's signed distance) is Lipschitz with constant |p'| (:func:`in_arc_sweep`).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import manifold3d
import numpy as np
import trimesh

from swept.frame import complete_frame
from swept.machining.cutter import Cutter, arc_segments
from swept.mesh.manifold import trimesh_of, unite

GOLDEN_STEPS = 90  # golden-section steps: the bracket shrinks by 0.618^90 ~ 1.6e-19
SEARCH_RESOLUTION = 1e-6  # mm: the membership search's guarantee for arcs off the z axis
CHUNK = 1 << 21  # (point, interval) pairs evaluated at once by the search


def _vector(value, what: str) -> np.ndarray:
    out = np.asarray(value, dtype=float).reshape(-1)
    if out.shape != (3,) or not np.all(np.isfinite(out)):
        raise ValueError(f"{what}: must be 3 finite numbers, got {value!r}")
    return out


# -- segments ---------------------------------------------------------------------------


def line_sweep(cutter: Cutter, start, end, tolerance: float) -> trimesh.Trimesh:
    """The sweep of ``cutter`` along start -> end: the hull of its two copies, meshed with
    :meth:`Cutter.mesh` (inscribed, within ``tolerance``; the hull of sets within d of two
    sets is within d of their hull)."""
    s, e = _vector(start, "start"), _vector(end, "end")
    body = cutter.manifold(tolerance)
    if np.array_equal(s, e):
        return trimesh_of(body.translate(s))
    return trimesh_of(manifold3d.Manifold.batch_hull([body.translate(s), body.translate(e)]))


def line_sweep_volume(cutter: Cutter, start, end) -> float:
    """V(K + [s, e]) = V(K) + |e - s| A_perp(K, (e - s) / |e - s|)."""
    d = _vector(end, "end") - _vector(start, "start")
    length = float(np.linalg.norm(d))
    if length == 0:
        return cutter.volume
    return cutter.volume + length * cutter.projected_area(d / length)


def in_line_sweep(points, cutter: Cutter, start, end) -> np.ndarray:
    """(k, 3) -> (k,) whether each p is in K + [s, e]: some t in [0, 1] has p - s - t d in K.

    With q(t) = p - s - t d, f(t) = |q_xy(t)| - r(q_z(t)) is convex on the t-interval where
    0 <= q_z <= length (a norm of an affine map minus a concave profile of an affine map),
    so p is inside iff that interval meets [0, 1] and min f <= 0 there. The minimum is
    bracketed by golden sections on all points at once; after GOLDEN_STEPS the bracket is
    1.6e-19 of [0, 1] wide, so f is known to |d| 1.6e-19 + sqrt(2 R |d_z| 1.6e-19) (the
    profile's worst slope, at a ball's tip): below 1e-9 mm for any real move."""
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    s = _vector(start, "start")
    d = _vector(end, "end") - s
    q0 = p - s
    L = cutter.length
    if d[2] == 0 or not d[:2].any():
        return _in_axis_line(q0, cutter, d)
    lo, hi = np.zeros(len(p)), np.ones(len(p))
    if d[2] != 0:
        a, b = (q0[:, 2] - L) / d[2], q0[:, 2] / d[2]
        lo, hi = np.maximum(lo, np.minimum(a, b)), np.minimum(hi, np.maximum(a, b))
    else:
        flat = (q0[:, 2] >= 0) & (q0[:, 2] <= L)
        hi = np.where(flat, hi, -1.0)
    valid = lo <= hi

    def f(t: np.ndarray, rows: np.ndarray) -> np.ndarray:
        q = q0[rows] - t[:, None] * d
        return np.hypot(q[:, 0], q[:, 1]) - cutter.radius(np.clip(q[:, 2], 0.0, L))

    inside = np.zeros(len(p), dtype=bool)
    live = np.flatnonzero(valid)
    a, b = lo[live], hi[live]
    g = (math.sqrt(5) - 1) / 2
    x1, x2 = b - g * (b - a), a + g * (b - a)
    fa, f1, f2, fb = (f(x, live) for x in (a, x1, x2, b))
    for _ in range(GOLDEN_STEPS):
        best = np.minimum(np.minimum(fa, fb), np.minimum(f1, f2))
        inside[live[best <= 0]] = True
        active = (best > 0) & (_convex_floor(a, x1, x2, b, fa, f1, f2, fb) <= 0)
        if not active.any():
            break
        live, a, x1, x2, b, fa, f1, f2, fb = (
            x[active] for x in (live, a, x1, x2, b, fa, f1, f2, fb)
        )
        left = f1 < f2  # the minimum is in [a, x2]
        a, fa = np.where(left, a, x1), np.where(left, fa, f1)
        b, fb = np.where(left, x2, b), np.where(left, f2, fb)
        new = np.where(left, b - g * (b - a), a + g * (b - a))
        fn = f(new, live)
        x1, x2, f1, f2 = (
            np.where(left, new, x2),
            np.where(left, x1, new),
            np.where(left, fn, f2),
            np.where(left, f1, fn),
        )
    else:
        best = np.minimum(np.minimum(fa, fb), np.minimum(f1, f2))
        inside[live[best <= 0]] = True
    return inside


def _in_axis_line(q0: np.ndarray, cutter: Cutter, d: np.ndarray) -> np.ndarray:
    """:func:`in_line_sweep` in closed form for the moves of 2.5-D machining. A level move
    (d_z = 0) keeps the height h = q_z: inside iff 0 <= h <= length and the distance in xy
    to the segment is <= r(h). A plunge or retract (d_xy = 0) keeps the distance rho in
    xy and sweeps h over [q_z - max(d_z, 0), q_z - min(d_z, 0)]: r never falls with h
    (every cutter widens from its tip), so inside iff that interval meets [0, length]
    and rho <= r at its highest point in [0, length]."""
    L = cutter.length
    if d[2] == 0:
        h = q0[:, 2]
        span = float(d[:2] @ d[:2])
        t = np.clip(q0[:, :2] @ d[:2] / span, 0.0, 1.0) if span > 0 else np.zeros(len(q0))
        gap = np.hypot(*(q0[:, :2] - t[:, None] * d[:2]).T)
        return (h >= 0) & (h <= L) & (gap <= cutter.radius(np.clip(h, 0.0, L)))
    low, high = q0[:, 2] - max(d[2], 0.0), q0[:, 2] - min(d[2], 0.0)
    top = np.clip(high, 0.0, L)
    rho = np.hypot(q0[:, 0], q0[:, 1])
    return (high >= 0) & (low <= L) & (rho <= cutter.radius(top))


def _convex_floor(a, x1, x2, b, fa, f1, f2, fb) -> np.ndarray:
    """A lower bound of a convex f on [a, b] from its values at a < x1 < x2 < b: the chord
    line through x1, x2 bounds f outside [x1, x2]; inside, f >= max(the line through a, x1,
    the line through x2, b), whose minimum is at an end or where the two cross."""
    with np.errstate(divide="ignore", invalid="ignore"):
        s12 = np.where(x2 > x1, (f2 - f1) / (x2 - x1), 0.0)  # a collapsed bracket: slope 0
        sl = np.where(x1 > a, (f1 - fa) / (x1 - a), 0.0)
        sr = np.where(b > x2, (fb - f2) / (b - x2), 0.0)
        outer = np.minimum(np.minimum(f1, f1 - s12 * (x1 - a)), np.minimum(f2, f2 + s12 * (b - x2)))
        cross = (f2 - f1 + sl * x1 - sr * x2) / (sl - sr)
        cross = np.clip(np.where(np.isfinite(cross), cross, x1), x1, x2)
        inner = np.minimum.reduce(
            [
                np.maximum(f1, f2 + sr * (x1 - x2)),
                np.maximum(f1 + sl * (x2 - x1), f2),
                np.maximum(f1 + sl * (cross - x1), f2 + sr * (cross - x2)),
            ]
        )
        floor = np.minimum(outer, inner)
    return np.where(np.isfinite(floor), floor, -np.inf)


# -- arcs ---------------------------------------------------------------------------------


class _Arc:
    """p(theta) = c + w0 n + rho0 (cos(theta) e1 + sin(theta) e2) + (advance theta / phi) n,
    theta in [0, phi], counterclockwise about the unit normal n; e1 points to the start."""

    def __init__(self, centre, normal, start, angle: float, advance: float):
        c, n, s = _vector(centre, "centre"), _vector(normal, "normal"), _vector(start, "start")
        if not np.linalg.norm(n) > 0:
            raise ValueError("normal: must be nonzero")
        if not (math.isfinite(angle) and angle >= 0 and math.isfinite(advance)):
            raise ValueError(f"angle, advance: must be finite, angle >= 0, got {angle}, {advance}")
        n = n / np.linalg.norm(n)
        v = s - c
        self.w0 = float(v @ n)
        radial = v - self.w0 * n
        self.rho0 = float(np.linalg.norm(radial))
        self.e1 = radial / self.rho0 if self.rho0 > 0 else complete_frame(n)[:, 0]
        self.e2 = np.cross(n, self.e1)
        self.c, self.n, self.start = c, n, s
        self.phi, self.advance = float(angle), float(advance)
        self.planar_z = advance == 0 and abs(abs(n[2]) - 1) <= 1e-12

    def at(self, theta: float | np.ndarray) -> np.ndarray:
        theta = np.asarray(theta, dtype=float)
        rise = self.advance * theta / self.phi if self.phi > 0 else 0 * theta
        return (
            self.c
            + (self.w0 + rise)[..., None] * self.n
            + self.rho0 * (np.cos(theta)[..., None] * self.e1 + np.sin(theta)[..., None] * self.e2)
        )

    @property
    def speed(self) -> float:
        """|p'(theta)|, constant."""
        rise = self.advance / self.phi if self.phi > 0 else 0.0
        return math.hypot(self.rho0, rise)


def arc_sweep(
    cutter: Cutter, centre, normal, start, angle: float, advance: float, tolerance: float
) -> tuple[trimesh.Trimesh, float]:
    """The sweep of ``cutter`` along an arc or helix, and a bound on its Hausdorff distance
    to the exact sweep.

    The tip starts at ``start`` and turns ``angle`` radians counterclockwise about
    ``normal`` through ``centre`` (clockwise: pass -normal), advancing ``advance`` mm along
    the normal meanwhile. An arc about the tool axis (normal +-z, no advance) is meshed as
    the revolved meridian region and two end copies, all within ``tolerance`` (the bound
    returned). Otherwise the path is cut into chords of error <= tolerance / 2 (sagitta,
    or rho0 dtheta^2 / 8 with an advance) and the hulls of consecutive copies of the cutter
    meshed within tolerance / 2 are united; the bound is the sum of the two.
    """
    arc = _Arc(centre, normal, start, angle, advance)
    if arc.phi == 0 or (arc.rho0 == 0 and arc.advance == 0):
        return line_sweep(cutter, arc.start, arc.at(arc.phi), tolerance), float(tolerance)
    if arc.planar_z:
        return _planar_mesh(cutter, arc, tolerance), float(tolerance)
    body = cutter.manifold(tolerance / 2)
    if arc.advance == 0:
        n = arc_segments(arc.rho0, arc.phi, tolerance / 2)
        path_error = arc.rho0 * (1 - math.cos(arc.phi / n / 2))
    else:
        n = max(1, math.ceil(arc.phi / math.sqrt(4 * tolerance / max(arc.rho0, 1e-300))))
        path_error = arc.rho0 * (arc.phi / n) ** 2 / 8
    points = arc.at(np.linspace(0.0, arc.phi, n + 1))
    copies = [body.translate(p) for p in points]
    hulls = [manifold3d.Manifold.batch_hull([a, b]) for a, b in zip(copies[:-1], copies[1:])]
    union = unite(hulls)
    return trimesh_of(union), float(tolerance / 2 + path_error)


def _planar_mesh(cutter: Cutter, arc: _Arc, tolerance: float) -> trimesh.Trimesh:
    """The meridian region {max(0, rho0 - r) <= rho <= rho0 + r} (the cutter's profile at
    chord error tolerance / 2, shifted by +-rho0; revolve keeps rho >= 0) revolved by phi in
    sections of chord error <= tolerance / 2 at the outer radius, plus the two end copies."""
    profile = cutter.profile(tolerance / 2)
    right = profile[:-1] * [1, 1] + [arc.rho0, 0]
    left = (profile[1:-1] * [-1, 1] + [arc.rho0, 0])[::-1]
    section = manifold3d.CrossSection([np.vstack([right, left])])
    outer = arc.rho0 + cutter.R
    phi = min(arc.phi, 2 * math.pi)
    if phi >= 2 * math.pi:
        ring = manifold3d.Manifold.revolve(section, max(3, arc_segments(outer, phi, tolerance / 2)))
    else:
        n = arc_segments(outer, phi, tolerance / 2)
        ring = manifold3d.Manifold.revolve(section, n, math.degrees(phi))
    sign = 1.0 if arc.n[2] > 0 else -1.0
    theta0 = math.atan2(arc.e1[1], arc.e1[0])
    first = theta0 if sign > 0 else theta0 - phi
    placed = ring.rotate((0.0, 0.0, math.degrees(first))).translate(
        (arc.c[0], arc.c[1], arc.start[2])
    )
    body = cutter.manifold(tolerance)
    ends = [body.translate(arc.start), body.translate(arc.at(arc.phi))]
    return trimesh_of(unite([placed, *ends]))


def planar_arc_sweep_volume(cutter: Cutter, centre, start, angle: float) -> float:
    """The volume swept along an arc about the tool axis (normal +-z, no advance).

    V = int_0^L A(r(h)) dh, A(r) the area of the offset by r of an arc of radius rho0 and
    turn phi (min(angle, 2 pi)). Where r <= reach (rho0 for phi <= pi, rho0 sin(phi / 2)
    for pi < phi < 2 pi) Steiner's tube formula A = 2 r rho0 phi + pi r^2 holds, so when the
    cutter's radius R is within reach V = phi rho0 A_mer + V(K) (Pappus). A full circle is
    an annulus, A = pi ((rho0 + r)^2 - max(0, rho0 - r)^2), so V = 2 pi rho0 A_mer when
    R <= rho0. Otherwise A(r) is taken exactly by Green's theorem on the boundary of the
    union (:func:`_offset_area`) and integrated by Gauss-Legendre quadrature between the
    heights where A or r is not analytic (r(h) = rho0, rho0 sin(phi / 2), rho0 |sin phi|,
    the profile's joints), with a substitution h - h_i ~ t^2 at both ends of each piece
    that makes the square-root onsets there analytic.
    """
    c, s = _vector(centre, "centre"), _vector(start, "start")
    rho0 = float(np.hypot(*(s - c)[:2]))
    phi = min(float(angle), 2 * math.pi)
    if phi < 0 or not math.isfinite(phi):
        raise ValueError(f"angle: must be >= 0, got {angle}")
    R = cutter.R
    if phi == 0 or rho0 == 0:
        return cutter.volume
    if phi >= 2 * math.pi and rho0 >= R:
        return 2 * math.pi * rho0 * cutter.meridian_area
    reach = rho0 if phi <= math.pi else rho0 * math.sin(phi / 2)
    if phi < 2 * math.pi and reach >= R:
        return phi * rho0 * cutter.meridian_area + cutter.volume
    return _integrated_volume(cutter, rho0, phi)


def _integrated_volume(cutter: Cutter, rho0: float, phi: float, nodes: int = 48) -> float:
    """int_0^L A(r(h)) dh by Gauss-Legendre quadrature on the analytic pieces."""
    R = cutter.R
    thresholds = [rho0, rho0 * math.sin(phi / 2), rho0 * abs(math.sin(phi))]
    heights = {0.0, cutter.length, min(cutter.bottom_height, cutter.length)}
    heights.update(_height_of(cutter, r) for r in thresholds if 0 < r < R)
    knots = np.array(sorted(heights))
    x, w = np.polynomial.legendre.leggauss(nodes)
    s01 = (x + 1) / 2
    smooth = (1 - np.cos(np.pi * s01)) / 2  # ~ t^2 at both ends
    jac = np.pi * np.sin(np.pi * s01) / 2 / 2  # d smooth / dx
    a, b = knots[:-1, None], knots[1:, None]
    h = a + (b - a) * smooth
    weights = (b - a) * jac * w
    area = _offset_area(cutter.radius(h.ravel()), rho0, phi).reshape(h.shape)
    return float(np.sum(area * weights))


def _height_of(cutter: Cutter, r: float) -> float:
    """The height on the rising part of the profile where r(h) = r (bisection)."""
    lo, hi = 0.0, min(cutter.bottom_height, cutter.length)
    for _ in range(200):
        mid = (lo + hi) / 2
        if cutter.radius(np.array([mid]))[0] < r:
            lo = mid
        else:
            hi = mid
    return (lo + hi) / 2


def _offset_area(r: np.ndarray, rho0: float, phi: float) -> np.ndarray:
    """Area of {p : dist(p, arc) <= r} for each r, arc centre 0 radius rho0 from angle 0 to
    phi, by Green's theorem: A = 1/2 oint (x dy - y dx) over the union's boundary, which
    lies on the outer arc (rho0 + r, counterclockwise), the inner arc (rho0 - r where
    positive, clockwise) and the two end circles (the sector's radial edges are diameters
    of the end discs). Each is split at its crossings with every other circle and with the
    lines at angles 0 and phi; a piece is kept where its midpoint is interior to none of
    the other shapes, and contributes 1/2 [R^2 dt + R (cx dsin - cy dcos)]."""
    r = np.asarray(r, dtype=float)
    out = np.zeros_like(r)
    if phi >= 2 * math.pi:
        return np.pi * ((rho0 + r) ** 2 - np.maximum(rho0 - r, 0) ** 2)
    ps = np.array([rho0, 0.0])
    pe = rho0 * np.array([math.cos(phi), math.sin(phi)])
    zero = np.zeros(2)
    k = len(r)
    circles = [  # centre, radius (k,), parameter range, orientation
        (zero, rho0 + r, (0.0, phi), 1.0),
        (zero, rho0 - r, (0.0, phi), -1.0),
        (ps, r, (0.0, 2 * np.pi), 1.0),
        (pe, r, (0.0, 2 * np.pi), 1.0),
    ]
    for i, (centre, radius, (t0, t1), sign) in enumerate(circles):
        live = radius > 0
        cuts = [np.full(k, t0), np.full(k, t1)]
        for j, (other, other_radius, _, _) in enumerate(circles):
            if j != i:
                cuts.extend(_circle_circle(centre, radius, other, np.abs(other_radius)))
        for angle in (0.0, phi):
            cuts.extend(_circle_line(centre, radius, angle))
        t = np.column_stack(cuts)
        t = np.where(np.isfinite(t), np.mod(t - t0, 2 * np.pi) + t0, np.nan)
        t = np.where((t >= t0) & (t <= t1), t, np.nan)
        t[:, 0], t[:, 1] = t0, t1
        t = np.sort(t, axis=1)  # NaN last
        lo, hi = t[:, :-1], t[:, 1:]
        piece = np.isfinite(hi) & (hi > lo)
        mid = np.where(piece, (lo + hi) / 2, 0.0)
        rad = radius[:, None]
        point = centre + rad[..., None] * np.stack([np.cos(mid), np.sin(mid)], axis=-1)
        covered = np.zeros(mid.shape, dtype=bool)
        if i < 2:
            covered |= np.linalg.norm(point - ps, axis=-1) < r[:, None]
            covered |= np.linalg.norm(point - pe, axis=-1) < r[:, None]
        else:
            rho = np.linalg.norm(point, axis=-1)
            alpha = np.mod(np.arctan2(point[..., 1], point[..., 0]), 2 * np.pi)
            covered |= (alpha > 0) & (alpha < phi) & (np.abs(rho - rho0) < r[:, None])
            other = pe if i == 2 else ps
            covered |= np.linalg.norm(point - other, axis=-1) < r[:, None]
        keep = piece & ~covered & live[:, None]
        lo, hi = np.where(keep, lo, 0.0), np.where(keep, hi, 0.0)
        green = rad**2 * (hi - lo) + rad * (
            centre[0] * (np.sin(hi) - np.sin(lo)) - centre[1] * (np.cos(hi) - np.cos(lo))
        )
        out += sign * 0.5 * np.sum(np.where(keep, green, 0.0), axis=1)
    return out


def _circle_circle(c1: np.ndarray, r1: np.ndarray, c2: np.ndarray, r2: np.ndarray):
    """The two parameters on circle 1 (angles about c1) where it meets circle 2 (NaN if not)."""
    d = float(np.linalg.norm(c2 - c1))
    if d == 0:
        nan = np.full(len(r1), np.nan)
        return nan, nan
    base = math.atan2(c2[1] - c1[1], c2[0] - c1[0])
    with np.errstate(divide="ignore", invalid="ignore"):
        cos = (r1**2 + d**2 - r2**2) / (2 * r1 * d)
    gamma = np.where(np.abs(cos) <= 1, np.arccos(np.clip(cos, -1, 1)), np.nan)
    return base + gamma, base - gamma


def _circle_line(c1: np.ndarray, r1: np.ndarray, angle: float):
    """Parameters on circle 1 where it meets the line through 0 at ``angle`` (NaN if not)."""
    cross = math.cos(angle) * c1[1] - math.sin(angle) * c1[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        x = -cross / r1
    ok = np.abs(x) <= 1
    asin = np.where(ok, np.arcsin(np.clip(x, -1, 1)), np.nan)
    return angle + asin, angle + np.pi - asin


def in_arc_sweep(
    points, cutter: Cutter, centre, normal, start, angle: float, advance: float
) -> np.ndarray:
    """(k, 3) -> (k,) whether each point is in the sweep of ``cutter`` along the arc or
    helix of :func:`arc_sweep`.

    About the tool axis (normal +-z, no advance) exactly: at height h above the path the
    point is inside iff its distance to the arc, |rho - rho0| where its angle is on the arc
    and the distance to the nearer end otherwise, is <= r(h). Otherwise by branch and
    bound on theta -> sd(p - p(theta)), sd the cutter's exact signed distance, which is
    Lipschitz with constant v = |p'|: an interval of half-width w about theta_c holds no
    copy containing p if sd(theta_c) > v w. Intervals are halved until v w <= 1e-6 mm; a
    point is inside once a sampled copy contains it. So no point outside is reported
    inside, and a point inside is reported inside unless its depth in every single copy
    is below 1e-6 mm (it lies within 1e-6 mm of those copies' boundaries).
    """
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    arc = _Arc(centre, normal, start, angle, advance)
    if arc.phi == 0 or (arc.rho0 == 0 and arc.advance == 0):
        return in_line_sweep(p, cutter, arc.start, arc.at(arc.phi))
    if arc.planar_z:
        return _in_planar(p, cutter, arc)
    return _search(p, cutter, arc)


def _in_planar(p: np.ndarray, cutter: Cutter, arc: _Arc) -> np.ndarray:
    h = p[:, 2] - arc.start[2]
    q = p[:, :2] - arc.c[:2]
    sign = 1.0 if arc.n[2] > 0 else -1.0
    theta0 = math.atan2(arc.e1[1], arc.e1[0])
    alpha = np.mod(sign * (np.arctan2(q[:, 1], q[:, 0]) - theta0), 2 * np.pi)
    on = alpha <= arc.phi
    ends = np.minimum(
        np.linalg.norm(p[:, :2] - arc.start[:2], axis=1),
        np.linalg.norm(p[:, :2] - arc.at(arc.phi)[:2], axis=1),
    )
    d = np.where(on, np.abs(np.linalg.norm(q, axis=1) - arc.rho0), ends)
    return (h >= 0) & (h <= cutter.length) & (d <= cutter.radius(h))


def _search(p: np.ndarray, cutter: Cutter, arc: _Arc) -> np.ndarray:
    """Branch and bound over theta (see :func:`in_arc_sweep`), all points at once."""
    v = arc.speed
    pieces = max(1, math.ceil(arc.phi * v / max(cutter.R, 1e-300)))

    def distance(i: np.ndarray, theta: np.ndarray) -> np.ndarray:
        return cutter.signed_distance(p[i] - arc.at(theta))

    return first_contact(distance, np.full(len(p), v), arc.phi, pieces)


def first_contact(
    distance: Callable[[np.ndarray, np.ndarray], np.ndarray],
    speed: np.ndarray,
    span: float,
    pieces: int,
    resolution: float = SEARCH_RESOLUTION,
) -> np.ndarray:
    """(k,) bool: for each of k points whether ``distance(i, t)`` (point rows i, times t;
    the cutter's signed distance at the pose of time t) is <= 0 for some t in [0, span],
    given that it is Lipschitz in t with constant ``speed[i]``.

    An interval of half-width w about t_c holds no t where the point is inside if
    distance(t_c) > speed w; the others are halved (from ``pieces`` equal ones) until
    speed w <= ``resolution``. No point outside is reported inside; a point inside is
    reported inside unless its depth at every time is below ``resolution``."""
    speed = np.asarray(speed, dtype=float)
    w = span / (2 * pieces)
    inside = np.zeros(len(speed), dtype=bool)
    index = np.repeat(np.arange(len(speed)), pieces)
    theta = np.tile((np.arange(pieces) + 0.5) * 2 * w, len(speed))
    while len(index):
        keep = np.zeros(len(index), dtype=bool)
        for lo in range(0, len(index), CHUNK):
            i, t = index[lo : lo + CHUNK], theta[lo : lo + CHUNK]
            sd = distance(i, t)
            inside[i[sd <= 0]] = True
            keep[lo : lo + CHUNK] = sd <= speed[i] * w
        keep &= ~inside[index] & (speed[index] * w > resolution)
        index, theta = np.repeat(index[keep], 2), np.repeat(theta[keep], 2)
        w /= 2
        theta += np.tile([-w, w], len(index) // 2)
    return inside
