"""Whether the box of an implicit entity's variables cuts its set K.

K is the set the constraints describe. Where K is closed off on one side by the constraints
(a ball), the box was meant to enclose it, and a bound that cuts it changes the solid with
no word in the spec: a point of that box face where every inequality holds strictly has
points of K just beyond it, and the constraints fail further out. Where the constraints
leave K open on that side (a cylinder along z, a cone's nappe), the bound is what closes it
and nothing is reported.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from swept.lambdified import vectorise
from swept.model.domain import Constraint
from swept.model.parameter import Parameter

SAMPLES = 61  # per side of each face grid
FAR = (1.0, 10.0, 1e3, 1e6)  # distances beyond a face, in box widths, where K should end


def clipping_bounds(
    variables: Sequence[Parameter], constraints: Sequence[Constraint]
) -> list[tuple[Parameter, str]]:
    """(variable, "lower" | "upper") for each box face that cuts K where the constraints
    close it (see the module).

    Only K's own constraints count (those in the variables alone); with an equation among
    them K has no interior and nothing is reported.
    """
    symbols = tuple(p.symbol for p in variables)
    own = [c for c in constraints if c.f.free_symbols <= set(symbols)]
    if not own or any(c.is_equation for c in own):
        return []
    values = vectorise([c.f for c in own], symbols)

    def inside(points: np.ndarray) -> np.ndarray:
        """Where every inequality holds strictly (relative margin 1e-9)."""
        with np.errstate(all="ignore"):
            f = values(points)
        margin = 1e-9 * (1 + np.abs(f))
        ok = np.ones(len(points), dtype=bool)
        for k, c in enumerate(own):
            if c.lower is not None:
                ok &= f[:, k] - float(c.lower) > margin[:, k]
            if c.upper is not None:
                ok &= float(c.upper) - f[:, k] > margin[:, k]
        return ok

    lower = np.array([p.bounds[0] for p in variables])
    upper = np.array([p.bounds[1] for p in variables])
    width = float(np.max(upper - lower)) or 1.0
    axes = [np.linspace(lo, hi, SAMPLES) for lo, hi in zip(lower, upper)]
    found = []
    for i, variable in enumerate(variables):
        others = [j for j in range(len(variables)) if j != i]
        grid = np.meshgrid(*(axes[j] for j in others), indexing="ij")
        for side, bound, outward in (("lower", lower[i], -1.0), ("upper", upper[i], 1.0)):
            face = np.empty((grid[0].size, len(variables)))
            face[:, i] = bound
            for j, axis in zip(others, grid):
                face[:, j] = axis.ravel()
            face = face[inside(face)]
            if not len(face):
                continue
            beyond = np.concatenate([face] * len(FAR))
            beyond[:, i] += outward * width * np.repeat(FAR, len(face))
            if not inside(beyond).all():
                found.append((variable, side))
    return found
