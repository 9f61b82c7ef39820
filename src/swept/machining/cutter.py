"""Milling cutters as exact solids of revolution, so that swept volumes have closed forms.

A 3-axis cutter never tilts and its spin is irrelevant, so it is the solid of revolution
K = {(x, y, h) : 0 <= h <= length, sqrt(x^2 + y^2) <= r(h)} about +z, its tip at the
origin. Every standard profile r(h) is concave on [0, length] (a constant, a quarter circle
joined to a constant, a line joined to a constant), so K is convex: the sweep of K along
a segment is the hull of two copies, and the projection and Cauchy formulas below hold.

With R = diameter / 2 the profiles are

    flat   r = R
    ball   r = sqrt(R^2 - (R - h)^2) for h < R, then R           (length >= R)
    bull   r = a + sqrt(c^2 - (c - h)^2) for h < c, then R       (c corner radius, a = R - c)
    taper  r = min(h tan(beta), R)                               (beta half the tip angle)

Volumes and meridian areas (int 2 r dh) follow by Pappus; projected areas by Cauchy's
formula A(u) = 1/2 int_{dK} |n . u| dS, whose azimuthal integral is elementary
(:func:`_azimuthal`); only a bull's torus corner leaves a one-dimensional integral, taken by
Gauss-Legendre quadrature after a substitution that makes the integrand analytic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from numbers import Real
from typing import overload

import manifold3d
import numpy as np
import trimesh

from swept.errors import SpecError
from swept.mesh.manifold import arrays_of, solid_of, trimesh_of

SHAPES = ("flat", "ball", "bull", "taper")
_GAUSS = np.polynomial.legendre.leggauss(64)


def _number(key: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, Real):
        raise SpecError(f"{key}: must be a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise SpecError(f"{key}: must be finite, got {value!r}")
    return value


def _positive(key: str, value: object) -> float:
    value = _number(key, value)
    if value <= 0:
        raise SpecError(f"{key}: must be positive, got {value:g}")
    return value


def arc_segments(radius: float, angle: float, tolerance: float) -> int:
    """The fewest equal chords of an arc (``radius``, turn ``angle``) whose chord error
    radius (1 - cos(dtheta / 2)) is at most ``tolerance`` (at least one)."""
    if radius <= tolerance or angle <= 0:
        return 1
    step = 2.0 * math.acos(1.0 - tolerance / radius)
    return max(1, math.ceil(angle / step - 1e-12))


@dataclass(frozen=True)
class Piece:
    """One piece of the right half of the meridian outline, in (r, h): a segment p0 -> p1,
    or an arc of ``radius`` about ``centre`` from angle a0 to a1 (a1 > a0)."""

    kind: str  # "segment" | "arc"
    p0: tuple[float, float]
    p1: tuple[float, float]
    centre: tuple[float, float] = (0.0, 0.0)
    radius: float = 0.0
    a0: float = 0.0
    a1: float = 0.0


@dataclass(frozen=True)
class Cutter:
    """A milling cutter: tip at the origin, axis +z, the body 0 <= h <= ``length``.

    ``angle`` (taper only) is the included cone angle at the tip in degrees (90 for a
    90-degree V-bit): the radius grows as h tan(angle / 2) until it reaches diameter / 2,
    then the body is a cylinder.
    """

    shape: str
    diameter: float
    length: float
    corner_radius: float = 0.0
    angle: float = 0.0

    def __post_init__(self):
        if self.shape not in SHAPES:
            raise SpecError(f"cutter.shape: must be one of {', '.join(SHAPES)}, got {self.shape!r}")
        diameter = _positive("cutter.diameter", self.diameter)
        length = _positive("cutter.length", self.length)
        corner = _number("cutter.corner_radius", self.corner_radius)
        angle = _number("cutter.angle", self.angle)
        radius = diameter / 2
        if self.shape == "bull":
            if not 0 < corner < radius:
                raise SpecError(
                    f"cutter.corner_radius: must be in (0, diameter / 2 = {radius:g}), "
                    f"got {corner:g}"
                )
            if length < corner:
                raise SpecError(
                    f"cutter.length: must be at least corner_radius = {corner:g}, got {length:g}"
                )
        elif corner != 0:
            raise SpecError(f"cutter.corner_radius: applies to bull cutters only, got {corner:g}")
        if self.shape == "taper":
            if not 0 < angle < 180:
                raise SpecError(f"cutter.angle: must be in (0, 180) degrees, got {angle:g}")
        elif angle != 0:
            raise SpecError(f"cutter.angle: applies to taper cutters only, got {angle:g}")
        if self.shape == "ball" and length < radius:
            raise SpecError(
                f"cutter.length: must be at least diameter / 2 = {radius:g} for a ball "
                f"cutter, got {length:g}"
            )
        for name, value in (
            ("diameter", diameter),
            ("length", length),
            ("corner_radius", corner),
            ("angle", angle),
        ):
            object.__setattr__(self, name, value)

    # -- the profile --------------------------------------------------------------------

    @property
    def R(self) -> float:  # the radius, as in the formulas
        return self.diameter / 2

    @property
    def _tan(self) -> float:
        return math.tan(math.radians(self.angle) / 2)

    @property
    def bottom_height(self) -> float:
        """Height where the curved or conical bottom meets the cylinder (<= length)."""
        if self.shape == "ball":
            return self.R
        if self.shape == "bull":
            return self.corner_radius
        if self.shape == "taper":
            return min(self.R / self._tan, self.length)
        return 0.0

    @property
    def top_radius(self) -> float:
        return float(self.radius(np.array([self.length]))[0])

    def radius(self, h: np.ndarray) -> np.ndarray:
        """r(h), the section radius at heights ``h`` above the tip; 0 outside [0, length]."""
        h = np.asarray(h, dtype=float)
        R, L = self.R, self.length
        if self.shape == "flat":
            r = np.full_like(h, R)
        elif self.shape == "ball":
            below = np.minimum(h, R)
            r = np.sqrt(np.maximum(below * (2 * R - below), 0.0))
        elif self.shape == "bull":
            c = self.corner_radius
            below = np.minimum(h, c)
            r = (R - c) + np.sqrt(np.maximum(below * (2 * c - below), 0.0))
        else:
            r = np.minimum(h * self._tan, R)
        return np.where((h >= 0) & (h <= L), r, 0.0)

    @cached_property
    def pieces(self) -> tuple[Piece, ...]:
        """The right half of the meridian outline from the tip (0, 0) to the top (0, L)."""
        R, L = self.R, self.length
        out: list[Piece] = []
        if self.shape == "flat":
            out.append(Piece("segment", (0.0, 0.0), (R, 0.0)))
        elif self.shape in ("ball", "bull"):
            c = R if self.shape == "ball" else self.corner_radius
            a = R - c
            if a > 0:
                out.append(Piece("segment", (0.0, 0.0), (a, 0.0)))
            out.append(Piece("arc", (a, 0.0), (R, c), (a, c), c, -math.pi / 2, 0.0))
        else:
            h1 = self.bottom_height
            out.append(Piece("segment", (0.0, 0.0), (min(h1 * self._tan, R), h1)))
        top = out[-1].p1
        if top[1] < L:
            out.append(Piece("segment", top, (top[0], L)))
        out.append(Piece("segment", (top[0], L), (0.0, L)))
        return tuple(out)

    def profile(self, tolerance: float) -> np.ndarray:
        """(m, 2) the meridian outline (r, h) from the tip (0, 0) up and over to the top of
        the axis (0, length), counterclockwise; its vertices on the exact outline, an arc
        cut into chords of error <= ``tolerance``."""
        tolerance = _positive("tolerance", tolerance)
        points = [np.array([[0.0, 0.0]])]
        for piece in self.pieces:
            if piece.kind == "segment":
                points.append(np.array([piece.p1]))
            else:
                n = arc_segments(piece.radius, piece.a1 - piece.a0, tolerance)
                t = np.linspace(piece.a0, piece.a1, n + 1)[1:]
                arc = np.column_stack([np.cos(t), np.sin(t)]) * piece.radius + piece.centre
                arc[-1] = piece.p1  # the end exactly (cos(0) is 1, but sin(-pi/2) rounds)
                points.append(arc)
        out = np.vstack(points)
        keep = np.r_[True, np.any(np.diff(out, axis=0) != 0, axis=1)]
        return out[keep]

    # -- closed forms -------------------------------------------------------------------

    @property
    def volume(self) -> float:
        """V(K) by Pappus: flat pi R^2 L; ball 2/3 pi R^3 + pi R^2 (L - R); bull
        pi a^2 c + pi^2 a c^2 / 2 + 2/3 pi c^3 + pi R^2 (L - c); taper with the cone up to
        h1 = min(R / tan(beta), L) of top radius r1: pi r1^2 h1 / 3 + pi R^2 (L - h1)."""
        R, L = self.R, self.length
        if self.shape == "flat":
            return math.pi * R * R * L
        if self.shape == "ball":
            return 2 / 3 * math.pi * R**3 + math.pi * R * R * (L - R)
        if self.shape == "bull":
            c = self.corner_radius
            a = R - c
            corner = math.pi * a * a * c + math.pi**2 * a * c * c / 2 + 2 / 3 * math.pi * c**3
            return corner + math.pi * R * R * (L - c)
        h1 = self.bottom_height
        r1 = min(h1 * self._tan, R)
        return math.pi * r1 * r1 * h1 / 3 + math.pi * R * R * (L - h1)

    @property
    def meridian_area(self) -> float:
        """int_0^L 2 r(h) dh: flat 2 R L; ball pi R^2 / 2 + 2 R (L - R); bull
        2 (a c + pi c^2 / 4) + 2 R (L - c); taper r1 h1 + 2 R (L - h1)."""
        R, L = self.R, self.length
        if self.shape == "flat":
            return 2 * R * L
        if self.shape == "ball":
            return math.pi * R * R / 2 + 2 * R * (L - R)
        if self.shape == "bull":
            c = self.corner_radius
            return 2 * ((R - c) * c + math.pi * c * c / 4) + 2 * R * (L - c)
        h1 = self.bottom_height
        r1 = min(h1 * self._tan, R)
        return r1 * h1 + 2 * R * (L - h1)

    @property
    def area(self) -> float:
        """The surface area of K (Pappus for the curved parts)."""
        R, L = self.R, self.length
        if self.shape == "flat":
            return 2 * math.pi * R * R + 2 * math.pi * R * L
        if self.shape == "ball":
            return 2 * math.pi * R * R + 2 * math.pi * R * (L - R) + math.pi * R * R
        if self.shape == "bull":
            c = self.corner_radius
            a = R - c
            corner = math.pi**2 * c * a + 2 * math.pi * c * c
            return math.pi * a * a + corner + 2 * math.pi * R * (L - c) + math.pi * R * R
        h1 = self.bottom_height
        r1 = min(h1 * self._tan, R)
        return math.pi * r1 * math.hypot(r1, h1) + 2 * math.pi * R * (L - h1) + math.pi * r1**2

    def projected_area(self, u) -> float:
        """The area of K's orthogonal projection onto the plane normal to ``u``.

        Cauchy: A = 1/2 int_{dK} |n . u| dS. With g the angle between u and the axis and a
        meridian normal (n_r, n_h), the azimuthal integral is I(n_r sin g, n_h cos g)
        (:func:`_azimuthal`). Discs of radius rho give pi rho^2 |cos g| / 2, the cylinder
        of height l 2 R l sin g, a cone of slant s (s^2 sin(beta) / 4) I(cos(beta) sin g,
        sin(beta) cos g); a hemisphere pi R^2 / 2 for every u (|n . u| is even on
        the sphere), so a ball is pi R^2 (1 + |cos g|) / 2 + 2 R (L - R) sin g. A bull's
        torus corner is pi c^2 / 2 + (a c / 2) J(g), J(g) = int_0^{pi/2}
        I(sin t sin g, cos t cos g) dt = 2 pi cos g sin t* on [0, t* = pi/2 - g] and
        quadrature on [t*, pi/2] with t = t* + (pi/2 - t*) s^2, where the integrand,
        ~ (t - t*)^{3/2} at t*, becomes analytic in s (64-point Gauss-Legendre: rounding).
        """
        u = np.asarray(u, dtype=float)
        norm = float(np.linalg.norm(u))
        if not norm > 0:
            raise ValueError(f"projected_area: the direction must be nonzero, got {u}")
        cg = min(abs(float(u[2])) / norm, 1.0)
        sg = math.sqrt(max(1.0 - cg * cg, 0.0))
        R, L = self.R, self.length
        rt = self.top_radius
        top = math.pi * rt * rt * cg / 2
        if self.shape == "flat":
            return math.pi * R * R * cg + 2 * R * L * sg
        if self.shape == "ball":
            return math.pi * R * R * (1 + cg) / 2 + 2 * R * (L - R) * sg
        if self.shape == "bull":
            c = self.corner_radius
            a = R - c
            bottom = math.pi * a * a * cg / 2
            side = 2 * R * (L - c) * sg
            return bottom + math.pi * c * c / 2 + a * c / 2 * _corner(cg, sg) + side + top
        h1 = self.bottom_height
        beta = math.radians(self.angle) / 2
        slant = h1 / math.cos(beta)
        cone = (
            slant
            * slant
            * math.sin(beta)
            / 4
            * _azimuthal(math.cos(beta) * sg, math.sin(beta) * cg)
        )
        return cone + 2 * R * (L - h1) * sg + top

    # -- membership ---------------------------------------------------------------------

    def contains(self, local: np.ndarray) -> np.ndarray:
        """(k, 3) points in the cutter frame -> (k,) whether each is in K (closed)."""
        local = np.asarray(local, dtype=float).reshape(-1, 3)
        h = local[:, 2]
        rho = np.hypot(local[:, 0], local[:, 1])
        return (h >= 0) & (h <= self.length) & (rho <= self.radius(h))

    def signed_distance(self, local: np.ndarray) -> np.ndarray:
        """(k, 3) -> (k,) the exact Euclidean signed distance to K (negative inside).

        K is a solid of revolution, so the distance is the planar one from (rho, h) to the
        mirrored meridian region, a convex set whose nearest boundary point to a point with
        rho >= 0 lies on the right half: the minimum over the outline's pieces."""
        local = np.asarray(local, dtype=float).reshape(-1, 3)
        q = np.column_stack([np.hypot(local[:, 0], local[:, 1]), local[:, 2]])
        d = np.min([_piece_distance(piece, q) for piece in self.pieces], axis=0)
        return np.where(self.contains(local), -d, d)

    # -- tessellation -------------------------------------------------------------------

    def segments(self, tolerance: float) -> int:
        """Azimuthal segments whose chord error R (1 - cos(pi / n)) is <= ``tolerance``."""
        return max(3, arc_segments(self.R, 2 * math.pi, tolerance))

    def mesh(self, tolerance: float) -> trimesh.Trimesh:
        """A closed, outward, watertight mesh of K inscribed in it, within ``tolerance`` of
        it (Hausdorff): the profile with chord error tolerance / 2 revolved in sections of
        chord error <= tolerance / 2 (a point of dK is within the first of the revolved
        outline, which is within the second of the facets)."""
        return trimesh_of(self.manifold(tolerance))

    def manifold(self, tolerance: float) -> manifold3d.Manifold:
        """:meth:`mesh` as a manifold3d solid."""
        tolerance = _positive("tolerance", tolerance)
        profile = self.profile(tolerance / 2)
        section = manifold3d.CrossSection([profile])
        raw = manifold3d.Manifold.revolve(section, self.segments(tolerance / 2))
        vertices, faces = arrays_of(raw)
        return solid_of(_snapped(vertices[:, :3], profile), faces, f"the {self.shape} cutter")


