"""A serial arm's link meshes over a box of joint ranges: the region every link occupies
for some joint values in the box (its reach and clearance envelope).

Stage by stage, innermost joint first. Each DH row moves the frame after it by
``T_k(q) = Rot_z(theta(q)) Trans_z(d(q)) Trans_x(a) Rot_x(alpha)``; with theta and d affine
in the row's joint and a, alpha constant, ``T_k(q) = Screw_z(dtheta, dd) T_k(lo)``: over the
joint's range the frame moves by one constant-twist screw about the z axis of the frame
before (a rotation, a translation along it, or both). So the solid of links k..n in frame
k-1,

    S_k = T_k([lo_k, hi_k]) · (link_k ∪ S_{k+1}),

is a one-parameter mesh sweep of the closed mesh ``link_k ∪ S_{k+1}`` (a manifold3d union),
built exactly for that polyhedron by :mod:`.assembly` within its chordal tolerance. The
stage's mesh is within that tolerance of its true solid (Hausdorff) and a rigid motion keeps
the Hausdorff distance of two sets, so the sweep of the stage's mesh is within it of the
sweep of the true solid: the bounds add up over the stages, and each moving stage gets an
equal share of the tolerance (``share``).

The volume is extrapolated as a mesh sweep's is, over the whole chain: a second chain on
every other node of every stage's grid (each stage's error four times the fine one's, to
leading order) gives ``(4 V_h - V_2h) / 3``.

The membership test (:class:`WorkspaceMembership`) shares nothing with the stages: a
branch and bound over the joint box with the Lipschitz bound of a link point's motion.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from functools import cached_property

import numpy as np
import trimesh

from swept.errors import BuildError
from swept.mesh.manifold import solid_of, trimesh_of, unite
from swept.mesh.proximity import within
from swept.mesh.solid import Pair, extrapolated
from swept.mesh.winding import winding_numbers
from swept.polyhedral.assembly import MAX_TRIANGLES, REFINEMENT, Built, intervals, plan, union
from swept.polyhedral.screw import ScrewSegment
from swept.polyhedral.trajectory import Chain, Link

__all__ = ["ArmWorkspace", "JointRange", "Stage", "WorkspaceMembership"]

BOUNDS_SAMPLES = 4096  # random joint values at which the workspace's box is first estimated
MAX_PIECES = 600  # pieces one stage unites; beyond, manifold3d's union of them blows up
CHUNK = 2048  # points searched together by the membership test
MAX_BOXES = 1_000_000  # live joint boxes of one chunk before it is halved
FAR = 0.05  # of a link's diagonal: a reach beyond it is split without asking the distance
Progress = Callable[[str, int, int], None]


@dataclass(frozen=True)
class JointRange:
    """The joint of one DH row: its variable ``name`` (None: a fixed row), its range, and
    the rates ``dtheta/dq`` (``turn``) and ``dd/dq`` (``slide``); ``a`` and ``d_max`` the
    row's constant a and the largest |d| over the range (the Lipschitz bound's lengths)."""

    name: str | None
    lower: float
    upper: float
    turn: float
    slide: float
    a: float
    d_max: float

    @property
    def moves(self) -> bool:
        return self.name is not None and self.upper > self.lower and bool(self.turn or self.slide)

    @property
    def reach(self) -> float:
        """The largest distance of the frame's origin from the frame before's."""
        return math.hypot(self.a, self.d_max)


@dataclass(frozen=True)
class Stage:
    """What one stage took: the joint, the body it swept (triangles), its grid and pieces,
    the triangles of the solid it made, the seconds (both chains) and the fine volume."""

    row: int
    joint: str | None
    body_triangles: int
    steps: int
    pieces: int
    piece_triangles: int
    triangles: int
    seconds: float
    volume: float

    def describe(self) -> dict:
        """report.json's ``motion.workspace.stages[]`` entry: every field."""
        return asdict(self)


