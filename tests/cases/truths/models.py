"""Independent models of the truth specs: forward map, membership, volume.

Each model knows its parameters (names and bounds in the spec's order), its own forward
map x(q) (NumPy, written from the geometry, not from swept), the constraints its domain
has, a box that surely contains the solid, and an exact membership test ``contains``
(does x(q) = y have a solution in the domain?) decided by inverse kinematics or by the
geometry of the motion, never by a search over q. Its volume comes from a closed form
(``closed_form``), a quadrature, or an estimator (``estimate``) that integrates one or
two coordinates exactly and samples the rest; every formula says where it holds and
checks it (:func:`require`).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from math import asin, pi, sqrt

import numpy as np
from scipy.integrate import IntegrationWarning, quad

from cases.truths.geometry import (
    TAU,
    arc_coverage,
    closest_in_range_mod,
    dh_matrices,
    in_range_mod,
    maximise_concave,
    planar_two_link,
    point_segment_distance2,
    rotate,
    union_length,
)

Box = tuple[tuple[float, float, float], tuple[float, float, float]]
Z = (0.0, 0.0, 1.0)
X = (1.0, 0.0, 0.0)


class FormulaOutOfRange(ValueError):
    """A closed form was asked for outside the range it holds on."""


def require(condition: bool, name: str, why: str) -> None:
    if not condition:
        raise FormulaOutOfRange(f"{name}: the formula needs {why}")


def lens_area(a: float, delta: float) -> float:
    """Area of the intersection of two disks of radius a whose centres are delta apart."""
    if delta >= 2 * a:
        return 0.0
    return 2 * a**2 * math.acos(delta / (2 * a)) - delta / 2 * sqrt(4 * a**2 - delta**2)


def polar(points: np.ndarray):
    """rho, psi (angle about z), z of (N, 3) points."""
    x, y, z = np.asarray(points, dtype=float).T
    return np.hypot(x, y), np.arctan2(y, x), z


@dataclass(frozen=True)
class Model:
    """Base: a parameter box, optional inequality constraints (values >= 0), a box around
    the solid. Subclasses give ``point`` and ``contains``, and ``closed_form`` or
    ``estimate``."""

    name: str

    names: tuple[str, ...] = ()
    bounds: tuple[tuple[float, float], ...] = ()

    @property
    def lower(self) -> np.ndarray:
        return np.array([b[0] for b in self.bounds], dtype=float)

    @property
    def upper(self) -> np.ndarray:
        return np.array([b[1] for b in self.bounds], dtype=float)

    def inequalities(self, q: np.ndarray) -> np.ndarray:
        """(N, m) values that are >= 0 on the domain (none: the box is the domain)."""
        return np.zeros((len(q), 0))

    def equations(self, q: np.ndarray) -> np.ndarray:
        """(N, k) values that are 0 on the domain."""
        return np.zeros((len(q), 0))

    def sample(self, count: int, rng: np.random.Generator) -> np.ndarray:
        """``count`` parameter vectors uniform in the domain (rejection from the box)."""
        out, have = [], 0
        while have < count:
            q = rng.uniform(self.lower, self.upper, (max(2 * count, 1000), len(self.bounds)))
            q = q[(self.inequalities(q) >= 0).all(axis=1)]
            out.append(q)
            have += len(q)
        return np.concatenate(out)[:count]

    def chart(self):
        """(bounds, lift): a box of free coordinates and the map to admissible q (the
        parameter box itself unless the domain has an equation)."""
        return self.bounds, lambda w: w

    def point(self, q: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def contains(self, points: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    @property
    def box(self) -> Box:
        raise NotImplementedError

    def closed_form(self) -> float | None:
        return None

    def estimate(self, count: int, rng: np.random.Generator) -> tuple[float, float] | None:
        return None


def plain_monte_carlo(model: Model, count: int, rng: np.random.Generator, chunk=200_000):
    """Uniform points in ``model.box`` classified by ``model.contains``: (V, stderr)."""
    lo, hi = (np.array(b, dtype=float) for b in model.box)
    hits = 0
    for start in range(0, count, chunk):
        n = min(chunk, count - start)
        hits += int(model.contains(rng.uniform(lo, hi, (n, 3))).sum())
    p = hits / count
    volume = float(np.prod(hi - lo))
    return volume * p, volume * sqrt(p * (1 - p) / count)


def weighted_mean(sampler, count: int, chunk: int = 1_000_000):
    """Mean and standard error of the samples ``sampler(n)`` returns, drawn in chunks."""
    total = total2 = 0.0
    for start in range(0, count, chunk):
        values = sampler(min(chunk, count - start))
        total += float(values.sum())
        total2 += float((values**2).sum())
    mean = total / count
    variance = max(total2 / count - mean**2, 0.0)
    return mean, sqrt(variance / count)


# --------------------------------------------------------------------------------------
# Serial arms (standard DH)


@dataclass(frozen=True)
class Joint:
    """One standard DH row. Revolute ("R"): theta = offset + q. Prismatic ("P"): d =
    offset + q, theta is the constant ``theta``."""

    kind: str
    theta: float = 0.0
    d: float = 0.0
    a: float = 0.0
    alpha: float = 0.0


def chain_point(joints, tool, q: np.ndarray) -> np.ndarray:
    """Tool point of the chain base first: T_1(q_1) ... T_n(q_n) (tool, 1)."""
    q = np.atleast_2d(q)
    t = np.broadcast_to(np.eye(4), (len(q), 4, 4))
    for joint, qi in zip(joints, q.T):
        theta = joint.theta + qi if joint.kind == "R" else np.full_like(qi, joint.theta)
        d = joint.d + qi if joint.kind == "P" else np.full_like(qi, joint.d)
        t = t @ dh_matrices(theta, d, joint.a, joint.alpha)
    return (t @ np.append(np.asarray(tool, dtype=float), 1.0))[:, :3]


def rot_x(alpha: float, v) -> np.ndarray:
    c, s = math.cos(alpha), math.sin(alpha)
    x, y, z = v
    return np.array([x, c * y - s * z, s * y + c * z])


def rot_z(theta: float, v) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    x, y, z = v
    return np.array([c * x - s * y, s * x + c * y, z])


def sign_of(value: float, name: str, what: str) -> int:
    """+1 or -1 for value = +-1 (to 1e-12), else the model does not apply."""
    for s in (1, -1):
        if abs(value - s) < 1e-12:
            return s
    raise FormulaOutOfRange(f"{name}: the inverse kinematics needs {what}")


@dataclass(frozen=True)
class Arm(Model):
    """A serial chain of DH rows with joint limits; the point is the tool point."""

    joints: tuple[Joint, ...] = ()
    tool: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def point(self, q):
        return chain_point(self.joints, self.tool, q)


@dataclass(frozen=True)
class BaseRevoluteArm(Arm):
    """Three joints, the first revolute about the base z axis. After joint 1 the point is
    Rot_z(theta1) (u, hy, z): the rest of the chain moves it in the (u, z) plane at the
    constant offset hy. So a point (rho, psi, z) is reached iff some branch u = +-sqrt(rho^2
    - hy^2) is reached by joints 2-3 and theta1 = psi - atan2(hy, u) is within joint 1's
    limits (modulo 2 pi). ``sub_solutions(u, z)`` are joints 2-3's inverse kinematics."""

    def sub_solutions(self, u, z):
        raise NotImplementedError

    @property
    def hy(self) -> float:
        raise NotImplementedError

    @property
    def sub_reach(self) -> float:
        """A bound on |(u - a1, z - d1)| over joints 2-3."""
        raise NotImplementedError

    def solutions(self, points):
        """Every IK branch: a list of (q (N, 3), valid (N,))."""
        rho, psi, z = polar(points)
        w2 = rho**2 - self.hy**2
        real = w2 >= 0
        w = np.sqrt(np.maximum(w2, 0))
        out = []
        for s in (1, -1):
            u = s * w
            q1 = psi - np.arctan2(self.hy, u) - self.joints[0].theta
            ok1 = real & in_range_mod(q1, *self.bounds[0])
            for q23, ok in self.sub_solutions(u, z):
                out.append((np.column_stack([q1, *q23]), ok1 & ok))
        return out

    def contains(self, points):
        return np.any([ok for _, ok in self.solutions(points)], axis=0)

    @property
    def meridian(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """(rho range, z range) surely holding the solid's meridian section."""
        j1 = self.joints[0]
        reach = self.sub_reach
        rho_max = sqrt((abs(j1.a) + reach) ** 2 + self.hy**2)
        return (abs(self.hy), rho_max), (j1.d - reach, j1.d + reach)

    @property
    def box(self) -> Box:
        (_, r), (z0, z1) = self.meridian
        return (-r, -r, z0), (r, r, z1)

    def estimate(self, count, rng):
        """V = int int rho C(rho, z) drho dz, C the angle of joint-1 positions that reach
        (rho, z): the union of one arc of joint 1's range per reached branch u = +-sqrt(rho^2
        - hy^2), starting at lo1 + offset1 + atan2(hy, u). (rho, z) uniform in the meridian
        box; C is exact, so only the 2-D integral is sampled."""
        (r0, r1), (z0, z1) = self.meridian
        lo1, hi1 = self.bounds[0]
        length = hi1 - lo1

        def sampler(n):
            rho = rng.uniform(r0, r1, n)
            z = rng.uniform(z0, z1, n)
            w = np.sqrt(np.maximum(rho**2 - self.hy**2, 0))
            starts, present = [], []
            for s in (1, -1):
                u = s * w
                reached = np.any([ok for _, ok in self.sub_solutions(u, z)], axis=0)
                starts.append(lo1 + self.joints[0].theta + np.arctan2(self.hy, u))
                present.append(reached)
            return rho * arc_coverage(starts, present, length)

        mean, error = weighted_mean(sampler, count)
        area = (r1 - r0) * (z1 - z0)
        return area * mean, area * error


@dataclass(frozen=True)
class ElbowArm(BaseRevoluteArm):
    """Revolute 1 with alpha1 = +-pi/2, revolutes 2 and 3 about parallel axes (alpha2 = 0
    or pi), any d, a, alpha3, offsets and tool (PUMA, UR, ABB IRB, a plain elbow arm).

    Frame 2 sees the tool at radius r3 and angle theta3 + phi3 with t' = (a3, 0, d3) +
    Rot_x(alpha3) tool. Frame 1 sees the planar two-link point P = a2 e(theta2) + r3
    e(theta2 + sigma (theta3 + phi3)) (sigma = cos alpha2) at height h = d2 + sigma t'_z.
    The base sees Rot_z(theta1) (a1 + Px, -eps h, d1 + eps Py), eps = sin alpha1: so u =
    a1 + Px, hy = -eps h, and the planar inverse kinematics gives both elbows."""

    @property
    def _frame(self):
        j1, j2, j3 = self.joints
        kinds = "".join(j.kind for j in self.joints)
        require(kinds == "RRR", self.name, "three revolute joints")
        eps = sign_of(math.sin(j1.alpha), self.name, "alpha1 = +-pi/2")
        sigma = sign_of(math.cos(j2.alpha), self.name, "alpha2 = 0 or pi")
        t = np.array([j3.a, 0.0, j3.d]) + rot_x(j3.alpha, self.tool)
        r3, phi3 = math.hypot(t[0], t[1]), math.atan2(t[1], t[0])
        require(r3 > 0 and abs(j2.a) > 0, self.name, "a2 != 0 and the tool off joint 3's axis")
        return eps, sigma, r3, phi3, j2.d + sigma * t[2]

    @property
    def hy(self):
        eps, _, _, _, h = self._frame
        return -eps * h

    @property
    def sub_reach(self):
        _, _, r3, _, _ = self._frame
        return abs(self.joints[1].a) + r3

    def sub_solutions(self, u, z):
        j1, j2, j3 = self.joints
        eps, sigma, r3, phi3, _ = self._frame
        flip = pi if j2.a < 0 else 0.0  # a2 e(t) = |a2| e(t + pi)
        px, py = u - j1.a, eps * (z - j1.d)
        reachable, branches = planar_two_link(px, py, abs(j2.a), r3)
        out = []
        for t, g in branches:
            q2 = t - flip - j2.theta
            q3 = sigma * (g + flip) - phi3 - j3.theta
            ok = reachable & in_range_mod(q2, *self.bounds[1]) & in_range_mod(q3, *self.bounds[2])
            out.append(((q2, q3), ok))
        return out

    def closed_form(self):
        """All three joints with ranges of 2 pi or more and a1 = 0: joints 2-3 sweep the
        annulus Ri <= |P| <= Ro (Ro = |a2| + r3, Ri = ||a2| - r3|) and joint 1 revolves it
        at the offset h. With u = sqrt(rho^2 - h^2), rho drho = u du, so V = 2 pi int u dA
        over the half annulus u >= 0: V = 4 pi (Ro^3 - Ri^3) / 3, whatever h."""
        full = all(hi - lo >= TAU - 1e-12 for lo, hi in self.bounds)
        if not (full and self.joints[0].a == 0):
            return None
        _, _, r3, _, _ = self._frame
        a2 = abs(self.joints[1].a)
        return 4 * pi / 3 * ((a2 + r3) ** 3 - abs(a2 - r3) ** 3)


@dataclass(frozen=True)
class StanfordArm(BaseRevoluteArm):
    """R (alpha1 = -pi/2), R (alpha2 = +pi/2), P (constant theta3): the Stanford arm.

    Frame 2 sees the tool at (X0, Y0, Z0 + d), (X0, Y0, Z0) = Rot_z(theta3) ((a3, 0, 0) +
    Rot_x(alpha3) tool), d the prismatic offset. Frame 1: Rot_z(theta2) (a2 + X0, -(Z0 + d),
    d2 + Y0). Base: Rot_z(theta1) (a1 + P1, h, d1 - P2) with h = d2 + Y0. So |(P1, P2)|^2 =
    A^2 + m^2 (A = a2 + X0, m = Z0 + d): m = +-sqrt(|P|^2 - A^2) and theta2 = atan2(P2, P1) -
    atan2(-m, A)."""

    @property
    def _frame(self):
        j1, j2, j3 = self.joints
        require("".join(j.kind for j in self.joints) == "RRP", self.name, "joints R, R, P")
        require(
            abs(j1.alpha + pi / 2) < 1e-12 and abs(j2.alpha - pi / 2) < 1e-12,
            self.name,
            "alpha1 = -pi/2, alpha2 = pi/2",
        )
        x0, y0, z0 = rot_z(j3.theta, np.array([j3.a, 0.0, 0.0]) + rot_x(j3.alpha, self.tool))
        return j2.a + x0, z0, j2.d + y0

    @property
    def hy(self):
        return self._frame[2]

    @property
    def sub_reach(self):
        a, z0, _ = self._frame
        lo, hi = self.bounds[2]
        d = self.joints[2].d
        return sqrt(a**2 + max(abs(z0 + d + lo), abs(z0 + d + hi)) ** 2)

    def sub_solutions(self, u, z):
        j1, j2, j3 = self.joints
        a, z0, _ = self._frame
        p1, p2 = u - j1.a, j1.d - z
        m2 = p1**2 + p2**2 - a**2
        real = m2 >= 0
        out = []
        for s in (1, -1):
            m = s * np.sqrt(np.maximum(m2, 0))
            q2 = np.arctan2(p2, p1) - np.arctan2(-m, a) - j2.theta
            q3 = m - z0 - j3.d
            lo, hi = self.bounds[2]
            ok = real & in_range_mod(q2, *self.bounds[1]) & (q3 >= lo - 1e-12) & (q3 <= hi + 1e-12)
            out.append(((q2, q3), ok))
        return out


@dataclass(frozen=True)
class ScaraArm(Arm):
    """R, R about parallel vertical axes (alpha1 = 0, alpha2 = 0 or pi), then P along the
    last axis, tool at the prismatic joint's origin: the point is the planar two-link point
    a1 e(theta1) + a2 e(theta1 + theta2) at height d1 + d2 + sigma (d3 + q3).

    Its volume is the stroke times the planar workspace's area, and that area is int rho
    C(rho) drho, C the angle of positions at radius rho: cos(theta2) = (rho^2 - a1^2 -
    a2^2) / (2 a1 a2), each elbow theta2 = +-acos within joint 2's limits giving an arc of
    joint 1's range starting at lo1 + atan2(a2 sin theta2, a1 + a2 cos theta2). One 1-D
    quadrature (scipy quad, breakpoints where an elbow meets a limit)."""

    @property
    def _frame(self):
        j1, j2, j3 = self.joints
        require("".join(j.kind for j in self.joints) == "RRP", self.name, "joints R, R, P")
        require(
            abs(j1.alpha) < 1e-12
            and j3.a == 0
            and j3.alpha == 0
            and j3.theta == 0
            and tuple(self.tool) == (0.0, 0.0, 0.0),
            self.name,
            "alpha1 = 0, a plain prismatic joint 3 and the tool at its origin",
        )
        sigma = sign_of(math.cos(j2.alpha), self.name, "alpha2 = 0 or pi")
        require(j1.a > 0 and j2.a > 0, self.name, "a1, a2 > 0")
        return sigma

    def _elbows(self, rho):
        """(start of joint 1's arc, elbow within limits) for both elbows at radius rho."""
        j1, j2, _ = self.joints
        a1, a2 = j1.a, j2.a
        c = (rho**2 - a1**2 - a2**2) / (2 * a1 * a2)
        reach = np.abs(c) <= 1
        g = np.arccos(np.clip(c, -1, 1))
        starts, present = [], []
        for e in (g, -g):
            starts.append(
                self.bounds[0][0] + j1.theta + np.arctan2(a2 * np.sin(e), a1 + a2 * np.cos(e))
            )
            present.append(reach & in_range_mod(e - j2.theta, *self.bounds[1]))
        return starts, present

    def contains(self, points):
        sigma = self._frame
        j1, j2, j3 = self.joints
        x, y, z = np.asarray(points, dtype=float).T
        q3 = sigma * (z - j1.d - j2.d) - j3.d
        ok3 = (q3 >= self.bounds[2][0] - 1e-12) & (q3 <= self.bounds[2][1] + 1e-12)
        reachable, branches = planar_two_link(x, y, j1.a, j2.a)
        inside = np.zeros(len(x), dtype=bool)
        for t, g in branches:
            inside |= (
                reachable
                & in_range_mod(t - j1.theta, *self.bounds[0])
                & in_range_mod(g - j2.theta, *self.bounds[1])
            )
        return inside & ok3

    @property
    def box(self) -> Box:
        sigma = self._frame
        j1, j2, j3 = self.joints
        r = j1.a + j2.a
        ends = [j1.d + j2.d + sigma * (j3.d + b) for b in self.bounds[2]]
        return (-r, -r, min(ends)), (r, r, max(ends))

    def planar_area(self) -> tuple[float, float]:
        """(area, quad's error estimate) of the planar workspace."""
        self._frame  # noqa: B018 -- checks the chain is a SCARA
        j1, j2, _ = self.joints
        a1, a2 = j1.a, j2.a
        length = self.bounds[0][1] - self.bounds[0][0]

        def integrand(rho):
            starts, present = self._elbows(np.array([rho]))
            return rho * float(arc_coverage(starts, present, length)[0])

        lo, hi = abs(a1 - a2), a1 + a2
        breaks = []
        for limit in self.bounds[1]:
            g = limit + j2.theta
            breaks.append(sqrt(max(a1**2 + a2**2 + 2 * a1 * a2 * math.cos(g), 0)))
        # the arcs' union has kinks where its form changes: short pieces keep each smooth
        # or nearly so, and a quadrature that does not converge is an error, not a warning
        edges = sorted({*np.linspace(lo, hi, 129), *(b for b in breaks if lo < b < hi)})
        area = error = 0.0
        with warnings.catch_warnings():
            warnings.simplefilter("error", IntegrationWarning)
            for left, right in zip(edges[:-1], edges[1:]):
                piece, err = quad(integrand, left, right, limit=200, epsabs=1e-14, epsrel=1e-12)
                area, error = area + piece, error + err
        return area, error

    def closed_form(self):
        area, error = self.planar_area()
        require(error < 1e-9 * max(area, 1e-30), self.name, "a converged quadrature")
        return area * (self.bounds[2][1] - self.bounds[2][0])


@dataclass(frozen=True)
class PlanarArm(Arm):
    """Revolute joints about parallel axes (every alpha = 0) and no prismatic joint: every
    tool point has the same z, so the workspace lies in a plane and has volume 0."""

    def closed_form(self):
        require(
            all(j.kind == "R" and j.alpha == 0 for j in self.joints),
            self.name,
            "revolute joints with alpha = 0",
        )
        return 0.0

    def contains(self, points):
        return np.zeros(len(points), dtype=bool)

    @property
    def box(self) -> Box:
        r = sum(abs(j.a) for j in self.joints) + math.hypot(*self.tool[:2])
        z = sum(j.d for j in self.joints) + self.tool[2]
        return (-r, -r, z - 1e-9), (r, r, z + 1e-9)


@dataclass(frozen=True)
class SurfaceArm(Arm):
    """Two joint variables: x maps a 2-D box smoothly, so its image is a surface (a set of
    measure zero, by Sard's theorem and the area formula): volume 0."""

    def closed_form(self):
        require(len(self.joints) == 2, self.name, "two joints")
        return 0.0


@dataclass(frozen=True)
class WristShellArm(Arm):
    """An elbow arm (waist about z, shoulder and elbow about parallel axes, no offsets: the
    wrist centre W at |W| = |l1 e(q2) + l2 e(q2 + q3)|) carrying a spherical wrist whose
    joints all pass through W, the tool a fixed t from W. With the waist and shoulder a
    full turn, the elbow over [0, pi] and the wrist turning the tool through every
    direction, W fills the shell |l1 - l2| <= |W| <= l1 + l2 and the tool fills the shell
    r1 - t <= |p| <= r2 + t (t <= r1): V = 4/3 pi ((r2 + t)^3 - (r1 - t)^3). The wrist's
    rows have a = 0 but the last, whose a and d and the tool give t."""

    @property
    def _radii(self) -> tuple[float, float, float]:
        j = self.joints
        require(all(k.kind == "R" for k in j) and len(j) >= 5, self.name, "5+ revolute joints")
        require(
            j[0].a == 0 and j[0].d == 0 and j[1].d == 0 and j[2].d == 0,
            self.name,
            "a waist through the shoulder and no offsets in the arm",
        )
        require(
            j[1].alpha == 0 and j[2].alpha == 0 and all(k.a == 0 and k.d == 0 for k in j[3:-1]),
            self.name,
            "parallel shoulder and elbow, a wrist through one point",
        )
        span = [hi - lo for lo, hi in self.bounds]
        full = 2 * pi - 1e-9
        require(
            span[0] >= full and span[1] >= full and self.bounds[2] == (0.0, pi),
            self.name,
            "a full waist and shoulder, the elbow over [0, pi]",
        )
        last = j[-1]
        tool = np.array([last.a, 0.0, last.d]) + rot_x(last.alpha, self.tool)
        t = float(np.linalg.norm(tool))
        l1, l2 = abs(j[1].a), abs(j[2].a)
        require(t <= abs(l1 - l2), self.name, "a tool offset within the inner radius")
        return abs(l1 - l2) - t, l1 + l2 + t, t

    def closed_form(self):
        inner, outer, _ = self._radii
        return 4 / 3 * pi * (outer**3 - inner**3)

    def contains(self, points):
        inner, outer, _ = self._radii
        r = np.linalg.norm(points, axis=1)
        return (r >= inner) & (r <= outer)

    @property
    def box(self) -> Box:
        _, outer, _ = self._radii
        return (-outer,) * 3, (outer,) * 3


GRIDS = (2, 8, 24)  # equal-area grids of the tool axis c: 2 n^2 directions, coarse first
ZOOMS = 6  # local 7 x 7 refinements about the best c, each a third of the last spacing
CHUNK = 1024  # points per search (a grid of c for each)


def sphere_grid(n: int) -> np.ndarray:
    """(2 n^2, 3) unit vectors, one per cell of an equal-area grid (n bands of z, 2n of
    longitude)."""
    z = (np.arange(n) + 0.5) / n * 2 - 1
    phi = (np.arange(2 * n) + 0.5) / (2 * n) * TAU
    z, phi = (v.ravel() for v in np.meshgrid(z, phi, indexing="ij"))
    ring = np.sqrt(1 - z**2)
    return np.column_stack([ring * np.cos(phi), ring * np.sin(phi), z])


def zoomed(c: np.ndarray, spacing: float) -> np.ndarray:
    """(R, 49, 3) unit vectors about each of ``c`` (R, 3): a 7 x 7 grid of half the
    ``spacing`` in its tangent plane, projected onto the sphere."""
    helper = np.where(np.abs(c[:, :1]) < 0.9, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    e1 = np.cross(c, helper)
    e1 /= np.linalg.norm(e1, axis=1)[:, None]
    e2 = np.cross(c, e1)
    steps = (np.arange(7) - 3) * spacing / 2
    x, y = (v.ravel() for v in np.meshgrid(steps, steps, indexing="ij"))
    local = c[:, None] + x[None, :, None] * e1[:, None] + y[None, :, None] * e2[:, None]
    return local / np.linalg.norm(local, axis=2)[..., None]


@dataclass(frozen=True)
class SRSArm(Arm):
    """A 7-joint redundant arm of the S-R-S kind (KUKA LBR iiwa): every a = 0; joints 1-3
    meet at the shoulder S = (0, 0, d1), joints 5-7 at the wrist, the tool on joint 7's
    axis. With l1 = d3, l2 = d5, t = d7 + tool_z and a, b, c the unit vectors along the
    upper arm (z2), the forearm (z4) and the tool axis (z6), the tool point is
    ``S + l1 a + l2 b + t c``, and joint 7 does not move it.

    The bending joints 2, 4, 6 (limits +-beta) set the angles between e3 and a, a and b,
    b and c, when the twists of each pair (1, 2), (3, 4), (5, 6) have opposite signs
    (e3 . z2 = -sin alpha1 sin alpha2 cos q2, and so on). The turning joints 1, 3, 5 set
    the azimuth of each bend; a range of +-pi/2 or more, with the bend's sign flipping it
    by pi, gives every azimuth. So a point p = y - S is reached iff unit a, b, c exist
    with l1 a + l2 b + t c = p, a . e3 >= cos beta2, a . b >= cos beta4, b . c >=
    cos beta6.

    Membership: c is searched on the unit sphere (the wrist W = p - t c); for a given W,
    |W| fixes the elbow's triangle (a at angle A from W's direction, b at angle B on the
    other side, the bend allowed iff |W| >= the forearm-folded |W| at beta4), and the one
    free angle psi (the elbow's turn about W) enters both remaining constraints as
    ``g_i = A_i + X_i cos psi + Y_i sin psi >= 0``; ``max_psi min(g1, g2)`` is exact
    (the maximum of either, or where they cross). A witness c with margin >= 0 proves
    the point inside; the search is equal-area grids of c, then zooms about the best c.
    A point is called outside when no witness is found, wrong where the witnesses are too
    few for the search to meet: 30 000 meridian points searched again with 48 bands and 9
    zooms changed one answer (in to out: a witness only the coarser grids met), so misses
    are about 3e-5 of the points, a volume bias of about 2e-4 m^3 on the iiwa (0.4 of the
    truth's standard error).
    """

    @property
    def _geometry(self) -> tuple[float, float, float, float, float, float, float]:
        j = self.joints
        require(len(j) == 7 and all(k.kind == "R" for k in j), self.name, "7 revolute joints")
        require(all(k.a == 0 for k in j), self.name, "every a = 0")
        require(j[1].d == 0 and j[3].d == 0 and j[5].d == 0, self.name, "d2 = d4 = d6 = 0")
        for first in (0, 2, 4):
            s = sign_of(math.sin(j[first].alpha), self.name, "twists +-pi/2")
            s *= sign_of(math.sin(j[first + 1].alpha), self.name, "twists +-pi/2")
            require(s == -1, self.name, "opposite twists in each pair (1, 2), (3, 4), (5, 6)")
        require(j[6].alpha == 0 and self.tool[:2] == (0.0, 0.0), self.name, "tool on axis 7")
        for k in (0, 2, 4):
            lo, hi = self.bounds[k]
            require(-lo >= pi / 2 and hi >= pi / 2, self.name, "turning joints reach +-pi/2")
        betas = []
        for k in (1, 3, 5):
            lo, hi = self.bounds[k]
            require(lo == -hi and 0 < hi <= pi, self.name, "bending joints in [-beta, beta]")
            betas.append(hi)
        t = j[6].d + self.tool[2]
        return j[0].d, j[2].d, j[4].d, t, *betas

    @property
    def radii(self) -> tuple[float, float]:
        """The wrist's |W| range: from the elbow folded to beta4, to straight."""
        _, l1, l2, _, _, beta4, _ = self._geometry
        return sqrt(l1**2 + l2**2 + 2 * l1 * l2 * math.cos(beta4)), l1 + l2

    def margin(self, p: np.ndarray, c: np.ndarray) -> np.ndarray:
        """max over the elbow's turn psi of the least constraint margin (the wrist's
        distance within its |W| range, over t, and the cosines' margins), for tool axis c
        (unit, (..., 3)) and points p (relative to S, broadcast): >= 0 iff reached so."""
        return self._elbow(p, c)[0]

    def _elbow(self, p: np.ndarray, c: np.ndarray):
        """(margin, upper arm a, forearm b) at the best turn psi of the elbow."""
        _, l1, l2, t, beta2, _, beta6 = self._geometry
        w_min, w_max = self.radii
        wrist = p - t * c
        w = np.linalg.norm(wrist, axis=-1)
        reach = np.minimum(w - w_min, w_max - w) / t  # the elbow's triangle closes
        w = np.maximum(w, 1e-300)
        axis = wrist / w[..., None]
        cos_a = np.clip((w**2 + l1**2 - l2**2) / (2 * w * l1), -1, 1)
        cos_b = np.clip((w**2 + l2**2 - l1**2) / (2 * w * l2), -1, 1)
        sin_a, sin_b = np.sqrt(1 - cos_a**2), np.sqrt(1 - cos_b**2)
        helper = np.where(np.abs(axis[..., :1]) < 0.9, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
        u1 = np.cross(axis, helper)
        u1 /= np.linalg.norm(u1, axis=-1)[..., None]
        u2 = np.cross(axis, u1)
        # a = cos_a axis + sin_a e(psi), b = cos_b axis - sin_b e(psi), e = cos u1 + sin u2;
        # a . e3 - cos beta2 and b . c - cos beta6 are then A + X cos psi + Y sin psi
        a1, x1, y1 = cos_a * axis[..., 2] - math.cos(beta2), sin_a * u1[..., 2], sin_a * u2[..., 2]
        a2 = cos_b * np.sum(axis * c, axis=-1) - math.cos(beta6)
        x2, y2 = -sin_b * np.sum(u1 * c, axis=-1), -sin_b * np.sum(u2 * c, axis=-1)
        r = np.hypot(x1 - x2, y1 - y2)
        cross = np.arccos(np.clip((a2 - a1) / np.maximum(r, 1e-300), -1, 1))
        phase = np.arctan2(y1 - y2, x1 - x2)
        psi = np.stack(
            [np.arctan2(y1, x1), np.arctan2(y2, x2), phase + cross, phase - cross], axis=-1
        )
        cos, sin = np.cos(psi), np.sin(psi)
        low = np.minimum(
            a1[..., None] + x1[..., None] * cos + y1[..., None] * sin,
            a2[..., None] + x2[..., None] * cos + y2[..., None] * sin,
        )
        k = np.argmax(low, axis=-1)[..., None]
        margin = np.minimum(np.take_along_axis(low, k, -1)[..., 0], reach)
        cos, sin = np.take_along_axis(cos, k, -1), np.take_along_axis(sin, k, -1)
        e = cos * u1 + sin * u2
        return (
            margin,
            cos_a[..., None] * axis + sin_a[..., None] * e,
            cos_b[..., None] * axis - sin_b[..., None] * e,
        )

    def contains(self, points):
        return self._witnesses(points)[0]

    def _witnesses(self, points):
        """(found, p relative to S, tool axis c) for each point: c a witness where found."""
        s, _, _, t, _, _, _ = self._geometry
        w_min, w_max = self.radii
        p = np.asarray(points, dtype=float) - [0.0, 0.0, s]
        r = np.linalg.norm(p, axis=1)
        found = np.zeros(len(p), dtype=bool)
        c = np.zeros_like(p)
        open_ = np.flatnonzero((r >= w_min - t) & (r <= w_max + t))
        for start in range(0, len(open_), CHUNK):
            rows = open_[start : start + CHUNK]
            found[rows], c[rows] = self._searched(p[rows])
        return found, p, c

    def _searched(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Whether a witness c is found for each point (coarse grids first, then zooms
        about the best c), and the best c."""
        found = np.zeros(len(p), dtype=bool)
        best = np.full(len(p), -np.inf)
        best_c = np.zeros((len(p), 3))
        spacing = 2 / GRIDS[-1]
        for level in range(len(GRIDS) + ZOOMS):
            rows = np.flatnonzero(~found)
            if not rows.size:
                break
            if level < len(GRIDS):
                candidates = np.broadcast_to(
                    sphere_grid(GRIDS[level]), (len(rows), 2 * GRIDS[level] ** 2, 3)
                )
            else:
                candidates = zoomed(best_c[rows], spacing)  # (R, 49, 3)
                spacing /= 3
            m = self.margin(p[rows, None], candidates)
            k = np.argmax(m, axis=1)
            top = m[np.arange(len(rows)), k]
            better = top > best[rows]
            best[rows[better]] = top[better]
            best_c[rows[better]] = candidates[np.arange(len(rows)), k][better]
            found[rows] = best[rows] >= 0
        return found, best_c

    def solutions(self, points):
        """Joint values reaching each point found inside (q7 = 0), from its witness: each
        turning / bending pair aims its axis (a, b, c in turn), the bend's sign chosen to
        keep the turn within its limits. (q (N, 7), found (N,))."""
        found, p, c = self._witnesses(points)
        _, a, b = self._elbow(p, c)
        q = np.zeros((len(p), 7))
        frame = np.broadcast_to(np.eye(3), (len(p), 3, 3))
        for pair, target in zip((0, 2, 4), (a, b, c)):
            turn, bend = self.joints[pair], self.joints[pair + 1]
            v = np.einsum("nji,nj->ni", frame, target)  # in the frame before the pair
            sign = math.sin(bend.alpha)  # the axis is (sign sin q_b cos q_t, ..., cos q_b)
            options = []
            for branch in (1, -1):
                q_b = branch * np.arccos(np.clip(v[:, 2], -1, 1)) - bend.theta
                q_t = np.arctan2(sign * branch * v[:, 1], sign * branch * v[:, 0]) - turn.theta
                ok = in_range_mod(q_t, *self.bounds[pair])
                ok &= in_range_mod(q_b, *self.bounds[pair + 1])
                options.append((q_t, q_b, ok))
            (t1, b1, ok1), (t2, b2, _) = options
            q[:, pair], q[:, pair + 1] = np.where(ok1, t1, t2), np.where(ok1, b1, b2)
            for k in (pair, pair + 1):
                joint = self.joints[k]
                frame = (
                    frame
                    @ dh_matrices(joint.theta + q[:, k], joint.d, joint.a, joint.alpha)[:, :3, :3]
                )
        return q, found

    @property
    def box(self) -> Box:
        s, _, _, t, _, _, _ = self._geometry
        r = self.radii[1] + t
        return (-r, -r, s - r), (r, r, s + r)

    def estimate(self, count, rng):
        """V = 2 pi int int rho 1[(rho, z) reached] drho dz: the workspace is a solid of
        revolution about z (every azimuth of every bend is reached), so only its meridian
        section [0, R] x [s - R, s + R] is sampled, stratified: two uniform points in each
        cell of an m x m grid (2 m^2 ~ count). The standard error is the stratified one,
        each cell's variance estimated from its pair: A / (2 m^2) sqrt(sum (f1 - f2)^2)."""
        (_, _, z0), (r, _, z1) = self.box
        m = max(1, round(sqrt(count / 2)))
        cells = np.stack(np.meshgrid(np.arange(m), np.arange(m), indexing="ij"), -1)
        u = (cells.reshape(-1, 1, 2) + rng.uniform(size=(m * m, 2, 2))) / m
        rho, z = r * u[..., 0], z0 + (z1 - z0) * u[..., 1]
        points = np.column_stack([rho.ravel(), 0 * rho.ravel(), z.ravel()])
        f = 2 * pi * rho * self.contains(points).reshape(rho.shape)
        area = r * (z1 - z0)
        return area * float(f.mean()), area / (2 * m * m) * float(
            np.sqrt(np.sum((f[:, 0] - f[:, 1]) ** 2))
        )


# --------------------------------------------------------------------------------------
# Rotations, screws, translations of shapes


@dataclass(frozen=True)
class RevolvedDisk(Model):
    """Disk {(R + r cos t, 0, r sin t)} turned about z by v in [0, turn]. A point at angle
    psi is covered iff some v = psi (mod 2 pi) is in [0, turn] and (rho - R)^2 + z^2 <= a^2.
    Pappus: V = pi a^2 R min(turn, 2 pi) (a < R)."""

    big: float = 3.0
    a: float = 1.0
    turn: float = TAU

    def point(self, q):
        r, t, v = q.T
        g = np.column_stack([self.big + r * np.cos(t), 0 * r, r * np.sin(t)])
        return rotate(g, Z, v)

    def contains(self, points):
        rho, psi, z = polar(points)
        return in_range_mod(psi, 0, self.turn) & ((rho - self.big) ** 2 + z**2 <= self.a**2)

    @property
    def box(self):
        r = self.big + self.a
        return (-r, -r, -self.a), (r, r, self.a)

    def closed_form(self):
        require(self.a < self.big, self.name, "a < R")
        return pi * self.a**2 * self.big * min(self.turn, TAU)


@dataclass(frozen=True)
class RotatedBox(Model):
    """Box [x0, x1] x [y0, y1] x [z0, z1] turned about the z axis by v in [0, turn].

    Membership: at radius rho the box's section is a set S of angles bounded by the
    angles where the circle crosses the lines x = x0, x1, y = y0, y1. The point at angle psi
    is covered iff the arc [psi - turn, psi] meets S, i.e. one of its ends is in S or one of
    S's boundary angles is on it.

    Volume: a turn of 2 pi or more sweeps the annulus dmin <= rho <= dmax of the section
    (dmin the distance from the axis to the rectangle, dmax to its farthest corner): V = pi
    (dmax^2 - dmin^2) h. A box with an edge on the axis (x0 = y0 = 0) turned by phi <= 3
    pi/2: the section is half the first rectangle, a sector of radius dmax and angle phi,
    half the last: V = (ab + phi (a^2 + b^2) / 2) h, while the two ends do not overlap."""

    x0: float = 0.0
    x1: float = 1.0
    y0: float = 0.0
    y1: float = 1.0
    z0: float = 0.0
    z1: float = 1.0
    turn: float = pi / 2

    def point(self, q):
        return rotate(q[:, :3], Z, q[:, 3])

    def _in_section(self, rho, theta, slack=1e-12):
        x, y = rho * np.cos(theta), rho * np.sin(theta)
        return (
            (x >= self.x0 - slack)
            & (x <= self.x1 + slack)
            & (y >= self.y0 - slack)
            & (y <= self.y1 + slack)
        )

    def contains(self, points):
        rho, psi, z = polar(points)
        tall = (z >= self.z0) & (z <= self.z1)
        covered = self._in_section(rho, psi) | self._in_section(rho, psi - self.turn)
        safe = np.maximum(rho, 1e-300)
        candidates = []
        for c in (self.x0, self.x1):
            acos = np.arccos(np.clip(c / safe, -1, 1))
            candidates += [(acos, np.abs(c) <= rho), (-acos, np.abs(c) <= rho)]
        for c in (self.y0, self.y1):
            asin_ = np.arcsin(np.clip(c / safe, -1, 1))
            candidates += [(asin_, np.abs(c) <= rho), (pi - asin_, np.abs(c) <= rho)]
        for theta, real in candidates:
            on_arc = in_range_mod(psi - theta, 0, self.turn)
            covered |= real & on_arc & self._in_section(rho, theta, 1e-9)
        return tall & covered

    @property
    def _distances(self):
        corners = [(x, y) for x in (self.x0, self.x1) for y in (self.y0, self.y1)]
        dmax = max(math.hypot(*c) for c in corners)
        nx = min(max(0.0, self.x0), self.x1)
        ny = min(max(0.0, self.y0), self.y1)
        return math.hypot(nx, ny), dmax

    @property
    def box(self):
        r = self._distances[1]
        return (-r, -r, self.z0), (r, r, self.z1)

    def closed_form(self):
        dmin, dmax = self._distances
        h = self.z1 - self.z0
        if self.turn >= TAU:
            return pi * (dmax**2 - dmin**2) * h
        a, b = self.x1 - self.x0, self.y1 - self.y0
        require(
            self.x0 == 0 and self.y0 == 0 and self.turn <= 3 * pi / 2,
            self.name,
            "a full turn, or an edge on the axis and a turn <= 3 pi / 2",
        )
        return (a * b + self.turn * (a**2 + b**2) / 2) * h


@dataclass(frozen=True)
class BallRevolved(Model):
    """Ball of radius r centred (R, 0, 0) turned about z by v in [0, turn]; parametric
    (rho, theta, phi, v) or implicit (x, y, z, v). The point is covered iff its distance to
    the nearest centre, at the angle v in [0, turn] closest to its own, is <= r.

    Volume: a turn of 2 pi or more and R >= r: the torus 2 pi^2 R r^2 (Pappus); R < r: the
    spindle torus, whose section at height z is the disk of radius R + s when s = sqrt(r^2 -
    z^2) >= R: V = 2 pi^2 R r^2 + pi int_{|z| <= z0} (s - R)^2 dz, z0 = sqrt(r^2 - R^2),
    = 2 pi^2 R r^2 + pi (2 z0 (r^2 + R^2) - 2 z0^3 / 3 - 2 R (z0 R + r^2 asin(z0 / r))). A
    partial turn with R > r: the wedge of the meridian disk (Pappus, pi r^2 R turn) plus the
    two half balls at the ends, V = 4 pi r^3 / 3 + pi r^2 R turn, while the ends do not meet
    (turn <= 2 pi - 2 asin(r / R))."""

    big: float = 2.0
    r: float = 0.5
    turn: float = TAU
    implicit: bool = False

    def _entity(self, q):
        if self.implicit:
            return q[:, :3]
        rho, theta, phi = q[:, 0], q[:, 1], q[:, 2]
        return np.column_stack(
            [
                self.big + rho * np.sin(theta) * np.cos(phi),
                rho * np.sin(theta) * np.sin(phi),
                rho * np.cos(theta),
            ]
        )

    def inequalities(self, q):
        if not self.implicit:
            return super().inequalities(q)
        x, y, z = q[:, :3].T
        return (self.r**2 - (x - self.big) ** 2 - y**2 - z**2)[:, None]

    def point(self, q):
        return rotate(self._entity(q), Z, q[:, 3])

    def contains(self, points):
        rho, psi, z = polar(points)
        cos = closest_in_range_mod(psi, 0, self.turn)
        return rho**2 + self.big**2 - 2 * rho * self.big * cos + z**2 <= self.r**2

    @property
    def box(self):
        s = self.big + self.r
        return (-s, -s, -self.r), (s, s, self.r)

    def closed_form(self):
        big, r = self.big, self.r
        if self.turn >= TAU:
            if big >= r:
                return 2 * pi**2 * big * r**2
            z0 = sqrt(r**2 - big**2)
            extra = (
                2 * z0 * (r**2 + big**2)
                - 2 * z0**3 / 3
                - 2 * big * (z0 * big + r**2 * asin(z0 / r))
            )
            return 2 * pi**2 * big * r**2 + pi * extra
        require(
            big > r and self.turn <= TAU - 2 * asin(r / big),
            self.name,
            "a full turn, or R > r and turn <= 2 pi - 2 asin(r / R)",
        )
        return 4 * pi * r**3 / 3 + pi * r**2 * big * self.turn


@dataclass(frozen=True)
class DiskTwoRotations(BallRevolved):
    """Disk {(R + r cos t, 0, r sin t)} in the xz plane, turned about the x axis by u in
    [0, pi], then about the z axis by v in [0, turn]. The x axis is the disk's diameter
    line: Rot_x(-u) takes any (y, z) to (0, +-sqrt(y^2 + z^2)) for some u in [0, pi], so a
    point is reached iff Rot_z(-v) of it lies in the ball of radius a about (R, 0, 0) for
    some v: the ball turned by ``turn``, whose volume :class:`BallRevolved` gives."""

    def point(self, q):
        r, t, u, v = q.T
        g = np.column_stack([self.big + r * np.cos(t), 0 * r, r * np.sin(t)])
        return rotate(rotate(g, X, u), Z, v)


@dataclass(frozen=True)
class CapsuleRevolved(Model):
    """Ball (radius r, centre (R, 0, 0)) translated by (0, 0, s), s in [0, L], then turned
    about z by v in [0, turn]. A point is covered iff its horizontal distance to the centre
    line at the closest angle v, with its height's distance to [0, L], is <= r.

    Volume: the capsule C has the stadium meridian M (area 2 r L + pi r^2, symmetric about
    rho = R); the turned C is the wedge of M (Pappus: R |M| turn) and the halves of C that
    stick out at either end (together |C| = pi r^2 L + 4 pi r^3 / 3), while R > r and the
    ends do not meet (turn <= 2 pi - 2 asin(r / R))."""

    big: float = 1.0
    r: float = 0.3
    length: float = 0.8
    turn: float = 2 * pi / 3

    def point(self, q):
        rho, theta, phi, s, v = q.T
        g = np.column_stack(
            [
                self.big + rho * np.sin(theta) * np.cos(phi),
                rho * np.sin(theta) * np.sin(phi),
                rho * np.cos(theta) + s,
            ]
        )
        return rotate(g, Z, v)

    def contains(self, points):
        rho, psi, z = polar(points)
        cos = closest_in_range_mod(psi, 0, self.turn)
        dz = z - np.clip(z, 0, self.length)
        return rho**2 + self.big**2 - 2 * rho * self.big * cos + dz**2 <= self.r**2

    @property
    def box(self):
        s = self.big + self.r
        return (-s, -s, -self.r), (s, s, self.length + self.r)

    def closed_form(self):
        big, r, length = self.big, self.r, self.length
        require(
            big > r and self.turn <= TAU - 2 * asin(r / big),
            self.name,
            "R > r and turn <= 2 pi - 2 asin(r / R)",
        )
        return (
            self.turn * big * (2 * r * length + pi * r**2) + pi * r**2 * length + 4 * pi * r**3 / 3
        )


@dataclass(frozen=True)
class ConeTurned(Model):
    """Implicit cone x^2 + y^2 <= (r z / h)^2, 0 <= z <= h, turned by t in [0, turn] about
    the vertical line through (c, 0, 0). Its section at height z is a disk of radius r z / h
    centred at distance R = |c| from the axis; the point is covered iff it is within that
    radius of the centre at the closest angle.

    Volume: the meridian triangle |rho - R| <= r z / h has area r h and centroid R
    (Pappus: R r h turn), plus the two half cones at the ends: V = pi r^2 h / 3 + R r h
    turn, while r < R and the ends do not meet (turn <= 2 pi - 2 asin(r / R))."""

    r: float = 0.5
    h: float = 1.0
    c: float = 2.0
    turn: float = pi

    def inequalities(self, q):
        x, y, z = q[:, :3].T
        return ((self.r * z / self.h) ** 2 - x**2 - y**2)[:, None]

    def point(self, q):
        return rotate(q[:, :3], Z, q[:, 3], origin=(self.c, 0.0, 0.0))

    def contains(self, points):
        p = np.asarray(points, dtype=float) - (self.c, 0.0, 0.0)
        rho, psi, z = polar(p)
        centre_angle = math.atan2(0.0, -self.c)
        big = abs(self.c)
        cos = closest_in_range_mod(psi - centre_angle, 0, self.turn)
        s = self.r * z / self.h
        return (z >= 0) & (z <= self.h) & (rho**2 + big**2 - 2 * rho * big * cos <= s**2)

    @property
    def box(self):
        s = abs(self.c) + self.r
        return (self.c - s, -s, 0.0), (self.c + s, s, self.h)

    def closed_form(self):
        big = abs(self.c)
        require(
            self.r < big and self.turn <= TAU - 2 * asin(self.r / big),
            self.name,
            "r < R and turn <= 2 pi - 2 asin(r / R)",
        )
        return pi * self.r**2 * self.h / 3 + big * self.r * self.h * self.turn


@dataclass(frozen=True)
class CylinderTumbled(Model):
    """Implicit cylinder x^2 + y^2 <= a^2, |z| <= h/2 turned about the x axis by v in [0,
    turn], turn >= 2 pi. At abscissa x the section is the rectangle |y| <= w = sqrt(a^2 -
    x^2), |z| <= h/2, which holds the axis: a full turn sweeps the disk of radius sqrt(w^2 +
    h^2/4). V = pi int (a^2 - x^2 + h^2/4) dx = pi (4 a^3 / 3 + a h^2 / 2)."""

    a: float = 0.5
    h: float = 2.0
    turn: float = 3 * pi

    def inequalities(self, q):
        x, y = q[:, 0], q[:, 1]
        return (self.a**2 - x**2 - y**2)[:, None]

    def point(self, q):
        return rotate(q[:, :3], X, q[:, 3])

    def contains(self, points):
        x, y, z = np.asarray(points, dtype=float).T
        return (np.abs(x) <= self.a) & (y**2 + z**2 <= self.a**2 - x**2 + self.h**2 / 4)

    @property
    def box(self):
        s = sqrt(self.a**2 + self.h**2 / 4)
        return (-self.a, -s, -s), (self.a, s, s)

    def closed_form(self):
        require(self.turn >= TAU, self.name, "a turn of 2 pi or more")
        return pi * (4 * self.a**3 / 3 + self.a * self.h**2 / 2)


@dataclass(frozen=True)
class BallOverTriangle(Model):
    """Implicit ball of radius r translated by (A s, B t, 0) over s, t >= 0, s + t <= 1:
    the Minkowski sum of the ball and the triangle T = (0,0), (A,0), (0,B). A point is in it
    iff its distance to T is <= r. Steiner's formula for a planar convex T: V = 2 r |T| +
    (pi r^2 / 2) perimeter(T) + 4 pi r^3 / 3 (any A, B, r > 0)."""

    r: float = 0.25
    big_a: float = 2.0
    big_b: float = 1.0

    def inequalities(self, q):
        x, y, z, s, t = q.T
        return np.column_stack([self.r**2 - x**2 - y**2 - z**2, 1 - s - t])

    def point(self, q):
        x, y, z, s, t = q.T
        return np.column_stack([x + self.big_a * s, y + self.big_b * t, z])

    def contains(self, points):
        x, y, z = np.asarray(points, dtype=float).T
        a, b = self.big_a, self.big_b
        inside = (x >= 0) & (y >= 0) & (x / a + y / b <= 1)
        d2 = np.minimum.reduce(
            [
                point_segment_distance2(x, y, 0, 0, a, 0),
                point_segment_distance2(x, y, a, 0, 0, b),
                point_segment_distance2(x, y, 0, b, 0, 0),
            ]
        )
        return np.where(inside, 0.0, d2) + z**2 <= self.r**2

    @property
    def box(self):
        r = self.r
        return (-r, -r, -r), (self.big_a + r, self.big_b + r, r)

    def closed_form(self):
        a, b, r = self.big_a, self.big_b, self.r
        require(a > 0 and b > 0 and r > 0, self.name, "A, B, r > 0")
        return 2 * r * a * b / 2 + pi * r**2 / 2 * (a + b + math.hypot(a, b)) + 4 * pi * r**3 / 3


@dataclass(frozen=True)
class EllipsoidTranslated(Model):
    """Implicit ellipsoid (x/a)^2 + (y/b)^2 + (z/c)^2 <= 1 translated by s d, s in [0, 1].
    A point is in it iff the quadratic min over s in [0, 1] of sum ((p_i - s d_i)/a_i)^2 is
    <= 1. Cavalieri along d: V = |E| + |d| (area of E's shadow across d) = 4 pi abc / 3 + pi
    abc sqrt((dx/a)^2 + (dy/b)^2 + (dz/c)^2) (any d)."""

    axes: tuple[float, float, float] = (0.6, 0.4, 0.3)
    offset: tuple[float, float, float] = (1.0, 0.5, 0.8)

    def inequalities(self, q):
        return (1 - ((q[:, :3] / self.axes) ** 2).sum(1))[:, None]

    def point(self, q):
        return q[:, :3] + q[:, 3:4] * np.asarray(self.offset)

    def contains(self, points):
        p = np.asarray(points, dtype=float) / self.axes
        d = np.asarray(self.offset) / self.axes
        s = np.clip(p @ d / (d @ d), 0, 1)
        return ((p - s[:, None] * d) ** 2).sum(1) <= 1

    @property
    def box(self):
        axes, d = np.asarray(self.axes), np.asarray(self.offset)
        return tuple(np.minimum(0, d) - axes), tuple(np.maximum(0, d) + axes)

    def closed_form(self):
        a, b, c = self.axes
        d = np.asarray(self.offset) / self.axes
        return 4 * pi * a * b * c / 3 + pi * a * b * c * float(np.linalg.norm(d))


@dataclass(frozen=True)
class ScrewDisk(Model):
    """Disk {(R + r cos t, 0, r sin t)} under the screw about z: turned by v, advanced p v,
    v in [0, 2 pi N]. A point at angle psi in [0, 2 pi) is covered iff one of v = psi + 2 pi
    k <= 2 pi N puts it within a of (R, p v) in its half plane.

    Volume: every half plane holds N disks of radius a centred p 2 pi apart on the line
    rho = R; for equal disks on a line each one meets the union of the earlier ones in its
    lens with the previous one, so the section has area pi a^2 + (N - 1)(pi a^2 - lens(2 pi
    p)), centroid R: V = 2 pi R (pi a^2 + (N - 1)(pi a^2 - lens)) (a < R, N whole)."""

    big: float = 2.0
    a: float = 1.0
    pitch: float = 1 / TAU
    turns: int = 2

    def point(self, q):
        r, t, v = q.T
        g = np.column_stack([self.big + r * np.cos(t), 0 * r, r * np.sin(t)])
        return rotate(g, Z, v) + np.outer(self.pitch * v, Z)

    def contains(self, points):
        rho, psi, z = polar(points)
        psi = np.mod(psi, TAU)
        inside = np.zeros(len(rho), dtype=bool)
        for k in range(self.turns + 1):
            v = psi + TAU * k
            inside |= (v <= TAU * self.turns) & (
                (rho - self.big) ** 2 + (z - self.pitch * v) ** 2 <= self.a**2
            )
        return inside

    @property
    def box(self):
        s = self.big + self.a
        return (-s, -s, -self.a), (s, s, self.pitch * TAU * self.turns + self.a)

    def closed_form(self):
        a = self.a
        require(
            a < self.big and self.turns >= 1 and self.pitch >= 0,
            self.name,
            "a < R, whole turns N >= 1, pitch >= 0",
        )
        section = pi * a**2 + (self.turns - 1) * (pi * a**2 - lens_area(a, TAU * self.pitch))
        return TAU * self.big * section


@dataclass(frozen=True)
class ScrewBall(Model):
    """Ball of radius r centred (R, 0, 0) (parametric or implicit) under the screw about z
    by v in [0, turn] at pitch p: centre (R cos v, R sin v, p v).

    Membership: g(v) = |y - centre(v)|^2 = rho^2 + R^2 - 2 rho R cos(v - psi) + (z - p v)^2.
    Where cos(v - psi) < 0, g > R^2 > r^2 (R > r); on each window |v - psi - 2 pi k| <=
    pi/2, g'' >= 2 p^2 > 0: bisection of g' gives its minimum there. Covered iff min g <=
    r^2.

    Volume: in the half plane at angle phi, turn k covers (t = v - phi - 2 pi k) the
    heights p (phi + 2 pi k) + [min (p t - w(t)), max (p t + w(t))], w(t)^2 = r^2 - rho^2 -
    R^2 + 2 rho R cos t, t over the window and [0, turn]; p t + w(t) is concave there, so
    each end is one bisection and a clip. V = int int rho |union of those| drho dphi, the
    length exact and (rho, phi) uniform in [R - r, R + r] x [0, 2 pi).

    Voids: none while no half-plane section has a hole (a point of the complement then
    leaves within its half plane). Each turn's part of a section meets every line rho =
    const in one interval, over an interval of rho, and consecutive whole turns are the same
    shape shifted by 2 pi p, so a hole needs two turns that overlap at two separate rho
    but not between. For both specs here no section has one: checked on a 200 x 900 raster
    of 72 half planes. That is not a proof, so the catalog leaves their voids unknown."""

    big: float = 1.5
    r: float = 0.5
    pitch: float = 0.1
    turn: float = 4 * pi
    implicit: bool = False

    def _entity(self, q):
        if self.implicit:
            return q[:, :3]
        rho, theta, phi = q[:, 0], q[:, 1], q[:, 2]
        return np.column_stack(
            [
                self.big + rho * np.sin(theta) * np.cos(phi),
                rho * np.sin(theta) * np.sin(phi),
                rho * np.cos(theta),
            ]
        )

    def inequalities(self, q):
        if not self.implicit:
            return super().inequalities(q)
        x, y, z = q[:, :3].T
        return (self.r**2 - (x - self.big) ** 2 - y**2 - z**2)[:, None]

    def point(self, q):
        v = q[:, 3]
        return rotate(self._entity(q), Z, v) + np.outer(self.pitch * v, Z)

    def _check(self):
        require(self.big > self.r and self.pitch > 0, self.name, "R > r and pitch > 0")

    def contains(self, points):
        self._check()
        rho, psi, z = polar(points)
        big, p = self.big, self.pitch
        best = np.full(len(rho), np.inf)
        for k in range(-1, int(math.ceil(self.turn / TAU)) + 1):
            lo = np.maximum(psi + TAU * k - pi / 2, 0.0)
            hi = np.minimum(psi + TAU * k + pi / 2, self.turn)
            ok = lo <= hi

            def slope(v):
                return -(2 * rho * big * np.sin(v - psi) - 2 * p * (z - p * v))

            v = maximise_concave(slope, lo, np.maximum(lo, hi))
            g = rho**2 + big**2 - 2 * rho * big * np.cos(v - psi) + (z - p * v) ** 2
            best = np.where(ok, np.minimum(best, g), best)
        return best <= self.r**2

    @property
    def box(self):
        s = self.big + self.r
        return (-s, -s, -self.r), (s, s, self.pitch * self.turn + self.r)

    def section_lengths(self, rho, phi):
        """|{z : (rho, phi, z) covered}| for arrays rho, phi."""
        big, r, p = self.big, self.r, self.pitch
        cos_tm = np.clip((rho**2 + big**2 - r**2) / (2 * rho * big), -1, 1)
        tm = np.arccos(cos_tm)
        base = r**2 - rho**2 - big**2

        def f(t):
            return p * t + np.sqrt(np.maximum(base + 2 * rho * big * np.cos(t), 0))

        def slope(t):
            with np.errstate(divide="ignore", invalid="ignore"):
                w = np.sqrt(np.maximum(base + 2 * rho * big * np.cos(t), 0))
                return p - rho * big * np.sin(t) / w

        top = maximise_concave(slope, -tm, tm)
        ks = range(-1, int(math.ceil(self.turn / TAU)) + 1)
        lows, highs, valid = [], [], []
        for k in ks:
            t0 = np.maximum(-tm, -phi - TAU * k)
            t1 = np.minimum(tm, self.turn - phi - TAU * k)
            shift = p * (phi + TAU * k)
            highs.append(shift + f(np.clip(top, t0, t1)))
            lows.append(shift - f(np.clip(top, -t1, -t0)))
            valid.append(t0 <= t1)
        return union_length(np.array(lows), np.array(highs), np.array(valid))

    def estimate(self, count, rng):
        self._check()
        big, r = self.big, self.r

        def sampler(n):
            rho = rng.uniform(big - r, big + r, n)
            phi = rng.uniform(0, TAU, n)
            return rho * self.section_lengths(rho, phi)

        mean, error = weighted_mean(sampler, count)
        area = 2 * r * TAU
        return area * mean, area * error


@dataclass(frozen=True)
class PaperSurface(Model):
    """Seed 000, eqs. 18-21: the surface z^2 + (x^2 + 2 y^2)/2 = 30, z >= 0, over 0 <= x
    <= 4.5, |y| <= 2, turned about z by pi q4, q4 in [0, turn / pi]; implicit (x, y, z, q4:
    four parameters, one equation) or parametric (q1, q2, q4).

    Membership: a point (rho, psi, z) can only come from the surface points on the circle of
    radius rho at height z: x^2 + y^2 = rho^2 and x^2 + 2 y^2 = 60 - 2 z^2 give y^2 = 60 - 2
    z^2 - rho^2 and x = sqrt(rho^2 - y^2); with 0 <= y^2 <= 4 and x <= 4.5 the candidates
    are (x, +-|y|) at angles psi0 = +-atan2(|y|, x), and the point is covered iff psi - psi0
    is in [0, turn] (mod 2 pi) for one of them. The copies of the surface cross one another
    (two psi0 per circle): the sweep folds over itself.

    Volume: for a turn of 2 pi or more, y^2 runs over [max(0, rho^2 - 20.25), min(4,
    rho^2)] on the circle, so z over [zlo(rho), zhi(rho)] with z^2 = (60 - rho^2 - y^2)/2:
    V = 2 pi int rho (zhi - zlo) drho, a 1-D quadrature. For a partial turn, ``estimate``
    integrates the angle exactly (the union of the arcs [psi0, psi0 + turn]) and samples
    (rho, z)."""

    turn: float = TAU
    implicit: bool = True

    def equations(self, q):
        if not self.implicit:
            return super().equations(q)
        x, y, z = q[:, :3].T
        return (z**2 + (x**2 + 2 * y**2) / 2 - 30)[:, None]

    def sample(self, count, rng):
        x = rng.uniform(0, 4.5, count)
        y = rng.uniform(-2, 2, count)
        q4 = rng.uniform(0, self.turn / pi, count)
        if not self.implicit:
            return np.column_stack([x, y, q4])
        return np.column_stack([x, y, np.sqrt(30 - (x**2 + 2 * y**2) / 2), q4])

    def chart(self):
        if not self.implicit:
            return super().chart()
        bounds = (self.bounds[0], self.bounds[1], self.bounds[3])

        def lift(w):
            x, y, q4 = np.atleast_2d(w).T
            return np.column_stack([x, y, np.sqrt(30 - (x**2 + 2 * y**2) / 2), q4])

        return bounds, lift

    def point(self, q):
        if self.implicit:
            g, q4 = q[:, :3], q[:, 3]
        else:
            x, y, q4 = q.T
            g = np.column_stack([x, y, np.sqrt(30 - (x**2 + 2 * y**2) / 2)])
        return rotate(g, Z, pi * q4)

    def _candidates(self, rho, z):
        y2 = 60 - 2 * z**2 - rho**2
        x2 = rho**2 - y2
        valid = (z >= 0) & (y2 >= 0) & (y2 <= 4) & (x2 >= 0) & (x2 <= 4.5**2)
        angle = np.arctan2(np.sqrt(np.maximum(y2, 0)), np.sqrt(np.maximum(x2, 0)))
        return valid, angle

    def contains(self, points):
        rho, psi, z = polar(points)
        valid, angle = self._candidates(rho, z)
        return valid & (
            in_range_mod(psi - angle, 0, self.turn) | in_range_mod(psi + angle, 0, self.turn)
        )

    @property
    def box(self):
        r = sqrt(4.5**2 + 4)
        return (-r, -r, sqrt(30 - (4.5**2 + 8) / 2)), (r, r, sqrt(30))

    def closed_form(self):
        if self.turn < TAU:
            return None

        def height(rho):
            bottom, top = self._band(np.array(rho))
            return float(rho * (top - bottom))

        rho_max = sqrt(4.5**2 + 4)
        value, error = quad(
            height, 0, rho_max, points=[2.0, 4.5], limit=200, epsabs=1e-13, epsrel=1e-13
        )
        require(error < 1e-10, self.name, "a converged quadrature")
        return TAU * value

    @staticmethod
    def _band(rho):
        """The heights [zlo, zhi] of the surface points on the circle of radius rho."""
        top = np.sqrt((60 - rho**2 - np.maximum(0.0, rho**2 - 4.5**2)) / 2)
        bottom = np.sqrt((60 - rho**2 - np.minimum(4.0, rho**2)) / 2)
        return bottom, top

    def estimate(self, count, rng):
        """rho uniform in [0, sqrt 24.25], z uniform in its band [zlo, zhi]: V = rho_max
        E[rho (zhi - zlo) C(rho, z)], C the covered angle."""
        r1 = sqrt(4.5**2 + 4)

        def sampler(n):
            rho = rng.uniform(0, r1, n)
            bottom, top = self._band(rho)
            z = rng.uniform(bottom, top)
            valid, angle = self._candidates(rho, z)
            cover = arc_coverage((angle, -angle), (valid, valid), self.turn)
            return rho * (top - bottom) * cover

        mean, error = weighted_mean(sampler, count)
        return r1 * mean, r1 * error


def segment_distance2_3d(points: np.ndarray, a, b) -> np.ndarray:
    """Squared distance from (N, 3) points to the segment [a, b] in space."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    d = b - a
    t = np.clip((points - a) @ d / (d @ d), 0, 1)
    return ((points - a - t[:, None] * d) ** 2).sum(1)


@dataclass(frozen=True)
class CylinderTranslated(Model):
    """Implicit cylinder x^2 + y^2 <= a^2, 0 <= z <= h translated by s d, s in [0, 1]. A
    point is in it iff the s in [0, 1] with |p_xy - s d_xy| <= a (a quadratic's interval)
    meet those with 0 <= p_z - s d_z <= h. Cavalieri along d: V = pi a^2 h + |d| (2 a h
    sin(theta) + pi a^2 |cos(theta)|), theta the angle between d and the axis (the shadow is
    a rectangle and two half ellipses); any d."""

    a: float = 0.5
    h: float = 1.0
    offset: tuple[float, float, float] = (1.0, 0.0, 0.0)

    def inequalities(self, q):
        return (self.a**2 - q[:, 0] ** 2 - q[:, 1] ** 2)[:, None]

    def point(self, q):
        return q[:, :3] + q[:, 3:4] * np.asarray(self.offset)

    def contains(self, points):
        p = np.asarray(points, dtype=float)
        d = np.asarray(self.offset, dtype=float)
        lo, hi = np.zeros(len(p)), np.ones(len(p))
        big_a = d[0] ** 2 + d[1] ** 2
        b = p[:, 0] * d[0] + p[:, 1] * d[1]
        c = p[:, 0] ** 2 + p[:, 1] ** 2 - self.a**2
        if big_a > 0:
            disc = b**2 - big_a * c
            root = np.sqrt(np.maximum(disc, 0))
            lo, hi = np.maximum(lo, (b - root) / big_a), np.minimum(hi, (b + root) / big_a)
            hi = np.where(disc >= 0, hi, -np.inf)
        else:
            hi = np.where(c <= 0, hi, -np.inf)
        z = p[:, 2]
        if d[2] != 0:
            ends = np.sort(np.column_stack([(z - self.h) / d[2], z / d[2]]), axis=1)
            lo, hi = np.maximum(lo, ends[:, 0]), np.minimum(hi, ends[:, 1])
        else:
            hi = np.where((z >= 0) & (z <= self.h), hi, -np.inf)
        return lo <= hi

    @property
    def box(self):
        d = np.asarray(self.offset)
        lo = np.minimum(0, d) + (-self.a, -self.a, 0)
        hi = np.maximum(0, d) + (self.a, self.a, self.h)
        return tuple(lo), tuple(hi)

    def closed_form(self):
        d = np.asarray(self.offset, dtype=float)
        length = float(np.linalg.norm(d))
        cos = abs(d[2]) / length if length else 1.0
        sin = sqrt(max(0.0, 1 - cos**2))
        shadow = 2 * self.a * self.h * sin + pi * self.a**2 * cos
        return pi * self.a**2 * self.h + length * shadow


@dataclass(frozen=True)
class BallOverParallelogram(Model):
    """Implicit ball of radius r translated by s d1 + t d2, s, t in [0, 1]: the Minkowski
    sum of the ball and the parallelogram P spanned by d1, d2. A point is in it iff its
    distance to P (the normal offset when its projection falls in P, else the nearest
    edge) is <= r. Steiner: V = 2 r |P| + (pi r^2 / 2) perimeter(P) + 4 pi r^3 / 3, |P| =
    |d1 x d2|, perimeter 2 (|d1| + |d2|) (d1, d2 not parallel)."""

    r: float = 0.25
    d1: tuple[float, float, float] = (1.0, 0.0, 0.0)
    d2: tuple[float, float, float] = (0.0, 1.0, 0.0)

    def inequalities(self, q):
        return (self.r**2 - (q[:, :3] ** 2).sum(1))[:, None]

    def point(self, q):
        return q[:, :3] + q[:, 3:4] * np.asarray(self.d1) + q[:, 4:5] * np.asarray(self.d2)

    def contains(self, points):
        p = np.asarray(points, dtype=float)
        d1, d2 = np.asarray(self.d1, dtype=float), np.asarray(self.d2, dtype=float)
        normal = np.cross(d1, d2)
        normal = normal / np.linalg.norm(normal)
        height = p @ normal
        gram = np.array([[d1 @ d1, d1 @ d2], [d1 @ d2, d2 @ d2]])
        s, t = np.linalg.solve(gram, np.column_stack([p @ d1, p @ d2]).T)
        inside = (s >= 0) & (s <= 1) & (t >= 0) & (t <= 1)
        corners = [np.zeros(3), d1, d1 + d2, d2]
        edges = np.minimum.reduce(
            [segment_distance2_3d(p, corners[i], corners[(i + 1) % 4]) for i in range(4)]
        )
        return np.where(inside, height**2, edges) <= self.r**2

    @property
    def box(self):
        corners = np.array([np.zeros(3), self.d1, np.add(self.d1, self.d2), self.d2])
        return tuple(corners.min(0) - self.r), tuple(corners.max(0) + self.r)

    def closed_form(self):
        d1, d2 = np.asarray(self.d1, dtype=float), np.asarray(self.d2, dtype=float)
        area = float(np.linalg.norm(np.cross(d1, d2)))
        require(area > 0, self.name, "d1 and d2 not parallel")
        perimeter = 2 * (np.linalg.norm(d1) + np.linalg.norm(d2))
        return 2 * self.r * area + pi * self.r**2 / 2 * perimeter + 4 * pi * self.r**3 / 3


@dataclass(frozen=True)
class Framed(Model):
    """Another model seen in a rigid frame: x = o + M x_inner (M a rotation). Volumes are
    the inner model's; membership maps the point back."""

    inner: Model | None = None
    rotation: tuple[tuple[float, float, float], ...] = ((1, 0, 0), (0, 1, 0), (0, 0, 1))
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self):
        object.__setattr__(self, "names", self.inner.names)
        object.__setattr__(self, "bounds", self.inner.bounds)

    def inequalities(self, q):
        return self.inner.inequalities(q)

    def equations(self, q):
        return self.inner.equations(q)

    def sample(self, count, rng):
        return self.inner.sample(count, rng)

    def chart(self):
        return self.inner.chart()

    def point(self, q):
        return self.inner.point(q) @ np.asarray(self.rotation, dtype=float).T + self.origin

    def contains(self, points):
        back = (np.asarray(points, dtype=float) - self.origin) @ np.asarray(self.rotation)
        return self.inner.contains(back)

    @property
    def box(self):
        lo, hi = self.inner.box
        corners = np.array(
            [[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
        )
        world = corners @ np.asarray(self.rotation, dtype=float).T + self.origin
        return tuple(world.min(0)), tuple(world.max(0))

    def closed_form(self):
        return self.inner.closed_form()

    def estimate(self, count, rng):
        return self.inner.estimate(count, rng)


@dataclass(frozen=True)
class RootSurfaceTurned(Model):
    """The surface (r(v) cos u, r(v) sin u, v), r = sqrt(2 + cos(pi/18) cos v), u in
    [0, 1], |v| <= 1, turned about the x axis by t in [0, turn]: a fold with no closed form
    (swept cuts it by numbers, swept.mesh.numeric_folds).

    In cylindrical coordinates about x, (x, rho, phi), the turn adds t to phi. A surface
    point has x = r cos u, rho^2 = r^2 sin^2 u + v^2, so on the circle (x, rho) its v solves
    h(v) = 2 + c cos v + v^2 - x^2 - rho^2 = 0, even in v and increasing in |v| (2v > c sin
    v): v = +-w, by bisection; it is on the surface where |w| <= 1 and u = acos(x / r(w))
    is in [0, 1], at the angles phi0 = atan2(+-w, r sin u). A point is covered iff phi -
    phi0 is in [0, turn] mod 2 pi for one of them; the volume is the integral over (x, rho)
    of rho times the length of the union of the two arcs [phi0, phi0 + turn]."""

    turn: float = pi / 2

    def point(self, q):
        u, v, t = q.T
        r = np.sqrt(2 + np.cos(pi / 18) * np.cos(v))
        return rotate(np.column_stack([r * np.cos(u), r * np.sin(u), v]), X, t)

    def _angles(self, x: np.ndarray, rho: np.ndarray) -> np.ndarray:
        """(n, 2) angles phi0 of the surface's points on the circles (x, rho), NaN where
        there is none."""
        c = math.cos(pi / 18)
        target = x**2 + rho**2 - 2
        lo, hi = np.zeros_like(x), np.full_like(x, 1.0)
        for _ in range(60):  # h(w) = c cos w + w^2 - target, increasing on [0, 1]
            mid = (lo + hi) / 2
            below = c * np.cos(mid) + mid**2 < target
            lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
        w = (lo + hi) / 2
        r = np.sqrt(2 + c * np.cos(w))
        found = np.abs(c * np.cos(w) + w**2 - target) <= 1e-9
        with np.errstate(invalid="ignore"):
            u = np.arccos(np.clip(x / r, -1, 1))
            found &= (np.abs(x) <= r) & (u <= 1)
        side = r * np.sin(u)
        angles = np.column_stack([np.arctan2(w, side), np.arctan2(-w, side)])
        return np.where(found[:, None], angles, np.nan)

    def contains(self, points):
        x, y, z = points.T
        rho, phi = np.hypot(y, z), np.arctan2(z, y)
        angles = self._angles(x, rho)
        with np.errstate(invalid="ignore"):
            return (np.mod(phi[:, None] - angles, TAU) <= self.turn + 1e-12).any(1)

    @property
    def box(self):
        near = sqrt(2 + math.cos(pi / 18) * math.cos(1.0)) * math.cos(1.0)  # v = +-1, u = 1
        far = sqrt(2 + math.cos(pi / 18))  # v = 0, u = 0
        reach = 1.7  # |(y, z)| <= r(1) sin 1 and 1 in quadrature: 1.671
        return (near - 0.01, -1.01, -1.01), (far + 0.01, reach, reach)

    def estimate(self, count, rng):
        (x0, _, _), (x1, reach, _) = self.box

        def sampler(n):
            x, rho = rng.uniform(x0, x1, n), rng.uniform(0, reach, n)
            a, b = self._angles(x, rho).T
            one = np.where(np.isnan(a), 0.0, self.turn)
            gap = np.mod(a - b, TAU)  # the arcs [b, b + turn] and [a, a + turn] overlap
            both = np.minimum(2 * self.turn, self.turn + np.minimum(gap, TAU - gap))
            length = np.where(np.isnan(a) | np.isnan(b), one, both)
            return (x1 - x0) * reach * rho * length

        return weighted_mean(sampler, count)
