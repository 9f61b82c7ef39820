"""Which constraints can be solved for a variable w, and their roots: the elimination takes
g linear in w, or quadratic with a constant leading coefficient, whose roots m -+ h have a
square root at most (no case split on the sign of a leading coefficient)."""

from __future__ import annotations

import sympy as sp


def roots(g: sp.Expr, w: sp.Symbol) -> tuple[list[sp.Expr], sp.Expr | None] | None:
    """Roots of g in w where g is linear, or quadratic with a constant leading coefficient
    (then also h^2, the square of their half distance)."""
    if not solvable(g, w):
        return None
    poly = sp.Poly(g, w)
    if poly.degree() == 1:
        a, b = poly.all_coeffs()
        return [sp.expand(-b / a)], None
    m, radicand = vertex(*poly.all_coeffs())
    h = sp.sqrt(radicand)
    return [sp.expand(m - h), sp.expand(m + h)], radicand


def vertex(a: sp.Expr, b: sp.Expr, c: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """a w^2 + b w + c = a ((w - m)^2 - h^2): the centre m and h^2 of its roots m -+ h."""
    return -b / (2 * a), sp.expand((b**2 - 4 * a * c) / (4 * a**2))


def solvable(g: sp.Expr, w: sp.Symbol) -> bool:
    """Linear in w, or a w**2 + b w + c with a constant (for ``g >= 0`` a negative a puts w
    between the roots, a positive one outside them: :func:`.bounds.side`)."""
    return why_not(g, w) is None


def why_not(g: sp.Expr, w: sp.Symbol) -> str | None:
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
