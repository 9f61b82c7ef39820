"""The sweep: an entity carried by motions, i.e. the map x(q) on the box Q (docs/method.md §1)."""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np
import sympy as sp

from swept.errors import SpecError
from swept.expr import MAX_MAGNITUDE
from swept.lambdified import vectorise
from swept.model.domain import Domain
from swept.model.entity import ImplicitEntity, ParametricEntity
from swept.model.motions import NEGLIGIBLE, Motion, carried
from swept.model.parameter import Parameter


class MapError(SpecError):
    """x(q) is undefined, infinite or too large at the parameters ``q`` (a numeric sample)."""

    def __init__(self, sweep: Sweep, q: np.ndarray, problem: str):
        self.q = np.asarray(q, dtype=float)
        self.problem = problem
        parameters, values = sweep.parameters, self.q
        if sweep.domain is not None:  # the user's parameters, not the box's
            parameters, values = sweep.domain.original, sweep.domain.original_values(self.q)
        self.at = ", ".join(f"{p.name} = {v:.6g}" for p, v in zip(parameters, values))
        super().__init__(f"{sweep.source}: the map x(q) {problem} at {self.at}")


@dataclass(frozen=True)
class Sweep:
    """x(q) = R_m( ... R_1 G(u) + Y_1 ... ) + Y_m on the parameter box Q.

    With a ``domain`` (constraints, an implicit entity) the user's parameters range over a
    set that is not a box; then ``parameters`` is the box of
    :func:`swept.model.cylindrical.decompose` and x is composed with its map phi, so every
    stage downstream sees a map on a box. Immutable; the symbolic map and its lambdified
    forms are computed once, on demand.

    Attributes
    ----------
    name : str
        The spec's name (the output folder's).
    parameters : tuple of Parameter
        The box Q: each parameter's name and exact bounds.
    entity : ParametricEntity or ImplicitEntity
        The moving object G(u).
    motions : tuple of Motion
        Applied in order, motion 1 first.
    description : str
        The spec's description.
    domain : Domain or None
        The constraints and their map phi onto a box, if any.
    point : sympy.Matrix
        x(q), 3 x 1 (see the property).
    evaluate : callable
        Vectorised x: an (..., N) float array of parameters to (..., 3) points.
    evaluate_jacobian : callable
        Vectorised x_q: an (..., N) float array to (..., 3, N) Jacobians.
    bounds : (2, 3) float array
        Lower and upper corners of the bounding box of x(Q).

    Examples
    --------
    >>> import numpy as np
    >>> import swept
    >>> torus = swept.load("torus")
    >>> torus.symbols, torus.point[2]
    ((r, t, v), r*sin(t))
    >>> torus.evaluate(np.array([[1.0, 0.0, np.pi / 2], [0.0, 0.0, 0.0]])).round(12) + 0.0
    array([[0., 4., 0.],
           [3., 0., 0.]])
    >>> torus.bounds.round(6) + 0.0
    array([[-4., -4., -1.],
           [ 4.,  4.,  1.]])
    """

    name: str
    parameters: tuple[Parameter, ...]
    entity: ParametricEntity | ImplicitEntity
    motions: tuple[Motion, ...] = ()
    description: str = ""
    constants: dict[str, sp.Expr] = field(default_factory=dict, compare=False)
    source: str = field(default="<python>", compare=False)
    domain: Domain | None = None

    @property
    def symbols(self) -> tuple[sp.Symbol, ...]:
        return tuple(p.symbol for p in self.parameters)

    @cached_property
    def lower(self) -> np.ndarray:
        lower = np.array([p.bounds[0] for p in self.parameters])
        lower.flags.writeable = False
        return lower

    @cached_property
    def upper(self) -> np.ndarray:
        upper = np.array([p.bounds[1] for p in self.parameters])
        upper.flags.writeable = False
        return upper

    @cached_property
    def unconstrained(self) -> Sweep:
        """The same entity and motions over the box of the user's own parameters (no phi)."""
        if self.domain is None:
            return self
        return replace(self, parameters=self.domain.original, domain=None)

    @cached_property
    def entity_point(self) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
        """The entity's point in the box parameters (phi applied): what the motions carry."""
        x = self.entity.position
        if self.domain is not None:
            x = x.xreplace(self.domain.substitution)
        return tuple(sp.expand(c) for c in x)

    @cached_property
    def entity_parameters(self) -> frozenset[sp.Symbol]:
        """The parameters the entity's point depends on."""
        return frozenset().union(*(c.free_symbols for c in self.entity_point)) & set(self.symbols)

    @cached_property
    def motion_parameters(self) -> tuple[frozenset[sp.Symbol], ...]:
        """The parameters each motion's rigid map depends on, motion 1 first."""
        owned = []
        for motion in self.motions:
            rotation, translation = motion.rigid()
            owned.append(
                frozenset(rotation.free_symbols | translation.free_symbols) & set(self.symbols)
            )
        return tuple(owned)

    @cached_property
    def point(self) -> sp.Matrix:
        """x(q) as a 3x1 SymPy matrix, motions composed in order (then phi, if any),
        expanded (:func:`~swept.model.motions.carried`)."""
        x = carried(self.entity.position, self.motions)
        if self.domain is not None:
            x = x.xreplace(self.domain.substitution).applyfunc(sp.expand)
        ranges = {p.symbol: float(max(abs(p.lower), abs(p.upper))) for p in self.parameters}
        return x.applyfunc(lambda c: _without_negligible_terms(c, ranges))

    @cached_property
    def jacobian(self) -> sp.Matrix:
        """x_q, the 3 x N sweep Jacobian."""
        return self.point.jacobian(self.symbols)

    @cached_property
    def evaluate(self):
        """Vectorised x(q): an (..., N) array of parameters to (..., 3) points. Common
        subexpressions are taken once (the products of a chain's cosines and sines): 2 to
        5 times faster on arms, for what every mesh and check evaluates most."""
        return vectorise(list(self.point), self.symbols, cse=True)

    @cached_property
    def evaluate_jacobian(self):
        """Vectorised x_q: an (..., N) array to (..., 3, N) Jacobians."""
        flat = vectorise(list(self.jacobian), self.symbols, cse=True)
        n = len(self.symbols)
        return lambda q: flat(q).reshape(*np.shape(q)[:-1], 3, n)

    @cached_property
    def bounds(self) -> np.ndarray:
        """(2, 3) lower and upper corners of the bounding box of x(Q): the best of random
        and corner samples of Q along each axis, polished by bounded L-BFGS-B (a ball's
        pole is where no random sample lands)."""
        from scipy.optimize import minimize

        corners = np.array(np.meshgrid(*[p.bounds for p in self.parameters]))
        q = np.concatenate([self.sample(20_000), corners.reshape(len(self.parameters), -1).T])
        with np.errstate(all="ignore"):
            points = self.evaluate(q)
        finite = np.isfinite(points).all(1)
        if not finite.any():
            raise SpecError(f"{self.source}: x(Q) has no finite point")
        q, points = q[finite], points[finite]
        if not np.isfinite(np.linalg.norm(points.max(0) - points.min(0))):
            raise SpecError(f"{self.source}: x(Q) reaches beyond the floating-point range")
        bounds = np.empty((2, 3))
        for k, side in itertools.product(range(3), (0, 1)):
            w = np.eye(3)[k] * (1.0 if side else -1.0)
            best = int(np.argmax(points @ w))
            with np.errstate(all="ignore"):
                polished = minimize(
                    lambda p, w=w: -float(self.evaluate(p) @ w),
                    q[best],
                    jac=lambda p, w=w: -w @ self.evaluate_jacobian(p),
                    bounds=list(zip(self.lower, self.upper)),
                    method="L-BFGS-B",
                )
            value = float(np.fmax(points[best] @ w, -polished.fun))  # nan never wins
            bounds[side, k] = value if side else -value
        bounds.flags.writeable = False
        return bounds

    @cached_property
    def diagonal(self) -> float:
        """Diagonal of the bounding box of x(Q): the length tolerances are relative to."""
        return float(np.linalg.norm(self.bounds[1] - self.bounds[0])) or 1.0

    def sample(self, count: int, seed: int = 0) -> np.ndarray:
        """``count`` uniform random parameter vectors in Q."""
        rng = np.random.default_rng(seed)
        return rng.uniform(self.lower, self.upper, size=(count, len(self.parameters)))

    def check(self, count: int = 20_000) -> None:
        """Raise :class:`MapError` unless x is real and finite at ``count`` random points of
        Q, finite (or only undefined, as a limit 0 * log 0 can be) at its corners, and within
        :data:`~swept.expr.MAX_MAGNITUDE` wherever sampled."""
        corners = np.array(np.meshgrid(*[p.bounds for p in self.parameters]))
        corners = corners.reshape(len(self.parameters), -1).T
        q = np.concatenate([self.sample(count), corners])
        with np.errstate(all="ignore"):
            points = self.evaluate(q)
        interior = np.arange(len(q)) < count
        bad = np.isinf(points).any(1) | (interior & np.isnan(points).any(1))
        huge = np.nan_to_num(np.abs(points), posinf=0.0).max(1) > MAX_MAGNITUDE
        for rows, problem in (
            (bad & np.isnan(points).any(1), "is not a real number"),
            (bad, "is infinite"),
            (huge, f"is beyond {MAX_MAGNITUDE:g} in magnitude"),
        ):
            if rows.any():
                raise MapError(self, q[int(np.argmax(rows))], problem)
        if not np.isfinite(points).all(1).any():
            raise MapError(self, q[-1], "is undefined at every corner")

    def __str__(self) -> str:
        params = ", ".join(str(p) for p in self.parameters)
        text = f"Sweep {self.name!r}: x({', '.join(p.name for p in self.parameters)}), {params}"
        if self.domain is not None:
            phi = ", ".join(f"{k} = {v}" for k, v in self.domain.substitution.items())
            constraints = ", ".join(str(c) for c in self.domain.constraints)
            text += f"; domain {constraints}" + (f" as {phi}" if phi else "")
        return text

    def _repr_html_(self) -> str:
        rows = "".join(
            f"<tr><td>{p.name}</td><td>{p.lower}</td><td>{p.upper}</td></tr>"
            for p in self.parameters
        )
        point = "<br>".join(f"x{i + 1} = {c}" for i, c in enumerate(self.point))
        if self.domain is not None:
            point += "<br>" + "<br>".join(f"{c}" for c in self.domain.constraints)
        return (
            f"<b>Sweep {self.name}</b> <i>{self.description}</i><br>{point}"
            f"<table><tr><th>parameter</th><th>lower</th><th>upper</th></tr>{rows}</table>"
        )


