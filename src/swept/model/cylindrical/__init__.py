"""Cylindrical decomposition: a constrained domain written as the image of a box.

D = {q in a box : l_i <= f_i(q) <= h_i} (MATH.md A.1) is taken one variable at a time. Each
constraint on the variable w must be linear in w, or quadratic with a constant leading
coefficient (w between two roots, or on the one side of a hole the domain keeps); over the
rest of D the largest lower and the smallest upper bound are chosen (checked on samples),
and w becomes, preferring the first form over all variables,

    w = m + h sin(phi_w),  phi_w in [-pi/2, pi/2]   the bounds the roots m -+ h of one quadric
    w in [lo, hi]                                    constant bounds (a tightened box)
    w = lo + (hi - lo) t_w,  t_w in [0, 1]           otherwise (lo, hi functions of the rest)

with ``lo <= hi`` (or h^2 >= 0) passed on as a constraint on the rest. The sine keeps nested
square roots polynomial: 1 - sin^2 = cos^2, so a ball becomes (r sin a, r cos a sin b,
r cos a cos b sin c), a trigonometric polynomial the (c_i, s_i) algebra of swept.singular
takes as it is; a root vanishing at a bound of p takes p = lo + tau^2. An equation f = v
removes its variable (w = a root; the branch inside the bounds). A positive definite
quadric with a hole, lo <= f <= hi and no other constraint on its variables (a hollow
ball, a pipe), takes a radius and angles instead. Where the bounds cross in every order,
an oblique linear constraint is made a variable of its own by a shear (a ball cut by
x + y + z <= c). Redundancy, dominance and sign conditions are decided on random points of
D (relative to each constraint's size), and phi(box) is checked to lie in D before use.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import scipy.optimize
import sympy as sp

from swept.errors import DomainError
from swept.lambdified import vectorise
from swept.model.domain import Constraint, Domain, Limit, Sources, outside
from swept.model.parameter import Parameter

SAMPLES = 20_000
TOLERANCE = 1e-9


@dataclass(frozen=True)
class _Half:
    """g >= 0; ``sources`` hold where g = 0; ``box`` marks a parameter's own bound."""

    g: sp.Expr
    sources: Sources
    key: str
    box: bool = False


@dataclass(frozen=True)
class _Bound:
    """A bound on the variable being eliminated, and the quadric it is a root of (if any)."""

    value: sp.Expr
    sources: Sources
    key: str
    quadric: int | None = None
    radicand: sp.Expr | None = None
    centre: sp.Expr | None = None
    box: bool = False


_FORMS = ("sine", "box", "linear")


@dataclass(frozen=True)
class _Plan:
    """One way to eliminate ``variable`` (see :meth:`_Decomposer.plan`)."""

    variable: sp.Symbol
    form: str
    ends: tuple[sp.Expr, sp.Expr]
    data: tuple
    gaps: list[_Half]
    limits: tuple[Sources, Sources]
    rest: list[_Half]


def decompose(
    parameters: tuple[Parameter, ...],
    constraints: tuple[Constraint, ...],
    implicit: bool = False,
    keys: dict[str, str] | None = None,
) -> Domain:
    """The box and the map phi with phi(box) = {q in the box of ``parameters`` : constraints}.

    Raises :class:`DomainError` (naming the constraint) where D is empty, has no interior,
    or a constraint cannot be solved for any of its variables. ``keys`` names the spec key
    of each parameter's bounds (default ``parameters.<name>``), for those messages.
    """
    keys = keys or {}
    try:
        return _Decomposer(parameters, constraints, keys).run(implicit)
    except DomainError as failure:
        for plane in constraints:
            frame = _frame(plane, parameters)
            if frame is not None:
                try:
                    return _rotated(parameters, constraints, implicit, keys, *frame)
                except DomainError:
                    continue
        raise failure


def _frame(plane: Constraint, parameters: tuple[Parameter, ...]):
    """A shear of the variables of an oblique linear constraint a . u: v = S u with v_k = a . u
    (k its last variable), the others kept. The plane then bounds v_k alone (a ball cut by
    x + y + z <= c becomes a sheared ball cut by v_z <= c), quadrics stay quadrics with
    constant leading coefficients, and S is rational (no radicals in the algebra)."""
    symbols = [p.symbol for p in parameters]
    variables = [s for s in symbols if s in plane.f.free_symbols]
    if plane.is_equation or len(variables) < 2 or not plane.f.is_polynomial(*variables):
        return None
    if sp.Poly(plane.f, *variables).total_degree() != 1:
        return None
    normal = [sp.diff(plane.f, v) for v in variables]
    if any(a.free_symbols for a in normal):
        return None
    shear = sp.eye(len(variables))
    shear[len(variables) - 1, :] = sp.Matrix([normal])
    return variables, shear


