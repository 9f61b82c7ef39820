"""A stratum: one candidate boundary surface of the swept solid (docs/method.md §3)."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Literal

import numpy as np
import sympy as sp

from swept.lambdified import vectorise
from swept.model.sweep import Sweep
from swept.singular.budget import OutOfTime, time_limit

LIMIT_SECONDS = 5.0  # for the one-sided limit where x is undefined on the stratum itself

Kind = Literal["face", "interior", "mixed"]


@dataclass(frozen=True, eq=False)
class Stratum:
    """The image x(fixed, free) of a 2-parameter piece of the box Q.

    ``fixed`` maps parameters to their values on the piece: limits of the box, roots of the
    rank condition, or (for a curved piece) closed-form functions of the free parameters.
    ``face`` lists the free parameters of the face of Q the piece was found on, the
    ones whose Jacobian loses rank there. A stratum that no closed form was found for carries
    its parameter-space triangles in ``samples`` instead (``closed_form`` false).
    ``solved`` are the parameters whose values come from the rank condition (not limits).
    ``also`` lists other values of ``fixed`` that give the same surface (merged duplicates).
    ``equations`` writes a stratum of a constrained sweep as a system in the user's
    parameters (swept.singular.equations).

    Attributes
    ----------
    id : str
        ``S1``, ``S2``, ... in the order :func:`swept.solve` found them.
    kind : {"face", "interior", "mixed"}
        Where it was found: a 2-face of Q (two parameters free, the others at limits),
        inside Q where x_q loses rank, or where it loses rank on a face of Q of three or
        more free parameters.
    fixed : dict of sympy.Symbol to sympy.Expr
        The parameters that are not free, each at its value on the piece.
    free : tuple of sympy.Symbol
        The two parameters the stratum is a surface in.
    domain : tuple of (float, float)
        The range of each free parameter.
    condition : str
        The stratum's equations in words, e.g. ``"s = 0 (limits)"``.
    face : tuple of sympy.Symbol
        The free parameters of the face of Q it was found on.
    sweep : Sweep
        The sweep it belongs to.
    closed_form : bool
        False where no closed form was found (``samples`` holds its triangles then).

    Examples
    --------
    >>> import numpy as np
    >>> import swept
    >>> result = swept.solve(swept.load("torus"), solid=False)
    >>> surface = result.strata[-1]  # r = 1: the torus itself
    >>> print(surface)
    S3 [face] r = 1; free t, v (closed form)
    >>> surface.domain == ((0.0, 2 * np.pi), (0.0, 2 * np.pi))
    True
    >>> points, q, valid = surface.evaluate(np.array([[0.0, 0.0], [np.pi, np.pi / 2]]))
    >>> points.round(12) + 0.0, valid
    (array([[4., 0., 0.],
           [0., 2., 0.]]), array([ True,  True]))
    """

    id: str
    kind: Kind
    fixed: dict[sp.Symbol, sp.Expr]
    free: tuple[sp.Symbol, ...]
    domain: tuple[tuple[float, float], ...]
    condition: str
    face: tuple[sp.Symbol, ...]
    sweep: Sweep = field(repr=False)
    closed_form: bool = True
    solved: tuple[sp.Symbol, ...] = ()
    also: tuple[dict[sp.Symbol, sp.Expr], ...] = ()
    samples: tuple[np.ndarray, np.ndarray] | None = field(default=None, repr=False)
    equations: tuple[str, ...] = ()

    @cached_property
    def point(self) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
        """x on the stratum, in closed form in the free parameters."""
        ends = dict(zip(self.sweep.symbols, zip(self.sweep.lower, self.sweep.upper)))
        return tuple(_restricted(c, self.fixed, ends) for c in self.sweep.point)

    @cached_property
    def _layout(self) -> tuple[list[int], np.ndarray, list[int]]:
        """Where the constant fixed values (as floats) and the free values go in q."""
        symbols = self.sweep.symbols
        constant = {q: float(v) for q, v in self.fixed.items() if not v.free_symbols}
        return (
            [symbols.index(q) for q in constant],
            np.array(list(constant.values())),
            [symbols.index(q) for q in self.free],
        )

    @cached_property
    def _curved(self):
        """Lambdified values of the fixed parameters that depend on the free ones."""
        curved = {q: v for q, v in self.fixed.items() if v.free_symbols}
        if not curved:
            return None
        index = [self.sweep.symbols.index(q) for q in curved]
        return index, vectorise(list(curved.values()), self.free, cse=True)

    def evaluate(self, uv: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Points, full parameters and validity at an (..., 2) array of free values.

        A point is valid where it is finite and every solved parameter is inside its
        bounds (a closed-form root may leave the box over part of the domain).
        """
        uv = np.asarray(uv, dtype=float)
        shape = uv.shape[:-1]
        constant_index, constant_values, free_index = self._layout
        q = np.empty(shape + (len(self.sweep.symbols),))
        q[..., constant_index] = constant_values
        q[..., free_index] = uv
        with np.errstate(all="ignore"):
            if self._curved is not None:
                index, fn = self._curved
                q[..., index] = fn(uv)
            points = self.sweep.evaluate(q)
        lower, upper = self.sweep.lower, self.sweep.upper
        slack = 1e-9 * np.maximum(upper - lower, 1.0)
        valid = np.isfinite(q).all(-1) & np.isfinite(points).all(-1)
        with np.errstate(invalid="ignore"):
            valid &= ((q >= lower - slack) & (q <= upper + slack)).all(-1)
        return points, q, valid

    def grid(self, nu: int, nv: int) -> np.ndarray:
        """An (nu, nv, 2) grid of free values spanning the domain."""
        (u0, u1), (v0, v1) = self.domain
        u, v = np.meshgrid(np.linspace(u0, u1, nu), np.linspace(v0, v1, nv), indexing="ij")
        return np.stack([u, v], -1)

    def describe(self) -> dict:
        """The stratum's entry of report.json (without the mesh-derived fields)."""
        return {
            "id": self.id,
            "kind": self.kind,
            "fixed": {str(k): str(v) for k, v in self.fixed.items()},
            "condition": self.condition,
            "point": [str(c) for c in self.point],
            "free": [str(s) for s in self.free],
            "closed_form": self.closed_form,
            "also": [{str(k): str(v) for k, v in alt.items()} for alt in self.also],
            **({"equations": list(self.equations)} if self.equations else {}),
        }

    def __str__(self) -> str:
        fixed = ", ".join(f"{k} = {v}" for k, v in self.fixed.items()) or "none fixed"
        free = ", ".join(map(str, self.free))
        form = "closed form" if self.closed_form else "numeric"
        return f"{self.id} [{self.kind}] {fixed}; free {free} ({form})"


