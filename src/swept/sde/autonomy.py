"""Autonomy, Theorem 3.2 (ii): the SDE is autonomous iff B = A'A^T and b = A^T xi' are constant.

Then A(t) = exp(tB), xi' = exp(tB) b and the SDE is x' = Bx + b (Theorem 3.2 (iii), (iv)).
Symbolically the test is dB/dt = 0 and d(A^T xi')/dt = 0 after simplification; a derivative
that does not simplify to 0 but vanishes at every sample time leaves the verdict to the
numeric test, which compares B(t), b(t) at sample times with their mean.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from swept.sde.field import SweepField
from swept.sde.motion import T, time_curve

SAMPLES = np.linspace(0.0, 1.0, 65)


@dataclass(frozen=True, eq=False)
class Autonomy:
    """The verdict; for an autonomous sweep the constant B and b of x' = Bx + b."""

    autonomous: bool
    method: str
    deviation: float
    reason: str
    B: np.ndarray | None = None
    b: np.ndarray | None = None

    def __str__(self) -> str:
        verdict = "autonomous" if self.autonomous else "not autonomous"
        return f"{verdict} ({self.method}): {self.reason}"


def _numeric(field: SweepField, tol: float, method: str) -> Autonomy:
    big_b, small_b = field.B(SAMPLES), field.b(SAMPLES)
    mean_big, mean_small = big_b.mean(axis=0), small_b.mean(axis=0)
    dev_big = np.abs(big_b - mean_big).max(axis=(1, 2))
    dev_small = np.abs(small_b - mean_small).max(axis=1)
    scale = 1.0 + np.abs(mean_big).max() + np.abs(mean_small).max()
    deviation = float(max(dev_big.max(), dev_small.max()))
    if deviation <= tol * scale:
        return Autonomy(
            True,
            method,
            deviation,
            f"B(t) and b(t) constant within {deviation:.2g} over 65 times in [0, 1]",
            mean_big,
            mean_small,
        )
    which, k = (
        ("B", int(dev_big.argmax()))
        if dev_big.max() >= dev_small.max()
        else (
            "b = A^T xi'",
            int(dev_small.argmax()),
        )
    )
    return Autonomy(
        False,
        method,
        deviation,
        f"{which} varies: off its mean by {deviation:.3g} at t = {SAMPLES[k]:.3g}",
    )


def autonomy_of(field: SweepField, tol: float | None = None) -> Autonomy:
    """Theorem 3.2 (ii), symbolic where the field is, numeric with tolerance ``tol`` otherwise.

    The sweep is autonomous (its SDE x' = Bx + b has constant coefficients, a screw motion)
    exactly when B(t) and b(t) = A^T xi' are constant.

    Parameters
    ----------
    field : SweepField
        What :func:`~swept.sde.sweep_field` returns.
    tol : float, optional
        How far B and b may vary and still count as constant (default the motion's
        ``tolerance``).

    Returns
    -------
    Autonomy
        ``autonomous``, ``method`` ("symbolic" or "numeric"), the ``deviation`` found, the
        ``reason`` in words, and the constant (n, n) ``B`` and (n,) ``b`` when autonomous.

    Examples
    --------
    >>> import sympy as sp
    >>> from swept.sde import symbolic_motion
    >>> t = sp.Symbol("t")
    >>> c, s = sp.cos(sp.pi * t / 2), sp.sin(sp.pi * t / 2)
    >>> motion = symbolic_motion([[c, -s, 0], [s, c, 0], [0, 0, 1]], [0, 0, t])  # a screw
    >>> from swept.sde import autonomy_of, sweep_field
    >>> autonomy = autonomy_of(sweep_field(motion))
    >>> print(autonomy)
    autonomous (symbolic): dB/dt = 0 and d(A^T xi')/dt = 0
    >>> autonomy.b
    array([0., 0., 1.])
    """
    tol = field.motion.tolerance if tol is None else tol
    if field.symbolic is None:
        return _numeric(field, tol, "numeric")
    big_b, small_b, _ = field.symbolic
    derivatives = {
        "dB/dt": big_b.diff(T).applyfunc(sp.simplify),
        "d(A^T xi')/dt": small_b.diff(T).applyfunc(sp.simplify),
    }
    nonzero = {name: m for name, m in derivatives.items() if any(e != 0 for e in m)}
    if not nonzero:
        constant = field.B(np.zeros(1))[0], field.b(np.zeros(1))[0]
        return Autonomy(True, "symbolic", 0.0, "dB/dt = 0 and d(A^T xi')/dt = 0", *constant)
    for name, m in nonzero.items():
        values = time_curve(m)(SAMPLES)
        k = int(np.abs(values).reshape(len(SAMPLES), -1).max(axis=1).argmax())
        if np.abs(values[k]).max() > tol:
            shown = [str(e) for e in m if e != 0][0]
            return Autonomy(
                False,
                "symbolic",
                float(np.abs(values[k]).max()),
                f"{name} != 0 (an entry is {shown}; {np.abs(values[k]).max():.3g} at "
                f"t = {SAMPLES[k]:.3g})",
            )
    return _numeric(field, tol, "numeric (symbolic simplification inconclusive)")
