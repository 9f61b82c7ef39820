"""Trigonometric expressions made polynomial (docs/method.md §3, solving in closed form).

Each parameter q that appears inside sin/cos with arguments linear in it gets an angle
theta = k q (k the largest common factor of its coefficients) and two generators
c = cos(theta), s = sin(theta) tied by c^2 + s^2 = 1. A parameter that also appears outside
trig functions keeps the generator ``theta`` for those appearances (the relation between
theta and (c, s) is then transcendental and left to numeric solving).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache, reduce

import sympy as sp


@dataclass(frozen=True)
class Angle:
    """theta = factor * parameter, with generators c = cos(theta), s = sin(theta)."""

    parameter: sp.Symbol
    factor: sp.Expr
    theta: sp.Symbol
    c: sp.Symbol
    s: sp.Symbol


@dataclass(frozen=True)
class PolyForm:
    """The change of variables of one map x(q): parameters -> polynomial generators."""

    parameters: tuple[sp.Symbol, ...]
    angles: tuple[Angle, ...]

    @staticmethod
    def of(exprs: list[sp.Expr], parameters: tuple[sp.Symbol, ...]) -> PolyForm:
        angles = []
        for q in parameters:
            factors = _trig_factors(exprs, q)
            if factors:
                factor = reduce(_rational_gcd, factors)
                angles.append(
                    Angle(
                        q,
                        factor,
                        sp.Symbol(f"theta_{q}", real=True),
                        sp.Symbol(f"c_{q}", real=True),
                        sp.Symbol(f"s_{q}", real=True),
                    )
                )
        return PolyForm(parameters, tuple(angles))

    @cached_property
    def angle_of(self) -> dict[sp.Symbol, Angle]:
        return {a.parameter: a for a in self.angles}

    @cached_property
    def generators(self) -> tuple[sp.Symbol, ...]:
        """Ordered generators: c before s (so reduction leaves c-degree <= 1), then plain q."""
        gens: list[sp.Symbol] = []
        for q in self.parameters:
            a = self.angle_of.get(q)
            gens += [a.c, a.s, a.theta] if a else [q]
        return tuple(gens)

    @cached_property
    def ideal(self) -> list[sp.Expr]:
        return [a.c**2 + a.s**2 - 1 for a in self.angles]

    @cached_property
    def parameter_of(self) -> dict[sp.Symbol, sp.Symbol]:
        """generator -> the parameter it belongs to."""
        owner: dict[sp.Symbol, sp.Symbol] = {}
        for q in self.parameters:
            a = self.angle_of.get(q)
            for g in (a.c, a.s, a.theta) if a else (q,):
                owner[g] = q
        return owner

    def to_poly(self, expr: sp.Expr) -> sp.Expr:
        """Rewrite ``expr`` in the generators (trig of linear arguments expanded)."""
        theta_sub = {a.parameter: a.theta / a.factor for a in self.angles}
        expr = sp.expand_trig(sp.expand(expr.xreplace(theta_sub)))
        trig_sub = {}
        for a in self.angles:
            trig_sub[sp.cos(a.theta)] = a.c
            trig_sub[sp.sin(a.theta)] = a.s
        return sp.expand(expr.xreplace(trig_sub))

    def to_expr(self, poly_expr: sp.Expr) -> sp.Expr:
        """Back from generators to an expression in the parameters."""
        return poly_expr.xreplace(self.values({a.parameter: a.parameter for a in self.angles}))

    def values(self, assignment: dict[sp.Symbol, sp.Expr]) -> dict[sp.Symbol, sp.Expr]:
        """Generator values for parameter values (exact where the values are)."""
        out: dict[sp.Symbol, sp.Expr] = {}
        for q, value in assignment.items():
            a = self.angle_of.get(q)
            if a is None:
                out[q] = value
            else:
                angle = a.factor * value
                out[a.c], out[a.s], out[a.theta] = sp.cos(angle), sp.sin(angle), angle
        return out

    def derivative(self, poly_expr: sp.Expr, q: sp.Symbol) -> sp.Expr:
        """d/dq of an expression in the generators (chain rule: c' = -k s, s' = k c)."""
        a = self.angle_of.get(q)
        if a is None:
            return sp.diff(poly_expr, q)
        return sp.expand(
            a.factor
            * (
                -a.s * sp.diff(poly_expr, a.c)
                + a.c * sp.diff(poly_expr, a.s)
                + sp.diff(poly_expr, a.theta)
            )
        )

    def jacobian(self, exprs: list[sp.Expr]) -> list[list[sp.Expr]]:
        """d expr / d q for each expression and parameter, in the generators."""
        polys = [self.to_poly(e) for e in exprs]
        return [[self.derivative(p, q) for q in self.parameters] for p in polys]

    def reduce(self, poly_expr: sp.Expr) -> sp.Expr:
        """The numerator of ``poly_expr``, reduced modulo c^2 + s^2 - 1 (0 if it vanishes)."""
        numerator, _ = sp.fraction(sp.together(sp.expand(poly_expr)))
        numerator = on_constant_circles(sp.expand(numerator))
        if numerator == 0 or not self.ideal:
            return numerator
        # a root of the generators (a stage's stratum through atan2: cos q = X / sqrt(X^2 +
        # Y^2)) is an opaque generator of its own, so that c^2 + s^2 outside it still
        # reduces to 1 (left alone, c3^2 + s3^2 kept a factor in q6 alone from looking so)
        opaque = {a: sp.Dummy() for a in numerator.atoms(sp.Pow) if not a.exp.is_Integer}
        hidden = numerator.xreplace(opaque)
        generators = (*self.generators, *opaque.values())
        if hidden.is_polynomial(*generators):
            reduced = sp.reduced(hidden, self.ideal, *generators)[1]
            numerator = sp.expand(reduced.xreplace({d: a for a, d in opaque.items()}))
        return numerator

    @lru_cache(maxsize=4096)  # noqa: B019 (forms live as long as their analysis)
    def factors(self, expr: sp.Expr) -> tuple[sp.Expr, ...]:
        """The non-constant irreducible factors of ``expr`` on the circles c^2 + s^2 = 1.

        Reduction modulo c^2 + s^2 - 1 hides products: (d c - a s)(A c + B s) has a c^2
        term, and once it is rewritten as 1 - s^2 the polynomial no longer factors over
        QQ (a PUMA's elbow and shoulder conditions came out as one irreducible minor). The
        ring of trigonometric polynomials is factored instead through the half-angle
        substitution t = tan(theta / 2), c = (1 - t^2)/(1 + t^2), s = 2t/(1 + t^2), which
        makes it a polynomial ring, where factoring is complete (:func:`_half_angle`).
        """
        expr = sp.expand(expr)
        if not expr.free_symbols:
            return ()
        # roots, say, are not polynomial: SymPy takes their atoms as generators
        parts = [expr] if _rational_polynomial(expr) else _atom_factors(expr)
        out: list[sp.Expr] = []
        for f in parts:
            if not f.free_symbols:
                continue
            for g in _half_angle(self, f) if _rational_polynomial(f) else [f]:
                g = _primitive(g)
                if g not in out and -g not in out:
                    out.append(g)
        return tuple(out)

    def common_factors(self, exprs: list[sp.Expr]) -> tuple[sp.Expr, ...]:
        """The factors that all of ``exprs`` share on the circles (their common zeros of
        codimension one), by the gcd of their half-angle forms."""
        exprs = [sp.expand(e) for e in exprs if sp.expand(e) != 0]
        if not exprs or not all(_rational_polynomial(e) for e in exprs):
            return ()
        t, numerators = _to_half_angle(self, exprs)
        common = reduce(sp.gcd, numerators)
        found = _factor_t(self, t, common) if common.free_symbols else []
        return tuple(found + _at_pi(self, t, exprs, found))

    def parameters_in(self, expr: sp.Expr) -> set[sp.Symbol]:
        return {self.parameter_of[g] for g in expr.free_symbols if g in self.parameter_of}


def on_constant_circles(expr: sp.Expr) -> sp.Expr:
    """``expr`` (expanded) with cos(a)^2 = 1 - sin(a)^2 for every constant angle a.

    Constants such as cos(pi/18) and sin(pi/18) (a joint limit of 170 degrees put into a
    stratum) are independent atoms to SymPy, so a coefficient sin^3 + sin cos^2 - sin is
    not seen to vanish: a factor linear in (c_q, s_q) then looked quadratic and the RRPRR
    arm's stage lost its closed form. The reduction is exact.
    """
    angles = {a.args[0] for a in expr.atoms(sp.cos) if not a.free_symbols}
    angles &= {a.args[0] for a in expr.atoms(sp.sin) if not a.free_symbols}
    for angle in angles:
        c, s = sp.Dummy("c"), sp.Dummy("s")
        try:
            poly = sp.Poly(expr.xreplace({sp.cos(angle): c}), c)
        except sp.PolynomialError:
            continue  # cos(a) under a root: not a polynomial in it, left as it is
        expr = sp.expand(
            sum(k * c ** (n % 2) * (1 - s**2) ** (n // 2) for (n,), k in poly.terms())
            .xreplace({s: sp.sin(angle)})
            .xreplace({c: sp.cos(angle)})
        )
    return expr


def _trig_factors(exprs: list[sp.Expr], q: sp.Symbol) -> list[sp.Expr]:
    """Coefficients of ``q`` in the arguments of sin/cos/tan that contain it."""
    factors = []
    for expr in exprs:
        for f in expr.atoms(sp.sin, sp.cos, sp.tan):
            arg = sp.expand(f.args[0])
            if q in arg.free_symbols:
                k = sp.diff(arg, q)
                if k.free_symbols:
                    continue  # not linear in q: the atom stays a generator of its own
                factors.append(k)
    return factors


def _rational_gcd(a: sp.Expr, b: sp.Expr) -> sp.Expr:
    """The largest k with a/k and b/k integers (for a/b rational), else a."""
    ratio = sp.simplify(b / a)
    return a / ratio.q if ratio.is_Rational else a


def _generators(expr: sp.Expr) -> list:
    """Polynomial generators of ``expr``: its symbols, and pi where it is a coefficient (a
    pitch of 1/pi; factoring over an algebraic extension is slow in SymPy)."""
    gens: list = sorted(expr.free_symbols, key=str)
    if expr.has(sp.pi) and not any(a.has(sp.pi) for a in expr.atoms(sp.Function)):
        gens.append(sp.pi)
    return gens


def _rational_polynomial(expr: sp.Expr) -> bool:
    """A polynomial over ZZ or QQ in its symbols (and pi): factored exactly and fast, where
    algebraic or float coefficients (cos(pi/18)) make SymPy slow."""
    gens = _generators(expr)
    return (
        bool(gens) and expr.is_polynomial(*gens) and sp.Poly(expr, *gens).domain in (sp.ZZ, sp.QQ)
    )


def _half_angle(form: PolyForm, f: sp.Expr) -> list[sp.Expr]:
    """The trigonometric factors of ``f`` over QQ, by t = tan(theta / 2) (:func:`_factor_t`)."""
    t, (numerator,) = _to_half_angle(form, [f], hiding=True)
    found = _factor_t(form, t, numerator)
    return found + _at_pi(form, t, [f], found)


def _at_pi(form: PolyForm, t: dict, exprs: list[sp.Expr], found: list[sp.Expr]) -> list[sp.Expr]:
    """1 + c for each substituted angle at whose theta = pi all of ``exprs`` vanish and none
    of the ``found`` factors does: t = tan(theta / 2) is infinite there, so a factor
    (1 + c)^k (an arm of two equal links folded back, whose reach is 2 l cos(theta / 2))
    leaves no trace in the numerator in t."""

    def vanishes(e: sp.Expr, a) -> bool:
        return form.reduce(sp.expand(e.xreplace({a.c: -1, a.s: 0}))) == 0

    return [
        1 + a.c
        for a in t
        if all(vanishes(e, a) for e in exprs) and not any(vanishes(g, a) for g in found)
    ]


def _to_half_angle(
    form: PolyForm, exprs: list[sp.Expr], hiding: bool = False
) -> tuple[dict, list[sp.Expr]]:
    """Polynomials in t = tan(theta / 2) with the zeros of ``exprs`` (but theta = pi): the
    numerators of c = (1 - t^2)/(1 + t^2), s = 2t/(1 + t^2) substituted, and the map from
    each angle substituted to its t. With ``hiding``, only the angles in which some
    expression has degree 2 or more in (c, s): a product of two factors in theta has, so
    only those can hide one."""
    involved = set().union(*(e.free_symbols for e in exprs))
    angles = [
        a
        for a in form.angles
        if {a.c, a.s} & involved
        and a.theta not in involved
        and (not hiding or any(sp.Poly(e, a.c, a.s).total_degree() >= 2 for e in exprs))
    ]
    t = {a: sp.Dummy(f"t_{a.parameter}") for a in angles}
    half = {}
    for a in angles:
        half[a.c] = (1 - t[a] ** 2) / (1 + t[a] ** 2)
        half[a.s] = 2 * t[a] / (1 + t[a] ** 2)
    return t, [sp.expand(sp.numer(sp.together(e.xreplace(half)))) for e in exprs]


def _factor_t(form: PolyForm, t: dict, numerator: sp.Expr) -> list[sp.Expr]:
    """The factors of a polynomial in t, back in (c, s).

    With k the degree in t of a factor F(t), F(s / (1 + c)) (1 + c)^ceil(k/2) is a
    polynomial in (c, s) with the same zeros on the circle, plus theta = pi when k is
    odd. Odd factors of the same angles are multiplied in pairs first ((1 - t)(1 + t) is
    c, where alone they would give 1 + c -+ s), so theta = pi is added only where the
    parity forces it.
    """
    odd: dict[tuple, list[sp.Expr]] = {}
    even: list[sp.Expr] = []
    for g, power in sp.factor_list(numerator, *_generators(numerator))[1]:
        if not g.free_symbols:
            continue
        parity = tuple(a for a in t if sp.degree(g, t[a]) % 2)
        if parity:  # a copy per power to pair: (t - 1)^2 (t + 1) gives c and 1 + c - s
            odd.setdefault(parity, []).extend([g] * power)
        else:
            even.append(g)
    for group in odd.values():
        group.sort(key=lambda g: (len(g.free_symbols), sp.count_ops(g)))
        pairs = [sp.expand(group[i] * group[i + 1]) for i in range(0, len(group) - 1, 2)]
        even += [g for g in dict.fromkeys(pairs + group[len(group) - len(group) % 2 :])]
    out = []
    for g in even:
        for a in t:
            if t[a] in g.free_symbols:
                g = _from_half_angle(g, t[a], a.c, a.s)
        g = form.reduce(g)
        if g.free_symbols:
            out.append(g)
    return out


def _from_half_angle(g: sp.Expr, t: sp.Symbol, c: sp.Symbol, s: sp.Symbol) -> sp.Expr:
    """sum_m g_m t^m -> sum_m g_m tau_m, tau_m = t^m (1 + c)^e with t = s / (1 + c) and
    e = ceil(k / 2), written without denominators by s^2 = (1 - c)(1 + c)."""
    poly = sp.Poly(g, t)
    e = (poly.degree() + 1) // 2
    total = sp.Integer(0)
    for (m,), coefficient in poly.terms():
        if m % 2 == 0:
            tau = (1 - c) ** (m // 2) * (1 + c) ** (e - m // 2)
        else:
            tau = s * (1 - c) ** ((m - 1) // 2) * (1 + c) ** (e - (m + 1) // 2)
        total += coefficient * tau
    return sp.expand(total)


def _primitive(g: sp.Expr) -> sp.Expr:
    """``g`` without its constant content (the zero set is what matters)."""
    content, rest = sp.factor_terms(g).as_coeff_Mul()
    return sp.expand(rest) if content.is_Number and content != 0 else g


def _atom_factors(expr: sp.Expr) -> list[sp.Expr]:
    """The factors of a non-polynomial expression over its atoms as generators, or the
    expression itself where SymPy cannot make it a polynomial (abs of a constant that
    simplifies to 1, say)."""
    try:
        return [f for f, _ in sp.factor_list(expr)[1]]
    except sp.PolynomialError:
        return [expr]