def _rotated(parameters, constraints, implicit, keys, variables, shear) -> Domain:
    """Decompose in sheared variables v = S u (their box: the sheared box's bounding box;
    the old box becomes constraints), then write phi and the limits back in u."""
    names = {p.name for p in parameters}
    turned = [sp.Symbol(_fresh(f"{v}_", names), real=True) for v in variables]
    u_of_v = dict(zip(variables, shear.inv() * sp.Matrix(turned)))
    v_of_u = dict(zip(turned, shear * sp.Matrix(variables)))
    by_symbol = {p.symbol: p for p in parameters}
    box = []
    for i, v in enumerate(turned):
        ends = [
            (shear[i, j] * by_symbol[u].lower, shear[i, j] * by_symbol[u].upper)
            for j, u in enumerate(variables)
        ]
        low = sum(min(e, key=float) for e in ends)
        high = sum(max(e, key=float) for e in ends)
        box.append(Parameter(str(v), low, high))
    new_parameters = []
    for p in parameters:
        if p.symbol in variables:
            new_parameters.append(box[variables.index(p.symbol)])
        else:
            new_parameters.append(p)
    moved = tuple(replace(c, f=sp.expand(c.f.xreplace(u_of_v))) for c in constraints) + tuple(
        Constraint(
            sp.expand(u_of_v[u]),
            by_symbol[u].lower,
            by_symbol[u].upper,
            keys.get(str(u), f"parameters.{u}"),
        )
        for u in variables
    )
    inner = _Decomposer(tuple(new_parameters), moved, keys).run(implicit)
    substitution = {}
    for p in parameters:
        value = u_of_v.get(p.symbol, inner.substitution.get(p.symbol))
        if value is not None:
            substitution[p.symbol] = sp.expand(value.xreplace(inner.substitution))
    limits = {
        s: tuple(
            frozenset(Limit(sp.expand(b.f.xreplace(v_of_u)), b.value) for b in side)
            for side in sides
        )
        for s, sides in inner.limits.items()
    }
    notes = _unused(tuple(_normalised(c) for c in constraints), limits)
    return Domain(parameters, constraints, inner.parameters, substitution, limits, notes, implicit)


def _unused(constraints: tuple[Constraint, ...], limits) -> tuple[str, ...]:
    """Notes for the inequalities no limit of the box holds on (redundant or touching)."""
    used = {(sp.expand(b.f), b.value) for sides in limits.values() for side in sides for b in side}
    return tuple(
        f"{c.key}: {c} never bounds the domain (redundant, or touching it only at isolated points)"
        for c in constraints
        if not c.is_equation and not {(sp.expand(c.f), c.lower), (sp.expand(c.f), c.upper)} & used
    )


def _normalised(c: Constraint) -> Constraint:
    """|g| <= h as -h <= g <= h, and sqrt(P) in [lo, hi] (lo, hi >= 0) as P in [lo^2, hi^2]
    (P >= 0 where no lower limit is given): the same set, in the polynomial form the
    elimination solves."""
    f, lower, upper = c.f, c.lower, c.upper
    if isinstance(f, sp.Abs) and upper is not None and (lower is None or float(lower) <= 0):
        return replace(c, f=f.args[0], lower=-upper, upper=upper)
    nonnegative = all(v is None or float(v) >= 0 for v in (lower, upper))
    if f.is_Pow and f.exp == sp.Rational(1, 2) and nonnegative:
        return replace(
            c,
            f=f.base,
            lower=lower**2 if lower is not None else sp.Integer(0),
            upper=upper**2 if upper is not None else None,
        )
    return c


