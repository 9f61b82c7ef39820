"""One step of the elimination: drop the redundant constraints, plan each variable that can
go next, apply the best plan (a sine form first, then a tightened box, then the linear
form, the last variable first among equals)."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import sympy as sp

from swept.errors import DomainError
from swept.model.cylindrical.bounds import Bound, bounds, dominant, union
from swept.model.cylindrical.quadratic import solvable, why_not
from swept.model.cylindrical.sampling import (
    TOLERANCE,
    box_points,
    holds,
    magnitude,
    region,
    satisfied,
    still_open,
    values,
)
from swept.model.cylindrical.state import Half, State
from swept.model.domain import Sources
from swept.model.parameter import Parameter

FORMS = ("sine", "box", "linear")


@dataclass(frozen=True)
class Plan:
    """One way to eliminate ``variable`` (see :func:`plan`)."""

    variable: sp.Symbol
    form: str
    ends: tuple[sp.Expr, sp.Expr]
    data: tuple
    gaps: list[Half]
    limits: tuple[Sources, Sources]
    rest: list[Half]


def drop_redundant(rng: np.random.Generator, state: State) -> State:
    """Remove constraints that hold wherever the others do (box bounds and bounds on a
    single variable stay: dominance picks among those, preferring a quadric's pair)."""
    points = box_points(state, rng)
    held = holds(state, state.halves, points)
    kept = np.ones(len(state.halves), dtype=bool)
    for i, half in enumerate(state.halves):
        if half.box or len(half.g.free_symbols) == 1:
            continue
        others = kept.copy()
        others[i] = False
        inside = held[others].all(axis=0)
        if inside.sum() >= 100 and satisfied(state, [half], points[inside]).all():
            kept[i] = False
    return replace(state, halves=tuple(h for h, keep in zip(state.halves, kept) if keep))


def eliminate_one(rng: np.random.Generator, state: State) -> State:
    """Eliminate the last variable that the constraints on it bound by one interval."""
    candidates = [
        w
        for w in reversed(state.remaining)
        if all(solvable(h.g, w) for h in state.halves if w in h.g.free_symbols)
    ]
    if not candidates:
        blocking = next(h for h in state.halves if not h.box)
        w = max(blocking.g.free_symbols & set(state.remaining), key=state.remaining.index)
        raise DomainError(
            blocking.key,
            f"cannot bound a variable by it (it {why_not(blocking.g, w)}, and so for its "
            "other variables): each constraint must give one of its variables an interval "
            "(linear, or quadratic with a constant leading coefficient); write such a "
            "solid as a parametric entity",
        )
    points, state = region(state, rng, state.halves)
    plans, failures = [], []
    for w in candidates:
        try:
            plans.append(plan(state, w, points))
        except DomainError as exc:
            failures.append(exc)
    if not plans:
        raise failures[0]
    # a sine form first (it keeps the roots of later variables polynomial), then a
    # tightened box, then the linear form, the last variable first among equals
    return apply(rng, state, min(plans, key=lambda p: FORMS.index(p.form)))


def plan(state: State, w: sp.Symbol, points: np.ndarray) -> Plan:
    """How w would be eliminated: its form, the bounds of its new box parameter, the
    conditions passed on to the rest, the limits' equations and the other constraints."""
    lower, upper, rest = bounds(state, w, points)
    lo = dominant(state, w, lower, points, "lower")
    hi = dominant(state, w, upper, points, "upper")
    limits = (union(lo), union(hi))
    low, high = lo[0], hi[0]
    quadric = next((b for b in (high, low) if b.centre is not None), None)
    if quadric is not None:
        ends = angles(low, high, quadric)
        if ends is not None:
            gap = Half(quadric.radicand, union(lo + hi), quadric.key)
            return Plan(w, "sine", ends, (quadric.centre, quadric.radicand), [gap], limits, rest)
    if not low.value.free_symbols and not high.value.free_symbols:
        span = np.ptp(state.numeric[w])
        if float(high.value) - float(low.value) <= TOLERANCE * span:
            raise DomainError(high.key, f"the domain has no interior: {w} is fixed by it")
        return Plan(w, "box", (low.value, high.value), (), [], limits, rest)
    linear = rationalised(state, Half(high.value - low.value, union(lo + hi), high.key), points)
    gaps = [linear] if linear is not None else []
    gaps += [Half(b.radicand, b.sources, b.key) for b in (low, high) if b.radicand is not None]
    ends = (sp.Integer(0), sp.Integer(1))
    return Plan(w, "linear", ends, (low.value, high.value), gaps, limits, rest)


def apply(rng: np.random.Generator, state: State, chosen: Plan) -> State:
    """The state with the plan's variable replaced by its new box parameter: itself with
    constant bounds, else phi_w (the sine form) or t_w (the linear form)."""
    w = chosen.variable
    expression, angle = dict(state.expression), state.angles
    if chosen.form == "box":
        parameter = Parameter(str(w), *chosen.ends)
    else:
        prefix = "phi" if chosen.form == "sine" else "t"
        name, state = state.fresh(f"{prefix}_{w}")
        parameter = Parameter(name, *chosen.ends)
        symbol = parameter.symbol
        if chosen.form == "sine":
            centre, radicand = chosen.data
            expression[w] = centre + sp.sqrt(radicand) * sp.sin(symbol)
            angle = angle | {symbol}
        else:
            low, high = chosen.data
            expression[w] = low + (high - low) * symbol
    state = replace(
        state,
        remaining=state.without(w),
        expression=expression,
        box={**state.box, w: parameter},
        limits={**state.limits, parameter.symbol: chosen.limits},
        angles=angle,
    )
    return replace(state, halves=(*chosen.rest, *still_open(state, rng, chosen.gaps)))


def rationalised(state: State, half: Half, points: np.ndarray) -> Half | None:
    """A sqrt(R) + B >= 0 squared, so the next variable can be solved for it: as
    A^2 R - B^2 >= 0 where A > 0 >= B on D, as B^2 - A^2 R >= 0 where A < 0 <= B;
    None where A, B >= 0 make it hold wherever R >= 0."""
    found = [a for a in half.g.atoms(sp.Pow) if a.exp == sp.Rational(1, 2)]
    if len(found) != 1:
        return half
    root = found[0]
    parts = sp.collect(sp.expand(half.g), root, evaluate=False)
    if not set(parts) <= {root, sp.S.One}:
        return half
    a, b = parts.get(root, sp.S.Zero), parts.get(sp.S.One, sp.S.Zero)
    a_values, b_values = values(state, [a, b], points)
    small = TOLERANCE * magnitude(b_values)
    square = sp.expand(a**2 * root.base - b**2)
    if np.all(a_values > 0) and np.all(b_values >= -small):
        return None
    if np.all(a_values > 0) and np.all(b_values <= small):
        return Half(square, half.sources, half.key)
    if np.all(a_values < 0) and np.all(b_values >= -small):
        return Half(-square, half.sources, half.key)
    return half


def angles(low: Bound, high: Bound, quadric: Bound) -> tuple[sp.Expr, sp.Expr] | None:
    """Bounds of phi in w = m + h sin(phi) when both bounds of w are constant there:
    [-pi/2, pi/2] for the quadric's own pair, asin((bound - m)/h) at another bound."""
    h = sp.sqrt(quadric.radicand)
    ends = []
    for bound, end in ((low, -sp.pi / 2), (high, sp.pi / 2)):
        if bound.quadric is not None and bound.quadric == quadric.quadric:
            ends.append(end)
            continue
        ratio = sp.simplify((bound.value - quadric.centre) / h)
        if ratio.free_symbols or not -1 <= float(ratio) <= 1:
            return None
        ends.append(sp.asin(ratio))
    return ends[0], ends[1]