@dataclass(frozen=True, eq=False)
class ArmWorkspace:
    """``links`` (the base, frame 0, first if any; then one per DH row) of ``chain`` over
    the box of ``joints`` (one per row)."""

    file: str
    chain: Chain
    joints: tuple[JointRange, ...]
    links: tuple[Link, ...]
    stages: list[Stage] = field(default_factory=list, repr=False)  # of the last build

    @property
    def moving(self) -> tuple[int, ...]:
        """The rows (0-based) whose joint moves over its range."""
        return tuple(k for k, j in enumerate(self.joints) if j.moves)

    def corner(self, which: float) -> np.ndarray:
        """(1, rows) the joint values at a fraction of every range (0 lower, 1 upper)."""
        return np.array([[j.lower + which * (j.upper - j.lower) for j in self.joints]])

    def row_pose(self, row: int, value: float) -> tuple[np.ndarray, np.ndarray]:
        """Row ``row``'s transform (frame row+1 in frame row) at joint value ``value``."""
        q = self.corner(0.0)
        q[0, row] = value
        table = self.chain.rows(q).reshape(len(self.joints), 12)[row]
        return table[:9].reshape(3, 3), table[9:]

    def segments(self, row: int) -> tuple[ScrewSegment, ...]:
        """The row's motion over its range as screws about the z axis of the frame before
        (split into equal turns of at most pi)."""
        joint = self.joints[row]
        turn = joint.turn * (joint.upper - joint.lower)
        count = max(1, math.ceil(abs(turn) / math.pi - 1e-12))
        step = (joint.upper - joint.lower) / count
        out = []
        for i in range(count):
            rotation, shift = self.row_pose(row, joint.lower + i * step)
            omega = np.array([0.0, 0.0, joint.turn * step])
            advance = np.array([0.0, 0.0, joint.slide * step])
            out.append(
                ScrewSegment(
                    rotation,
                    shift,
                    rotation.T @ omega,
                    rotation.T @ (np.cross(omega, shift) + advance),
                )
            )
        return tuple(out)

    def sample(self, count: int, seed: int = 0) -> np.ndarray:
        """(count, rows) uniform joint values in the box, its corners first."""
        rng = np.random.default_rng(seed)
        lower = np.array([j.lower for j in self.joints])
        upper = np.array([j.upper for j in self.joints])
        corners = np.array(np.meshgrid(*zip(lower, upper), indexing="ij")).reshape(
            len(self.joints), -1
        )
        random = lower + (upper - lower) * rng.random((count, len(self.joints)))
        return np.concatenate([corners.T, random])

    @cached_property
    def rough_bounds(self) -> np.ndarray:
        """(2, 3) the box of the links' hull vertices at the box's corners and
        BOUNDS_SAMPLES random joint values: the scale the tolerance is relative to."""
        q = self.sample(BOUNDS_SAMPLES)
        boxes = []
        for link in self.links:
            hull = np.asarray(link.mesh.convex_hull.vertices, dtype=float)
            rotation, shift = self.chain.frame(link.frame, q)
            placed = np.einsum("nij,kj->nki", rotation, hull) + shift[:, None]
            boxes.append(placed.reshape(-1, 3))
        everything = np.concatenate(boxes)
        return np.array([everything.min(axis=0), everything.max(axis=0)])

    def share(self, tolerance: float) -> float:
        """The chordal tolerance of each moving stage: the bounds add up to ``tolerance``."""
        return tolerance / max(1, len(self.moving))

    def build(
        self,
        tolerance: float,
        progress: Progress | None = None,
        max_triangles: int = MAX_TRIANGLES,
        max_pieces: int = MAX_PIECES,
    ) -> Built:
        """The workspace's solid within the absolute chordal ``tolerance`` (Hausdorff, the
        stages' shares added), its volume extrapolated over the fine and the coarse chain;
        :class:`BuildError` where a stage would take more than ``max_triangles`` triangles
        or ``max_pieces`` pieces. The stages' figures are left in :attr:`stages`."""
        share = self.share(tolerance)
        by_frame = {link.frame: link for link in self.links}
        fine: trimesh.Trimesh | None = None
        coarse: trimesh.Trimesh | None = None
        plans, stages = [], []
        for row in reversed(range(len(self.joints))):
            start = time.perf_counter()
            link = by_frame.get(row + 1)
            fine_body = _united(link.mesh if link else None, fine)
            coarse_body = _united(link.mesh if link else None, coarse)
            joint = self.joints[row]
            if not joint.moves:  # a fixed row: its transform, no sweep
                rotation, shift = self.row_pose(row, joint.lower)
                fine, coarse = (_placed(body, rotation, shift) for body in (fine_body, coarse_body))
                stages.append(
                    Stage(
                        row, joint.name, len(fine_body.faces), 0, 0, 0, len(fine.faces),
                        time.perf_counter() - start, float(fine.volume),
                    )
                )  # fmt: skip
                continue
            vertices = np.asarray(fine_body.vertices, dtype=float)
            segments = self.segments(row)
            steps = [intervals(s, vertices, share, None) for s in segments]
            own = [plan(s, fine_body, n, share) for s, n in zip(segments, steps)]
            count = sum(p.count for p in own)
            triangles = sum(p.triangles for p in own)
            if triangles > max_triangles or count > max_pieces:
                raise BuildError(
                    f"{self.file}: the stage of robot.dh[{row}] ({joint.name} over "
                    f"[{joint.lower:g}, {joint.upper:g}]) would unite {count} pieces of "
                    f"{triangles} triangles (the links after it make a body of "
                    f"{len(fine_body.faces)} triangles), over the limit of {max_pieces} "
                    f"pieces or {max_triangles} triangles; use a coarser --tolerance, "
                    "narrower joint ranges or fewer moving joints"
                )
            fine = trimesh_of(union(fine_body, own, 1, progress))
            exact = all(n == 1 for n in steps)
            if exact and coarse_body is fine_body:
                coarse = fine
            else:
                second = [plan(s, coarse_body, n, share) for s, n in zip(segments, steps)]
                coarse = trimesh_of(union(coarse_body, second, 1 if exact else 2))
            plans += own
            stages.append(
                Stage(
                    row, joint.name, len(fine_body.faces), sum(steps), count, triangles,
                    len(fine.faces), time.perf_counter() - start, float(fine.volume),
                )
            )  # fmt: skip
        base = by_frame.get(0)
        if base is not None:
            fine, coarse = _united(base.mesh, fine), _united(base.mesh, coarse)
        self.stages[:] = stages[::-1]
        assert fine is not None and coarse is not None  # every dh row made a stage, one at least
        solid = extrapolated(Pair(fine, coarse), tolerance / REFINEMENT)
        return Built(solid, tuple(plans))

    def membership(self) -> WorkspaceMembership:
        return WorkspaceMembership(self)


