"""A serial sweep as stages: a three-parameter solid, then one parameter at a time.

x(q) = M_m(v_m)( ... M_1(v_1) G(u) ) where every motion has its own parameters. Once the
entity and the first motions carry three parameters, the set they sweep is a solid S_0,
and each further motion of one parameter v in [lo, hi] sweeps the previous solid:
S_k = M(lo) S_{k-1} u M(hi) S_{k-1} u M([lo, hi]) dS_{k-1} (every point of the sweep not
in M(lo) S_{k-1} entered it through its boundary; Weld and Leu, MATH.md B.4), a problem
of three parameters on each piece of the boundary, so the cost grows with the number of
motions, not with the 2^N faces of Q.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import sympy as sp

from swept.model.motions import Motion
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
    """The stages of ``sweep``, or None where it is not serial that way: a constrained
    domain, motions sharing a parameter, or a motion of several parameters after the
    first three."""
    if sweep.domain is not None:
        return None
    owned = [_parameters(sweep, m.rigid()) for m in sweep.motions]
    entity = sweep.entity.position.free_symbols & set(sweep.symbols)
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


def _parameters(sweep: Sweep, rigid: tuple[sp.Matrix, sp.Matrix]) -> set[sp.Symbol]:
    rotation, translation = rigid
    return (rotation.free_symbols | translation.free_symbols) & set(sweep.symbols)
