"""Entities: the object that moves (MATH.md A.1)."""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp


@dataclass(frozen=True)
class ParametricEntity:
    """A point G(u) of a curve, surface or solid in its own parameters."""

    point: tuple[sp.Expr, sp.Expr, sp.Expr]

    @property
    def position(self) -> sp.Matrix:
        return sp.Matrix(self.point)

    def __str__(self) -> str:
        return "G = (" + ", ".join(str(c) for c in self.point) + ")"
