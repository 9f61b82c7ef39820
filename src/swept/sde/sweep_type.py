"""Type 1 / type 2 of a sweep w.r.t. Q (Definition 4.1, Theorems 4.2 and 4.3).

Q is an arc in the plane (a polyline) or a convex planar polygon in space (a disk is a regular
256-gon). The definition is read through Sigma(y, t) = sigma_t(y) on Q x [0, 1] (Weld and
Leu): the sweep is type 1 when Sigma is a diffeomorphism onto S(Q) (or induces one of
Q x S^1 when sigma_1 = sigma_0), so that interior points stay interior and boundary points
boundary; otherwise type 2. Two conditions are checked, each reported with where it fails:

* transversality of X_sigma to int sigma_t(Q) for every t, i.e. Sigma is an immersion. Pulled
  back to Q the velocity is v(y, t) = b(t) + Omega(t) y (see :mod:`swept.sde.field`), and
  the test quantity, cross(e, v) along an edge e of the arc or n . v on the polygon with
  normal n, is affine in y: its sign is decided exactly at the vertices;
* injectivity: sigma_t(Q) and sigma_t'(Q) are disjoint for t != t' (cyclically when
  sigma_1 = sigma_0), i.e. Q and sigma_t^-1 sigma_t'(Q) are, tested on a grid of times.

The extracted text of Theorem 4.2 reads "x* in Q"; a diffeomorphism needs the stationary
point off Q (as L cap Q = empty in Theorem 4.3), and a stationary point on Q is reported as a
failure of injectivity (every section passes through it).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import sympy as sp
from scipy.spatial import ConvexHull

from swept.errors import ArgumentError
from swept.frame import complete_frame
from swept.lambdified import vectorise
from swept.model import Sweep
from swept.sde.field import SweepField
from swept.sde.normal_form import ScrewForm

TIMES = 161
ARC_TIMES = 97
ARC_POINTS = 65


def _cross2(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


@dataclass(frozen=True, eq=False)
class Arc:
    """Q in the plane: the polyline through ``points`` (k, 2); its ends are the boundary of Q."""

    points: np.ndarray

    @classmethod
    def curve(cls, gamma: Callable[[np.ndarray], np.ndarray], count: int = ARC_POINTS) -> Arc:
        """The arc gamma(s), s in [0, 1], as a polyline of ``count`` points."""
        return cls(np.asarray(gamma(np.linspace(0.0, 1.0, count)), dtype=float))

    @property
    def dim(self) -> int:
        return 2


@dataclass(frozen=True, eq=False)
class PlanarRegion:
    """Q in space: a convex polygon, vertices (k, 3) counter-clockwise about ``normal``."""

    vertices: np.ndarray
    normal: np.ndarray

    @property
    def dim(self) -> int:
        return 3

    @property
    def basis(self) -> np.ndarray:
        """Rows e_u, e_v, n: a right-handed frame of the plane of Q."""
        e_u = self.vertices[1] - self.vertices[0]
        e_u = e_u / np.linalg.norm(e_u)
        return np.array([e_u, np.cross(self.normal, e_u), self.normal])

    def moved(self, a: np.ndarray, xi: np.ndarray) -> PlanarRegion:
        """The region x -> A x + xi."""
        return PlanarRegion(xi + self.vertices @ a.T, a @ self.normal)

    @classmethod
    def polygon(cls, vertices: np.ndarray, tol: float = 1e-9) -> PlanarRegion:
        """A convex planar polygon; its vertices are re-ordered as their convex hull."""
        vertices = np.asarray(vertices, dtype=float)
        centre = vertices.mean(axis=0)
        _, s, vt = np.linalg.svd(vertices - centre)
        if len(vertices) < 3 or s[1] <= tol * s[0]:
            raise ArgumentError("a polygon needs three vertices not on one line")
        if s[2] > tol * s[0]:
            raise ArgumentError(f"the polygon is not planar (off its plane by {s[2]:.3g})")
        flat = (vertices - centre) @ vt[:2].T
        hull = ConvexHull(flat)
        if len(hull.vertices) != len(_distinct(flat)):
            raise ArgumentError("the polygon is not convex")
        return cls(vertices[hull.vertices], np.cross(vt[0], vt[1]))

    @classmethod
    def disk(cls, centre, normal, radius: float, count: int = 256) -> PlanarRegion:
        """The disk as a regular ``count``-gon inscribed in its circle."""
        normal = np.asarray(normal, dtype=float) / np.linalg.norm(normal)
        e_u, e_v, _ = complete_frame(normal).T
        a = np.linspace(0.0, 2 * np.pi, count, endpoint=False)
        ring = np.outer(np.cos(a), e_u) + np.outer(np.sin(a), e_v)
        return cls(np.asarray(centre, dtype=float) + radius * ring, normal)


def _distinct(points: np.ndarray) -> np.ndarray:
    return np.unique(np.round(points / (np.abs(points).max() + 1e-300), 12), axis=0)


def region_of_entity(sweep: Sweep, count: int = 65) -> PlanarRegion | None:
    """The entity as a convex planar region, or None when it is not one.

    A two-parameter entity is sampled; it must be planar, and its area (Gauss-Legendre on
    |G_u1 x G_u2|) must match its convex hull's within 1% (convex, covered once).
    """
    entity = sp.Matrix(sweep.entity_point)
    params = [p for p in sweep.parameters if p.symbol in entity.free_symbols]
    if len(params) != 2:
        return None
    symbols = tuple(p.symbol for p in params)
    lower, upper = (np.array([p.bounds[i] for p in params]) for i in (0, 1))
    grid = np.stack(np.meshgrid(*np.linspace(lower, upper, count).T, indexing="ij"), -1)
    points = vectorise(list(entity), symbols)(grid.reshape(-1, 2))
    try:
        region = PlanarRegion.polygon(_hull_of(points))
    except ValueError:
        return None
    nodes, weights = np.polynomial.legendre.leggauss(24)
    u = lower + (upper - lower) * (nodes[:, None] + 1) / 2
    mesh = np.stack(np.meshgrid(u[:, 0], u[:, 1], indexing="ij"), -1).reshape(-1, 2)
    jac = vectorise(list(entity.jacobian(symbols)), symbols)(mesh).reshape(-1, 3, 2)
    density = np.linalg.norm(np.cross(jac[:, :, 0], jac[:, :, 1]), axis=1)
    area = float(density @ np.outer(weights, weights).ravel() * np.prod(upper - lower) / 4)
    flat = (region.vertices - region.vertices[0]) @ region.basis[:2].T
    hull_area = 0.5 * abs(_cross2(flat, np.roll(flat, -1, axis=0)).sum())
    return region if abs(area - hull_area) <= 0.01 * area else None


def _hull_of(points: np.ndarray) -> np.ndarray:
    """The points of a planar sample that span its convex hull (others dropped)."""
    centre = points.mean(axis=0)
    _, s, vt = np.linalg.svd(points - centre, full_matrices=False)
    if s[2] > 1e-9 * s[0]:
        raise ValueError("not planar")
    return points[ConvexHull((points - centre) @ vt[:2].T).vertices]


@dataclass(frozen=True, eq=False)
class SweepType:
    """The verdict: type 1 or 2, the condition that fails (if any), where and when."""

    type: int
    condition: str | None
    reason: str
    t: float | None = None
    t_other: float | None = None
    point: np.ndarray | None = None
    periodic: bool = False

    def __str__(self) -> str:
        return f"type {self.type}: {self.reason}"


def _transversality(region, frames, times, tol) -> SweepType | None:
    """The first t at which the test quantity takes both signs inside Q (or vanishes on Q).

    Points are reported where they are at that t, sigma_t(y).
    """
    a, xi, omega, b = frames
    if isinstance(region, Arc):
        y = region.points
        edges = np.diff(y, axis=0)
        ends = np.stack([y[:-1], y[1:]], axis=1)
        v = b[:, None, None, :] + np.einsum("kij,sej->ksei", omega, ends)
        values = _cross2(edges[None, :, None, :], v).reshape(len(times), -1)
        where = ends.reshape(-1, 2)
    else:
        y = region.vertices
        v = b[:, None, :] + np.einsum("kij,sj->ksi", omega, y)
        values = v @ region.normal
        where = y
    zero = tol * max(float(np.abs(values).max()), 1e-300)
    positive, negative = (values > zero).any(axis=1), (values < -zero).any(axis=1)
    for k, t in enumerate(times):
        if positive[k] and negative[k]:
            point = xi[k] + a[k] @ _sign_change(values[k], where, region)
            return SweepType(
                2,
                "transversality",
                f"X_sigma is tangent to the interior of sigma_t(Q) at "
                f"{np.round(point, 6).tolist()}, t = {t:.4g}: Sigma folds",
                t=float(t),
                point=point,
            )
        if not (positive[k] or negative[k]):
            return SweepType(
                2,
                "transversality",
                f"X_sigma is tangent to sigma_t(Q) all over Q at t = {t:.4g}: Q moves in itself",
                t=float(t),
                point=xi[k] + a[k] @ where[0],
            )
    flips = np.flatnonzero(positive != positive[0])
    if flips.size:
        k = flips[0]
        return SweepType(
            2,
            "transversality",
            f"X_sigma crosses sigma_t(Q) from the other side after t = {times[k - 1]:.4g}",
            t=float(times[k]),
            point=xi[k] + a[k] @ where[int(np.abs(values[k]).argmin())],
        )
    return None


def _sign_change(values: np.ndarray, where: np.ndarray, region) -> np.ndarray:
    """A point of int Q where the affine test quantity vanishes.

    Its zeros on the edges between vertex values of opposite sign are found by linear
    interpolation; on a polygon the midpoint of the zero chord is returned.
    """
    closed = isinstance(region, PlanarRegion)
    nxt = np.roll(values, -1) if closed else np.append(values[1:], values[-1])
    after = np.roll(where, -1, axis=0) if closed else np.vstack([where[1:], where[-1:]])
    change = np.sign(values) * np.sign(nxt) < 0
    if not change.any():
        return where[int(np.abs(values).argmin())]
    w = values[change] / (values[change] - nxt[change])
    zeros = where[change] + w[:, None] * (after[change] - where[change])
    return zeros.mean(axis=0) if closed else zeros[0]


def _relative(a, xi, i, js):
    """sigma_t_i^-1 sigma_t_j as (R, s): y -> R y + s, for the indices js."""
    rot = np.einsum("ji,kjl->kil", a[i], a[js])
    shift = np.einsum("ji,kj->ki", a[i], xi[js] - xi[i])
    return rot, shift


def _arc_hits(region: Arc, rot, shift, scale):
    """Per relative motion: a point where Q meets R Q + s (NaN if none)."""
    p0, p1 = region.points[:-1], region.points[1:]
    q0 = np.einsum("kij,sj->ksi", rot, p0) + shift[:, None]
    q1 = np.einsum("kij,sj->ksi", rot, p1) + shift[:, None]
    d = p1 - p0
    e = q1 - q0
    eps = 1e-12 * scale**2
    a0 = _cross2(d[None, :, None], q0[:, None] - p0[None, :, None])
    a1 = _cross2(d[None, :, None], q1[:, None] - p0[None, :, None])
    b0 = _cross2(e[:, None], p0[None, :, None] - q0[:, None])
    b1 = _cross2(e[:, None], p1[None, :, None] - q0[:, None])
    hit = (a0 * a1 <= eps) & (b0 * b1 <= eps)
    hit &= ~((np.abs(a0) <= eps) & (np.abs(a1) <= eps) & ~_collinear_overlap(p0, p1, q0, q1))
    out = np.full((len(rot), 2), np.nan)
    rows = np.flatnonzero(hit.any(axis=(1, 2)))
    for k in rows:
        s, u = np.argwhere(hit[k])[0]
        w = a0[k, s, u] / (a0[k, s, u] - a1[k, s, u]) if a0[k, s, u] != a1[k, s, u] else 0.0
        out[k] = q0[k, u] + w * (q1[k, u] - q0[k, u])
    return out


def _collinear_overlap(p0, p1, q0, q1):
    """For collinear segment pairs: do their projections on the first overlap?"""
    d = p1 - p0
    length = np.einsum("si,si->s", d, d)[None, :, None]
    s0 = np.einsum("sj,ksuj->ksu", d, q0[:, None] - p0[None, :, None]) / length
    s1 = np.einsum("sj,ksuj->ksu", d, q1[:, None] - p0[None, :, None]) / length
    return (np.maximum(s0, s1) >= 0) & (np.minimum(s0, s1) <= 1)


def _region_hits(region: PlanarRegion, rot, shift, scale):
    """Per relative motion: a point (world of Q) where Q meets R Q + s (NaN if none)."""
    frame = region.basis
    origin = region.vertices[0]
    flat = (region.vertices - origin) @ frame[:2].T
    local_rot = np.einsum("ai,kij,bj->kab", frame, rot, frame)
    local_shift = np.einsum(
        "ai,ki->ka", frame, np.einsum("kij,j->ki", rot, origin) + shift - origin
    )
    image = local_shift[:, None, :] + np.einsum("kab,sb->ksa", local_rot[:, :, :2], flat)
    out = np.full((len(rot), 3), np.nan)
    eps = 1e-12 * scale
    for k in range(len(rot)):
        z = image[k, :, 2]
        if np.abs(z).max() <= eps:
            if _convex_overlap(flat, image[k, :, :2], eps):
                out[k] = origin + image[k, :, :2].mean(axis=0) @ frame[:2]
            continue
        if z.min() > eps or z.max() < -eps:
            continue
        chord = _plane_chord(image[k], eps)
        if chord is None:
            continue
        inside = _clip_line(flat, chord[0], chord[1] - chord[0], eps)
        if inside is not None:
            lo, hi = max(0.0, inside[0]), min(1.0, inside[1])
            if hi - lo > eps / scale:
                mid = chord[0] + (lo + hi) / 2 * (chord[1] - chord[0])
                out[k] = origin + mid @ frame[:2]
    return out


def _plane_chord(polygon: np.ndarray, eps: float):
    """The segment (2 points, xy) where a convex polygon in 3-space crosses z = 0."""
    z = polygon[:, 2]
    nxt = np.roll(polygon, -1, axis=0)
    zn = nxt[:, 2]
    cross = (z * zn < 0) | (np.abs(z) <= eps)
    if not cross.any():
        return None
    w = np.where(np.abs(z) <= eps, 0.0, z / np.where(z != zn, z - zn, 1.0))
    points = (polygon + w[:, None] * (nxt - polygon))[cross, :2]
    if len(points) < 2:
        return points[0], points[0]
    direction = points[-1] - points[0]
    if np.linalg.norm(direction) == 0:
        return points[0], points[0]
    along = (points - points[0]) @ direction
    return points[int(along.argmin())], points[int(along.argmax())]


def _clip_line(flat: np.ndarray, p: np.ndarray, d: np.ndarray, eps: float):
    """The parameters [lo, hi] of p + s d inside the convex polygon ``flat`` (ccw), or None."""
    if np.linalg.norm(d) == 0:
        d = np.array([1e-300, 0.0])
    lo, hi = -math.inf, math.inf
    edges = np.roll(flat, -1, axis=0) - flat
    for v, e in zip(flat, edges, strict=True):
        num, den = _cross2(e, p - v), _cross2(e, d)
        if abs(den) <= 1e-300:
            if num < -eps:
                return None
            continue
        s = -num / den
        if den > 0:
            lo = max(lo, s)
        else:
            hi = min(hi, s)
    return (lo, hi) if hi >= lo else None


def _convex_overlap(p: np.ndarray, q: np.ndarray, eps: float) -> bool:
    """Separating-axis test for two convex polygons in the plane."""
    for poly in (p, q):
        edges = np.roll(poly, -1, axis=0) - poly
        normals = np.stack([-edges[:, 1], edges[:, 0]], axis=1)
        a, b = p @ normals.T, q @ normals.T
        if ((a.max(axis=0) < b.min(axis=0) - eps) | (b.max(axis=0) < a.min(axis=0) - eps)).any():
            return False
    return True


def _boxes_meet(points, rot, shift, scale) -> np.ndarray:
    """Which images R Q + s have a bounding box that meets Q's (a cheap prefilter)."""
    images = np.einsum("kij,sj->ksi", rot, points) + shift[:, None]
    lo, hi = points.min(axis=0) - 1e-9 * scale, points.max(axis=0) + 1e-9 * scale
    return ((images.min(axis=1) <= hi) & (images.max(axis=1) >= lo)).all(axis=1)


