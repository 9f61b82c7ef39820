"""A serial arm's links along a joint trajectory, as constant-twist segments per link.

The joint CSV (a header ``t`` and one column per joint variable) is the motion: between
rows the joint values are interpolated linearly, as a controller does, and each link rides
its DH frame, the forward kinematics of q(t). That motion is not a screw (two joints turning
at once make no constant twist), so each row interval is cut, per link, until Chasles'
screw between the poses at the ends of every sub-interval stays within ``FRACTION`` of the
chordal tolerance of the true pose, for every point of the link
(:func:`swept.polyhedral.sampling.sampled_screws`, over the vertices of the link's convex
hull). The sweep of the screws is then within that bound of the true one (Hausdorff),
and the bound is reported.
"""

from __future__ import annotations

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
from swept.polyhedral.sampling import FRACTION, MAX_DEPTH, sampled_screws
from swept.polyhedral.screw import ScrewSegment
from swept.sde.keyframes import checked_times
from swept.sde.table import read_named_table

__all__ = ["FRACTION", "ArmTrajectory", "Chain", "JointTable", "Link", "read_joint_table"]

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
    def hull(self) -> np.ndarray:
        """(m, 3) the vertices of the mesh's convex hull, which holds every point of it."""
        return np.asarray(self.mesh.convex_hull.vertices, dtype=float)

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
            rotation, shift = self.poses(link.frame, t)
            placed = np.einsum("nij,kj->nki", rotation, link.hull) + shift[:, None]
            boxes.append(placed.reshape(-1, 3))
        everything = np.concatenate(boxes)
        return np.array([everything.min(axis=0), everything.max(axis=0)])

    def sample(self, tolerance: float) -> Sampling:
        """The screws of every link within ``FRACTION * tolerance`` of its true motion."""
        segments: list[tuple[ScrewSegment, ...]] = []
        times, bounds = [], []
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
                found += self._refined(link, float(a), float(b), FRACTION * tolerance)
            segments.append(tuple(s for _, s, _ in found))
            times.append(np.array([a for a, _, _ in found] + [ends[1]]))
            bounds.append(max(e for _, _, e in found))
        return Sampling(tolerance, tuple(segments), tuple(times), tuple(bounds))

    def _refined(
        self, link: Link, a: float, b: float, budget: float
    ) -> list[tuple[float, ScrewSegment, float]]:
        """(start time, screw, bound) of the row interval [a, b] or of its parts, in
        order, each bound within the budget (the joints linear in the time between)."""
        qa, qb = self.table.at(np.array([a, b]))

        def true(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            return self.chain.frame(link.frame, qa + u[:, None] * (qb - qa))

        def refuse(u: float, w: float) -> BuildError:
            return BuildError(
                f"{self.file}: the links cannot follow the joint trajectory within "
                f"{budget:.3g} by screws between t = {a + u * (b - a):g} and "
                f"{a + w * (b - a):g} in parts of 2^-{MAX_DEPTH} of a row; use a coarser "
                "--tolerance or more rows"
            )

        found = sampled_screws(true, link.hull, budget, refuse)
        return [(a + u * (b - a), screw, bound) for u, screw, bound in found]
