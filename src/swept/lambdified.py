"""SymPy expressions to NumPy functions, the one way swept does it.

Exact constants are evaluated to floats first: an exact rational or a square root of a
big integer (what a normalised axis such as (0.6, 0, 0.8) becomes) would reach NumPy as
a Python int too large for int64 and break its ufuncs. No docstring is generated (SymPy
would print every expression into it, the slowest part of lambdify here).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import sympy as sp


def lambdify(
    arguments: Sequence[sp.Symbol] | sp.Symbol, exprs, modules: str = "numpy", **options
) -> Callable:
    """``sp.lambdify`` of ``exprs`` (an expression, a list or a Matrix) with float constants."""
    return sp.lambdify(arguments, _floats(exprs), modules=modules, docstring_limit=0, **options)


def vectorise(exprs: list[sp.Expr], symbols: tuple[sp.Symbol, ...]):
    """Lambdify ``exprs`` once; the result maps an (..., N) array to (..., len(exprs))."""
    fn = lambdify(symbols, exprs)

    def evaluate(q: np.ndarray) -> np.ndarray:
        q = np.asarray(q, dtype=float)
        columns = fn(*np.moveaxis(q, -1, 0))
        shape = q.shape[:-1]
        return np.stack([np.broadcast_to(np.asarray(c, dtype=float), shape) for c in columns], -1)

    return evaluate


def _floats(exprs):
    if isinstance(exprs, sp.MatrixBase):
        return exprs.applyfunc(_floats)
    if isinstance(exprs, (list, tuple)):
        return type(exprs)(_floats(e) for e in exprs)
    return sp.sympify(exprs).evalf(17) if isinstance(exprs, sp.Basic) else exprs
