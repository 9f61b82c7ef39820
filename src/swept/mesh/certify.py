"""Certifying a solid: its mesh against the membership test, at random points.

The solid is assembled from meshed strata by unions; the membership test
(:mod:`swept.mesh.contains`) decides each point by solving x(q) = y over Q, a different
computation that shares nothing with the assembly but the map. At stratified random
points y of a box around x(Q):

- the mesh's own inside (its winding number, :mod:`swept.mesh.winding`) must be 0 or 1:
  anything else is a self-overlapping or inverted mesh;
- the mesh and the membership test must agree except within the chordal band, where the
  mesh's triangles (chords of the exact surfaces, ``tolerance`` away at most) and the exact
  surface may put a point on different sides;
- the volume: the plain estimate ``box * mean(inside)`` with its binomial standard error,
  and the paired one ``V_mesh + box * mean(inside - mesh_inside)``, whose error is that of
  the few points where the two differ, ``box * sqrt(lambda) / n`` for k of n differing,
  lambda the 97.5 % upper confidence limit of the Poisson mean of k (a count of 1 where
  7 were due, in the chordal band of a coarse screw, made k itself 2.2 times too small an
  error and failed a right solid; lambda is 3.7 for k = 0, 5.6 for k = 1, k + 2 sqrt(k)
  for large k); the
  solid's (extrapolated) volume must lie within ``AGREE`` of those errors of it
  (disagreements all inside the band can still add up: a tolerance so coarse that the
  band covers the solid);
- the area: at random points of the mesh's surface (area-weighted), ``BAND`` tolerances
  out along the face's normal, the membership test must say outside. A point it finds in
  x(Q) shows a wall inside the solid: a slit where two caps met 1e-16 apart (a disk at
  both ends of a full screw turn gave 3 % of area that was no boundary), the walls of a
  crack that a left-out region would have filled. The share of such points estimates the
  area that is walls, with the same Poisson interval as the volume's, which the area's
  error takes in; more than ``WALLS`` of the area is said in a note. Walls leave the
  volume and the membership of every point right, so they do not fail the check. (Area
  the mesh lacks leaves a volume it lacks too, which the volume's points see.)

A True of the membership test is certified (a q was found); a wrong False, its only
possible error, counts here as a disagreement, never as agreement.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np
import trimesh
from scipy.special import gammaincinv

from swept.mesh.proximity import within
from swept.mesh.winding import winding_numbers
from swept.model import Sweep

if TYPE_CHECKING:
    from swept.mesh.solid import Solid

POINTS = 8000  # default number of check points
BAND = 3.0  # chordal band half-width, in tolerances
SIGMAS = 3.0  # width of the paired estimate's interval in volume_error
AGREE = 5.0  # the solid's volume must lie within this many standard errors of the estimate
SURFACE = 4  # one surface point per this many volume points
WALLS = 0.01  # share of the mesh's area that may be walls inside the solid


@dataclass(frozen=True)
class Check:
    """What the membership test said of the solid at ``points`` random points."""

    points: int
    mc_volume: float  # box * share inside, by membership alone
    mc_stderr: float
    estimate: float  # the paired estimate of the true volume
    estimate_stderr: float
    disagree: int  # points where mesh and membership differ beyond the chordal band
    band: int  # points where they differ within it (chords of curved surfaces)
    surface_points: int = 0  # points on the mesh's surface, checked just outside it
    walls: int = 0  # of those, the ones the membership test found in x(Q)
    area_estimate: float | None = None  # the mesh's area less the walls' share of it
    area_stderr: float | None = None
    reason: str = ""  # why the solid is not certified; empty when it is

    @property
    def certified(self) -> bool:
        return not self.reason

    def bound(self, volume: float) -> float:
        """How far the true volume can be from ``volume`` at ``SIGMAS`` standard errors."""
        return abs(volume - self.estimate) + SIGMAS * self.estimate_stderr

    def area_bound(self, area: float) -> float | None:
        """As :meth:`bound`, for the area (None where no surface point was checked)."""
        if self.area_estimate is None or self.area_stderr is None:
            return None
        return abs(area - self.area_estimate) + SIGMAS * self.area_stderr

    def describe(self) -> dict:
        """report.json's ``boundary.check``."""
        return {
            "points": self.points,
            "mc_volume": self.mc_volume,
            "mc_stderr": self.mc_stderr,
            "estimate": self.estimate,
            "estimate_stderr": self.estimate_stderr,
            "disagree": self.disagree,
            "band": self.band,
            "surface_points": self.surface_points,
            "walls": self.walls,
            "area_estimate": self.area_estimate,
            "area_stderr": self.area_stderr,
            "reason": self.reason or None,
        }