def _restricted(
    expr: sp.Expr, fixed: dict[sp.Symbol, sp.Expr], ends: dict[sp.Symbol, tuple[float, float]]
) -> sp.Expr:
    """``expr`` with ``fixed`` substituted; its limit where it is undefined there.

    A map such as atan2(u, atan2(u, u)) is defined for u > 0 but not at u = 0, where
    SymPy's atan2(0, 0) is NaN (and atan2(0, NaN) raises); its limit from inside Q is the
    value the stratum's surface takes (from above at the lower end of a parameter's
    range, from below at the upper end). Without a limit in time the substitution is kept
    unevaluated: NumPy evaluates it as its mesh was (atan2(0, 0) = 0).
    """
    try:
        value = expr.xreplace(fixed)
        if not value.has(sp.nan, sp.zoo):
            return sp.expand(value)
    except (TypeError, ValueError):
        pass
    try:
        with time_limit(LIMIT_SECONDS):
            value = expr
            for q, v in fixed.items():
                at = float(v) if v.is_number else None
                side = "+" if at == ends[q][0] else "-" if at == ends[q][1] else "+-"
                value = sp.limit(value, q, v, side)
            if value.is_finite is not False and not value.has(sp.nan, sp.zoo, sp.Limit):
                return sp.expand(value)
    except (OutOfTime, NotImplementedError, TypeError, ValueError):
        pass
    with sp.evaluate(False):
        return expr.xreplace(fixed)
