"""A parameter domain that is not a box: constraints, and the box it is the image of.

docs/method.md §1: an implicit entity is K = {u : l_i <= f_i(u) <= h_i}, and constraints may
also tie parametric-entity or motion parameters. :func:`swept.model.cylindrical.decompose`
writes such a domain D as the image of a box B under a map q = phi(p) (one variable at a
time, between the bounds the constraints put on it), so the whole box machinery applies to
x(phi(p)) unchanged; this module holds what it produces.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import sympy as sp

from swept.lambdified import vectorise
from swept.model.parameter import Parameter


@dataclass(frozen=True)
class Constraint:
    """``lower <= f(q) <= upper``; a side that is ``None`` is open, equal sides an equation.

    ``key`` names where it was written (``entity.constraints[1]``), for error messages.
    """

    f: sp.Expr
    lower: sp.Expr | None
    upper: sp.Expr | None
    key: str = "constraints"

    @property
    def is_equation(self) -> bool:
        return self.lower is not None and self.lower == self.upper

    def __str__(self) -> str:
        if self.is_equation:
            return f"{self.f} = {self.lower}"
        if self.lower is None:
            return f"{self.f} <= {self.upper}"
        if self.upper is None:
            return f"{self.f} >= {self.lower}"
        return f"{self.lower} <= {self.f} <= {self.upper}"


@dataclass(frozen=True)
class Limit:
    """The equation ``f = value`` of a constraint (or a parameter bound) held at a limit."""

    f: sp.Expr
    value: sp.Expr

    def __str__(self) -> str:
        return f"{self.f} = {self.value}"


Sources = frozenset[Limit]


@dataclass(frozen=True, eq=False)
class Domain:
    """D = {q in the box of ``original`` : ``constraints``} = phi(box of ``parameters``).

    ``substitution`` is phi: each original symbol -> its expression in the box symbols
    (absent where a parameter is its own box parameter). ``limits`` maps each box symbol
    to the equations that hold where it sits at its lower and at its upper bound: the
    strata on those faces lie on those constraint surfaces. Compared (and hashed) by
    identity: its fields hold dicts.
    """

    original: tuple[Parameter, ...]
    constraints: tuple[Constraint, ...]
    parameters: tuple[Parameter, ...]
    substitution: dict[sp.Symbol, sp.Expr]
    limits: Mapping[sp.Symbol, tuple[Sources, Sources]]
    notes: tuple[str, ...] = ()
    implicit: bool = field(default=False, compare=False)

    @cached_property
    def tied(self) -> set[sp.Symbol]:
        """The symbols the domain constrains or reparametrises: the originals phi replaces,
        the box parameters it uses and those in a constraint. The others are free: their
        ranges are the user's (a motion's angle, which can be cut to one period)."""
        tied = set(self.substitution).union(*(v.free_symbols for v in self.substitution.values()))
        return tied.union(*(c.f.free_symbols for c in self.constraints))

    @cached_property
    def _phi(self):
        originals = [p.symbol for p in self.original]
        exprs = [self.substitution.get(s, s) for s in originals]
        return vectorise(exprs, tuple(p.symbol for p in self.parameters))

    def original_values(self, p: np.ndarray) -> np.ndarray:
        """phi at an (..., B) array of box parameters: the (..., N) original parameters."""
        with np.errstate(all="ignore"):
            return self._phi(p)

    def violation(self, q: np.ndarray) -> np.ndarray:
        """The largest amount by which (..., N) original parameters break a constraint."""
        return violation(self.constraints, [p.symbol for p in self.original], q)

    def describe(self) -> dict:
        """The ``domain`` entry of report.json."""
        return {
            "entity": "implicit" if self.implicit else "parametric",
            "parameters": {p.name: list(p.bounds) for p in self.original},
            "constraints": [str(c) for c in self.constraints],
            "substitution": {str(k): str(v) for k, v in self.substitution.items()},
            "notes": list(self.notes),
        }


def violation(
    constraints: tuple[Constraint, ...], symbols: list[sp.Symbol], q: np.ndarray
) -> np.ndarray:
    """max over constraints of how far ``q`` (..., N) lies outside [lower, upper] (0 inside)."""
    q = np.asarray(q, dtype=float)
    if not constraints:
        return np.zeros(q.shape[:-1])
    with np.errstate(all="ignore"):
        values = vectorise([c.f for c in constraints], tuple(symbols))(q)
    return np.max([outside(c, values[..., i]) for i, c in enumerate(constraints)], axis=0)


def outside(c: Constraint, value: np.ndarray) -> np.ndarray:
    """How far values of ``c.f`` lie outside [lower, upper]: 0 inside, inf where undefined."""
    worst = np.zeros(np.shape(value))
    if c.lower is not None:
        worst = np.fmax(worst, float(c.lower) - value)
    if c.upper is not None:
        worst = np.fmax(worst, value - float(c.upper))
    return np.where(np.isnan(value), np.inf, worst)
