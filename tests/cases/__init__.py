"""Ground truths: specs beside this file, each with its closed-form volume, area and bbox.

``from cases import CASES`` (tests/ is on the test path): ``CASES[name].sweep()`` loads the
spec, and the formulas below read their constants from that same spec, so the two cannot
drift apart. Each formula states the range it holds on; a spec outside it fails at import.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations
from math import pi, sin, sqrt, tan
from pathlib import Path

import numpy as np

from swept import Sweep, load

DIRECTORY = Path(__file__).parent


@dataclass(frozen=True)
class Case:
    """A spec and what the exact solid must come out as."""

    name: str
    volume: float
    area: float | None  # None: no closed form known
    bbox: tuple[tuple[float, float, float], tuple[float, float, float]]
    voids: int = 0
    components: int = 1

    @property
    def spec(self) -> Path:
        return DIRECTORY / f"{self.name}.toml"

    def sweep(self) -> Sweep:
        return load(self.spec)

    @property
    def box_volume(self) -> float:
        lo, hi = np.array(self.bbox)
        return float(np.prod(hi - lo))


def constants(name: str) -> dict[str, float]:
    return {k: float(v) for k, v in load(DIRECTORY / f"{name}.toml").constants.items()}


def require(condition: bool, name: str, why: str) -> None:
    if not condition:
        raise ValueError(f"{name}.toml: the closed form needs {why}")


def capsule(name: str = "capsule") -> Case:
    """Ball of radius r translated L: a cylinder plus two half balls."""
    c = constants(name)
    r, length = c["r"], c["L"]
    return Case(
        name,
        volume=pi * r**2 * length + 4 / 3 * pi * r**3,
        area=2 * pi * r * length + 4 * pi * r**2,
        bbox=((-r, -r, -r), (length + r, r, r)),
    )


def torus() -> Case:
    """Disk of radius a at distance R revolved 2 pi (Pappus: V = 2 pi R * pi a^2)."""
    c = constants("torus")
    big, a = c["R"], c["a"]
    require(a < big, "torus", "a < R")
    return Case(
        "torus",
        volume=2 * pi**2 * big * a**2,
        area=4 * pi**2 * big * a,
        bbox=((-big - a, -big - a, -a), (big + a, big + a, a)),
    )


def ball_torus() -> Case:
    """Ball of radius r revolved about an axis at distance R: the same torus as a disk's."""
    c = constants("ball_torus")
    big, r = c["R"], c["r"]
    require(r < big, "ball_torus", "r < R")
    return Case(
        "ball_torus",
        volume=2 * pi**2 * big * r**2,
        area=4 * pi**2 * big * r,
        bbox=((-big - r, -big - r, -r), (big + r, big + r, r)),
    )


def partial_revolution() -> Case:
    """Disk revolved by phi: V = pi a^2 R phi (Pappus); area adds the two end disks."""
    c = constants("partial_revolution")
    big, a, phi = c["R"], c["a"], c["phi"]
    require(a < big and 3 * pi / 2 <= phi <= 2 * pi, "partial_revolution", "a < R, phi >= 3pi/2")
    return Case(
        "partial_revolution",
        volume=pi * a**2 * big * phi,
        area=2 * pi * a * big * phi + 2 * pi * a**2,
        bbox=((-big - a, -big - a, -a), (big + a, big + a, a)),
    )


def cube_edge() -> Case:
    """Unit cube turned by phi about an edge. The section is the first square's half below
    its diagonal, a sector of radius sqrt(2) and angle phi, and the last square's other
    half: area 1 + phi, perimeter 4 + sqrt(2) phi, while the pieces do not overlap."""
    phi = constants("cube_edge")["phi"]
    require(pi / 4 <= phi <= pi / 2, "cube_edge", "pi/4 <= phi <= pi/2 (bbox; V, A to 3pi/2)")
    return Case(
        "cube_edge",
        volume=1 + phi,
        area=2 * (1 + phi) + 4 + sqrt(2) * phi,
        bbox=((-sin(phi), 0, 0), (1, sqrt(2), 1)),
    )


