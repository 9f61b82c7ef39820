"""Moves that turn the rotary axes A, B, C: tool-centre-point (RTCP) 5-axis motion.

The machine model (LinuxCNC TCP / Fanuc G43.4): X Y Z are the tool tip in the workpiece
frame, and the tool's orientation is ``R = Rz(C) Ry(B) Rx(A)`` (A about X first, then B
about Y, then C about Z, all workpiece axes) applied about the tip to the cutter (tip at
the origin, axis +z). Within a block the tip moves linearly and the three angles linearly.
With a pivot length L (``Segment.pivot``; a head-rotary machine without tool-centre-point
control) X Y Z are instead where the tip is when the head is untilted, and the head turns
about the pivot L above that point: the tip is X + L (e_z - R e_z) (:func:`pivot_offset`),
and it is the pivot that moves linearly (on the arc) while the angles turn.

A cutter is a solid of revolution about its axis, so what it occupies depends on its axis
``R e_z`` only. A move that keeps the axis (no turn, or a turn about the tool's own axis)
is the tilted cutter's Minkowski sum with the path: the 3-axis closed forms in the tool's
frame (:func:`tool_frame`). A move that turns the axis is not a Minkowski sum: the cutter's
inscribed mesh is swept by the general engine along screws (:mod:`swept.polyhedral`).
One angle turning, with the tip still or moving along the turning axis (which is then a
fixed world axis through the tip), is exactly one screw; any other turn is cut into
Chasles' screws within ``FRACTION`` of the tolerance of the true motion
(:func:`swept.polyhedral.sampling.sampled_screws`). A turning arc (G2, G3 with A, B or C
changing) is such a motion too: the tip follows the arc or helix (``Segment.point``), the
angles linear in the same fraction of the block. The membership test of a turning move
(:func:`in_rotary_move`) uses the exact cutter along the true motion, not the screws.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import lru_cache

import manifold3d
import numpy as np
from scipy.spatial.transform import Rotation

from swept.errors import BuildError
from swept.frame import rotate
from swept.machining.cutter import Cutter
from swept.machining.gcode import Segment
from swept.machining.segment_sweep import first_contact
from swept.mesh.manifold import solid_of
from swept.polyhedral.assembly import build
from swept.polyhedral.sampling import FRACTION, MAX_DEPTH, sampled_screws
from swept.polyhedral.screw import ScrewSegment

AXES = np.eye(3)
PARALLEL = 1e-12  # |a x b| below this: the axes are parallel
UPRIGHT = (0.0, 0.0, 0.0)
MAX_PIECES = 4096  # first intervals of the membership search


def orientation(abc: np.ndarray) -> np.ndarray:
    """(n, 3, 3) ``Rz(C) Ry(B) Rx(A)`` for (n, 3) angles in degrees (scipy's extrinsic
    x, y, z)."""
    return Rotation.from_euler("xyz", np.atleast_2d(abc), degrees=True).as_matrix()


def turns(move: Segment) -> bool:
    """Whether the move changes any rotary axis."""
    return move.rotary_start != move.rotary_end


def _turning_axis(move: Segment) -> tuple[np.ndarray, float] | None:
    """(world axis, turn in radians) when exactly one rotary axis turns: Rx(A) turns about
    Rz(C) Ry(B) e_x, Ry(B) about Rz(C) e_y, Rz(C) about e_z, each fixed while it alone
    turns; None when none or several turn."""
    start, end = move.rotary_start, move.rotary_end
    changing = [i for i in range(3) if start[i] != end[i]]
    if len(changing) != 1:
        return None
    i = changing[0]
    outer = [0.0] * (i + 1) + list(start[i + 1 :])  # the axes applied after axis i
    axis = orientation(np.array(outer))[0] @ AXES[i]
    return axis, math.radians(end[i] - start[i])


def keeps_axis(move: Segment) -> bool:
    """Whether the cutter's axis stays put over the move (no turn, or one axis turning
    about the tool's own axis): then the move is a Minkowski sum."""
    if not turns(move):
        return True
    turning = _turning_axis(move)
    if turning is None:
        return False
    tool = orientation(np.array(move.rotary_start))[0][:, 2]
    return float(np.linalg.norm(np.cross(turning[0], tool))) <= PARALLEL


