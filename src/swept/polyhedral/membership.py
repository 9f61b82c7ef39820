"""Whether points lie in a mesh's swept solid, by a branch and bound over the time.

y is in the solid iff some segment's body path ``t -> E(t)^-1 P^-1 y`` meets K. That path
is a helix (a line for a translation) run at the constant speed
``L = sqrt(angle² r² + advance²)`` (:meth:`ScrewSegment.speed`), so a time interval of half
width w around its midpoint holds no point of K when the midpoint is outside K and farther
than ``L w`` from its surface. Bisection keeps only the intervals that could meet K; a
midpoint inside K (the mesh's winding number, :mod:`swept.mesh.winding`) decides the
point, an interval whose reach ``L w`` falls below the tolerance and whose midpoint is
within it of K's surface decides it too (inside within the tolerance), and a point whose
every interval was dropped is outside.

It shares nothing with the union of pieces it checks: no fold, no grid, no manifold3d;
only K, the segments, and the exact distances of :func:`swept.mesh.proximity.within`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import trimesh

from swept.mesh.proximity import within
from swept.mesh.winding import winding_numbers
from swept.polyhedral.screw import ScrewSegment

BOX_TIMES = 17  # times at which a segment's box is placed
CHUNK = 4096  # points searched together
FAR = 0.05  # of K's diagonal: a reach beyond it is split without asking the distance
MAX_INTERVALS = 2_000_000  # live intervals of one chunk before it is halved


@dataclass(frozen=True, eq=False)
class MeshMembership:
    """The membership of the solid swept by ``mesh`` (closed, outward) along ``segments``."""

    mesh: trimesh.Trimesh
    segments: Sequence[ScrewSegment]
    lower: np.ndarray = field(init=False)
    upper: np.ndarray = field(init=False)
    hull: np.ndarray = field(init=False)

    def __post_init__(self):
        bounds = np.asarray(self.mesh.bounds, dtype=float)
        object.__setattr__(self, "lower", bounds[0])
        object.__setattr__(self, "upper", bounds[1])
        object.__setattr__(self, "hull", np.asarray(self.mesh.convex_hull.vertices, dtype=float))

    @property
    def diagonal(self) -> float:
        return float(np.linalg.norm(self.upper - self.lower))

    def contains(self, points: np.ndarray, tolerance: float | None = None) -> np.ndarray:
        """(n, 3) world points -> (n,) bool; ``tolerance`` (absolute, default 1e-6 of K's
        diagonal): a point that far from the solid at most may count as inside."""
        points = np.asarray(points, dtype=float).reshape(-1, 3)
        tolerance = 1e-6 * self.diagonal if tolerance is None else float(tolerance)
        inside = np.zeros(len(points), dtype=bool)
        for segment in self.segments:
            lower, upper = self._swept_box(segment)
            near = np.all((points >= lower - tolerance) & (points <= upper + tolerance), axis=1)
            for start in range(0, len(points), CHUNK):
                rows = np.arange(start, min(start + CHUNK, len(points)))
                rows = rows[~inside[rows] & near[rows]]
                if len(rows):
                    inside[rows] = self._segment(segment, points[rows], tolerance)
        return inside

    def _swept_box(self, segment: ScrewSegment) -> tuple[np.ndarray, np.ndarray]:
        """A box that holds K along the whole segment: its hull's vertices at BOX_TIMES
        times, grown by how far a point moves in half their spacing (every point runs its
        helix at a constant speed, the largest at a hull vertex: the speed grows with the
        distance from the axis, a convex function)."""
        rotation, shift = segment.pose(np.linspace(0.0, 1.0, BOX_TIMES))
        placed = np.einsum("nij,kj->nki", rotation, self.hull) + shift[:, None]
        grow = float(segment.speed(self.hull).max()) / (2 * (BOX_TIMES - 1))
        placed = placed.reshape(-1, 3)
        return placed.min(axis=0) - grow, placed.max(axis=0) + grow

    def _inside(self, body: np.ndarray) -> np.ndarray:
        return winding_numbers(self.mesh.vertices, self.mesh.faces, body) > 0.5

    def _segment(self, segment: ScrewSegment, points: np.ndarray, tolerance: float) -> np.ndarray:
        """The points whose body path over the segment meets K (within ``tolerance``)."""
        z = segment.start_frame(points)
        n = len(z)
        return self._search(
            segment, z, segment.speed(z), np.arange(n), np.zeros(n), np.ones(n), tolerance
        )

    def _search(
        self,
        segment: ScrewSegment,
        z: np.ndarray,
        speed: np.ndarray,
        owner: np.ndarray,
        lo: np.ndarray,
        hi: np.ndarray,
        tolerance: float,
    ) -> np.ndarray:
        """(len(z),) bool: which start-frame points ``z`` meet K in one of the intervals
        [lo, hi] of time given for them (``owner`` the point of each interval)."""
        found = np.zeros(len(z), dtype=bool)
        far = FAR * self.diagonal
        while len(owner):
            if len(owner) > MAX_INTERVALS:  # a grazing crowd: one half, then the other
                half = len(owner) // 2
                for part in (slice(None, half), slice(half, None)):
                    found |= self._search(
                        segment, z, speed, owner[part], lo[part], hi[part], tolerance
                    )
                return found
            mid = (lo + hi) / 2
            reach = speed[owner] * (hi - lo) / 2
            body = segment.back(z[owner], mid)
            gap = self._box_gap(body)
            boxed = np.flatnonzero(gap == 0)  # only there can the midpoint be inside K
            found[owner[boxed[self._inside(body[boxed])]]] = True
            live = ~found[owner]
            live &= gap <= np.maximum(reach, tolerance)
            ask = np.flatnonzero(live & (reach <= far) & (reach > tolerance))
            if len(ask):
                live[ask] = self._near(body[ask], reach[ask])
            last = np.flatnonzero(live & (reach <= tolerance))
            if len(last):  # within the tolerance of K's surface at the midpoint: inside
                found[owner[last[within(self.mesh, body[last], tolerance)]]] = True
                live[last] = False
            live &= ~found[owner]
            owner, lo, hi, mid = owner[live], lo[live], hi[live], mid[live]
            owner = np.concatenate([owner, owner])
            lo, hi = np.concatenate([lo, mid]), np.concatenate([mid, hi])
        return found

    def _box_gap(self, body: np.ndarray) -> np.ndarray:
        """The distance from each point to K's bounding box (0 inside it): a lower bound of
        its distance to K."""
        gap = np.maximum(np.maximum(self.lower - body, body - self.upper), 0.0)
        return np.linalg.norm(gap, axis=1)

    def _near(self, body: np.ndarray, radius: np.ndarray) -> np.ndarray:
        """Whether each point is within its radius of K's surface; radii are rounded up to
        powers of two so that a few exact queries answer all (a larger radius only keeps
        more intervals alive, never drops one that meets K)."""
        rounded = 2.0 ** np.ceil(np.log2(radius))
        near = np.zeros(len(body), dtype=bool)
        for value in np.unique(rounded):
            rows = np.flatnonzero(rounded == value)
            near[rows] = within(self.mesh, body[rows], float(value))
        return near


@dataclass(frozen=True, eq=False)
class AnyMembership:
    """The membership of the union of several bodies' swept solids (an arm's links): a
    point is inside where it is inside one of ``members``."""

    members: tuple[MeshMembership, ...]

    def contains(self, points: np.ndarray, tolerance: float | None = None) -> np.ndarray:
        """(n, 3) world points -> (n,) bool, each body asked only about the points that
        no earlier one holds; ``tolerance`` as :meth:`MeshMembership.contains`."""
        points = np.asarray(points, dtype=float).reshape(-1, 3)
        inside = np.zeros(len(points), dtype=bool)
        for member in self.members:
            rows = np.flatnonzero(~inside)
            if len(rows):
                inside[rows] = member.contains(points[rows], tolerance)
        return inside