def _without_negligible_terms(expr: sp.Expr, ranges: dict[sp.Symbol, float]) -> sp.Expr:
    """``expr`` less the terms of its sum whose size on Q is below ``NEGLIGIBLE`` of the
    whole's bound: no float evaluation of x can see them, and their exact coefficients
    (1e-300 as a rational of 300 digits) made SymPy's factoring of the minors run for
    minutes past every time limit (a single big-integer power does not return to Python).

    A term's bound is |coefficient| times max |q| ** k over Q for each parameter power,
    1 for sin and cos; a term with any other factor is always kept.
    """
    terms = sp.Add.make_args(expr)
    if len(terms) < 2:
        return expr
    sizes = [_term_bound(t, ranges) for t in terms]
    total = sum(sizes)
    if not np.isfinite(total) or total == 0:
        return expr
    kept = [t for t, size in zip(terms, sizes) if size >= NEGLIGIBLE * total]
    return expr if len(kept) == len(terms) else sp.Add(*kept)


def _term_bound(term: sp.Expr, ranges: dict[sp.Symbol, float]) -> float:
    """An upper bound of |term| over Q (inf where a factor is not bounded here)."""
    coefficient, rest = term.as_coeff_Mul()
    bound = abs(float(coefficient))
    for factor in sp.Mul.make_args(rest):
        base, exponent = factor.as_base_exp()
        if isinstance(base, (sp.sin, sp.cos)) and exponent.is_positive:
            continue
        if base in ranges and exponent.is_Integer and exponent > 0:
            bound *= ranges[base] ** int(exponent)
        elif base.is_number and base.is_real and exponent.is_number:
            bound *= abs(complex(factor))  # (-1) ** (1/2) is a number, not a real one
        else:
            return float("inf")
    return bound
