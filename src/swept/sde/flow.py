"""Trajectories: integrating the SDE x' = B(t) x + d(t) with scipy's solve_ivp (docs/method.md §10).

All points go into one system, the right-hand side evaluated for every point at once. The flow
is an isometry, so the *isometric path* integrates only the frame, the n + 1 points 0, e_1..e_n
(giving xi(t) and the columns of A(t), re-projected onto SO(n)), and then moves every point
rigidly, x(t) = xi(t) + A(t) x0: the cost no longer grows with the number of points' ODEs.
Either way the result is compared with the exact flow sigma_t(x0) of the motion.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import cast

import numpy as np
import scipy.sparse as sps
from scipy.integrate import solve_ivp

from swept.errors import ArgumentError, MotionError
from swept.sde.field import SweepField
from swept.sde.motion import move
from swept.sde.rotations import nearest_rotation

METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")
IMPLICIT = ("Radau", "BDF")


@dataclass(frozen=True, eq=False)
class Trajectories:
    """positions[k, i] = x_i(times[k]); error = max |x_i(t_k) - sigma_t(x_i(0))|."""

    times: np.ndarray
    positions: np.ndarray
    method: str
    isometric: bool
    nfev: int
    error: float

    def __str__(self) -> str:
        path = "isometric (frame) path" if self.isometric else "every point integrated"
        m, p, _ = self.positions.shape
        return (
            f"{p} points at {m} times, {self.method}, {path}: {self.nfev} field evaluations, "
            f"max error vs the exact flow {self.error:.3g}"
        )


def integrate_points(
    field: SweepField,
    points: np.ndarray,
    times: np.ndarray,
    method: str = "DOP853",
    rtol: float = 1e-10,
    atol: float = 1e-12,
) -> tuple[np.ndarray, int]:
    """Solve x' = X_sigma(x, t), x(0) = points, for all points in one vectorised system.

    Returns the (m, p, n) positions at ``times`` and the number of field evaluations. The
    implicit methods get the exact Jacobian, block-diagonal I_p (x) B(t); LSODA is told the
    band (n - 1 either side) so its finite-difference Jacobian stays cheap.
    """
    if method not in METHODS:
        raise ArgumentError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    points = np.asarray(points, dtype=float)
    p, n = points.shape
    times = np.asarray(times, dtype=float)

    def rhs(t, y):
        return field(y.reshape(p, n), t).ravel()

    options = {}
    if method in IMPLICIT:
        options["jac"] = lambda t, y: sps.kron(sps.eye(p), field.B(np.array([t]))[0], "csr")
    elif method == "LSODA":
        options.update(lband=n - 1, uband=n - 1)
    span = (min(0.0, times.min()), max(times.max(), 0.0))
    sol = solve_ivp(
        rhs, span, points.ravel(), method=method, t_eval=times, rtol=rtol, atol=atol, **options
    )
    if not sol.success:
        raise MotionError(f"solve_ivp ({method}) failed: {sol.message}")
    return sol.y.T.reshape(len(times), p, n), int(sol.nfev)


def integrate_frame(
    field: SweepField, times: np.ndarray, method: str = "DOP853", **tolerances: float
) -> tuple[np.ndarray, np.ndarray, int]:
    """(A(t_k), xi(t_k), nfev) from the SDE alone: the flow of 0, e_1..e_n, A put back on SO(n)."""
    n = field.dim
    frame, nfev = integrate_points(
        field, np.vstack([np.zeros(n), np.eye(n)]), times, method, **tolerances
    )
    xi = frame[:, 0]
    a, _ = nearest_rotation(np.swapaxes(frame[:, 1:] - xi[:, None], -1, -2))
    return a, xi, nfev


def flow_error(field: SweepField, points: np.ndarray, times: np.ndarray, positions) -> float:
    """max |positions - sigma_t(points)|, one time at a time to keep memory flat."""
    a, xi = field.motion.frame(times)
    return float(
        max(np.abs(positions[k] - (xi[k] + points @ a[k].T)).max() for k in range(len(times)))
    )


def trajectories(
    field: SweepField,
    points: np.ndarray,
    times: np.ndarray | int = 101,
    *,
    method: str = "DOP853",
    rtol: float = 1e-10,
    atol: float = 1e-12,
    isometric: bool = True,
) -> Trajectories:
    """Move ``points`` (p, n) along the SDE to ``times`` (an array, or a count on [0, 1]).

    Parameters
    ----------
    field : SweepField
        The sweep vector field (:func:`~swept.sde.sweep_field`).
    points : (p, n) float array
        The starting points, at t = 0.
    times : (m,) float array or int, default 101
        Where to report the positions; a count is that many times evenly on [0, 1].
    method : str, default "DOP853"
        A :func:`scipy.integrate.solve_ivp` method.
    rtol, atol : float
        The integrator's tolerances.
    isometric : bool, default True
        Integrate the frame (0, e_1, ..., e_n) and move the points with it, kept rigid;
        False integrates every point.

    Returns
    -------
    Trajectories
        ``positions`` (m, p, n) at ``times``, the field evaluations used, and ``error``,
        the largest distance from the motion's own sigma_t(points).

    Raises
    ------
    ArgumentError
        ``method`` is not a solve_ivp method.
    MotionError
        The integrator failed.

    Examples
    --------
    >>> import sympy as sp
    >>> from swept.sde import symbolic_motion
    >>> t = sp.Symbol("t")
    >>> c, s = sp.cos(sp.pi * t / 2), sp.sin(sp.pi * t / 2)
    >>> motion = symbolic_motion([[c, -s, 0], [s, c, 0], [0, 0, 1]], [0, 0, t])  # a screw
    >>> import numpy as np
    >>> from swept.sde import sweep_field, trajectories
    >>> paths = trajectories(sweep_field(motion), np.array([[1.0, 0.0, 0.0]]), times=5)
    >>> paths.positions.shape
    (5, 1, 3)
    >>> paths.positions[-1].round(9) + 0.0, paths.error < 1e-9
    (array([[0., 1., 1.]]), True)
    """
    # np.isscalar narrows to numpy's scalar types: a scalar times here is the count
    times = (
        np.linspace(0.0, 1.0, cast(int, times)) if np.isscalar(times) else np.asarray(times, float)
    )
    points = np.asarray(points, dtype=float)
    if isometric:
        a, xi, nfev = integrate_frame(field, times, method, rtol=rtol, atol=atol)
        positions = move(a, xi, points)
    else:
        positions, nfev = integrate_points(field, points, times, method, rtol, atol)
    error = flow_error(field, points, times, positions)
    return Trajectories(times, positions, method, isometric, nfev, error)