class _Decomposer:
    def __init__(
        self,
        parameters: tuple[Parameter, ...],
        constraints: tuple[Constraint, ...],
        keys: dict[str, str],
    ):
        self.parameters = parameters
        for c in constraints:
            if c.lower is not None and c.upper is not None and float(c.lower) > float(c.upper):
                raise DomainError(c.key, f"lower limit {c.lower} is above upper limit {c.upper}")
        self.constraints = constraints = tuple(_normalised(c) for c in constraints)
        self.numeric = {p.symbol: p.bounds for p in parameters}
        self.remaining = [p.symbol for p in parameters]
        self.halves: list[_Half] = []
        for p in parameters:
            s = p.symbol
            key = keys.get(p.name, f"parameters.{p.name}")
            self.halves.append(_Half(s - p.lower, frozenset({Limit(s, p.lower)}), key, True))
            self.halves.append(_Half(p.upper - s, frozenset({Limit(s, p.upper)}), key, True))
        self.equations: list[Constraint] = []
        for c in constraints:
            if c.is_equation:
                self.equations.append(c)
                continue
            if c.lower is not None:
                self.halves.append(_Half(c.f - c.lower, frozenset({Limit(c.f, c.lower)}), c.key))
            if c.upper is not None:
                self.halves.append(_Half(c.upper - c.f, frozenset({Limit(c.f, c.upper)}), c.key))
        self.expression: dict[sp.Symbol, sp.Expr] = {}
        self.box: dict[sp.Symbol, Parameter] = {}
        self.limits: dict[sp.Symbol, tuple[Sources, Sources]] = {}
        self.names = {p.name for p in parameters}
        self.rng = np.random.default_rng(7)
        self.quadrics = 0
        self.angles_: set[sp.Symbol] = set()

    def run(self, implicit: bool) -> Domain:
        for constraint in self.constraints:
            self.shell(constraint)
        for equation in self.equations:
            self.solve_equation(equation)
        while self.remaining:
            self.drop_redundant()
            self.eliminate_one()
        return self.domain(implicit)

    # -- sampling ---------------------------------------------------------------------

    def values(self, exprs: list[sp.Expr], points: np.ndarray) -> np.ndarray:
        """(len(exprs), n) values at (n, remaining) points; NaN where undefined."""
        with np.errstate(all="ignore"):
            return vectorise(exprs, tuple(self.remaining))(points).T

    def box_points(self, count: int = SAMPLES) -> np.ndarray:
        lower = np.array([self.numeric[s][0] for s in self.remaining])
        upper = np.array([self.numeric[s][1] for s in self.remaining])
        return self.rng.uniform(lower, upper, size=(count, len(self.remaining)))

    def region(self, halves: list[_Half]) -> np.ndarray:
        """Random points of the current domain (all ``halves`` hold), at least one. A domain
        that fills under 1 % of the sampling box first shrinks the box to its own extent."""
        points = self.box_points()
        inside = self.satisfied(halves, points)
        if inside.mean() < 0.01:
            self.tighten(halves)
            points = self.box_points()
            inside = self.satisfied(halves, points)
            if not inside.any():
                self.empty(halves)
        return points[inside]

    def satisfied(self, halves: list[_Half], points: np.ndarray) -> np.ndarray:
        return self.holds(halves, points).all(axis=0)

    def holds(self, halves: list[_Half], points: np.ndarray) -> np.ndarray:
        """(len(halves), n): each g >= 0 at each point, to 1e-9 of its size there."""
        g = self.values([h.g for h in halves], points)
        slack = -TOLERANCE * _magnitude(g, axis=1)[:, None]
        return np.nan_to_num(g, nan=-np.inf) >= slack

    def margin(self, halves: list[_Half]):
        """The point with the largest margin t, every g >= t |g| (|g| its size over the
        box), by SLSQP from a few starts in the box scaled to the unit cube; the scaled g
        there, and g as a function of unit coordinates. t < 0: D is empty; t = 0: D has
        no interior."""
        fn = vectorise([h.g for h in halves], tuple(self.remaining))
        size = _magnitude(self.values([h.g for h in halves], self.box_points(2000)), axis=1)
        lower = np.array([self.numeric[s][0] for s in self.remaining])
        span = np.array([np.ptp(self.numeric[s]) for s in self.remaining])
        n = len(self.remaining)

        def g(unit):
            with np.errstate(all="ignore"):
                values = fn(lower + span * unit[:n]) / size
            return np.nan_to_num(values, nan=-1e6, posinf=1e6, neginf=-1e6)

        best = max(
            (
                scipy.optimize.minimize(
                    lambda z: -z[-1],
                    np.append(start, g(start).min()),
                    bounds=[(0.0, 1.0)] * n + [(None, None)],
                    constraints={"type": "ineq", "fun": lambda z: g(z) - z[-1]},
                    method="SLSQP",
                    options={"ftol": 1e-12, "maxiter": 200},
                )
                for start in self.rng.uniform(0, 1, (6, n))
            ),
            key=lambda r: g(r.x).min(),
        )
        unit = best.x[:n]
        return lower + span * unit, g(unit), g, unit

    def empty(self, halves: list[_Half]):
        """Raise the error of a domain with no sampled point: empty, or without interior."""
        x, values, _, _ = self.margin(halves)
        self.refuse(halves, x, values)

    def refuse(self, halves: list[_Half], x: np.ndarray, values: np.ndarray):
        point = ", ".join(f"{s} = {np.round(v, 6) + 0:.4g}" for s, v in zip(self.remaining, x))
        worst = halves[int(np.argmin(values))]
        if values.min() < -1e-7:
            raise DomainError(
                worst.key,
                f"the constraints leave the domain empty within the bounds (closest point "
                f"{point}, where this one is off by {-values.min():.3g} of its size)",
            )
        raise DomainError(
            worst.key, f"the domain has no interior: the constraints meet only near {point}"
        )

    def tighten(self, halves: list[_Half]) -> None:
        """Shrink the sampling box to the domain's extent (each variable's least and greatest
        value on it, by SLSQP from an interior point), so that sampling sees a small
        domain in a large box."""
        x, values, g, unit = self.margin(halves)
        if values.min() <= 1e-7:
            self.refuse(halves, x, values)
        n = len(self.remaining)
        for i, s in enumerate(list(self.remaining)):
            lo, hi = self.numeric[s]
            ends = []
            for sign in (1, -1):
                found = scipy.optimize.minimize(
                    lambda z, i=i, sign=sign: sign * z[i],
                    unit,
                    bounds=[(0.0, 1.0)] * n,
                    constraints={"type": "ineq", "fun": g},
                    method="SLSQP",
                    options={"ftol": 1e-12, "maxiter": 200},
                )
                ends.append(lo + (hi - lo) * found.x[i])
            pad = 1e-3 * (ends[1] - ends[0])
            self.numeric[s] = (max(lo, ends[0] - pad), min(hi, ends[1] + pad))

    # -- shells ---------------------------------------------------------------------------

    def shell(self, c: Constraint) -> None:
        """lo <= f <= hi with f a positive definite quadric in 2 or 3 variables that no other
        constraint touches, whose hole lo > min f the interval form cannot take (a hollow
        ball, a pipe): u = centre + L^-T rho n(angles), rho in [sqrt(lo - m), sqrt(hi - m)],
        n the unit circle or sphere (f = m + |L^T (u - centre)|^2)."""
        variables = sorted(c.f.free_symbols & set(self.remaining), key=self.remaining.index)
        if (
            c.is_equation
            or c.lower is None
            or c.upper is None
            or c.f.free_symbols != set(variables)
        ):
            return
        if len(variables) not in (2, 3) or not c.f.is_polynomial(*variables):
            return
        u = sp.Matrix(variables)
        hessian = sp.hessian(c.f, variables)
        if hessian.free_symbols or sp.Poly(c.f, *variables).total_degree() != 2:
            return
        if not np.all(np.linalg.eigvalsh(np.array(hessian, dtype=float)) > 0):
            return
        gradient0 = sp.Matrix([sp.diff(c.f, v) for v in variables]).xreplace(dict.fromkeys(u, 0))
        centre = -hessian.inv() * gradient0
        least = sp.nsimplify(c.f.xreplace(dict(zip(variables, centre))))
        if float(c.lower) <= float(least):
            return  # no hole: the interval form takes it
        others = [h for h in self.halves if not h.box and h.g.free_symbols & set(variables)]
        if any(h.key != c.key for h in others) or any(
            e.f.free_symbols & set(variables) for e in self.equations
        ):
            return
        half_axes = [
            float(sp.sqrt((c.upper - least) * hessian.inv()[i, i] * 2)) for i in range(len(u))
        ]
        for v, centre_v, half in zip(variables, centre, half_axes):
            lo, hi = self.numeric[v]
            slack = TOLERANCE * (hi - lo)
            if float(centre_v) - half < lo - slack or float(centre_v) + half > hi + slack:
                return  # the box cuts the shell: left to the interval form (which refuses)
        tag = "".join(map(str, variables))
        rho = Parameter(
            self.fresh(f"rho_{tag}"), sp.sqrt(c.lower - least), sp.sqrt(c.upper - least)
        )
        phi = Parameter(self.fresh(f"phi_{tag}"), sp.Integer(0), 2 * sp.pi)
        if len(variables) == 2:
            angles = [phi]
            direction = sp.Matrix([sp.cos(phi.symbol), sp.sin(phi.symbol)])
        else:
            theta = Parameter(self.fresh(f"theta_{tag}"), sp.Integer(0), sp.pi)
            angles = [theta, phi]
            st, ct = sp.sin(theta.symbol), sp.cos(theta.symbol)
            direction = sp.Matrix([st * sp.cos(phi.symbol), st * sp.sin(phi.symbol), ct])
        lower = (hessian / 2).cholesky(hermitian=False)
        values = centre + lower.T.inv() * (rho.symbol * direction)
        self.box[variables[0]] = rho
        self.limits[rho.symbol] = (
            frozenset({Limit(c.f, c.lower)}),
            frozenset({Limit(c.f, c.upper)}),
        )
        for v, angle in zip(variables[1:], angles):
            self.box[v] = angle
            self.limits[angle.symbol] = (frozenset(), frozenset())
        for v, value in zip(variables, values):
            self.expression[v] = sp.expand(value)
            self.remaining.remove(v)
        self.halves = [h for h in self.halves if not h.g.free_symbols & set(variables)]

    # -- equations ----------------------------------------------------------------------

    def solve_equation(self, equation: Constraint) -> None:
        g = sp.expand(equation.f - equation.lower)
        for w in reversed(self.remaining):
            solved = _roots(g, w)
            if solved is None:
                continue
            roots, radicand = solved
            root = self.branch(equation, w, roots)
            self.substitute(w, root)
            if radicand is not None:
                sources = frozenset({Limit(equation.f, equation.lower)})
                self.halves.append(_Half(radicand, sources, equation.key))
            return
        raise DomainError(
            equation.key,
            "cannot solve this equation for any of its variables (it must be linear, or "
            "quadratic with a constant leading coefficient, in one of them)",
        )

    def branch(self, equation: Constraint, w: sp.Symbol, roots: list[sp.Expr]) -> sp.Expr:
        """The root (of one or two) that satisfies the other constraints somewhere."""
        if len(roots) == 1:
            return roots[0]
        rest = [s for s in self.remaining if s != w]
        saved, self.remaining = self.remaining, rest
        points = self.box_points()
        feasible = []
        for root in roots:
            halves = [_Half(h.g.xreplace({w: root}), h.sources, h.key) for h in self.halves]
            feasible.append(self.satisfied(halves, points).any())
        self.remaining = saved
        if all(feasible):
            raise DomainError(
                equation.key,
                f"two branches {w} = {roots[0]} and {w} = {roots[1]} satisfy it; "
                f"bound {w} to one side",
            )
        if not any(feasible):
            raise DomainError(equation.key, "no point within the bounds satisfies it")
        return roots[feasible.index(True)]

    def substitute(self, w: sp.Symbol, value: sp.Expr) -> None:
        self.expression[w] = value
        self.remaining.remove(w)
        self.halves = [
            h
            if w not in h.g.free_symbols
            else _Half(sp.expand(h.g.xreplace({w: value})), h.sources, h.key)
            for h in self.halves
        ]
        self.halves = [h for h in self.halves if self.involves(h)]

    def involves(self, half: _Half) -> bool:
        """Keep a half that still has a variable; a constant one must hold."""
        if half.g.free_symbols & set(self.remaining):
            return True
        if half.g.is_negative or float(half.g) < 0:
            self.empty([half])
        return False

    # -- inequalities ---------------------------------------------------------------------

    def drop_redundant(self) -> None:
        """Remove constraints that hold wherever the others do (box bounds and bounds on a
        single variable stay: dominance picks among those, preferring a quadric's pair)."""
        points = self.box_points()
        holds = self.holds(self.halves, points)
        kept = np.ones(len(self.halves), dtype=bool)
        for i, half in enumerate(self.halves):
            if half.box or len(half.g.free_symbols) == 1:
                continue
            others = kept.copy()
            others[i] = False
            inside = holds[others].all(axis=0)
            if inside.sum() >= 100 and self.satisfied([half], points[inside]).all():
                kept[i] = False
        self.halves = [h for h, keep in zip(self.halves, kept) if keep]

    def eliminate_one(self) -> None:
        """Eliminate the last variable that the constraints on it bound by one interval."""
        candidates = [
            w
            for w in reversed(self.remaining)
            if all(_solvable(h.g, w) for h in self.halves if w in h.g.free_symbols)
        ]
        if not candidates:
            blocking = next(h for h in self.halves if not h.box)
            w = max(blocking.g.free_symbols & set(self.remaining), key=self.remaining.index)
            raise DomainError(
                blocking.key,
                f"cannot bound a variable by it (it {_why_not(blocking.g, w)}, and so for its "
                "other variables): each constraint must give one of its variables an interval "
                "(linear, or quadratic with a constant leading coefficient); write such a "
                "solid as a parametric entity",
            )
        points = self.region(self.halves)
        plans, failures = [], []
        for w in candidates:
            try:
                plans.append(self.plan(w, points))
            except DomainError as exc:
                failures.append(exc)
        if not plans:
            raise failures[0]
        # a sine form first (it keeps the roots of later variables polynomial), then a
        # tightened box, then the linear form, the last variable first among equals
        self.apply(min(plans, key=lambda plan: _FORMS.index(plan.form)))

    def plan(self, w: sp.Symbol, points: np.ndarray) -> _Plan:
        """How w would be eliminated: its form, the bounds of its new box parameter, the
        conditions passed on to the rest, the limits' equations and the other constraints."""
        lower, upper, rest = self.bounds(w, points)
        lo = self.dominant(w, lower, points, "lower")
        hi = self.dominant(w, upper, points, "upper")
        limits = (_union(lo), _union(hi))
        low, high = lo[0], hi[0]
        quadric = next((b for b in (high, low) if b.centre is not None), None)
        if quadric is not None:
            angles = self.angles(low, high, quadric)
            if angles is not None:
                gap = _Half(quadric.radicand, _union(lo + hi), quadric.key)
                return _Plan(
                    w, "sine", angles, (quadric.centre, quadric.radicand), [gap], limits, rest
                )
        if not low.value.free_symbols and not high.value.free_symbols:
            span = np.ptp(self.numeric[w])
            if float(high.value) - float(low.value) <= TOLERANCE * span:
                raise DomainError(high.key, f"the domain has no interior: {w} is fixed by it")
            return _Plan(w, "box", (low.value, high.value), (), [], limits, rest)
        gap = self.rationalised(_Half(high.value - low.value, _union(lo + hi), high.key), points)
        gaps = [gap] if gap is not None else []
        gaps += [_Half(b.radicand, b.sources, b.key) for b in (low, high) if b.radicand is not None]
        ends = (sp.Integer(0), sp.Integer(1))
        return _Plan(w, "linear", ends, (low.value, high.value), gaps, limits, rest)

    def apply(self, plan: _Plan) -> None:
        w = plan.variable
        if plan.form == "box":
            parameter = Parameter(str(w), *plan.ends)
        else:
            prefix = "phi" if plan.form == "sine" else "t"
            parameter = Parameter(self.fresh(f"{prefix}_{w}"), *plan.ends)
            symbol = parameter.symbol
            if plan.form == "sine":
                centre, radicand = plan.data
                self.expression[w] = centre + sp.sqrt(radicand) * sp.sin(symbol)
                self.angles_.add(symbol)
            else:
                low, high = plan.data
                self.expression[w] = low + (high - low) * symbol
        self.box[w] = parameter
        self.limits[parameter.symbol] = plan.limits
        self.remaining.remove(w)
        self.halves = plan.rest + [g for g in plan.gaps if self.involves(g)]

    def rationalised(self, half: _Half, points: np.ndarray) -> _Half | None:
        """A sqrt(R) + B >= 0 squared, so the next variable can be solved for it: as
        A^2 R - B^2 >= 0 where A > 0 >= B on D, as B^2 - A^2 R >= 0 where A < 0 <= B;
        None where A, B >= 0 make it hold wherever R >= 0."""
        roots = [a for a in half.g.atoms(sp.Pow) if a.exp == sp.Rational(1, 2)]
        if len(roots) != 1:
            return half
        parts = sp.collect(sp.expand(half.g), roots[0], evaluate=False)
        if not set(parts) <= {roots[0], sp.S.One}:
            return half
        a, b = parts.get(roots[0], sp.S.Zero), parts.get(sp.S.One, sp.S.Zero)
        a_values, b_values = self.values([a, b], points)
        small = TOLERANCE * _magnitude(b_values)
        square = sp.expand(a**2 * roots[0].base - b**2)
        if np.all(a_values > 0) and np.all(b_values >= -small):
            return None
        if np.all(a_values > 0) and np.all(b_values <= small):
            return _Half(square, half.sources, half.key)
        if np.all(a_values < 0) and np.all(b_values >= -small):
            return _Half(-square, half.sources, half.key)
        return half

    @staticmethod
    def angles(low: _Bound, high: _Bound, quadric: _Bound) -> tuple[sp.Expr, sp.Expr] | None:
        """Bounds of phi in w = m + h sin(phi) when both bounds of w are constant there:
        [-pi/2, pi/2] for the quadric's own pair, asin((bound - m)/h) at another bound."""
        h = sp.sqrt(quadric.radicand)
        ends = []
        for bound, end in ((low, -sp.pi / 2), (high, sp.pi / 2)):
            if bound.quadric is not None and bound.quadric == quadric.quadric:
                ends.append(end)
                continue
            ratio = sp.simplify((bound.value - quadric.centre) / h)
            if ratio.free_symbols or not -1 <= float(ratio) <= 1:
                return None
            ends.append(sp.asin(ratio))
        return ends[0], ends[1]

    def bounds(self, w: sp.Symbol, points: np.ndarray):
        """Lower and upper bounds on w from each constraint on it; the other constraints."""
        lower: list[_Bound] = []
        upper: list[_Bound] = []
        rest = []
        for half in self.halves:
            if w not in half.g.free_symbols:
                rest.append(half)
                continue
            poly = sp.Poly(half.g, w)
            if poly.degree() == 1:
                a, b = poly.all_coeffs()
                sign = np.sign(self.values([a], points)[0])
                if not (np.all(sign > 0) or np.all(sign < 0)):
                    raise DomainError(half.key, f"the coefficient {a} of {w} changes sign")
                bound = _Bound(sp.expand(-b / a), half.sources, half.key, box=half.box)
                (lower if sign[0] > 0 else upper).append(bound)
                continue
            a = poly.all_coeffs()[0]
            m, radicand = _vertex(*poly.all_coeffs())
            h = sp.sqrt(radicand)
            if float(a) > 0:  # w outside (m - h, m + h): one side of it, or refused
                lower_side = self.side(half, w, m, radicand, points)
                bound = _Bound(sp.expand(m + h if lower_side else m - h), half.sources, half.key)
                (lower if lower_side else upper).append(replace(bound, radicand=radicand))
                continue
            self.quadrics += 1
            for bounds, value in ((lower, m - h), (upper, m + h)):
                bounds.append(
                    _Bound(sp.expand(value), half.sources, half.key, self.quadrics, radicand, m)
                )
        return lower, upper, rest

    def side(self, half: _Half, w: sp.Symbol, m: sp.Expr, radicand: sp.Expr, points) -> bool:
        """Whether D keeps w above the hole (m - h, m + h) of ``half`` (else below it): a
        cone x^2 + y^2 <= z^2 with z >= 0 is z >= sqrt(x^2 + y^2). A hole D reaches on both
        sides, or one that closes (h^2 < 0: no hole there), is refused."""
        w_values = points[:, self.remaining.index(w)]
        m_values, r_values = self.values([m, radicand], points)
        small = TOLERANCE * _magnitude(np.concatenate([w_values, m_values]))
        if np.all(r_values >= -TOLERANCE * _magnitude(r_values)):
            if np.all(w_values >= m_values - small):
                return True
            if np.all(w_values <= m_values + small):
                return False
        raise DomainError(
            half.key,
            f"it keeps {w} outside an interval (a hole) that the domain reaches on both sides "
            "or that closes inside it; write such a solid as a parametric entity",
        )

    def dominant(self, w, bounds: list[_Bound], points: np.ndarray, side: str) -> list[_Bound]:
        """The bounds that are the tightest at every point of D (equal ones together)."""
        values = self.values([b.value for b in bounds], points)
        values = np.nan_to_num(values, nan=np.inf if side == "lower" else -np.inf)
        sign = 1 if side == "lower" else -1
        scale = TOLERANCE * _magnitude(values)
        with np.errstate(invalid="ignore"):
            gaps = np.nan_to_num(sign * (values[:, None] - values[None]), nan=0.0)
        tight = [i for i in range(len(bounds)) if np.all(gaps[i] >= -1e3 * scale)]
        if not tight:
            best = np.argmax(sign * values, axis=0)
            winners = [bounds[i] for i in sorted(set(best.tolist()))]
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
        tight.sort(key=lambda i: (bounds[i].quadric is None, bool(bounds[i].value.free_symbols)))
        return [bounds[i] for i in tight]

    def fresh(self, name: str) -> str:
        return _fresh(name, self.names)

    # -- the result -----------------------------------------------------------------------

    def domain(self, implicit: bool) -> Domain:
        """phi composed (later-eliminated variables substituted) and its roots simplified."""
        final: dict[sp.Symbol, sp.Expr] = {}
        for w in reversed(list(self.expression)):
            final[w] = _simplify_roots(self.expression[w].xreplace(final), self.angles_, self)
        for w in list(self.box):
            self.unroot(w, final)
        order = [p.symbol for p in self.parameters]
        substitution = {s: final[s] for s in order if s in final}
        box = tuple(self.box[s] for s in order if s in self.box)
        if len(box) < 3:
            raise DomainError(
                self.constraints[0].key if self.constraints else "parameters",
                f"the constraints leave {len(box)} free parameter(s); a swept solid needs 3",
            )
        notes = _unused(self.constraints, self.limits)
        domain = Domain(
            self.parameters, self.constraints, box, substitution, self.limits, notes, implicit
        )
        self.check(domain)
        return domain

    def unroot(self, w: sp.Symbol, final: dict[sp.Symbol, sp.Expr]) -> None:
        """A box parameter p under a square root that vanishes at its bounds (the paraboloid
        x = sqrt(z) sin a at z = 0) has an infinite slope there; p = lo + tau^2 (one end)
        or lo + (hi - lo) sin(tau)^2 (both) takes the root: sqrt(p - lo) = tau."""
        parameter = self.box[w]
        p, lo, hi = parameter.symbol, parameter.lower, parameter.upper
        ends = set()
        for expr in final.values():
            for root in expr.atoms(sp.Pow):
                if root.exp != sp.Rational(1, 2) or p not in root.base.free_symbols:
                    continue
                for factor, power in sp.factor_list(root.base)[1]:
                    if (
                        power % 2
                        and factor.free_symbols == {p}
                        and factor.is_polynomial(p)
                        and sp.degree(factor, p) == 1
                    ):
                        ends |= {end for end in (lo, hi) if factor.xreplace({p: end}) == 0}
        if not ends:
            return
        tau = Parameter(self.fresh(f"tau_{parameter.name}"), sp.Integer(0), sp.sqrt(hi - lo))
        value = lo + tau.symbol**2
        if ends == {hi}:
            value = hi - tau.symbol**2
        elif ends == {lo, hi}:
            tau = Parameter(tau.name, sp.Integer(0), sp.pi / 2)
            value = lo + (hi - lo) * sp.sin(tau.symbol) ** 2
            self.angles_.add(tau.symbol)
        self.box[w] = tau
        self.limits[tau.symbol] = (
            self.limits.pop(p)
            if p in self.limits
            else (
                frozenset({Limit(p, lo)}),
                frozenset({Limit(p, hi)}),
            )
        )
        if ends == {hi}:
            self.limits[tau.symbol] = self.limits[tau.symbol][::-1]
        for v in list(final):
            final[v] = _simplify_roots(final[v].xreplace({p: value}), self.angles_, self)
        if w == p:
            final[w] = value

    def check(self, domain: Domain) -> None:
        """phi(box) must lie in D (each constraint and bound to 1e-7 of its size): a bound
        chosen on samples that fails between them (a crossing the samples missed) is
        refused here rather than meshed."""
        lower = [p.bounds[0] for p in domain.parameters]
        upper = [p.bounds[1] for p in domain.parameters]
        q = domain.original_values(self.rng.uniform(lower, upper, (SAMPLES, len(lower))))
        symbols = tuple(p.symbol for p in domain.original)
        bounds = tuple(Constraint(p.symbol, p.lower, p.upper) for p in domain.original)
        constraints = self.constraints + bounds
        with np.errstate(all="ignore"):
            values = vectorise([c.f for c in constraints], symbols)(q)
        for c, value in zip(constraints, values.T):
            worst = outside(c, value)
            limits = [abs(float(v)) for v in (c.lower, c.upper) if v is not None]
            if np.all(worst <= 1e-7 * max([_magnitude(value), *limits])):
                continue
            where = int(np.argmax(worst))
            point = ", ".join(f"{p.name} = {v:.4g}" for p, v in zip(domain.original, q[where]))
            raise DomainError(
                c.key,
                f"the box decomposition leaves the domain near {point}; the bounds cross "
                "between the points sampled, so the domain needs splitting into pieces",
            )

    def sign(self, expr: sp.Expr, symbols: list[sp.Symbol]) -> int:
        """+1 or -1 where ``expr`` keeps that sign over the box of the new parameters, else 0."""
        by_symbol = {p.symbol: p for p in self.box.values()}
        params = [by_symbol[s] for s in symbols if s in by_symbol]
        if len(params) != len(symbols):
            return 0
        lower = np.array([p.bounds[0] for p in params])
        upper = np.array([p.bounds[1] for p in params])
        points = self.rng.uniform(lower, upper, size=(2000, len(params)))
        with np.errstate(all="ignore"):
            values = vectorise([expr], tuple(symbols))(points)[:, 0]
        if np.all(values >= 0):
            return 1
        if np.all(values <= 0):
            return -1
        return 0