def cube_face_axis() -> Case:
    """Unit cube turned by phi about the axis through two face centres. Per quarter the
    section is a corner's sector (angle phi, radius 1/sqrt(2)) and two triangles cut where
    the first and last squares' edges cross (at half the angle): area 1 + phi - tan(phi/2),
    perimeter 4 + 2 sqrt(2) phi - 4 tan(phi/2)."""
    phi = constants("cube_face_axis")["phi"]
    require(pi / 4 <= phi <= pi / 2, "cube_face_axis", "pi/4 <= phi <= pi/2")
    section = 1 + phi - tan(phi / 2)
    half = sqrt(2) / 2
    return Case(
        "cube_face_axis",
        volume=section,
        area=2 * section + 4 + 2 * sqrt(2) * phi - 4 * tan(phi / 2),
        bbox=((-half, -half, 0), (half, half, 1)),
    )


def helix() -> Case:
    """Ball of radius r along N turns of a helix (radius a, rise b per radian): a tube of
    length l = 2 pi N sqrt(a^2 + b^2) plus two half balls, while the tube does not fold
    (r a / (a^2 + b^2) < 1) and turns do not touch."""
    c = constants("helix")
    r, a, b, turns = c["r"], c["a"], c["b"], c["N"]
    length = 2 * pi * turns * sqrt(a**2 + b**2)
    require(r * a / (a**2 + b**2) < 1, "helix", "r a / (a^2 + b^2) < 1")
    require(pi * b * a > r * sqrt(a**2 + b**2) and r < a and turns >= 1, "helix", "apart turns")
    return Case(
        "helix",
        volume=pi * r**2 * length + 4 / 3 * pi * r**3,
        area=2 * pi * r * length + 4 * pi * r**2,
        bbox=((-a - r, -a - r, -r), (a + r, a + r, 2 * pi * turns * b + r)),
    )


def hollow_ball(name: str = "hollow_ball") -> Case:
    """Shell r1 <= rho <= r2 translated d < 2 r1: the outer capsule less the one void, the
    lens of the two end cavities, volume pi (4 r1 + d)(2 r1 - d)^2 / 12, whose surface is
    two caps of height r1 - d/2."""
    c = constants(name)
    r1, r2, d = c["r1"], c["r2"], c["d"]
    require(0 < r1 < r2 and 0 < d < 2 * r1, name, "0 < r1 < r2 and 0 < d < 2 r1")
    lens = pi * (4 * r1 + d) * (2 * r1 - d) ** 2 / 12
    return Case(
        name,
        volume=pi * r2**2 * d + 4 / 3 * pi * r2**3 - lens,
        area=2 * pi * r2 * d + 4 * pi * r2**2 + 4 * pi * r1 * (r1 - d / 2),
        bbox=((-r2, -r2, -r2), (d + r2, r2, r2)),
        voids=1,
    )


def implicit_cylinder() -> Case:
    """Disk of radius a swept along an arc of radius R > a and angle alpha, plus its end
    positions (Pappus): section 2 a R alpha + pi a^2, times the height h. Its surface:
    two sections, the outer and inner walls (R +- a) alpha h, two half-cylinder ends."""
    c = constants("implicit_cylinder")
    a, h, big, alpha = c["a"], c["h"], c["R"], c["alpha"]
    require(a < big and alpha == pi / 2, "implicit_cylinder", "a < R and alpha = pi/2 (bbox)")
    return _turned_disk("implicit_cylinder", a, h, big, alpha)


def _turned_disk(name: str, a: float, h: float, big: float, alpha: float) -> Case:
    """A disk of radius a (height h) turned by alpha = pi/2 about a line at distance R."""
    section = 2 * a * big * alpha + pi * a**2
    return Case(
        name,
        volume=section * h,
        area=2 * section + 2 * big * alpha * h + 2 * pi * a * h,
        bbox=((-a, -big - a, 0), (big + a, a, h)),
    )


def implicit_pipe() -> Case:
    """Annulus a1 <= rho <= a2 swept along an arc of radius R > a2 and angle alpha. A point
    of the first (or last) bore is at distance < a1 from the first centre and, once the
    chord 2 R sin(alpha/2) exceeds a1 + a2, at more than a2 from the last: on the way it
    passes through some annulus. So no bore survives and the solid is the swept disk's,
    as for the solid cylinder: V = h (2 a2 R alpha + pi a2^2), and its surface too."""
    c = constants("implicit_pipe")
    a1, a2, h, big, alpha = c["a1"], c["a2"], c["h"], c["R"], c["alpha"]
    require(
        a2 < big and 2 * big * sin(alpha / 2) > a1 + a2 and alpha == pi / 2,
        "implicit_pipe",
        "a2 < R, chord > a1 + a2, alpha = pi/2 (bbox)",
    )
    return _turned_disk("implicit_pipe", a2, h, big, alpha)