def upright(move: Segment) -> bool:
    """The cutter's axis is +z over the whole move: the 3-axis case, untouched."""
    start = move.rotary_start
    return keeps_axis(move) and start[0] % 360.0 == 0.0 and start[1] % 360.0 == 0.0


def pivot_offset(rotation: np.ndarray, pivot: float) -> np.ndarray:
    """(n, 3) the tip minus the programmed point for (n, 3, 3) orientations: the head turns
    about the pivot ``pivot`` above the untilted tip, so the tip is at
    X + pivot e_z - pivot R e_z (0 at R = I, and for every R when ``pivot`` is 0)."""
    rotation = np.asarray(rotation, dtype=float).reshape(-1, 3, 3)
    return pivot * (AXES[2] - rotation[:, :, 2])


def tool_frame(move: Segment) -> tuple[np.ndarray, Segment]:
    """(R, the move in the tool's frame) for a move that keeps its axis: K moved by
    R (the orientation at its start) along the path P is R (K + R^T P), so the 3-axis
    forms apply to the path turned by R^T and the result is turned back by R; with a pivot
    length the path is first shifted by the constant :func:`pivot_offset` of R e_z."""
    rotation = orientation(np.array(move.rotary_start))[0]
    offset = pivot_offset(rotation, move.pivot)[0]

    def back(point):
        if point is None:
            return None
        return tuple(float(v) for v in rotation.T @ (np.asarray(point) + offset))

    local = replace(
        move,
        start=back(move.start),
        end=back(move.end),
        centre=back(move.centre),
        normal=_triple(rotation.T @ move.normal) if move.normal else None,
        rotary_start=UPRIGHT,
        rotary_end=UPRIGHT,
        pivot=0.0,
    )
    return rotation, local


def tilted_solid(rotation: np.ndarray, solid: manifold3d.Manifold) -> manifold3d.Manifold:
    """A solid of the tool's frame in the workpiece frame."""
    return solid.transform(np.column_stack([rotation, np.zeros(3)]))