def _snapped(vertices: np.ndarray, profile: np.ndarray) -> np.ndarray:
    """Vertices of a revolved profile put back on it: CrossSection rounds coordinates to
    about 1e-8 (Clipper2's integer grid), so each vertex takes the radius and height of
    the nearest profile vertex, along its own azimuth."""
    rho = np.hypot(vertices[:, 0], vertices[:, 1])
    rh = np.column_stack([rho, vertices[:, 2]])
    nearest = np.argmin(((rh[:, None, :] - profile[None]) ** 2).sum(axis=2), axis=1)
    target = profile[nearest]
    scale = np.where(rho > 0, target[:, 0] / np.where(rho > 0, rho, 1.0), 0.0)
    return np.column_stack([vertices[:, :2] * scale[:, None], target[:, 1]])


@overload
def _azimuthal(a: float, b: float) -> float: ...
@overload
def _azimuthal(a: float | np.ndarray, b: float | np.ndarray) -> float | np.ndarray: ...
def _azimuthal(a: float | np.ndarray, b: float | np.ndarray) -> float | np.ndarray:
    """I(a, b) = int_0^{2 pi} |a cos(phi) + b| dphi for a >= 0: 2 pi |b| when |b| >= a,
    else 4 sqrt(a^2 - b^2) + 4 |b| arcsin(|b| / a)."""
    a = np.asarray(a, dtype=float)
    b = np.abs(np.asarray(b, dtype=float))
    safe = np.where(a > b, a, 1.0)
    inner = 4 * np.sqrt(np.maximum(a * a - b * b, 0.0)) + 4 * b * np.arcsin(np.minimum(b / safe, 1))
    out = np.where(a > b, inner, 2 * np.pi * b)
    return float(out) if out.ndim == 0 else out


