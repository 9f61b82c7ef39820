"""A serial arm's links along a joint trajectory, as constant-twist segments per link.

The joint CSV (a header ``t`` and one column per joint variable) is the motion: between
rows the joint values are interpolated linearly, as a controller does, and each link rides
its DH frame, the forward kinematics of q(t). That motion is not a screw (two joints turning
at once make no constant twist), so each row interval is bisected, per link, until Chasles'
screw between the poses at the ends of every sub-interval stays within ``FRACTION`` of the
chordal tolerance of the true pose, for every point of the link: the bound is
``|dx| + R angle(R_screw^T R_true)`` (R the link's radius about its frame origin), taken
at check times dense enough that a point moving at the speed bound
``(|v| + |omega| R)_true + (|v| + |omega| R)_screw`` (Blackmore and Leu's sweep vector
field, at those times) moves at most half the budget in half their spacing. The sweep of
the screws is then within that bound of the true one (Hausdorff), and the bound is reported.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np
import sympy as sp
import trimesh

from swept.errors import BuildError, MotionError
from swept.lambdified import vectorise
from swept.model.motions import DHJoint
from swept.polyhedral.screw import ScrewSegment, screw_between
from swept.sde.keyframes import checked_times
from swept.sde.table import read_named_table

FRACTION = 0.25  # of the chordal tolerance: the screws' distance from the true motion
COARSE = 16  # sub-intervals of the first estimate of a sub-interval's speed
MAX_CHECKS = 200_000  # check times in one sub-interval; a faster one is bisected instead
MAX_DEPTH = 14  # bisections of one row interval before the trajectory is refused
STEP = 1e-6  # of a sub-interval: the central differences of the true speed
BOUNDS_SAMPLES = 32  # times per row interval at which the arm's bounding box is estimated


@dataclass(frozen=True, eq=False)
class JointTable:
    """The rows of a joint CSV: ``times`` (increasing) and ``values`` (rows, joints)."""

    label: str
    names: tuple[str, ...]
    times: np.ndarray
    values: np.ndarray

    def at(self, t: np.ndarray) -> np.ndarray:
        """(n, joints) the joint values at times ``t``, linear between rows."""
        t = np.asarray(t, dtype=float)
        return np.stack([np.interp(t, self.times, column) for column in self.values.T], -1)


def read_joint_table(path: str | Path, joints: Sequence[str]) -> JointTable:
    """The CSV ``path`` whose header is ``t`` and exactly the ``joints`` (any order);
    MotionError (a SpecError) naming the file, the row or column, and the problem."""
    label = str(path)
    accepted = ",".join(("t", *joints)) + " (any column order)"

    def check(names: list[str]) -> None:
        missing = [n for n in ("t", *joints) if n not in names]
        unknown = [n for n in names if n not in ("t", *joints)]
        if missing or unknown:
            problem = (
                f"missing column {missing[0]!r}" if missing else f"unknown column {unknown[0]!r}"
            )
            raise MotionError(f"{label}: the header has {problem}; expected {accepted}")

    columns = read_named_table(path, accepted, check)
    times = checked_times(columns["t"], label, "rows")
    values = np.column_stack([columns[name] for name in joints])
    return JointTable(label, tuple(joints), times, values)


@dataclass(frozen=True, eq=False)
class Chain:
    """Forward kinematics of standard DH rows in the joint ``symbols``: frame i is the
    product of rows 1..i (frame 0 the world)."""

    joints: tuple[DHJoint, ...]
    symbols: tuple[sp.Symbol, ...]
    rows: Callable[[np.ndarray], np.ndarray] = field(init=False, repr=False)

    def __post_init__(self):
        entries = []
        for joint in self.joints:
            rotation, translation = joint.rigid()
            entries += [*rotation, *translation]
        object.__setattr__(self, "rows", vectorise(entries, self.symbols))

    def frame(self, index: int, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """((n, 3, 3), (n, 3)): frame ``index``'s pose at the (n, joints) values ``q``."""
        q = np.asarray(q, dtype=float)
        table = self.rows(q).reshape(len(q), len(self.joints), 12)
        rotation = np.broadcast_to(np.eye(3), (len(q), 3, 3))
        shift = np.zeros((len(q), 3))
        for row in table.transpose(1, 0, 2)[:index]:
            r, x = row[:, :9].reshape(-1, 3, 3), row[:, 9:]
            shift = shift + np.einsum("nij,nj->ni", rotation, x)
            rotation = rotation @ r
        return rotation, shift


@dataclass(frozen=True, eq=False)
class Link:
    """A mesh riding DH frame ``frame`` (0: the static base), in that frame's coordinates."""

    name: str
    file: str
    mesh: trimesh.Trimesh = field(repr=False)
    frame: int

    @cached_property
    def radius(self) -> float:
        """The largest distance of a vertex from the frame's origin."""
        return float(np.linalg.norm(self.mesh.vertices, axis=1).max(initial=0.0))


@dataclass(frozen=True, eq=False)
class Sampling:
    """The links' screws for one chordal ``tolerance``: per link its ``segments``, the
    trajectory's ``times`` they join (one more), and the largest distance of a point of it
    from its true pose (``bounds``)."""

    tolerance: float
    segments: tuple[tuple[ScrewSegment, ...], ...]
    times: tuple[np.ndarray, ...]
    bounds: tuple[float, ...]

    @property
    def bound(self) -> float:
        """The Hausdorff bound of the screws' sweep from the true one."""
        return max(self.bounds, default=0.0)


