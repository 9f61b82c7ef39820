"""Ranges past a full period: a joint allowed +-2 pi covers every pose twice.

Where x(q) is exactly periodic in a parameter (every appearance of q is inside sin or cos
of k q, so x(q + 2 pi / k) = x(q)) and the parameter's range spans a period or more, the
image is the same over one period: x(Q) = x(Q with q in [lo, lo + 2 pi / k]). Cutting the
range there is exact, and it keeps every later stage from sweeping the same poses again
(whose images would overlap themselves).
"""

from __future__ import annotations

from dataclasses import replace

import sympy as sp

from swept.model.domain import Domain, Limit
from swept.model.parameter import Parameter
from swept.model.sweep import Sweep
from swept.singular.polyform import PolyForm


def one_period(sweep: Sweep) -> tuple[Sweep, tuple[str, ...]]:
    """``sweep`` with each periodic parameter's range cut to one period, and a note each.

    Periodicity is proved symbolically: in the polynomial form of x (swept.singular.polyform,
    c = cos(k q), s = sin(k q)) the angle theta = k q itself must not appear.
    """
    free = _unconstrained(sweep)
    form = PolyForm.of(list(sweep.point), sweep.symbols)
    polys = [form.to_poly(c) for c in sweep.point]
    appearing = set().union(*(p.free_symbols for p in polys))
    parameters = list(sweep.parameters)
    notes = []
    for angle in form.angles:
        if angle.theta in appearing:
            continue
        if angle.parameter not in free:
            continue
        index = sweep.symbols.index(angle.parameter)
        p = parameters[index]
        period = 2 * sp.pi / abs(angle.factor)
        if float(p.upper - p.lower) < float(period) * (1 + 1e-12):
            continue
        parameters[index] = replace(p, upper=p.lower + period)
        notes.append(
            f"{p.name} spans [{p.lower}, {p.upper}], more than its period {period} "
            f"(x is {period}-periodic in it): [{p.lower}, {parameters[index].upper}] is used"
        )
    if not notes:
        return sweep, ()
    cut = {p.symbol: p for p, old in zip(parameters, sweep.parameters) if p is not old}
    domain = sweep.domain and _cut(sweep.domain, cut)
    return replace(sweep, parameters=tuple(parameters), domain=domain), tuple(notes)


def _unconstrained(sweep: Sweep) -> set[sp.Symbol]:
    """The parameters whose range can be cut: with a domain (constraints, an implicit
    entity) only those in no constraint and no part of its map phi, which are their own
    box parameters."""
    return set(sweep.symbols) - (sweep.domain.tied if sweep.domain else set())


def _cut(domain: Domain, cut: dict[sp.Symbol, Parameter]) -> Domain:
    """The domain with the cut parameters' new bounds (box, originals and upper limits)."""

    def bounded(parameters):
        return tuple(cut.get(p.symbol, p) for p in parameters)

    limits = dict(domain.limits)
    for symbol, p in cut.items():
        if symbol in limits:
            lower, _ = limits[symbol]
            limits[symbol] = (lower, frozenset({Limit(f=symbol, value=p.upper)}))
    return replace(
        domain,
        original=bounded(domain.original),
        parameters=bounded(domain.parameters),
        limits=limits,
    )
