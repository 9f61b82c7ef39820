"""The values passed between the steps of the decomposition.

:class:`State` is what the steps have found and what is left; a step takes one and returns a
new one (``dataclasses.replace``), never changing it in place, so a step that raises leaves
the caller's state as it was (no attribute to restore). :class:`Context` is what stays fixed
for one decomposition: the parameters, the normalised constraints and the random generator
whose draws give the samples (the one mutable thing, owned by the decomposition that made it).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace

import numpy as np
import sympy as sp

from swept.errors import DomainError
from swept.model.domain import Constraint, Limit, Sources
from swept.model.parameter import Parameter

SEED = 7


@dataclass(frozen=True)
class Half:
    """g >= 0; ``sources`` hold where g = 0; ``box`` marks a parameter's own bound."""

    g: sp.Expr
    sources: Sources
    key: str
    box: bool = False


@dataclass(frozen=True)
class Context:
    """What one decomposition keeps fixed: its parameters and (normalised) constraints, the
    equations among them, and the generator of its random samples."""

    parameters: tuple[Parameter, ...]
    constraints: tuple[Constraint, ...]
    equations: tuple[Constraint, ...]
    rng: np.random.Generator


@dataclass(frozen=True)
class State:
    """The variables left (in parameter order), their sampling box, the halves g >= 0 still
    to take, and what the eliminated variables became: ``expression`` (w as a function of
    later variables and box parameters), ``box`` (w's new box parameter), ``limits`` (the
    equations at each box parameter's ends), the names taken and the angles among the box
    parameters (sin, cos of them are bounded by 1)."""

    remaining: tuple[sp.Symbol, ...]
    numeric: Mapping[sp.Symbol, tuple[float, float]]
    halves: tuple[Half, ...]
    expression: Mapping[sp.Symbol, sp.Expr]
    box: Mapping[sp.Symbol, Parameter]
    limits: Mapping[sp.Symbol, tuple[Sources, Sources]]
    names: frozenset[str]
    angles: frozenset[sp.Symbol]

    def fresh(self, name: str) -> tuple[str, State]:
        """``name`` made unique (underscores added), and the state that has it taken."""
        name = fresh_name(name, self.names)
        return name, replace(self, names=self.names | {name})

    def without(self, *variables: sp.Symbol) -> tuple[sp.Symbol, ...]:
        """The remaining variables less ``variables``, in order."""
        return tuple(s for s in self.remaining if s not in variables)


def fresh_name(name: str, taken: frozenset[str] | set[str]) -> str:
    """``name``, with underscores added until it is not in ``taken``."""
    while name in taken:
        name += "_"
    return name


def start(
    parameters: tuple[Parameter, ...], constraints: tuple[Constraint, ...], keys: dict[str, str]
) -> tuple[Context, State]:
    """The context and the first state: every bound of the box and every inequality as halves
    g >= 0 (``keys`` names each parameter's spec key), the equations apart."""
    for c in constraints:
        if c.lower is not None and c.upper is not None and float(c.lower) > float(c.upper):
            raise DomainError(c.key, f"lower limit {c.lower} is above upper limit {c.upper}")
    constraints = tuple(normalised(c) for c in constraints)
    halves = []
    for p in parameters:
        s = p.symbol
        key = keys.get(p.name, f"parameters.{p.name}")
        halves.append(Half(s - p.lower, frozenset({Limit(s, p.lower)}), key, True))
        halves.append(Half(p.upper - s, frozenset({Limit(s, p.upper)}), key, True))
    for c in constraints:
        if c.is_equation:
            continue
        if c.lower is not None:
            halves.append(Half(c.f - c.lower, frozenset({Limit(c.f, c.lower)}), c.key))
        if c.upper is not None:
            halves.append(Half(c.upper - c.f, frozenset({Limit(c.f, c.upper)}), c.key))
    equations = tuple(c for c in constraints if c.is_equation)
    context = Context(parameters, constraints, equations, np.random.default_rng(SEED))
    state = State(
        remaining=tuple(p.symbol for p in parameters),
        numeric={p.symbol: p.bounds for p in parameters},
        halves=tuple(halves),
        expression={},
        box={},
        limits={},
        names=frozenset(p.name for p in parameters),
        angles=frozenset(),
    )
    return context, state


def normalised(c: Constraint) -> Constraint:
    """|g| <= h as -h <= g <= h, and sqrt(P) in [lo, hi] (lo, hi >= 0) as P in [lo^2, hi^2]
    (P >= 0 where no lower limit is given): the same set, in the polynomial form the
    elimination solves."""
    f, lower, upper = c.f, c.lower, c.upper
    if isinstance(f, sp.Abs) and upper is not None and (lower is None or float(lower) <= 0):
        return replace(c, f=f.args[0], lower=-upper, upper=upper)
    nonnegative = all(v is None or float(v) >= 0 for v in (lower, upper))
    if f.is_Pow and f.exp == sp.Rational(1, 2) and nonnegative:
        return replace(
            c,
            f=f.base,
            lower=lower**2 if lower is not None else sp.Integer(0),
            upper=upper**2 if upper is not None else None,
        )
    return c