def _united(mesh: trimesh.Trimesh | None, other: trimesh.Trimesh | None) -> trimesh.Trimesh:
    """The union of two closed, outward meshes (either may be None, not both)."""
    if other is None or mesh is None:
        only = mesh if other is None else other
        assert only is not None, "no mesh to unite"
        return only
    parts = [
        solid_of(np.asarray(m.vertices, dtype=float), m.faces, what)
        for m, what in ((mesh, "a link mesh"), (other, "a stage's solid"))
    ]
    return trimesh_of(unite(parts))


def _placed(mesh: trimesh.Trimesh, rotation: np.ndarray, shift: np.ndarray) -> trimesh.Trimesh:
    vertices = np.asarray(mesh.vertices, dtype=float) @ rotation.T + shift
    return trimesh.Trimesh(vertices, mesh.faces, process=False)


@dataclass(frozen=True, eq=False)
class WorkspaceMembership:
    """Whether points lie in the arm's workspace, by a branch and bound over the joint box.

    y is in the workspace iff for some link i and q in the box the body point
    ``b(q) = T_i(q)^-1 y`` lies in link i. Between q and the box's midpoint m,
    ``|b(q) - b(m)| = |T_i(q) b(m) - T_i(m) b(m)|``, the displacement of the fixed body
    point b(m), whose speed along joint j is at most ``|turn_j| rho_j + |slide_j|`` with
    ``rho_j = |a_j| + sum_{l > j, l <= i} sqrt(a_l² + d_l,max²) + |b(m)|`` (the point's
    largest distance from joint j's axis, over the whole box). So a box whose midpoint's
    body point is farther than ``sum_j L_j h_j`` (h the half widths) from link i holds no
    solution and is dropped; a midpoint inside the link (its winding number) decides the
    point; a box whose reach falls below the tolerance decides it too when its midpoint is
    within the tolerance of the link's surface; the widest box dimension (in reach) is
    halved otherwise. It shares nothing with the stages: no screw, no grid, no manifold3d."""

    arm: ArmWorkspace

    def contains(self, points: np.ndarray, tolerance: float) -> np.ndarray:
        """(n, 3) world points -> (n,) bool; ``tolerance`` (absolute): a point that far from
        the workspace at most may count as inside."""
        points = np.asarray(points, dtype=float).reshape(-1, 3)
        inside = np.zeros(len(points), dtype=bool)
        for link in self.arm.links:
            for start in range(0, len(points), CHUNK):
                rows = np.arange(start, min(start + CHUNK, len(points)))
                rows = rows[~inside[rows]]
                if len(rows):
                    inside[rows] = self._link(link, points[rows], float(tolerance))
        return inside

    def _link(self, link: Link, points: np.ndarray, tolerance: float) -> np.ndarray:
        arm = self.arm
        dims = [k for k in arm.moving if k < link.frame]
        rates = np.array(
            [[abs(arm.joints[k].turn), abs(arm.joints[k].slide)] for k in dims]
        ).reshape(-1, 2)
        # rho_j without |b|: |a_j| and the reaches of the rows after j up to the link
        offsets = np.array(
            [
                abs(arm.joints[k].a) + sum(arm.joints[m].reach for m in range(k + 1, link.frame))
                for k in dims
            ]
        ).reshape(-1)
        n = len(points)
        q0 = np.repeat(arm.corner(0.0), n, axis=0)
        lo = np.array([[arm.joints[k].lower for k in dims]] * n).reshape(n, len(dims))
        hi = np.array([[arm.joints[k].upper for k in dims]] * n).reshape(n, len(dims))
        return self._search(link, points, q0, dims, rates, offsets, np.arange(n), lo, hi, tolerance)

    def _search(self, link, points, q0, dims, rates, offsets, owner, lo, hi, tolerance):
        mesh = link.mesh
        found = np.zeros(len(points), dtype=bool)
        lower, upper = np.asarray(mesh.bounds, dtype=float)
        far = FAR * float(np.linalg.norm(upper - lower))
        while len(owner):
            if len(owner) > MAX_BOXES:  # a grazing crowd: one half, then the other
                half = len(owner) // 2
                for part in (slice(None, half), slice(half, None)):
                    found |= self._search(
                        link, points, q0, dims, rates, offsets, owner[part], lo[part],
                        hi[part], tolerance,
                    )  # fmt: skip
                return found
            mid = (lo + hi) / 2
            q = q0[owner].copy()
            q[:, dims] = mid
            rotation, shift = self.arm.chain.frame(link.frame, q)
            body = np.einsum("nji,nj->ni", rotation, points[owner] - shift)
            radius = np.linalg.norm(body, axis=1)
            speed = rates[:, 0] * (offsets + radius[:, None]) + rates[:, 1]  # (n, dims)
            spread = speed * (hi - lo) / 2
            reach = spread.sum(axis=1)
            inside = winding_numbers(mesh.vertices, mesh.faces, body) > 0.5
            found[owner[inside]] = True
            gap = np.linalg.norm(np.maximum(np.maximum(lower - body, body - upper), 0.0), axis=1)
            live = ~found[owner] & (gap <= np.maximum(reach, tolerance))
            ask = np.flatnonzero(live & (reach <= far) & (reach > tolerance))
            if len(ask):
                live[ask] = _near(mesh, body[ask], reach[ask])
            last = np.flatnonzero(live & (reach <= tolerance))
            if len(last):
                found[owner[last[within(mesh, body[last], tolerance)]]] = True
                live[last] = False
            live &= ~found[owner]
            owner, lo, hi, spread = owner[live], lo[live], hi[live], spread[live]
            if not len(dims):
                break
            split = np.argmax(spread, axis=1)
            rows = np.arange(len(owner))
            cut = (lo[rows, split] + hi[rows, split]) / 2
            upper_lo, lower_hi = lo.copy(), hi.copy()
            upper_lo[rows, split] = cut
            lower_hi[rows, split] = cut
            owner = np.concatenate([owner, owner])
            lo, hi = np.concatenate([lo, upper_lo]), np.concatenate([lower_hi, hi])
        return found


def _near(mesh: trimesh.Trimesh, body: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """Whether each point is within its radius of the mesh; radii rounded up to powers of
    two so that a few exact queries answer all (a larger radius keeps more boxes alive)."""
    rounded = 2.0 ** np.ceil(np.log2(radius))
    near = np.zeros(len(body), dtype=bool)
    for value in np.unique(rounded):
        rows = np.flatnonzero(rounded == value)
        near[rows] = within(mesh, body[rows], float(value))
    return near