@dataclass(frozen=True, eq=False)
class ArmTrajectory:
    """``links`` (the base first, if any) carried by ``chain`` along ``table``."""

    file: str
    table: JointTable
    chain: Chain
    links: tuple[Link, ...]

    def poses(self, frame: int, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The true poses of DH frame ``frame`` at times ``t``."""
        return self.chain.frame(frame, self.table.at(t))

    @cached_property
    def rough_bounds(self) -> np.ndarray:
        """(2, 3) the box of the links' hull vertices at BOUNDS_SAMPLES times per row
        interval: the scale the tolerance is relative to, before any screw is made."""
        times = self.table.times
        t = np.concatenate(
            [np.linspace(a, b, BOUNDS_SAMPLES + 1) for a, b in zip(times[:-1], times[1:])]
        )
        boxes = []
        for link in self.links:
            hull = np.asarray(link.mesh.convex_hull.vertices, dtype=float)
            rotation, shift = self.poses(link.frame, t)
            placed = np.einsum("nij,kj->nki", rotation, hull) + shift[:, None]
            boxes.append(placed.reshape(-1, 3))
        everything = np.concatenate(boxes)
        return np.array([everything.min(axis=0), everything.max(axis=0)])

    def sample(self, tolerance: float) -> Sampling:
        """The screws of every link within ``FRACTION * tolerance`` of its true motion."""
        segments, times, bounds = [], [], []
        ends = self.table.times[[0, -1]]
        for link in self.links:
            if link.frame == 0:
                still = ScrewSegment(np.eye(3), np.zeros(3), np.zeros(3), np.zeros(3))
                segments.append((still,))
                times.append(ends)
                bounds.append(0.0)
                continue
            found: list[tuple[float, ScrewSegment, float]] = []
            for a, b in zip(self.table.times[:-1], self.table.times[1:]):
                found += self._refined(link, float(a), float(b), FRACTION * tolerance, 0)
            segments.append(tuple(s for _, s, _ in found))
            times.append(np.array([a for a, _, _ in found] + [ends[1]]))
            bounds.append(max(e for _, _, e in found))
        return Sampling(tolerance, tuple(segments), tuple(times), tuple(bounds))

    def _refined(
        self, link: Link, a: float, b: float, budget: float, depth: int
    ) -> list[tuple[float, ScrewSegment, float]]:
        """(start, screw, bound) of [a, b] or of its halves, in order, each bound within
        the budget."""
        segment, bound = self._screw(link, a, b, budget)
        if bound <= budget:
            return [(a, segment, bound)]
        if depth >= MAX_DEPTH:
            raise BuildError(
                f"{self.file}: the links cannot follow the joint trajectory within "
                f"{budget:.3g} by screws between t = {a:g} and {b:g} after {MAX_DEPTH} "
                "bisections; use a coarser --tolerance or more rows"
            )
        middle = (a + b) / 2
        return self._refined(link, a, middle, budget, depth + 1) + self._refined(
            link, middle, b, budget, depth + 1
        )

    def _screw(self, link: Link, a: float, b: float, budget: float) -> tuple[ScrewSegment, float]:
        """Chasles' screw between the poses at a and b, and the largest distance of a
        point of the link from its true pose over [a, b] (infinite where more than
        MAX_CHECKS check times would be needed)."""
        qa, qb = self.table.at(np.array([a, b]))

        def true(s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            return self.chain.frame(link.frame, qa + s[:, None] * (qb - qa))

        (ra, rb), (xa, xb) = true(np.array([0.0, 1.0]))
        segment = screw_between(ra, xa, rb, xb)
        radius = link.radius
        screw_speed = float(segment.speed(np.zeros((1, 3)))[0]) + segment.angle * radius
        rough = self._speed(true, np.linspace(0, 1, COARSE + 1), radius).max() + screw_speed
        checks = max(COARSE, math.ceil(rough / budget))
        if checks > MAX_CHECKS:
            return segment, math.inf
        s = np.linspace(0, 1, checks + 1)
        rotation, shift = true(s)
        screwed, moved = segment.pose(s)
        error = np.linalg.norm(shift - moved, axis=1) + radius * turn_between(rotation, screwed)
        speed = max(rough, self._speed(true, s, radius).max() + screw_speed)
        return segment, float(error.max() + speed / (2 * checks))

    @staticmethod
    def _speed(true, s: np.ndarray, radius: float) -> np.ndarray:
        """|v| + |omega| R per unit of the sub-interval at its fractions ``s`` (central
        differences along the straight line of joint values)."""
        (r0, x0), (r1, x1) = true(s - STEP), true(s + STEP)
        return (np.linalg.norm(x1 - x0, axis=1) + radius * turn_between(r0, r1)) / (2 * STEP)


def turn_between(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """(n,) the angle of first^T second for (n, 3, 3) rotations, from the Frobenius
    distance ``|A - B| = 2 sqrt(2) sin(angle / 2)`` (well conditioned at small angles)."""
    distance = np.linalg.norm(first - second, axis=(1, 2)) / (2 * math.sqrt(2))
    return 2 * np.arcsin(np.clip(distance, 0.0, 1.0))
