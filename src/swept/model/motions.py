"""Rigid motions x -> R(v) x + Y(v), each in its own bounded parameters (docs/method.md §1).

Every motion answers :meth:`rigid` with the exact 3x3 rotation R and translation Y; the
sweep composes them, motion 1 first. A DH joint is one such motion, so a robot is a tool
point carried by its joints from the last to the first.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import sympy as sp

Vector = tuple[sp.Expr, sp.Expr, sp.Expr]


class Motion(Protocol):
    @property
    def kind(self) -> str: ...  # read-only: the motions are frozen dataclasses

    def rigid(self) -> tuple[sp.Matrix, sp.Matrix]: ...


def carried(point: sp.Matrix, motions: Sequence[Motion]) -> sp.Matrix:
    """``point`` (3 x 1) carried by ``motions``, motion 1 first, expanded after every motion:
    each step then multiplies sums no longer than the result's, where one expansion at the
    end (of a tree that triples with each motion) took minutes for twenty rotations."""
    x = point.applyfunc(sp.expand)
    for motion in motions:
        rotation, translation = motion.rigid()
        x = (rotation * x + translation).applyfunc(sp.expand)
    return x


def composed(motions: Sequence[Motion]) -> tuple[sp.Matrix, sp.Matrix]:
    """x -> R_m( ... R_1 x + Y_1 ... ) + Y_m as one (A, xi), motion 1 applied first."""
    return chained((motion.rigid() for motion in motions), sp.eye(3), sp.zeros(3, 1))


def chained(maps: Iterable[tuple[Any, Any]], a: Any, xi: Any) -> tuple[Any, Any]:
    """x -> a x + xi, then each rigid map x -> R x + Y of ``maps`` in order, as one (A, xi):
    in SymPy matrices (:func:`composed`) or in NumPy arrays (a mesh sweep's placements,
    already numbers), the same products in the same order."""
    for r, y in maps:
        a, xi = r @ a, r @ xi + y
    return a, xi


NEGLIGIBLE = 1e-17  # of a size that floats resolve: below double precision, exactly 0


def unit(axis: Vector) -> sp.Matrix:
    """The axis over its length. A numeric component below NEGLIGIBLE of the largest is 0:
    no float evaluation sees it, and an exact 2.2e-311 (a subnormal float in a spec) put
    a 2000-digit rational into every entry of the rotation, and SymPy's factoring of the
    rank conditions then ran for minutes (a tilted-axis property test)."""
    n = sp.Matrix(axis)
    if all(c.is_number for c in n):
        sizes = [abs(float(c)) for c in n]
        if max(sizes) > 0:
            n = n.applyfunc(lambda c: 0 if abs(float(c)) < NEGLIGIBLE * max(sizes) else c)
    return n / sp.sqrt(sum(c**2 for c in n))


def axis_rotation(axis: Vector, angle: sp.Expr) -> sp.Matrix:
    """Rodrigues: R = I + sin(angle) K + (1 - cos(angle)) K^2 for the unit axis n, K = [n]x."""
    n = unit(axis)
    k = sp.Matrix([[0, -n[2], n[1]], [n[2], 0, -n[0]], [-n[1], n[0], 0]])
    return (sp.eye(3) + sp.sin(angle) * k + (1 - sp.cos(angle)) * k * k).applyfunc(sp.expand)


def about_point(rotation: sp.Matrix, origin: Vector) -> tuple[sp.Matrix, sp.Matrix]:
    """The rigid map x -> R (x - p) + p of a rotation about an axis through p."""
    p = sp.Matrix(origin)
    return rotation, (p - rotation * p).applyfunc(sp.expand)


@dataclass(frozen=True)
class Rotation:
    axis: Vector
    angle: sp.Expr
    origin: Vector = (sp.Integer(0),) * 3
    kind: str = "rotation"

    def rigid(self) -> tuple[sp.Matrix, sp.Matrix]:
        return about_point(axis_rotation(self.axis, self.angle), self.origin)


@dataclass(frozen=True)
class Translation:
    offset: Vector
    kind: str = "translation"

    def rigid(self) -> tuple[sp.Matrix, sp.Matrix]:
        return sp.eye(3), sp.Matrix(self.offset)


@dataclass(frozen=True)
class Screw:
    """Rotation about the axis by ``angle`` and advance ``pitch * angle`` along it."""

    axis: Vector
    angle: sp.Expr
    pitch: sp.Expr
    origin: Vector = (sp.Integer(0),) * 3
    kind: str = "screw"

    def rigid(self) -> tuple[sp.Matrix, sp.Matrix]:
        rotation, shift = about_point(axis_rotation(self.axis, self.angle), self.origin)
        return rotation, (shift + self.pitch * self.angle * unit(self.axis)).applyfunc(sp.expand)


@dataclass(frozen=True)
class MatrixMotion:
    rotation: tuple[Vector, Vector, Vector]
    translation: Vector
    kind: str = "matrix"

    def rigid(self) -> tuple[sp.Matrix, sp.Matrix]:
        return sp.Matrix(self.rotation), sp.Matrix(self.translation)


@dataclass(frozen=True)
class DHJoint:
    """One standard Denavit-Hartenberg row: Rot_z(theta) Trans_z(d) Trans_x(a) Rot_x(alpha)."""

    theta: sp.Expr
    d: sp.Expr
    a: sp.Expr
    alpha: sp.Expr
    kind: str = "dh"

    def rigid(self) -> tuple[sp.Matrix, sp.Matrix]:
        ct, st = sp.cos(self.theta), sp.sin(self.theta)
        ca, sa = sp.cos(self.alpha), sp.sin(self.alpha)
        rotation = sp.Matrix([[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [0, sa, ca]])
        return rotation, sp.Matrix([self.a * ct, self.a * st, self.d])
