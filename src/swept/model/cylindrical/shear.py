"""An oblique plane made a variable of its own: where the bounds cross in every order of the
variables (a ball cut by x + y + z <= c), the decomposition is tried again in sheared
variables in which the plane bounds one variable alone."""

from __future__ import annotations

from dataclasses import dataclass, replace

import sympy as sp

from swept.model.cylindrical.state import fresh_name, normalised
from swept.model.cylindrical.steps import run, unused
from swept.model.domain import Constraint, Domain, Limit, Sources
from swept.model.parameter import Parameter


@dataclass(frozen=True)
class Shear:
    """v = S u on ``variables`` u = (u_1, ..., u_k): S the identity with its last row the
    plane's normal a, so v_i = u_i (i < k) and v_k = a . u. S = I + e_k (a - e_k)^T is a
    shear along e_k (and a stretch by a_k != 0, u_k being in the plane): rational, with
    a rational inverse (no radicals in the algebra)."""

    variables: list[sp.Symbol]
    matrix: sp.Matrix


def plane_shear(plane: Constraint, parameters: tuple[Parameter, ...]) -> Shear | None:
    """The shear that makes the oblique linear constraint a . u a variable v_k (None for any
    other constraint). The plane then bounds v_k alone (a ball cut by x + y + z <= c becomes
    a sheared ball cut by v_z <= c); quadrics stay quadrics with constant leading
    coefficients."""
    symbols = [p.symbol for p in parameters]
    variables = [s for s in symbols if s in plane.f.free_symbols]
    if plane.is_equation or len(variables) < 2 or not plane.f.is_polynomial(*variables):
        return None
    if sp.Poly(plane.f, *variables).total_degree() != 1:
        return None
    normal = [sp.diff(plane.f, v) for v in variables]
    if any(a.free_symbols for a in normal):
        return None
    matrix = sp.eye(len(variables))
    matrix[len(variables) - 1, :] = sp.Matrix([normal])
    return Shear(variables, matrix)


def decompose_sheared(
    parameters: tuple[Parameter, ...],
    constraints: tuple[Constraint, ...],
    implicit: bool,
    keys: dict[str, str],
    shear: Shear,
) -> Domain:
    """Decompose in the sheared variables v = S u (their box: the bounding box of S times
    u's box; u's box becomes constraints u = S^-1 v in it), then write phi and the limits
    back in u."""
    variables, matrix = shear.variables, shear.matrix
    taken = {p.name for p in parameters}
    sheared = []
    for v in variables:
        name = fresh_name(f"{v}_", taken)
        taken.add(name)
        sheared.append(sp.Symbol(name, real=True))
    u_of_v = dict(zip(variables, matrix.inv() * sp.Matrix(sheared)))
    v_of_u = dict(zip(sheared, matrix * sp.Matrix(variables)))
    by_symbol = {p.symbol: p for p in parameters}
    box = []
    for i, v in enumerate(sheared):
        ends = [
            (matrix[i, j] * by_symbol[u].lower, matrix[i, j] * by_symbol[u].upper)
            for j, u in enumerate(variables)
        ]
        low = sum(min(e, key=float) for e in ends)
        high = sum(max(e, key=float) for e in ends)
        box.append(Parameter(str(v), low, high))
    new_parameters = tuple(
        box[variables.index(p.symbol)] if p.symbol in variables else p for p in parameters
    )
    moved = tuple(replace(c, f=sp.expand(c.f.xreplace(u_of_v))) for c in constraints) + tuple(
        Constraint(
            sp.expand(u_of_v[u]),
            by_symbol[u].lower,
            by_symbol[u].upper,
            keys.get(str(u), f"parameters.{u}"),
        )
        for u in variables
    )
    inner = run(new_parameters, moved, keys, implicit)
    substitution = {}
    for p in parameters:
        value = u_of_v.get(p.symbol, inner.substitution.get(p.symbol))
        if value is not None:
            substitution[p.symbol] = sp.expand(value.xreplace(inner.substitution))

    def back(side: Sources) -> Sources:
        return frozenset(Limit(sp.expand(b.f.xreplace(v_of_u)), b.value) for b in side)

    limits = {s: (back(lower), back(upper)) for s, (lower, upper) in inner.limits.items()}
    notes = unused(tuple(normalised(c) for c in constraints), limits)
    return Domain(parameters, constraints, inner.parameters, substitution, limits, notes, implicit)