def certify(
    sweep: Sweep,
    solid: Solid,
    tolerance: float,
    points: int = POINTS,
    strata: trimesh.Trimesh | None = None,
) -> Solid:
    """``solid`` with the membership test's check of it (:func:`check_solid`); a solid that
    fails it says why in its notes. A solid without faces (a flat image) has its chordal
    band around the ``strata`` (its candidate surfaces), not around its empty mesh."""
    surface = strata if strata is not None and not len(solid.mesh.faces) else None
    return judged(solid, check_solid(sweep, solid.mesh, tolerance, points, surface=surface))


def judged(solid: Solid, check: Check) -> Solid:
    """``solid`` with its ``check`` (of any membership test, :func:`check_mesh`), the
    volume held to the check's estimate too; a solid that fails says why in its notes
    (``NOT CERTIFIED: ...``)."""
    assert solid.volume is not None  # Solid.__post_init__ sets it (the mesh's) when not given
    off = abs(solid.volume - check.estimate)
    if off > AGREE * check.estimate_stderr:
        gap = (
            f"the volume {solid.volume:.6g} is {off / check.estimate_stderr:.0f} standard "
            f"errors from the membership test's estimate {check.estimate:.6g}"
        )
        check = replace(check, reason="; ".join(r for r in (check.reason, gap) if r))
    notes = solid.notes
    if check.walls > WALLS * check.surface_points:
        notes += (
            f"{check.walls} of {check.surface_points} points just outside the mesh's surface "
            f"are in the solid: about {100 * check.walls / check.surface_points:.2g} % of its "
            "area is walls inside it (slits where pieces met, or parts of the solid closer "
            f"than {BAND:g} tolerances), which the area's error takes in (without them: "
            f"{check.area_estimate:.6g})",
        )
    if not check.certified:
        notes += (f"NOT CERTIFIED: {check.reason}",)
    elif not solid.watertight:
        notes += ("NOT CERTIFIED: the mesh is not watertight",)
    return replace(solid, check=check, notes=notes)


def check_solid(
    sweep: Sweep,
    mesh: trimesh.Trimesh,
    tolerance: float,
    points: int = POINTS,
    seed: int = 0,
    surface: trimesh.Trimesh | None = None,
) -> Check:
    """The check of ``mesh`` as the boundary of x(Q); ``tolerance`` is the chordal one,
    the band measured from ``surface`` (the mesh itself by default)."""
    from swept.mesh.contains import membership

    band = BAND * tolerance
    lower = np.minimum(sweep.bounds[0], mesh.bounds[0] if len(mesh.faces) else np.inf) - band
    upper = np.maximum(sweep.bounds[1], mesh.bounds[1] if len(mesh.faces) else -np.inf) + band
    return check_mesh(
        membership(sweep).contains, mesh, (lower, upper), tolerance, points, seed, surface
    )


