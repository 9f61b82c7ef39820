"""The numeric checks: the halves g >= 0 on random points of the sampling box, and the point
of largest margin where none holds.

Every decision of the decomposition (redundancy, dominance, signs) is taken on samples, so
their tolerances are relative to each g's size (a spec in micrometres decides as one in
metres); where the domain is too small for the samples, the box shrinks to it first.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import NoReturn, cast, overload

import numpy as np
import scipy.optimize
import sympy as sp

from swept.errors import DomainError
from swept.lambdified import vectorise
from swept.model.cylindrical.state import Half, State

SAMPLES = 20_000
TOLERANCE = 1e-9


@overload
def magnitude(values: np.ndarray, axis: None = None) -> float: ...
@overload
def magnitude(values: np.ndarray, axis: int) -> np.ndarray: ...
def magnitude(values: np.ndarray, axis: int | None = None) -> np.ndarray | float:
    """The largest finite |value| (along ``axis``), at least the smallest normal float:
    tolerances are relative to it, so a spec in micrometres decides as one in metres."""
    finite = np.where(np.isfinite(values), np.abs(values), 0.0)
    return np.maximum(finite.max(axis=axis, initial=0.0), np.finfo(float).tiny)


def values(state: State, exprs: list[sp.Expr], points: np.ndarray) -> np.ndarray:
    """(len(exprs), n) values at (n, remaining) points; NaN where undefined."""
    with np.errstate(all="ignore"):
        return vectorise(exprs, state.remaining)(points).T


def box_points(state: State, rng: np.random.Generator, count: int = SAMPLES) -> np.ndarray:
    """``count`` uniform points of the sampling box of the remaining variables."""
    lower = np.array([state.numeric[s][0] for s in state.remaining])
    upper = np.array([state.numeric[s][1] for s in state.remaining])
    return rng.uniform(lower, upper, size=(count, len(state.remaining)))


def holds(state: State, halves: Sequence[Half], points: np.ndarray) -> np.ndarray:
    """(len(halves), n): each g >= 0 at each point, to 1e-9 of its size there."""
    g = values(state, [h.g for h in halves], points)
    slack = -TOLERANCE * magnitude(g, axis=1)[:, None]
    return np.nan_to_num(g, nan=-np.inf) >= slack


def satisfied(state: State, halves: Sequence[Half], points: np.ndarray) -> np.ndarray:
    """(n,): every half holds at the point."""
    # numpy types a reduction as scalar-or-array; of the 2-d holds it is an (n,) array
    return cast(np.ndarray, holds(state, halves, points).all(axis=0))


def region(
    state: State, rng: np.random.Generator, halves: Sequence[Half]
) -> tuple[np.ndarray, State]:
    """Random points of the current domain (all ``halves`` hold), at least one, and the state
    with the sampling box they came from: a domain that fills under 1 % of the box first
    shrinks the box to its own extent."""
    points = box_points(state, rng)
    inside = satisfied(state, halves, points)
    if inside.mean() < 0.01:
        state = tighten(state, rng, halves)
        points = box_points(state, rng)
        inside = satisfied(state, halves, points)
        if not inside.any():
            empty(state, rng, halves)
    return points[inside], state


def still_open(state: State, rng: np.random.Generator, halves: Sequence[Half]) -> tuple[Half, ...]:
    """The halves that still have a remaining variable; a constant one must hold (else the
    domain is empty, raised)."""
    kept = []
    for half in halves:
        if half.g.free_symbols & set(state.remaining):
            kept.append(half)
        elif half.g.is_negative or float(half.g) < 0:
            empty(state, rng, [half])
    return tuple(kept)


def margin(
    state: State, rng: np.random.Generator, halves: Sequence[Half]
) -> tuple[np.ndarray, np.ndarray, Callable[[np.ndarray], np.ndarray], np.ndarray]:
    """The point with the largest margin t, every g >= t |g| (|g| its size over the
    box), by SLSQP from a few starts in the box scaled to the unit cube; the scaled g
    there, and g as a function of unit coordinates. t < 0: D is empty; t = 0: D has
    no interior."""
    fn = vectorise([h.g for h in halves], state.remaining)
    size = magnitude(values(state, [h.g for h in halves], box_points(state, rng, 2000)), axis=1)
    lower = np.array([state.numeric[s][0] for s in state.remaining])
    span = np.array([np.ptp(state.numeric[s]) for s in state.remaining])
    n = len(state.remaining)

    def g(unit):
        with np.errstate(all="ignore"):
            scaled = fn(lower + span * unit[:n]) / size
        return np.nan_to_num(scaled, nan=-1e6, posinf=1e6, neginf=-1e6)

    best = max(
        (
            scipy.optimize.minimize(
                lambda z: -z[-1],
                np.append(start, g(start).min()),
                bounds=[(0.0, 1.0)] * n + [(None, None)],
                constraints={"type": "ineq", "fun": lambda z: g(z) - z[-1]},
                method="SLSQP",
                options={"ftol": 1e-12, "maxiter": 200},
            )
            for start in rng.uniform(0, 1, (6, n))
        ),
        key=lambda r: g(r.x).min(),
    )
    unit = best.x[:n]
    return lower + span * unit, g(unit), g, unit


def empty(state: State, rng: np.random.Generator, halves: Sequence[Half]) -> NoReturn:
    """Raise the error of a domain with no sampled point: empty, or without interior."""
    x, scaled, _, _ = margin(state, rng, halves)
    refuse(state, halves, x, scaled)


def refuse(state: State, halves: Sequence[Half], x: np.ndarray, scaled: np.ndarray) -> NoReturn:
    """The error at the point of largest margin: empty (some g < 0 there), else no interior."""
    point = ", ".join(f"{s} = {np.round(v, 6) + 0:.4g}" for s, v in zip(state.remaining, x))
    worst = halves[int(np.argmin(scaled))]
    if scaled.min() < -1e-7:
        raise DomainError(
            worst.key,
            f"the constraints leave the domain empty within the bounds (closest point "
            f"{point}, where this one is off by {-scaled.min():.3g} of its size)",
        )
    raise DomainError(
        worst.key, f"the domain has no interior: the constraints meet only near {point}"
    )


def tighten(state: State, rng: np.random.Generator, halves: Sequence[Half]) -> State:
    """The state whose sampling box is the domain's extent (each variable's least and
    greatest value on it, by SLSQP from an interior point), so that sampling sees a small
    domain in a large box."""
    x, scaled, g, unit = margin(state, rng, halves)
    if scaled.min() <= 1e-7:
        refuse(state, halves, x, scaled)
    n = len(state.remaining)
    numeric = dict(state.numeric)
    for i, s in enumerate(state.remaining):
        lo, hi = numeric[s]
        ends = []
        for sign in (1, -1):
            found = scipy.optimize.minimize(
                lambda z, i=i, sign=sign: sign * z[i],
                unit,
                bounds=[(0.0, 1.0)] * n,
                constraints={"type": "ineq", "fun": g},
                method="SLSQP",
                options={"ftol": 1e-12, "maxiter": 200},
            )
            ends.append(lo + (hi - lo) * found.x[i])
        pad = 1e-3 * (ends[1] - ends[0])
        numeric[s] = (max(lo, ends[0] - pad), min(hi, ends[1] + pad))
    return replace(state, numeric=numeric)
