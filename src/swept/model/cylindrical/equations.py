"""An equation f = v removes one of its variables: w = a root of f - v, the branch that
meets the other constraints (two that both do are refused: the solid would be two sheets).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import sympy as sp

from swept.errors import DomainError
from swept.model.cylindrical.quadratic import roots
from swept.model.cylindrical.sampling import box_points, satisfied, still_open
from swept.model.cylindrical.state import Half, State
from swept.model.domain import Constraint, Limit


def solve_equation(rng: np.random.Generator, state: State, equation: Constraint) -> State:
    """The state with the equation's last solvable variable substituted by its root (and
    h^2 >= 0 kept as a constraint where the root is a square root)."""
    g = sp.expand(equation.f - equation.lower)
    for w in reversed(state.remaining):
        solved = roots(g, w)
        if solved is None:
            continue
        candidates, radicand = solved
        root = branch(rng, state, equation, w, candidates)
        state = substitute(rng, state, w, root)
        if radicand is not None:
            sources = frozenset({Limit(equation.f, equation.lower)})
            state = replace(state, halves=(*state.halves, Half(radicand, sources, equation.key)))
        return state
    raise DomainError(
        equation.key,
        "cannot solve this equation for any of its variables (it must be linear, or "
        "quadratic with a constant leading coefficient, in one of them)",
    )


def branch(
    rng: np.random.Generator,
    state: State,
    equation: Constraint,
    w: sp.Symbol,
    candidates: list[sp.Expr],
) -> sp.Expr:
    """The root (of one or two) that satisfies the other constraints somewhere: each is
    tried on the box of the variables other than w."""
    if len(candidates) == 1:
        return candidates[0]
    rest = replace(state, remaining=state.without(w))
    points = box_points(rest, rng)
    feasible: list[bool] = []
    for root in candidates:
        halves = [Half(h.g.xreplace({w: root}), h.sources, h.key) for h in state.halves]
        feasible.append(bool(satisfied(rest, halves, points).any()))
    if all(feasible):
        raise DomainError(
            equation.key,
            f"two branches {w} = {candidates[0]} and {w} = {candidates[1]} satisfy it; "
            f"bound {w} to one side",
        )
    if not any(feasible):
        raise DomainError(equation.key, "no point within the bounds satisfies it")
    return candidates[feasible.index(True)]


def substitute(rng: np.random.Generator, state: State, w: sp.Symbol, value: sp.Expr) -> State:
    """The state with w = ``value`` put into every half (w no longer remaining)."""
    state = replace(state, expression={**state.expression, w: value}, remaining=state.without(w))
    halves = [
        h
        if w not in h.g.free_symbols
        else Half(sp.expand(h.g.xreplace({w: value})), h.sources, h.key)
        for h in state.halves
    ]
    return replace(state, halves=still_open(state, rng, halves))