def check_mesh(
    inside_of: Callable[[np.ndarray], np.ndarray],
    mesh: trimesh.Trimesh,
    box: tuple[np.ndarray, np.ndarray],
    tolerance: float,
    points: int = POINTS,
    seed: int = 0,
    surface: trimesh.Trimesh | None = None,
    region: str = "x(Q)",
    own_walls: bool = False,
) -> Check:
    """The check of ``mesh`` against an independent membership ``inside_of`` ((n, 3) points
    -> (n,) bool) of ``region`` at stratified random points of ``box`` (lower, upper
    corners), which must hold the solid, and just outside random points of its surface;
    ``tolerance`` is the mesh's chordal one. ``own_walls``: the points outside the surface
    are judged by the mesh's own winding number instead (walls with its inside on both
    sides), where the membership is too costly there."""
    band = BAND * tolerance
    lower, upper = (np.asarray(c, dtype=float) for c in box)
    size = float(np.prod(upper - lower))
    y = lower + (upper - lower) * jittered(points, seed)
    n = len(y)
    outside = _just_outside(mesh, points // SURFACE, band, seed)
    asked = np.concatenate([y, outside])  # one call each for both kinds of point
    answers = np.asarray(inside_of(y if own_walls else asked), dtype=bool)
    windings = winding_numbers(mesh.vertices, mesh.faces, asked if own_walls else y)
    inside, winding = answers[:n], windings[:n]
    walls = int(np.sum((windings[n:] > 0.5) if own_walls else answers[n:]))
    mesh_inside = winding > 0.5
    reasons = []
    odd = ~np.isin(winding, (0.0, 1.0))
    if odd.any():
        reasons.append(
            f"the mesh wraps {int(odd.sum())} of {n} check points {_values(winding[odd])} "
            "times (it overlaps itself or is inside out)"
        )
    differ = np.flatnonzero(inside != mesh_inside)
    far = differ[~within(mesh if surface is None else surface, y[differ], band)]
    if len(far):
        missing = int(inside[far].sum())
        reasons.append(
            f"{len(far)} of {n} check points disagree with the membership test beyond the "
            f"chordal band ({missing} in {region} but outside the mesh, "
            f"{len(far) - missing} inside the mesh but not found in {region})"
        )
    p = float(inside.mean())
    volume = float(mesh.volume) if len(mesh.faces) else 0.0
    if volume < 0:
        reasons.append(f"the mesh's volume is negative ({volume:.6g})")
    estimate = volume + size * float(np.mean(inside.astype(float) - mesh_inside))
    m, area = len(outside), float(mesh.area)
    return Check(
        points=n,
        mc_volume=size * p,
        mc_stderr=size * float(np.sqrt(p * (1 - p) / n)),
        estimate=estimate,
        estimate_stderr=size * float(np.sqrt(_poisson_upper(len(differ)))) / n,
        disagree=len(far),
        band=len(differ) - len(far),
        surface_points=m,
        walls=walls,
        area_estimate=area * (1 - walls / m) if m else None,
        area_stderr=area * float(np.sqrt(_poisson_upper(walls))) / m if m else None,
        reason="; ".join(reasons),
    )


def _just_outside(mesh: trimesh.Trimesh, count: int, band: float, seed: int) -> np.ndarray:
    """(count, 3) random points of ``mesh``'s surface (area-weighted), each moved ``band``
    out along its face's normal: outside the solid wherever the face is its boundary
    (none for a mesh without faces)."""
    if not len(mesh.faces) or count < 1:
        return np.empty((0, 3))
    on, face = trimesh.sample.sample_surface(mesh, count, seed=seed)
    return on + band * mesh.face_normals[face]


def jittered(count: int, seed: int) -> np.ndarray:
    """About ``count`` points of the unit cube, one uniform point in each cell of a grid
    (stratified: the share inside errs less than with independent points)."""
    m = max(1, round(count ** (1 / 3)))
    cells = np.stack(np.meshgrid(*[np.arange(m)] * 3, indexing="ij"), -1).reshape(-1, 3)
    return (cells + np.random.default_rng(seed).uniform(size=cells.shape)) / m


def _poisson_upper(count: int, level: float = 0.975) -> float:
    """The upper ``level`` confidence limit of a Poisson mean, ``count`` observed."""
    return float(gammaincinv(count + 1, level))  # chi2.ppf(level, 2 count + 2) / 2


def _values(winding: np.ndarray) -> str:
    return "/".join(str(int(v)) for v in np.unique(winding)[:4])
