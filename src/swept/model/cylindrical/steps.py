"""The decomposition in its own variables: the steps in order, then phi composed, its roots
rewritten, and phi(box) checked to lie in D before anything meshes it."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import sympy as sp

from swept.errors import DomainError
from swept.lambdified import vectorise
from swept.model.cylindrical.elimination import drop_redundant, eliminate_one
from swept.model.cylindrical.equations import solve_equation
from swept.model.cylindrical.roots import simplify_roots, unroot
from swept.model.cylindrical.sampling import SAMPLES, magnitude
from swept.model.cylindrical.shells import shell
from swept.model.cylindrical.state import Context, State, start
from swept.model.domain import Constraint, Domain, Sources, outside
from swept.model.parameter import Parameter


def run(
    parameters: tuple[Parameter, ...],
    constraints: tuple[Constraint, ...],
    keys: dict[str, str],
    implicit: bool,
) -> Domain:
    """Shells first, then the equations, then one variable at a time until none remain."""
    context, state = start(parameters, constraints, keys)
    for constraint in context.constraints:
        state = shell(context, state, constraint)
    for equation in context.equations:
        state = solve_equation(context.rng, state, equation)
    while state.remaining:
        state = drop_redundant(context.rng, state)
        state = eliminate_one(context.rng, state)
    return domain(context, state, implicit)


def domain(context: Context, state: State, implicit: bool) -> Domain:
    """phi composed (later-eliminated variables substituted) and its roots simplified."""
    final: dict[sp.Symbol, sp.Expr] = {}
    for w in reversed(list(state.expression)):
        value = state.expression[w].xreplace(final)
        final[w] = simplify_roots(value, state.angles, state.box, context.rng)
    for w in list(state.box):
        state, final = unroot(context.rng, state, w, final)
    order = [p.symbol for p in context.parameters]
    substitution = {s: final[s] for s in order if s in final}
    box = tuple(state.box[s] for s in order if s in state.box)
    if len(box) < 3:
        raise DomainError(
            context.constraints[0].key if context.constraints else "parameters",
            f"the constraints leave {len(box)} free parameter(s); a swept solid needs 3",
        )
    notes = unused(context.constraints, state.limits)
    result = Domain(
        context.parameters, context.constraints, box, substitution, state.limits, notes, implicit
    )
    check(context, result)
    return result


def check(context: Context, domain: Domain) -> None:
    """phi(box) must lie in D (each constraint and bound to 1e-7 of its size): a bound
    chosen on samples that fails between them (a crossing the samples missed) is
    refused here rather than meshed."""
    lower = [p.bounds[0] for p in domain.parameters]
    upper = [p.bounds[1] for p in domain.parameters]
    q = domain.original_values(context.rng.uniform(lower, upper, (SAMPLES, len(lower))))
    symbols = tuple(p.symbol for p in domain.original)
    bounds = tuple(Constraint(p.symbol, p.lower, p.upper) for p in domain.original)
    constraints = context.constraints + bounds
    with np.errstate(all="ignore"):
        values = vectorise([c.f for c in constraints], symbols)(q)
    for c, value in zip(constraints, values.T):
        worst = outside(c, value)
        limits = [abs(float(v)) for v in (c.lower, c.upper) if v is not None]
        if np.all(worst <= 1e-7 * max([magnitude(value), *limits])):
            continue
        where = int(np.argmax(worst))
        point = ", ".join(f"{p.name} = {v:.4g}" for p, v in zip(domain.original, q[where]))
        raise DomainError(
            c.key,
            f"the box decomposition leaves the domain near {point}; the bounds cross "
            "between the points sampled, so the domain needs splitting into pieces",
        )


def unused(
    constraints: tuple[Constraint, ...], limits: Mapping[sp.Symbol, tuple[Sources, Sources]]
) -> tuple[str, ...]:
    """Notes for the inequalities no limit of the box holds on (redundant or touching)."""
    used = {(sp.expand(b.f), b.value) for sides in limits.values() for side in sides for b in side}
    return tuple(
        f"{c.key}: {c} never bounds the domain (redundant, or touching it only at isolated points)"
        for c in constraints
        if not c.is_equation and not {(sp.expand(c.f), c.lower), (sp.expand(c.f), c.upper)} & used
    )