class _Motion:
    """The true pose of a turning move at fractions u: R(u) of the linear angles, the tip
    P(u) on the move's path: s + u (e - s) for a line, ``Segment.point`` for an arc (its
    start turned by u times its angle about its normal, plus u times its advance along the
    normal and the programmed end's small miss, ``drift``)."""

    def __init__(self, move: Segment):
        self.move = move
        self.abc0 = np.array(move.rotary_start, dtype=float)
        self.turn = np.array(move.rotary_end, dtype=float) - self.abc0
        self.start = np.array(move.start, dtype=float)
        self.path = np.array(move.end, dtype=float) - self.start
        self.arc = move.kind == "arc"
        if self.arc:
            normal = np.array(move.normal, dtype=float)
            arm = self.start - np.array(move.centre, dtype=float)
            self.axis_point = np.array(move.centre, dtype=float) + float(arm @ normal) * normal
            perpendicular = self.start - self.axis_point
            self.radius = float(np.linalg.norm(perpendicular))
            turned = rotate(perpendicular[None], normal, np.array([move.angle]))[0]
            # w, the part of P(u) linear in u: P(u) = a + (the arm turned by u angle) + u w
            self.drift = np.array(move.end, dtype=float) - self.axis_point - turned

    def tip(self, u: np.ndarray) -> np.ndarray:
        if self.arc:
            return self.move.point(u)
        return self.start + u[:, None] * self.path

    def __call__(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        u = np.asarray(u, dtype=float).reshape(-1)
        rotation = orientation(self.abc0 + u[:, None] * self.turn)
        tip = self.tip(u)
        if self.move.pivot:
            tip = tip + pivot_offset(rotation, self.move.pivot)
        return rotation, tip

    @property
    def spin(self) -> float:
        """A bound of |omega| (rad per unit of u): |A'| + |B'| + |C'| (omega is
        C' e_z + B' Rz e_y + A' Rz Ry e_x)."""
        return float(np.radians(np.abs(self.turn)).sum())

    @property
    def tip_speed(self) -> float:
        """A bound of |P'(u)| over [0, 1]: |e - s| for a line; for an arc
        angle * radius + |w| (P' is the turning arm's velocity, of length angle * radius,
        plus w); with a pivot length L plus L spin (the offset -L R e_z turns at |omega|)."""
        if self.arc:
            speed = self.move.angle * self.radius + float(np.linalg.norm(self.drift))
        else:
            speed = float(np.linalg.norm(self.path))
        return speed + self.move.pivot * self.spin

    def farthest(self, p: np.ndarray) -> np.ndarray:
        """(n,) a bound of max_u |p - P(u)| over [0, 1]: max(|p - s|, |p - e|) for a line
        (the distance is convex in u); for an arc |p - a| + radius + |w| (a the axis
        point: P(u) - a is the turned arm, of length radius, plus u w), and never more
        than |p - s| + the path's length (|P(u) - s| is at most the length travelled); with
        a pivot length L the tip is L from the pivot X(u) + L e_z, so the bound of the
        programmed path at p - L e_z, plus L."""
        pivot = self.move.pivot
        if pivot:
            p = p - [0.0, 0.0, pivot]
        end = np.array(self.move.end, dtype=float)
        ends = np.maximum(np.linalg.norm(p - self.start, axis=1), np.linalg.norm(p - end, axis=1))
        if self.arc:
            around = np.linalg.norm(p - self.axis_point, axis=1) + self.radius
            around += float(np.linalg.norm(self.drift))
            travelled = self.tip_speed - self.move.pivot * self.spin
            ends = np.minimum(around, np.linalg.norm(p - self.start, axis=1) + travelled)
        return ends + pivot


@dataclass(frozen=True, eq=False)
class RotaryPath:
    """A turning move's screws for one tolerance: ``exact`` when it is one screw, else
    ``bound`` (mm) is how far a point of the cutter can be from its true pose."""

    screws: tuple[ScrewSegment, ...]
    bound: float
    exact: bool


@lru_cache(maxsize=4096)
def rotary_path(cutter: Cutter, move: Segment, tolerance: float) -> RotaryPath:
    """The screws of a move that turns the cutter's axis, within ``FRACTION`` of the
    absolute ``tolerance`` of its true motion (exactly one screw where it is one)."""
    motion = _Motion(move)
    (rotation,), (tip,) = motion(np.zeros(1))
    turning = _turning_axis(move)
    if turning is not None and move.kind != "arc" and move.pivot == 0:
        axis, angle = turning
        path = motion.path
        across = float(np.linalg.norm(np.cross(path, axis)))
        if across <= PARALLEL * max(1.0, float(np.linalg.norm(path))):
            if not path.any() and abs(angle) > 2 * math.pi:
                angle = math.copysign(2 * math.pi, angle)  # more turns sweep nothing more
            screw = ScrewSegment(rotation, tip, rotation.T @ axis * angle, rotation.T @ path)
            return RotaryPath((screw,), 0.0, True)
    budget = FRACTION * tolerance
    if motion.spin > 2 * math.pi:
        raise BuildError(
            f"line {move.line}: a rotary move that turns by {math.degrees(motion.spin):.6g} "
            "degrees in all while it is not one screw; split it into moves of at most 360"
        )

    def refuse(a: float, b: float) -> BuildError:
        return BuildError(
            f"line {move.line}: the tool cannot follow the rotary move within {budget:.3g} mm "
            f"by screws between u = {a:g} and {b:g} of it in parts of 2^-{MAX_DEPTH}; use "
            "a coarser --tolerance or split the move"
        )

    found = sampled_screws(motion, reach(cutter), budget, refuse)
    return RotaryPath(tuple(s for _, s, _ in found), max(b for _, _, b in found), False)


def reach(cutter: Cutter, pivot: float = 0.0) -> float:
    """The farthest point of the cutter from the point ``pivot`` above its tip on its
    axis (the tip itself by default): a rim at h = 0 or h = length."""
    return math.hypot(cutter.R, max(pivot, abs(cutter.length - pivot)))


def _triple(vector: np.ndarray) -> tuple[float, float, float]:
    x, y, z = (float(v) for v in vector)
    return (x, y, z)


def rotary_solid(cutter: Cutter, move: Segment, tolerance: float) -> manifold3d.Manifold:
    """The region a turning move sweeps, within ``tolerance`` (mm): the cutter's inscribed
    mesh (within tolerance / 2) swept along the screws (within FRACTION of it of the true
    motion) by the engine at a chordal tolerance of tolerance / 4."""
    path = rotary_path(cutter, move, tolerance)
    body = cutter.mesh(tolerance / 2)
    built = build(body, path.screws, tolerance / 4)
    mesh = built.solid.mesh
    return solid_of(mesh.vertices, mesh.faces, f"the rotary move of line {move.line}")


def rotary_bounds(cutter: Cutter, move: Segment) -> np.ndarray:
    """(2, 3) a box holding a turning move's region. The cutter turns about the pivot
    (the programmed point + L e_z, L the pivot length: the tip itself when L is 0), so a
    point of it is within ``reach(cutter, L)`` of the pivot's path: the box of that path
    (an arc's: 65 points of it, grown by the sagitta of their spacing; the part linear in
    u is interpolated exactly) grown by that reach."""
    if move.kind == "arc":
        path = move.point(np.linspace(0.0, 1.0, 65))
        slack = move.radius * (1 - math.cos(move.angle / 128))
    else:
        path, slack = np.array([move.start, move.end], dtype=float), 0.0
    path = path + [0.0, 0.0, move.pivot]
    grow = reach(cutter, move.pivot) + slack
    return np.array([path.min(axis=0) - grow, path.max(axis=0) + grow])


def in_rotary_move(points: np.ndarray, cutter: Cutter, move: Segment) -> np.ndarray:
    """(n, 3) -> (n,) whether each point is in the region of a turning move, by the exact
    cutter along the true motion: p is inside iff f(u) = sd(R(u)^T (p - P(u))) <= 0 for
    some u in [0, 1], sd the cutter's exact signed distance (1-Lipschitz), and
    |d/du R^T (p - P)| <= |omega| |p - P(u)| + |P'| <= spin farthest(p) + tip_speed, a
    constant per point for the branch and bound: for a line farthest is
    max(|p - s|, |p - e|) (|p - P(u)| is convex in u) and tip_speed |e - s|; for an arc
    see :meth:`_Motion.farthest` and :attr:`_Motion.tip_speed` (the tip's speed along the
    arc, angle * radius, is part of the constant)."""
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    motion = _Motion(move)
    speed = motion.spin * motion.farthest(p) + motion.tip_speed
    pieces = min(MAX_PIECES, max(1, math.ceil(float(speed.max(initial=0.0)) / cutter.R)))

    def distance(i: np.ndarray, u: np.ndarray) -> np.ndarray:
        rotation, tip = motion(u)
        local = np.einsum("nji,nj->ni", rotation, p[i] - tip)
        return cutter.signed_distance(local)

    return first_contact(distance, speed, 1.0, pieces)


def rotary_summary(cutter: Cutter, moves: tuple[Segment, ...], tolerance: float) -> dict | None:
    """report.json's ``rotary``: the moves that turn the cutter's axis, how many screws
    they took, how many were one exact screw, and the screws' largest distance from the
    true motion (mm, Hausdorff, ``FRACTION`` of the tolerance at most); None without any."""
    turning = [m for m in moves if not keeps_axis(m)]
    if not turning:
        return None
    paths = [rotary_path(cutter, m, tolerance) for m in turning]
    return {
        "moves": len(turning),
        "tilted_moves": sum(1 for m in moves if keeps_axis(m) and not upright(m)),
        "exact_screws": sum(1 for p in paths if p.exact),
        "screws": sum(len(p.screws) for p in paths),
        "bound": max(p.bound for p in paths),
        "budget": FRACTION * tolerance,
        "lines": [m.line for m in turning[:20]],
    }
