"""A bounded parameter q_i in [lower, upper], kept exact (``2*pi`` stays ``2*pi``)."""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp


@dataclass(frozen=True)
class Parameter:
    name: str
    lower: sp.Expr
    upper: sp.Expr

    @property
    def symbol(self) -> sp.Symbol:
        return sp.Symbol(self.name, real=True)

    @property
    def bounds(self) -> tuple[float, float]:
        return float(self.lower), float(self.upper)

    def __str__(self) -> str:
        return f"{self.name} in [{self.lower}, {self.upper}]"
