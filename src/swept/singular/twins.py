"""Strata that are one surface with a free angle shifted: the flip of a spherical wrist.

A wrist puts the tool at the same point for (q4, q5) and (q4 + pi, -q5), so its strata at
q5 = -pi/2 and q5 = pi/2 are one cylinder, parametrized with q4 shifted by pi. Swept by the
next joint, the two are meshed with different triangles on the same surface, and the union
of two tessellations of one surface is a mesh of slivers: two such pieces of the paper's
RRPRR arm, 6.6 k triangles each, united in 80 s into 5.4 M triangles.

Where a stratum's point at free value b equals an earlier stratum's at s b + c (s = +-1,
c a multiple of pi, the other free parameter the same), the part of its domain the earlier
one already sweeps is covered: its sweep lies in the earlier one's, and leaving it out
changes no union. The identity is tested at random points to 1e-9 of the extent (both
points are analytic in b, so an identity that holds at 16 random points holds everywhere).
"""

from __future__ import annotations

import numpy as np
import sympy as sp

from swept.singular.stratum import Stratum

Box = tuple[tuple[sp.Expr, sp.Expr], tuple[sp.Expr, sp.Expr]]  # exact free-value ranges
SHIFTS = tuple(k * sp.pi for k in (0, 1, -1, 2, -2))
SAMPLES = 16


def covered(
    stratum: Stratum, box: Box, earlier: list[tuple[Stratum, list[Box]]]
) -> list[tuple[int, sp.Expr, sp.Expr]]:
    """The parts of ``box`` (of ``stratum``'s free values) that an ``earlier`` stratum's
    boxes already cover with a free angle shifted, as (axis, lo, hi) exact intervals of
    that axis (each spanning the other axis's whole range).

    Examples
    --------
    The torus covers itself, and so do its copies a period of t either side:

    >>> import sympy as sp
    >>> import swept
    >>> torus = swept.solve(swept.load("torus"), solid=False).strata[-1]
    >>> box = ((0, 2 * sp.pi), (0, 2 * sp.pi))
    >>> [c for c in covered(torus, box, [(torus, [box])]) if c[0] == 0]
    [(0, 0, 2*pi), (0, -2*pi, 0), (0, 2*pi, 4*pi)]
    """
    if not _constant(stratum):
        return []
    rng = np.random.default_rng(0)
    lo = np.array([float(a) for a, _ in box])
    hi = np.array([float(b) for _, b in box])
    uv = lo + (hi - lo) * rng.random((SAMPLES, 2))
    here = stratum.evaluate(uv)[0]  # constant fixed values: x anywhere, in the box or not
    if not np.isfinite(here).all():
        return []
    scale = max(float(np.abs(here).max()), 1.0)
    out = []
    for other, boxes in earlier:
        if other.free != stratum.free or not _constant(other):
            continue
        for axis in (0, 1):
            for sign, shift in _maps(stratum, other, uv, here, axis, scale):
                for other_box in boxes:
                    keep = 1 - axis
                    if not _inside(box[keep], other_box[keep]):
                        continue
                    a, b = ((end - shift) * sign for end in other_box[axis])
                    out.append((axis, *sorted((a, b), key=float)))
    return out


def _maps(
    stratum: Stratum, other: Stratum, uv: np.ndarray, here: np.ndarray, axis: int, scale: float
) -> list[tuple[int, sp.Expr]]:
    """The (sign, shift) with ``stratum``'s point at b equal to ``other``'s at sign b +
    shift on the free ``axis``."""
    found = []
    for sign in (1, -1):
        for shift in SHIFTS:
            moved = uv.copy()
            moved[:, axis] = sign * uv[:, axis] + float(shift)
            there = other.evaluate(moved)[0]
            if np.isfinite(there).all() and np.abs(there - here).max() <= 1e-9 * scale:
                found.append((sign, shift))
    return found


def _inside(inner: tuple[sp.Expr, sp.Expr], outer: tuple[sp.Expr, sp.Expr]) -> bool:
    slack = 1e-12 * max(abs(float(outer[1] - outer[0])), 1.0)
    return float(outer[0]) <= float(inner[0]) + slack and float(inner[1]) <= float(outer[1]) + slack


def _constant(stratum: Stratum) -> bool:
    return stratum.closed_form and not any(v.free_symbols for v in stratum.fixed.values())