def _injectivity(region, a, xi, times, periodic, scale) -> SweepType | None:
    count = len(times) - 1 if periodic else len(times)
    hits = _arc_hits if isinstance(region, Arc) else _region_hits
    points = region.points if isinstance(region, Arc) else region.vertices
    for i in range(count):
        gap = np.arange(i + 2, count)
        if periodic:
            gap = gap[count - gap + i >= 2]
        if gap.size:
            rot, shift = _relative(a, xi, i, gap)
            gap = gap[_boxes_meet(points, rot, shift, scale)]
        if not gap.size:
            continue
        rot, shift = _relative(a, xi, i, gap)
        points = hits(region, rot, shift, scale)
        found = np.flatnonzero(~np.isnan(points[:, 0]))
        if found.size:
            j = gap[found[0]]
            world = xi[i] + a[i] @ points[found[0]]
            return SweepType(
                2,
                "injectivity",
                f"Sigma is not injective: sigma_t(Q) and sigma_t'(Q) meet at "
                f"{np.round(world, 6).tolist()} for t = {times[i]:.4g}, t' = {times[j]:.4g}",
                t=float(times[i]),
                t_other=float(times[j]),
                point=world,
            )
    return None


def _theorem(region, screw: ScrewForm | None) -> str:
    """The case of Theorem 4.2 / 4.3 the sweep falls in (autonomous sweeps only)."""
    if screw is None:
        return ""
    number = "4.2" if region.dim == 2 else "4.3"
    if screw.kind == "translation":
        return f"; Theorem {number}: a translation with X_sigma transverse to int Q is type 1"
    if screw.kind == "twist":
        return (
            f"; Theorem {number}: a twist, |c3|/omega = {abs(screw.pitch):.4g}; type 1 when it is "
            "large enough, type 2 when small"
        )
    if screw.kind == "rotation":
        meets = _axis_meets(region, screw)
        axis = "x*" if region.dim == 2 else "L"
        side = f"{axis} meets Q" if meets else f"{axis} misses Q"
        claim = "" if meets else (", type 1 when X_sigma is transverse to int Q")
        return f"; Theorem {number}: a rotation, {side}{claim}"
    return ""


