"""The bounds that the constraints put on the variable w being eliminated, and the tightest
of them over the domain (decided on its samples)."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import sympy as sp

from swept.errors import DomainError
from swept.model.cylindrical.quadratic import vertex
from swept.model.cylindrical.sampling import TOLERANCE, magnitude, values
from swept.model.cylindrical.state import Half, State
from swept.model.domain import Sources


@dataclass(frozen=True)
class Bound:
    """A bound on the variable being eliminated, and the quadric it is a root of (if any):
    ``quadric`` tells the two roots m -+ h of one constraint apart from other bounds."""

    value: sp.Expr
    sources: Sources
    key: str
    quadric: int | None = None
    radicand: sp.Expr | None = None
    centre: sp.Expr | None = None
    box: bool = False


def union(bounds: list[Bound]) -> Sources:
    """The equations that hold at any of ``bounds``."""
    return frozenset().union(*(b.sources for b in bounds))


def bounds(
    state: State, w: sp.Symbol, points: np.ndarray
) -> tuple[list[Bound], list[Bound], list[Half]]:
    """Lower and upper bounds on w from each constraint on it; the other constraints."""
    lower: list[Bound] = []
    upper: list[Bound] = []
    rest: list[Half] = []
    for index, half in enumerate(state.halves):
        if w not in half.g.free_symbols:
            rest.append(half)
            continue
        poly = sp.Poly(half.g, w)
        if poly.degree() == 1:
            a, b = poly.all_coeffs()
            sign = np.sign(values(state, [a], points)[0])
            if not (np.all(sign > 0) or np.all(sign < 0)):
                raise DomainError(half.key, f"the coefficient {a} of {w} changes sign")
            bound = Bound(sp.expand(-b / a), half.sources, half.key, box=half.box)
            (lower if sign[0] > 0 else upper).append(bound)
            continue
        a = poly.all_coeffs()[0]
        m, radicand = vertex(*poly.all_coeffs())
        h = sp.sqrt(radicand)
        if float(a) > 0:  # w outside (m - h, m + h): one side of it, or refused
            lower_side = side(state, half, w, m, radicand, points)
            bound = Bound(sp.expand(m + h if lower_side else m - h), half.sources, half.key)
            (lower if lower_side else upper).append(replace(bound, radicand=radicand))
            continue
        for found, value in ((lower, m - h), (upper, m + h)):
            found.append(Bound(sp.expand(value), half.sources, half.key, index, radicand, m))
    return lower, upper, rest


def side(
    state: State, half: Half, w: sp.Symbol, m: sp.Expr, radicand: sp.Expr, points: np.ndarray
) -> bool:
    """Whether D keeps w above the hole (m - h, m + h) of ``half`` (else below it): a
    cone x^2 + y^2 <= z^2 with z >= 0 is z >= sqrt(x^2 + y^2). A hole D reaches on both
    sides, or one that closes (h^2 < 0: no hole there), is refused."""
    w_values = points[:, state.remaining.index(w)]
    m_values, r_values = values(state, [m, radicand], points)
    small = TOLERANCE * magnitude(np.concatenate([w_values, m_values]))
    if np.all(r_values >= -TOLERANCE * magnitude(r_values)):
        if np.all(w_values >= m_values - small):
            return True
        if np.all(w_values <= m_values + small):
            return False
    raise DomainError(
        half.key,
        f"it keeps {w} outside an interval (a hole) that the domain reaches on both sides "
        "or that closes inside it; write such a solid as a parametric entity",
    )


def dominant(
    state: State, w: sp.Symbol, found: list[Bound], points: np.ndarray, side: str
) -> list[Bound]:
    """The bounds that are the tightest at every point of D (equal ones together)."""
    at = values(state, [b.value for b in found], points)
    at = np.nan_to_num(at, nan=np.inf if side == "lower" else -np.inf)
    sign = 1 if side == "lower" else -1
    scale = TOLERANCE * magnitude(at)
    with np.errstate(invalid="ignore"):
        gaps = np.nan_to_num(sign * (at[:, None] - at[None]), nan=0.0)
    tight = [i for i in range(len(found)) if np.all(gaps[i] >= -1e3 * scale)]
    if not tight:
        best = np.argmax(sign * at, axis=0)
        winners = [found[i] for i in sorted(set(best.tolist()))]
        constraint = next((b for b in winners if not b.box), winners[0])
        box = next((b for b in winners if b.box), None)
        if box is not None:
            raise DomainError(
                constraint.key,
                f"the {side} bound it puts on {w} crosses {box.key} inside the domain: "
                f"widen {box.key} to contain the solid, or split the domain into pieces",
            )
        keys = " and ".join(sorted({b.key for b in winners}))
        raise DomainError(
            constraint.key,
            f"the {side} bounds that {keys} put on {w} cross inside the domain; "
            "split it into pieces where one bound holds",
        )
    # a quadric's own pair first (the sine form), then constants
    tight.sort(key=lambda i: (found[i].quadric is None, bool(found[i].value.free_symbols)))
    return [found[i] for i in tight]