def _corner(cg: float, sg: float) -> float:
    """J(g) = int_0^{pi/2} I(sin t sin g, cos t cos g) dt (see Cutter.projected_area)."""
    split = math.pi / 2 - math.atan2(sg, cg)  # t* = pi/2 - g
    closed = 2 * math.pi * cg * math.sin(split)
    width = math.pi / 2 - split
    if width <= 0:
        return closed
    s = (_GAUSS[0] + 1) / 2
    t = split + width * s * s
    values = _azimuthal(np.sin(t) * sg, np.cos(t) * cg) * 2 * width * s
    return closed + float(np.dot(_GAUSS[1], values)) / 2


def _piece_distance(piece: Piece, q: np.ndarray) -> np.ndarray:
    """Distances from (k, 2) points to one outline piece."""
    if piece.kind == "segment":
        p0, p1 = np.array(piece.p0), np.array(piece.p1)
        d = p1 - p0
        t = np.clip((q - p0) @ d / (d @ d), 0.0, 1.0)
        return np.linalg.norm(q - p0 - t[:, None] * d, axis=1)
    rel = q - np.array(piece.centre)
    theta = np.arctan2(rel[:, 1], rel[:, 0])
    on = (theta >= piece.a0) & (theta <= piece.a1)
    ends = np.minimum(
        np.linalg.norm(q - np.array(piece.p0), axis=1),
        np.linalg.norm(q - np.array(piece.p1), axis=1),
    )
    return np.where(on, np.abs(np.linalg.norm(rel, axis=1) - piece.radius), ends)
