"""A quadric shell lo <= f <= hi (a hollow ball, a pipe) as radius and angles.

The interval form takes one side of a quadric's hole only, so a positive definite f whose
hole lies inside the domain gets polar coordinates about its centre instead, before the
elimination starts.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import sympy as sp

from swept.model.cylindrical.sampling import TOLERANCE
from swept.model.cylindrical.state import Context, State
from swept.model.domain import Constraint, Limit
from swept.model.parameter import Parameter


def shell(context: Context, state: State, c: Constraint) -> State:
    """lo <= f <= hi with f a positive definite quadric in 2 or 3 variables that no other
    constraint touches, whose hole lo > min f the interval form cannot take (a hollow
    ball, a pipe): u = centre + L^-T rho n(angles), rho in [sqrt(lo - m), sqrt(hi - m)],
    n the unit circle or sphere (f = m + |L^T (u - centre)|^2). Any other constraint: the
    state unchanged."""
    variables = sorted(c.f.free_symbols & set(state.remaining), key=state.remaining.index)
    if c.is_equation or c.lower is None or c.upper is None or c.f.free_symbols != set(variables):
        return state
    if len(variables) not in (2, 3) or not c.f.is_polynomial(*variables):
        return state
    u = sp.Matrix(variables)
    hessian = sp.hessian(c.f, variables)
    if hessian.free_symbols or sp.Poly(c.f, *variables).total_degree() != 2:
        return state
    if not np.all(np.linalg.eigvalsh(np.array(hessian, dtype=float)) > 0):
        return state
    gradient0 = sp.Matrix([sp.diff(c.f, v) for v in variables]).xreplace(dict.fromkeys(u, 0))
    centre = -hessian.inv() * gradient0
    least = sp.nsimplify(c.f.xreplace(dict(zip(variables, centre))))
    if float(c.lower) <= float(least):
        return state  # no hole: the interval form takes it
    others = [h for h in state.halves if not h.box and h.g.free_symbols & set(variables)]
    if any(h.key != c.key for h in others) or any(
        e.f.free_symbols & set(variables) for e in context.equations
    ):
        return state
    half_axes = [float(sp.sqrt((c.upper - least) * hessian.inv()[i, i] * 2)) for i in range(len(u))]
    for v, centre_v, half in zip(variables, centre, half_axes):
        lo, hi = state.numeric[v]
        slack = TOLERANCE * (hi - lo)
        if float(centre_v) - half < lo - slack or float(centre_v) + half > hi + slack:
            return state  # the box cuts the shell: left to the interval form (which refuses)
    tag = "".join(map(str, variables))
    name, state = state.fresh(f"rho_{tag}")
    rho = Parameter(name, sp.sqrt(c.lower - least), sp.sqrt(c.upper - least))
    name, state = state.fresh(f"phi_{tag}")
    phi = Parameter(name, sp.Integer(0), 2 * sp.pi)
    if len(variables) == 2:
        angles = [phi]
        direction = sp.Matrix([sp.cos(phi.symbol), sp.sin(phi.symbol)])
    else:
        name, state = state.fresh(f"theta_{tag}")
        theta = Parameter(name, sp.Integer(0), sp.pi)
        angles = [theta, phi]
        st, ct = sp.sin(theta.symbol), sp.cos(theta.symbol)
        direction = sp.Matrix([st * sp.cos(phi.symbol), st * sp.sin(phi.symbol), ct])
    lower = (hessian / 2).cholesky(hermitian=False)
    values = centre + lower.T.inv() * (rho.symbol * direction)
    box = {**state.box, variables[0]: rho}
    limits = {
        **state.limits,
        rho.symbol: (frozenset({Limit(c.f, c.lower)}), frozenset({Limit(c.f, c.upper)})),
    }
    for v, angle in zip(variables[1:], angles):
        box[v] = angle
        limits[angle.symbol] = (frozenset(), frozenset())
    expression = {**state.expression}
    for v, value in zip(variables, values):
        expression[v] = sp.expand(value)
    return replace(
        state,
        remaining=state.without(*variables),
        halves=tuple(h for h in state.halves if not h.g.free_symbols & set(variables)),
        expression=expression,
        box=box,
        limits=limits,
    )