def implicit_cone() -> Case:
    """A convex body translated L sweeps V + L A, A its shadow across the motion (here a
    triangle r h). The surface: the stadium on top, the cone's side split between its two
    ends, and two planes tangent along its slant s = sqrt(r^2 + h^2)."""
    c = constants("implicit_cone")
    r, h, length = c["r"], c["h"], c["L"]
    slant = sqrt(r**2 + h**2)
    return Case(
        "implicit_cone",
        volume=pi * r**2 * h / 3 + length * r * h,
        area=2 * r * length + pi * r**2 + pi * r * slant + 2 * length * slant,
        bbox=((-r, -r, 0), (length + r, r, h)),
    )


def steinmetz() -> Case:
    """The bicylinder of two radius-r cylinders: V = 16 r^3 / 3, A = 16 r^2 (no motion)."""
    r = constants("steinmetz")["r"]
    return Case("steinmetz", volume=16 * r**3 / 3, area=16 * r**2, bbox=((-r,) * 3, (r,) * 3))


def paraboloid() -> Case:
    """x^2 + y^2 <= a z, z <= h: V = pi a h^2 / 2; its side pi a^2/6 ((1 + 4h/a)^(3/2) - 1)
    plus the top disk pi a h (no motion)."""
    c = constants("paraboloid")
    a, h = c["a"], c["h"]
    rim = sqrt(a * h)
    return Case(
        "paraboloid",
        volume=pi * a * h**2 / 2,
        area=pi * a**2 / 6 * ((1 + 4 * h / a) ** 1.5 - 1) + pi * a * h,
        bbox=((-rim, -rim, 0), (rim, rim, h)),
    )


def half_ball_screw() -> Case:
    """Half ball {|u| <= r, z >= 0} screwed by alpha about the x axis at pitch p. A point at
    polar angle theta about the axis is covered by the v in I = [theta - pi, theta] & [0,
    alpha]; integrating the disk sections along x first, each theta gives 4 r^3/3 + r^2 p|I|,
    so V = (2 r^3/3)(alpha + pi) + r^2 p alpha pi / 2 (alpha <= pi). No closed-form area."""
    c = constants("half_ball_screw")
    r, alpha, p = c["r"], c["alpha"], c["p"]
    require(pi / 2 <= alpha <= pi and p >= 0, "half_ball_screw", "pi/2 <= alpha <= pi, p >= 0")
    return Case(
        "half_ball_screw",
        volume=2 * r**3 / 3 * (alpha + pi) + r**2 * p * alpha * pi / 2,
        area=None,
        bbox=((-r, -r, -r), (r + p * alpha, r, r)),
    )


def triangle_revolved() -> Case:
    """Triangle (R, 0, 0), (R + 1, 0, 0), (R, 0, 1) revolved about z (Pappus): V = 2 pi
    (R + 1/3) / 2; the surface is the revolved legs and hypotenuse."""
    big = constants("triangle_revolved")["R"]
    return Case(
        "triangle_revolved",
        volume=pi * (big + 1 / 3),
        area=pi * ((big + 1) ** 2 - big**2) + 2 * pi * big + 2 * pi * (big + 0.5) * sqrt(2),
        bbox=((-big - 1, -big - 1, 0), (big + 1, big + 1, 1)),
    )


def steiner_zonotope(generators, r: float) -> tuple[float, float]:
    """Volume and area of a ball of radius r plus the zonotope Z of the (k, 3) generators
    g_i (Minkowski sum): Steiner's V = V(Z) + S(Z) r + M(Z) r^2 + 4 pi r^3 / 3 with
    V(Z) = sum_{i<j<l} |det(g_i, g_j, g_l)|, S(Z) = 2 sum_{i<j} |g_i x g_j|,
    M(Z) = pi sum |g_i|; the area is dV/dr."""
    g = np.asarray(generators, dtype=float).reshape(-1, 3)
    k = range(len(g))
    volume_z = sum(abs(float(np.linalg.det(g[list(c)]))) for c in combinations(k, 3))
    surface = 2 * sum(float(np.linalg.norm(np.cross(g[i], g[j]))) for i, j in combinations(k, 2))
    mean = pi * float(np.linalg.norm(g, axis=1).sum())
    volume = volume_z + surface * r + mean * r**2 + 4 / 3 * pi * r**3
    return volume, surface + 2 * mean * r + 4 * pi * r**2


