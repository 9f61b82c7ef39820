"""The sweep vector field and the sweep differential equation (docs/method.md §10).

Differentiating x(t) = xi(t) + A(t) x0 and eliminating x0 = A^T (x - xi) gives

    x' = X_sigma(x, t) = xi'(t) + B(t) (x - xi(t)),   B = A' A^T  (skew, as A A^T = I),

an affine linear ODE x' = B(t) x + d(t) with d = xi' - B xi. Pulled back to the object
(y = sigma_t^-1 x) the same velocity is b(t) + Omega(t) y with b = A^T xi' and
Omega = A^T A' = A^T B A: the quantities of Theorem 3.2 (ii) and of the type 1/2 tests.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from swept.errors import MotionError
from swept.sde.motion import CHECK_TIMES, Curve, T, TimeMotion, time_curve


def _transpose(a: np.ndarray) -> np.ndarray:
    return np.swapaxes(a, -1, -2)


@dataclass(frozen=True, eq=False)
class SweepField:
    """X_sigma of a motion; B, b, d, Omega map an (m,) array of times to stacked values."""

    motion: TimeMotion
    B: Curve
    b: Curve
    d: Curve
    Omega: Curve
    symbolic: tuple[sp.ImmutableMatrix, sp.ImmutableMatrix, sp.ImmutableMatrix] | None
    skew_error: float

    @property
    def dim(self) -> int:
        return self.motion.dim

    def __call__(self, x: np.ndarray, t: float) -> np.ndarray:
        """X_sigma(x, t) for (..., n) points at one time t."""
        b, d = self.B(np.array([t]))[0], self.d(np.array([t]))[0]
        return np.asarray(x, dtype=float) @ b.T + d

    @property
    def equation(self) -> str:
        """The SDE as text, exact where the motion is."""
        if self.symbolic is None:
            return "x' = B(t) x + d(t)  (B, d numeric)"
        b, _, d = self.symbolic
        return f"x' = B(t) x + d(t),  B(t) = {b.tolist()},  d(t) = {list(d)}"

    def __str__(self) -> str:
        return f"SVF of {self.motion.label}: {self.equation}"


def sweep_field(motion: TimeMotion) -> SweepField:
    """The SVF of ``motion``; symbolic (simplified) where the motion is symbolic.

    X_sigma(x, t) = B(t) x + d(t) with B = A' A^T and d = xi' - B xi (b = A^T xi' is the
    body-frame velocity the autonomy test reads).

    Parameters
    ----------
    motion : TimeMotion
        sigma_t(x) = xi(t) + A(t) x.

    Returns
    -------
    SweepField
        ``B``, ``b``, ``d`` and ``Omega`` as functions of an (m,) array of times ((m, n, n)
        and (m, n) arrays); calling it at (p, n) points and one time gives the (p, n)
        velocities; ``symbolic`` holds the exact (B, b, d) where the motion is exact.

    Raises
    ------
    MotionError
        B = A'A^T is not skew-symmetric at a sample time: the motion is not rigid.

    Examples
    --------
    >>> import sympy as sp
    >>> from swept.sde import symbolic_motion
    >>> t = sp.Symbol("t")
    >>> c, s = sp.cos(sp.pi * t / 2), sp.sin(sp.pi * t / 2)
    >>> motion = symbolic_motion([[c, -s, 0], [s, c, 0], [0, 0, 1]], [0, 0, t])  # a screw
    >>> import numpy as np
    >>> from swept.sde import sweep_field
    >>> field = sweep_field(motion)
    >>> print(field.equation)
    x' = B(t) x + d(t),  B(t) = [[0, -pi/2, 0], [pi/2, 0, 0], [0, 0, 0]],  d(t) = [0, 0, 1]
    >>> field(np.array([[1.0, 0.0, 0.0]]), 0.0).round(6)
    array([[0.      , 1.570796, 1.      ]])
    """
    symbolic = None
    if motion.symbolic is not None:
        a, xi = (sp.Matrix(m) for m in motion.symbolic)
        da, dxi = a.diff(T), xi.diff(T)
        b_mat = (da * a.T).applyfunc(sp.simplify)
        b_vec = (a.T * dxi).applyfunc(sp.simplify)
        d_vec = (dxi - b_mat * xi).applyfunc(sp.simplify)
        symbolic = tuple(sp.ImmutableMatrix(m) for m in (b_mat, b_vec, d_vec))
        big_b, small_b, d = (time_curve(m) for m in (b_mat, b_vec, d_vec))
    else:

        def big_b(t):
            return motion.rotation_rate(t) @ _transpose(motion.rotation(t))

        def small_b(t):
            return np.einsum("...ji,...j->...i", motion.rotation(t), motion.velocity(t))

        def d(t):
            xi = motion.translation(t)
            return motion.velocity(t) - np.einsum("...ij,...j->...i", big_b(t), xi)

    def omega(t):
        a = motion.rotation(t)
        return _transpose(a) @ big_b(t) @ a

    samples = big_b(CHECK_TIMES)
    skew = float(np.abs(samples + _transpose(samples)).max())
    scale = 1.0 + float(np.abs(samples).max())
    if skew > max(1e-6, 100 * motion.tolerance) * scale:
        raise MotionError(
            f"{motion.label}: not a rigid motion: B = A'A^T is not skew-symmetric "
            f"(|B + B^T| = {skew:.3g})"
        )
    return SweepField(motion, big_b, small_b, d, omega, symbolic, skew)
