"""SymPy expressions to NumPy functions, the one way swept does it.

Exact constants are evaluated to floats first: an exact rational or a square root of a
big integer (what a normalised axis such as (0.6, 0, 0.8) becomes) would reach NumPy as
a Python int too large for int64 and break its ufuncs; complex infinity (``log(0)`` on a
face) becomes NaN, an undefined value NumPy knows. No docstring is generated (SymPy
would print every expression into it, the slowest part of lambdify here).
"""

from __future__ import annotations

import builtins
import keyword
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
import sympy as sp


def lambdify(
    arguments: Sequence[sp.Symbol] | sp.Symbol,
    exprs,
    modules: str | Mapping[str, Any] | Sequence[str | Mapping[str, Any]] = "numpy",
    **options,
) -> Callable:
    """``sp.lambdify`` of ``exprs`` (an expression, a list or a Matrix) with float constants.

    Arguments whose names the generated code cannot use are renamed first: SymPy puts every
    symbol of the expressions into that code's namespace by name, so a parameter named
    ``arctan2`` would replace NumPy's function there, and ``__debug__`` cannot be an
    argument at all.
    """
    single = isinstance(arguments, sp.Symbol)
    names = [arguments] if single else list(arguments)
    unsafe = {a for a in names if isinstance(a, sp.Symbol) and not _usable(a.name)}
    if unsafe:
        safe = {a: sp.Dummy(f"q{i}", **a.assumptions0) for i, a in enumerate(unsafe)}
        exprs = _renamed(exprs, safe)
        arguments = safe.get(arguments, arguments) if single else [safe.get(a, a) for a in names]
    return sp.lambdify(arguments, _floats(exprs), modules=modules, docstring_limit=0, **options)


_TAKEN = set(dir(np)) | set(dir(builtins)) | {"numpy", "math", "mpmath", "scipy", "sympy"}


def _usable(name: str) -> bool:
    """Whether ``name`` can stand for itself in the code lambdify writes."""
    return (
        name.isidentifier()
        and not keyword.iskeyword(name)
        and not name.startswith("_")
        and name not in _TAKEN
    )


def vectorise(
    exprs: list[sp.Expr], symbols: tuple[sp.Symbol, ...], **options
) -> Callable[[np.ndarray], np.ndarray]:
    """Lambdify ``exprs`` once (``options`` to :func:`lambdify`, e.g. ``cse=True``); the
    result maps an (..., N) array to (..., len(exprs)), constants broadcast."""
    fn = lambdify(symbols, exprs, **options)

    def evaluate(q: np.ndarray) -> np.ndarray:
        q = np.asarray(q, dtype=float)
        columns = fn(*np.moveaxis(q, -1, 0))
        shape = q.shape[:-1]
        return np.stack([np.broadcast_to(_real(c), shape) for c in columns], -1)

    return evaluate


def _real(values) -> np.ndarray:
    """Float values; a complex one (an expression with I in it, such as a root of x**2 = -1
    taken by the domain decomposition) is NaN, undefined, where it is not real."""
    values = np.asarray(values)
    if np.iscomplexobj(values):
        real = values.real
        return np.where(np.abs(values.imag) <= 1e-12 * (1 + np.abs(real)), real, np.nan)
    return values.astype(float, copy=False)


def _renamed(exprs, names: dict):
    if isinstance(exprs, sp.MatrixBase):
        return exprs.xreplace(names)
    if isinstance(exprs, (list, tuple)):
        return type(exprs)(_renamed(e, names) for e in exprs)
    return exprs.xreplace(names) if isinstance(exprs, sp.Basic) else exprs


def _floats(exprs):
    if isinstance(exprs, sp.MatrixBase):
        return exprs.applyfunc(_floats)
    if isinstance(exprs, (list, tuple)):
        return type(exprs)(_floats(e) for e in exprs)
    if not isinstance(exprs, sp.Basic):
        return exprs
    expr, constant = _constants(sp.sympify(exprs), {})
    return _evaluated(expr) if constant else expr


def _constants(e: sp.Basic, seen: dict) -> tuple[sp.Basic, bool]:
    """``e`` with each largest constant subexpression evaluated (:func:`_evaluated`), and
    whether ``e`` is itself constant (then left to the caller). One pass over the tree,
    shared subexpressions once: ``evalf`` of the whole expression walked every node with
    mpmath, a fifth of the RRPRR's symbolic stage."""
    if e in seen:
        return seen[e]
    if e.is_Atom or getattr(type(e), "is_number", None) is True:  # a CRootOf holds a Poly
        out = (e, bool(e.is_number))
    else:
        parts = [_constants(a, seen) for a in e.args]
        if all(constant for _, constant in parts):
            out = (e, True)
        else:
            args = [_evaluated(a) if constant else a for a, constant in parts]
            changed = any(a is not b for a, b in zip(args, e.args))
            out = (e.func(*args) if changed else e, False)
    seen[e] = out
    return out


def _evaluated(e: sp.Basic) -> sp.Basic:
    """A constant as a float (NaN for complex infinity), small integers (exponents) kept
    exact."""
    if e.is_Integer and not _big(e):
        return e
    value = e.evalf(17)
    return sp.nan if value.has(sp.zoo) else value


def _big(r: sp.Rational) -> bool:
    """An exact number that evalf left inside a function of the parameters and that NumPy
    could not take (a Python int past int64) or SymPy could not print (4300+ digits); its
    node is then evaluated alone."""
    return max(abs(r.p).bit_length(), r.q.bit_length()) > 62