def _roots(g: sp.Expr, w: sp.Symbol) -> tuple[list[sp.Expr], sp.Expr | None] | None:
    """Roots of g in w where g is linear, or quadratic with a constant leading coefficient
    (then also h^2, the square of their half distance)."""
    if not _solvable(g, w):
        return None
    poly = sp.Poly(g, w)
    if poly.degree() == 1:
        a, b = poly.all_coeffs()
        return [sp.expand(-b / a)], None
    m, radicand = _vertex(*poly.all_coeffs())
    h = sp.sqrt(radicand)
    return [sp.expand(m - h), sp.expand(m + h)], radicand


def _vertex(a: sp.Expr, b: sp.Expr, c: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """a w^2 + b w + c = a ((w - m)^2 - h^2): the centre m and h^2 of its roots m -+ h."""
    return -b / (2 * a), sp.expand((b**2 - 4 * a * c) / (4 * a**2))


def _solvable(g: sp.Expr, w: sp.Symbol) -> bool:
    """Linear in w, or a w**2 + b w + c with a constant (for ``g >= 0`` a negative a puts w
    between the roots, a positive one outside them: :meth:`_Decomposer.side`)."""
    return _why_not(g, w) is None


def _why_not(g: sp.Expr, w: sp.Symbol) -> str | None:
    """Why ``g`` (>= 0, or = 0) cannot be solved for w; None if it can."""
    if not g.is_polynomial(w):
        return f"is not polynomial in {w}"
    poly = sp.Poly(g, w)
    if poly.degree() == 1:
        return None
    if poly.degree() != 2:
        return f"has degree {poly.degree()} in {w}"
    a = poly.all_coeffs()[0]
    if a.free_symbols:
        return f"has the non-constant leading coefficient {a} in {w}"
    return None


def _fresh(name: str, taken: set[str]) -> str:
    """``name``, with underscores added until it is not ``taken`` (then it is)."""
    while name in taken:
        name += "_"
    taken.add(name)
    return name


def _magnitude(values: np.ndarray, axis=None) -> np.ndarray | float:
    """The largest finite |value| (along ``axis``), at least the smallest normal float:
    tolerances are relative to it, so a spec in micrometres decides as one in metres."""
    finite = np.where(np.isfinite(values), np.abs(values), 0.0)
    return np.maximum(finite.max(axis=axis, initial=0.0), np.finfo(float).tiny)


def _union(bounds: list[_Bound]) -> Sources:
    return frozenset().union(*(b.sources for b in bounds))


def _simplify_roots(expr: sp.Expr, angles: set[sp.Symbol], decomposer: _Decomposer) -> sp.Expr:
    """sqrt(R) with R's square factors taken out: 1 - sin(phi)^2 is cos(phi)^2 and cos(phi) >= 0
    on [-pi/2, pi/2]; other squares leave the root with their sign over the box, and so
    does |f| (SymPy writes sqrt(z^2) so)."""

    def simplify(root: sp.Pow) -> sp.Expr:
        radicand = sp.expand(root.base)
        for a in angles & radicand.free_symbols:
            radicand = sp.expand(radicand.subs(sp.sin(a) ** 2, 1 - sp.cos(a) ** 2))
        coefficient, factors = sp.factor_list(radicand)
        outside, inside = sp.Integer(1), sp.sympify(coefficient)
        for factor, power in factors:
            inside *= factor ** (power % 2)
            if power // 2:
                symbols = sorted(factor.free_symbols, key=str)
                sign = 1 if factor.func == sp.cos and factor.args[0] in angles else 0
                sign = sign or decomposer.sign(factor, symbols)
                if sign == 0:
                    inside *= factor ** (2 * (power // 2))
                else:
                    outside *= (sign * factor) ** (power // 2)
        return outside * sp.sqrt(sp.expand(inside))

    def unsigned(value: sp.Abs) -> sp.Expr:
        inner = value.args[0]
        sign = decomposer.sign(inner, sorted(inner.free_symbols, key=str))
        return sign * inner if sign else value

    rooted = expr.replace(lambda e: e.is_Pow and e.exp == sp.Rational(1, 2), simplify)
    return sp.expand(rooted.replace(lambda e: isinstance(e, sp.Abs), unsigned))
