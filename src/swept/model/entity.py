"""Entities: the object that moves (docs/method.md §1)."""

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


@dataclass(frozen=True)
class ImplicitEntity:
    """K = {u : l_i <= f_i(u) <= h_i} (docs/method.md §1): the point is u itself; the
    inequalities live in the sweep's :class:`~swept.model.domain.Domain`."""

    variables: tuple[sp.Symbol, sp.Symbol, sp.Symbol]

    @property
    def position(self) -> sp.Matrix:
        return sp.Matrix(self.variables)

    def __str__(self) -> str:
        return "K in (" + ", ".join(map(str, self.variables)) + ")"