def ball_zonotope() -> Case:
    """Ball of radius r over the parallelepiped of g1, g2, g3 (:func:`steiner_zonotope`)."""
    c = constants("ball_zonotope")
    r = c["r"]
    g = np.array([[c[f"g{i}{axis}"] for axis in "xyz"] for i in (1, 2, 3)])
    require(abs(np.linalg.det(g)) > 0, "ball_zonotope", "g1, g2, g3 independent")
    volume, area = steiner_zonotope(g, r)
    lo, hi = np.minimum(g, 0).sum(0) - r, np.maximum(g, 0).sum(0) + r
    return Case(
        "ball_zonotope",
        volume=volume,
        area=area,
        bbox=(tuple(map(float, lo)), tuple(map(float, hi))),
    )


def screw_disk() -> Case:
    """Disk of radius a, R from the z axis in a plane through it, under one turn of a
    screw of pitch p: each azimuth holds one disk, so V = 2 pi R pi a^2 (Pappus). The
    boundary is the tube, int_0^2pi 2 pi sqrt((R + a cos t)^2 + p^2 sin^2 t) a dt (the
    circle's point times its helix, |tau x w|), and the two end disks less the lens where
    they meet (2 pi rise: disks 2 pi p apart) on both of them."""
    from scipy.integrate import quad

    c = constants("screw_disk")
    big, a, p = c["R"], c["a"], c["p"]
    rise = 2 * pi * p
    require(big > a and rise < 2 * a, "screw_disk", "R > a and ends that overlap (2 pi p < 2 a)")
    tube = quad(
        lambda t: 2 * pi * a * sqrt((big + a * np.cos(t)) ** 2 + p**2 * np.sin(t) ** 2),
        0,
        2 * pi,
        epsabs=1e-12,
    )[0]
    lens = 2 * a**2 * np.arccos(rise / (2 * a)) - rise / 2 * sqrt(4 * a**2 - rise**2)
    return Case(
        "screw_disk",
        volume=2 * pi**2 * big * a**2,
        area=tube + 2 * (pi * a**2 - lens),
        bbox=((-big - a, -big - a, -a), (big + a, big + a, a + rise)),
    )


def screw_disk_turns() -> Case:
    """The disk of :func:`screw_disk` under n turns whose rise d = 2 pi p is below 2 a:
    each azimuth holds n disks in a column d apart, whose union is n pi a^2 less n - 1
    lenses (disks i and i + 2 meet inside disk i + 1), and its moment about the axis is R
    times its area (each disk is symmetric about R): V = 2 pi R (n pi a^2 - (n - 1)
    lens(d)). No closed-form area."""
    c = constants("screw_disk_turns")
    big, a, p, n = c["R"], c["a"], c["p"], c["n"]
    rise = 2 * pi * p
    require(big > a and 0 < rise < 2 * a and n >= 1, "screw_disk_turns", "0 < 2 pi p < 2 a < 2 R")
    lens = 2 * a**2 * np.arccos(rise / (2 * a)) - rise / 2 * sqrt(4 * a**2 - rise**2)
    return Case(
        "screw_disk_turns",
        volume=2 * pi * big * (n * pi * a**2 - (n - 1) * lens),
        area=None,
        bbox=((-big - a, -big - a, -a), (big + a, big + a, a + n * rise)),
    )


CASES: dict[str, Case] = {
    case.name: case
    for case in (
        capsule(),
        torus(),
        ball_torus(),
        partial_revolution(),
        cube_edge(),
        cube_face_axis(),
        helix(),
        hollow_ball(),
        capsule("implicit_capsule"),
        hollow_ball("implicit_hollow_ball"),
        implicit_pipe(),
        implicit_cone(),
        steinmetz(),
        paraboloid(),
        implicit_cylinder(),
        half_ball_screw(),
        triangle_revolved(),
        ball_zonotope(),
        screw_disk(),
        screw_disk_turns(),
    )
}
