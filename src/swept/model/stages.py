"""A serial sweep as stages: a three-parameter solid, then one parameter at a time.

x(q) = M_m(v_m)( ... M_1(v_1) G(u) ) where every motion has its own parameters. Once the
entity and the first motions carry three parameters, the set they sweep is a solid S_0,
and each further motion of one parameter v in [lo, hi] sweeps the previous solid:
S_k = M(lo) S_{k-1} u M(hi) S_{k-1} u M([lo, hi]) dS_{k-1} (every point of the sweep not
in M(lo) S_{k-1} entered it through its boundary; Weld and Leu; docs/method.md §5), a problem
of three parameters on each piece of the boundary, so the cost grows with the number of
motions, not with the 2^N faces of Q.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import sympy as sp

from swept.model.domain import Domain
from swept.model.motions import Motion, Translation
from swept.model.parameter import Parameter
from swept.model.sweep import Sweep


@dataclass(frozen=True)
class Stage:
    """Motions applied together (fixed ones and the one with ``parameter``)."""

    motions: tuple[Motion, ...]
    parameter: Parameter


@dataclass(frozen=True)
class Stages:
    """The three-parameter sweep of the first motions, and the one-parameter stages after."""

    inner: Sweep
    outer: tuple[Stage, ...]

    def sweep_after(self, count: int) -> Sweep:
        """The sweep of the inner solid and the first ``count`` outer stages."""
        motions = self.inner.motions + tuple(m for s in self.outer[:count] for m in s.motions)
        parameters = self.inner.parameters + tuple(s.parameter for s in self.outer[:count])
        return replace(self.inner, motions=motions, parameters=parameters)


def serial_stages(sweep: Sweep) -> Stages | None:
    """The stages of ``sweep``, or None where it is not serial that way: a domain that
    constrains motion parameters, motions sharing a parameter, or a motion of several
    parameters after the first three (a translation by a sum of one-parameter terms is
    the translations by each in turn: they commute)."""
    entity = set(sweep.entity_parameters)
    if sweep.domain is not None and not _of_entity(sweep.domain, entity):
        return None
    motions = tuple(m for motion in sweep.motions for m in _split(motion, sweep.symbols))
    sweep = replace(sweep, motions=motions)
    owned = [set(symbols) for symbols in sweep.motion_parameters]
    if sum(len(s) for s in owned) + len(entity) != len(sweep.symbols) or any(
        a & b for i, a in enumerate([entity, *owned]) for b in [entity, *owned][i + 1 :]
    ):
        return None
    count, split = len(entity), 0
    while count < 3 and split < len(sweep.motions):
        count += len(owned[split])
        split += 1
    if count != 3:
        return None
    by_symbol = {p.symbol: p for p in sweep.parameters}
    inner_symbols = entity.union(*owned[:split])
    inner = replace(
        sweep,
        motions=sweep.motions[:split],
        parameters=tuple(p for p in sweep.parameters if p.symbol in inner_symbols),
        domain=None if sweep.domain is None else _restricted(sweep.domain, inner_symbols),
    )
    outer, pending = [], []
    for motion, symbols in zip(sweep.motions[split:], owned[split:]):
        pending.append(motion)
        if len(symbols) > 1:
            return None
        if symbols:
            (symbol,) = symbols
            outer.append(Stage(tuple(pending), by_symbol[symbol]))
            pending = []
    if pending:  # fixed motions after the last parameter ride with it
        if not outer:
            return None
        outer[-1] = replace(outer[-1], motions=outer[-1].motions + tuple(pending))
    return Stages(inner, tuple(outer))


def _split(motion: Motion, symbols: tuple[sp.Symbol, ...]) -> tuple[Motion, ...]:
    """A translation by a sum of terms of one parameter each as one translation per
    parameter (the constant part with the first); any other motion as it is."""
    if not isinstance(motion, Translation):
        return (motion,)
    parts: dict[sp.Symbol | None, list[sp.Expr]] = {}
    for axis, component in enumerate(motion.offset):
        for term in sp.Add.make_args(sp.expand(component)):
            used = term.free_symbols & set(symbols)
            if len(used) > 1:
                return (motion,)
            key = next(iter(used), None)
            parts.setdefault(key, [sp.Integer(0)] * 3)[axis] += term
    moving = [k for k in symbols if k in parts]
    if len(moving) < 2:
        return (motion,)
    constant = parts.get(None, [sp.Integer(0)] * 3)
    first = [a + b for a, b in zip(parts[moving[0]], constant)]
    return tuple(Translation(tuple(first if k == moving[0] else parts[k])) for k in moving)


def _of_entity(domain: Domain, entity: set[sp.Symbol]) -> bool:
    """Whether the domain constrains and reparametrises the entity's parameters alone
    (the originals phi replaces are the entity's; what they become must be too)."""
    return not (domain.tied - set(domain.substitution) - entity)


def _restricted(domain: Domain, symbols: set[sp.Symbol]) -> Domain:
    """The domain over the entity's parameters only (the inner stage's)."""
    keep = set(domain.substitution) | symbols
    return replace(
        domain,
        original=tuple(p for p in domain.original if p.symbol in keep),
        parameters=tuple(p for p in domain.parameters if p.symbol in symbols),
        limits={k: v for k, v in domain.limits.items() if k in symbols},
    )