def _axis_meets(region, screw: ScrewForm) -> bool:
    if isinstance(region, Arc):
        p = region.points
        d = np.diff(p, axis=0)
        s = np.clip(np.einsum("si,si->s", screw.axis_point - p[:-1], d) / (d * d).sum(1), 0, 1)
        gap = np.linalg.norm(p[:-1] + s[:, None] * d - screw.axis_point, axis=1).min()
        return bool(gap <= 1e-9 * (1 + np.abs(p).max()))
    n, o = region.normal, region.vertices[0]
    u, c = screw.axis_direction, screw.axis_point
    scale = 1 + np.abs(region.vertices).max()
    if abs(u @ n) <= 1e-12:
        return (
            bool(abs((c - o) @ n) <= 1e-9 * scale)
            and _clip_line(
                (region.vertices - o) @ region.basis[:2].T,
                (c - o) @ region.basis[:2].T,
                u @ region.basis[:2].T,
                1e-12,
            )
            is not None
        )
    hit = c + u * ((o - c) @ n) / (u @ n)
    flat = (region.vertices - o) @ region.basis[:2].T
    return _clip_line(flat, (hit - o) @ region.basis[:2].T, np.zeros(2), 1e-12) is not None


def sweep_type(
    field: SweepField,
    region: Arc | PlanarRegion,
    screw: ScrewForm | None = None,
    times: int | None = None,
) -> SweepType:
    """Decide type 1 / type 2 of the field's motion w.r.t. Q (``region``, at its t = 0 place).

    ``screw`` (the normal form of an autonomous sweep) adds which theorem case applies;
    ``times`` is the grid of the injectivity test (97 for arcs, 161 for regions).

    Type 1: X_sigma is transverse to the interior of sigma_t(Q) for every t and the sweep
    map (x, t) -> sigma_t(x) is injective (Theorems 4.2, 4.3); type 2 otherwise.

    Parameters
    ----------
    field : SweepField
        The motion's sweep vector field.
    region : Arc or PlanarRegion
        Q: a curve in the plane (2-D motions) or a convex planar region (3-D).
    screw : ScrewForm, optional
        The normal form of an autonomous sweep (:func:`~swept.sde.screw_form`).
    times : int, optional
        Time steps of the injectivity test.

    Returns
    -------
    SweepType
        ``type`` (1 or 2), the ``condition`` that fails (None for type 1), the ``reason``
        in words, and where and when it fails.

    Raises
    ------
    ArgumentError
        Q's dimension is not the motion's.

    Examples
    --------
    >>> import sympy as sp
    >>> from swept.sde import symbolic_motion
    >>> t = sp.Symbol("t")
    >>> c, s = sp.cos(sp.pi * t / 2), sp.sin(sp.pi * t / 2)
    >>> motion = symbolic_motion([[c, -s, 0], [s, c, 0], [0, 0, 1]], [0, 0, t])  # a screw
    >>> import numpy as np
    >>> from swept.sde import PlanarRegion, sweep_field, sweep_type
    >>> square = PlanarRegion.polygon(
    ...     np.array([[2.0, 0.0, 0.0], [3.0, 0.0, 0.0], [3.0, 0.0, 1.0], [2.0, 0.0, 1.0]])
    ... )
    >>> sweep_type(sweep_field(motion), square).type  # a quarter turn, off the axis
    1
    """
    if region.dim != field.dim:
        raise ArgumentError(f"a {field.dim}-D motion needs a {field.dim}-D Q")
    if times is None:
        times = ARC_TIMES if isinstance(region, Arc) else TIMES
    grid = np.linspace(0.0, 1.0, times)
    a, xi = field.motion.frame(grid)
    frames = (a, xi, field.Omega(grid), field.b(grid))
    tol = max(field.motion.tolerance, 1e-9)
    points = region.points if isinstance(region, Arc) else region.vertices
    scale = 1.0 + float(np.abs(points).max())
    periodic = bool(
        np.abs(a[-1] - np.eye(field.dim)).max() <= tol and np.abs(xi[-1]).max() <= tol * scale
    )
    verdict = _transversality(region, frames, grid, tol) or _injectivity(
        region, a, xi, grid, periodic, scale
    )
    if verdict is None:
        domain = "Q x S^1 (sigma_1 = sigma_0)" if periodic else "Q x [0, 1]"
        verdict = SweepType(
            1,
            None,
            f"X_sigma is transverse to int sigma_t(Q) for all t and Sigma is injective on {domain}",
            periodic=periodic,
        )
    theorem = _theorem(region, screw)
    return SweepType(
        verdict.type,
        verdict.condition,
        verdict.reason + theorem,
        verdict.t,
        verdict.t_other,
        verdict.point,
        periodic,
    )
