"""Motions of time: sigma_t(x) = xi(t) + A(t) x on t in [0, 1], A(t) in SO(n), n = 2, 3.

The paper (Blackmore and Leu) asks sigma_0 = identity. A motion that starts elsewhere is re-based to
sigma_t o sigma_0^-1, which moves sigma_0(M) instead of M; the placement sigma_0 is kept in
``start`` and the re-basing is said in ``notes``. Every motion is numeric (vectorised over t);
one that came from formulas also keeps its exact A(t), xi(t) in the symbol :data:`T`, from
which the sweep vector field and the autonomy test are derived symbolically.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np
import sympy as sp

from swept.errors import MotionError
from swept.lambdified import vectorise
from swept.model import Sweep
from swept.model.motions import composed

T = sp.Symbol("t", real=True)
RIGID_TOL = 1e-8
FD_STEP = 1e-3
CHECK_TIMES = np.linspace(0.0, 1.0, 17)

Curve = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True, eq=False)
class TimeMotion:
    """sigma_t(x) = xi(t) + A(t) x; the curves map an (m,) array of times to A, xi, A', xi'.

    ``symbolic`` is (A(t), xi(t)) as exact matrices in :data:`T` where known. ``tolerance`` is
    the size below which a quantity derived from this motion counts as zero (tight for exact
    motions, looser for finite differences and fitted data).
    """

    dim: int
    rotation: Curve
    translation: Curve
    rotation_rate: Curve
    velocity: Curve
    label: str = "motion"
    notes: tuple[str, ...] = ()
    symbolic: tuple[sp.ImmutableMatrix, sp.ImmutableMatrix] | None = None
    start: tuple[np.ndarray, np.ndarray] | None = None
    tolerance: float = 1e-9

    def frame(self, t: float | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(A(t), xi(t)) for an (m,) array of times (or one time)."""
        times = np.asarray(t, dtype=float)
        a, xi = self.rotation(np.atleast_1d(times)), self.translation(np.atleast_1d(times))
        return (a[0], xi[0]) if times.ndim == 0 else (a, xi)

    def apply(self, points: np.ndarray, t: float | np.ndarray) -> np.ndarray:
        """sigma_t(x) for (p, n) points: (m, p, n) for m times, (p, n) for one time."""
        a, xi = self.frame(t)
        if np.ndim(t) == 0:
            return move(a[None], xi[None], points)[0]
        return move(a, xi, points)

    def placed(self, points: np.ndarray) -> np.ndarray:
        """The object this motion moves: sigma_0(M) of the original motion (M if not re-based)."""
        points = np.asarray(points, dtype=float)
        if self.start is None:
            return points
        a0, xi0 = self.start
        return xi0 + points @ a0.T

    def __str__(self) -> str:
        body = f"{self.dim}-D motion {self.label}"
        if self.symbolic is not None:
            a, xi = self.symbolic
            body += f": A(t) = {a.tolist()}, xi(t) = {list(xi)}"
        return body


def move(a: np.ndarray, xi: np.ndarray, points: np.ndarray) -> np.ndarray:
    """xi_k + A_k x for frames (m, n, n), (m, n) and points (p, n): an (m, p, n) view.

    One matrix product (p, n) x (n, m n) rather than m small ones: the work is writing the
    result, so it runs at memory speed.
    """
    points = np.asarray(points, dtype=float)
    m, n = xi.shape
    flat = points @ a.reshape(m * n, n).T
    flat += xi.reshape(-1)
    return flat.reshape(len(points), m, n).swapaxes(0, 1)


def time_curve(matrix: sp.Matrix) -> Curve:
    """Lambdify a matrix of expressions in T once; the result is vectorised over times."""
    flat = vectorise(list(matrix), (T,))
    shape = (matrix.rows,) if matrix.cols == 1 else matrix.shape

    def evaluate(t: np.ndarray) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        return flat(t[..., None]).reshape(t.shape + shape)

    return evaluate


def _rebase(a, xi, a0, xi0):
    """sigma_t o sigma_0^-1: (A A0^T, xi - A A0^T xi0); applied to (A', xi') it gives the rates.

    Works on SymPy matrices and on stacked NumPy arrays alike.
    """
    r = a @ a0.T
    return r, xi - r @ xi0


def _rebase_note(a0: np.ndarray, xi0: np.ndarray) -> str:
    return (
        f"sigma_0 is not the identity (A(0) = {np.round(a0, 6).tolist()}, "
        f"xi(0) = {np.round(xi0, 6).tolist()}): re-based to sigma_t o sigma_0^-1, "
        "which moves sigma_0(M)"
    )


def _is_identity(a0: np.ndarray, xi0: np.ndarray) -> bool:
    return bool(np.abs(a0 - np.eye(len(a0))).max() <= 1e-12 and np.abs(xi0).max() <= 1e-12)


def check_rigid(motion: TimeMotion) -> TimeMotion:
    """A(t) must be a rotation (A^T A = I, det A = 1) on [0, 1]; checked at sample times."""
    a = motion.rotation(CHECK_TIMES)
    error = np.abs(np.swapaxes(a, -1, -2) @ a - np.eye(motion.dim)).max(axis=(-2, -1))
    det = np.linalg.det(a)
    bad = np.flatnonzero((error > RIGID_TOL) | (det < 0))
    if bad.size:
        k = bad[0]
        raise MotionError(
            f"{motion.label}: not a rigid motion: |A^T A - I| = {error[k]:.3g}, "
            f"det A = {det[k]:.3g} at t = {CHECK_TIMES[k]:.3g}"
        )
    return motion


def rebased(motion: TimeMotion) -> TimeMotion:
    """The motion with sigma_0 = identity (itself if it already is), saying so in its notes."""
    a0, xi0 = motion.frame(0.0)
    if _is_identity(a0, xi0):
        return motion
    notes = (*motion.notes, _rebase_note(a0, xi0))
    if motion.symbolic is not None:
        a, xi = (sp.Matrix(m) for m in motion.symbolic)
        a, xi = _rebase(a, xi, a.subs(T, 0), xi.subs(T, 0))
        result = symbolic_motion(a, xi, label=motion.label, notes=notes, rebase=False)
    else:

        def rotation(t):
            return _rebase(motion.rotation(t), motion.translation(t), a0, xi0)[0]

        def translation(t):
            return _rebase(motion.rotation(t), motion.translation(t), a0, xi0)[1]

        def rotation_rate(t):
            return _rebase(motion.rotation_rate(t), motion.velocity(t), a0, xi0)[0]

        def velocity(t):
            return _rebase(motion.rotation_rate(t), motion.velocity(t), a0, xi0)[1]

        result = replace(
            motion,
            rotation=rotation,
            translation=translation,
            rotation_rate=rotation_rate,
            velocity=velocity,
            notes=notes,
        )
    return replace(result, start=(a0, xi0), tolerance=motion.tolerance)


def symbolic_motion(
    rotation: sp.Matrix | Sequence,
    translation: sp.Matrix | Sequence,
    t: sp.Symbol | None = None,
    *,
    label: str = "<python>",
    notes: tuple[str, ...] = (),
    rebase: bool = True,
) -> TimeMotion:
    """A motion from exact A(t), xi(t) in the symbol ``t`` (default: their one free symbol).

    The derivatives, and so the sweep vector field, are exact too.

    Parameters
    ----------
    rotation : (n, n) sympy.Matrix or nested sequence
        A(t), a rotation for every t in [0, 1]; n = 2 or 3.
    translation : (n,) sympy.Matrix or sequence
        xi(t).
    t : sympy.Symbol, optional
        The time symbol, when the expressions hold more than one.
    label : str, default "<python>"
        The motion's name in messages and reports.
    notes : tuple of str
        Carried to the analysis's notes.
    rebase : bool, default True
        Re-base to sigma_0 = identity (the object is then taken at its t = 0 place).

    Returns
    -------
    TimeMotion
        With ``symbolic`` set to the exact (A(t), xi(t)).

    Raises
    ------
    MotionError
        A(t) is not 2x2 or 3x3, the motion depends on a symbol besides t, or A(t) is not a
        rotation at a sample time.

    Examples
    --------
    >>> import numpy as np
    >>> import sympy as sp
    >>> from swept.sde import symbolic_motion
    >>> t = sp.Symbol("t")
    >>> c, s = sp.cos(sp.pi * t / 2), sp.sin(sp.pi * t / 2)
    >>> motion = symbolic_motion([[c, -s, 0], [s, c, 0], [0, 0, 1]], [0, 0, t])  # a screw
    >>> motion.dim, motion.apply(np.array([[1.0, 0.0, 0.0]]), 1.0).round(12) + 0.0
    (3, array([[0., 1., 1.]]))
    >>> symbolic_motion([[1, t], [0, 1]], [0, 0])  # a shear
    Traceback (most recent call last):
        ...
    swept.errors.MotionError: <python>: not a rigid motion: |A^T A - I| = ...
    """
    a, xi = sp.Matrix(rotation), sp.Matrix(translation)
    if t is None:
        free = sorted(a.free_symbols | xi.free_symbols, key=str)
        t = free[0] if len(free) == 1 else T
    a = a.subs(t, T).applyfunc(sp.simplify)
    xi = xi.reshape(a.rows, 1).subs(t, T).applyfunc(sp.simplify)
    if a.rows != a.cols or a.rows not in (2, 3):
        raise MotionError(f"{label}: A(t) must be 2x2 or 3x3, got {a.rows}x{a.cols}")
    extra = (a.free_symbols | xi.free_symbols) - {T}
    if extra:
        names = ", ".join(sorted(map(str, extra)))
        raise MotionError(f"{label}: the motion depends on {names} besides t")
    motion = TimeMotion(
        dim=a.rows,
        rotation=time_curve(a),
        translation=time_curve(xi),
        rotation_rate=time_curve(a.diff(T)),
        velocity=time_curve(xi.diff(T)),
        label=label,
        notes=notes,
        symbolic=(sp.ImmutableMatrix(a), sp.ImmutableMatrix(xi)),
    )
    check_rigid(motion)
    return rebased(motion) if rebase else motion


def _stacked(f: Callable, vectorized: bool) -> Curve:
    if vectorized:
        return lambda t: np.asarray(f(np.asarray(t, dtype=float)), dtype=float)
    return lambda t: np.stack([np.asarray(f(float(s)), dtype=float) for s in np.ravel(t)]).reshape(
        np.shape(t) + np.shape(f(0.0))
    )


def _derivative(f: Curve) -> Curve:
    """Five-point central difference, error O(h^4) with h = 1e-3 (needs f just outside [0, 1])."""
    h = FD_STEP
    return lambda t: (f(t - 2 * h) - 8 * f(t - h) + 8 * f(t + h) - f(t + 2 * h)) / (12 * h)


def callable_motion(
    rotation: Callable,
    translation: Callable,
    velocity: Callable | None = None,
    rotation_rate: Callable | None = None,
    *,
    vectorized: bool = False,
    label: str = "<python>",
) -> TimeMotion:
    """A motion from Python callables of t: A(t) (n x n), xi(t) (n,), optionally xi'(t), A'(t).

    With ``vectorized`` the callables take an (m,) array of times and return stacked results.
    Missing derivatives are taken by finite differences (and the tolerance loosened to 1e-7).

    Parameters
    ----------
    rotation : callable
        t -> A(t), an (n, n) rotation; n = 2 or 3. With ``vectorized``, an (m,) array of
        times -> (m, n, n).
    translation : callable
        t -> xi(t), (n,) (or (m, n)).
    velocity, rotation_rate : callable, optional
        t -> xi'(t) and A'(t); five-point finite differences where not given (they evaluate
        the callables just outside [0, 1]).
    vectorized : bool, default False
        Whether the callables take and return arrays of times.
    label : str, default "<python>"
        The motion's name in messages and reports.

    Returns
    -------
    TimeMotion
        Re-based to sigma_0 = identity.

    Raises
    ------
    MotionError
        The shapes are not n x n and n with n = 2 or 3, or A(t) is not a rotation.

    Examples
    --------
    >>> import numpy as np
    >>> from swept.sde import callable_motion
    >>> def turn(t):
    ...     c, s = np.cos(np.pi * t / 2), np.sin(np.pi * t / 2)
    ...     return np.array([[c, -s], [s, c]])
    >>> motion = callable_motion(turn, lambda t: np.array([t, 0.0]))
    >>> motion.dim, motion.tolerance
    (2, 1e-07)
    >>> motion.apply(np.array([[1.0, 0.0]]), 1.0).round(9) + 0.0
    array([[1., 1.]])
    """
    a, xi = _stacked(rotation, vectorized), _stacked(translation, vectorized)
    a0, xi0 = a(np.zeros(1)), xi(np.zeros(1))
    dim = a0.shape[-1]
    if dim not in (2, 3) or a0.shape[-2:] != (dim, dim) or xi0.shape[-1] != dim:
        raise MotionError(f"{label}: A(t) must be n x n and xi(t) of length n, n = 2 or 3")
    da = _stacked(rotation_rate, vectorized) if rotation_rate else _derivative(a)
    dxi = _stacked(velocity, vectorized) if velocity else _derivative(xi)
    exact = rotation_rate is not None and velocity is not None
    motion = TimeMotion(dim, a, xi, da, dxi, label=label, tolerance=1e-9 if exact else 1e-7)
    return rebased(check_rigid(motion))


def _motion_parameters(sweep: Sweep, rigid: tuple[sp.Matrix, sp.Matrix]) -> list:
    symbols = rigid[0].free_symbols | rigid[1].free_symbols
    tied = sweep.domain is not None and symbols & set(sweep.domain.substitution)
    if tied:
        names = ", ".join(sorted(map(str, tied)))
        raise MotionError(
            f"{sweep.source}: constraints tie the motion parameter(s) {names} to others; "
            "the sweep differential equation needs a motion of its own parameters"
        )
    return [p for p in sweep.parameters if p.symbol in symbols]


def _time_motion(sweep: Sweep, motions: Sequence, label: str) -> TimeMotion:
    """Compose ``motions`` (first applied first) with every parameter mapped onto t."""
    a, xi = composed(motions)
    parameters = _motion_parameters(sweep, (a, xi))
    driven = {p.symbol: p.lower + (p.upper - p.lower) * T for p in parameters}
    entity = set().union(*(c.free_symbols for c in sweep.entity_point))
    shared = sorted(str(p.name) for p in parameters if p.symbol in entity)
    if shared:
        raise MotionError(
            f"{label}: parameter {', '.join(shared)} drives the entity too; "
            "a sweep moves a fixed object"
        )
    notes: tuple[str, ...] = ()
    if len(parameters) > 1:
        names = ", ".join(p.name for p in parameters)
        notes = (f"parameters {names} are driven together by t",)
    return symbolic_motion(a.subs(driven), xi.subs(driven), label=label, notes=notes)


def _describe(sweep: Sweep, motions: Sequence) -> str:
    parameters: set[str] = set()
    for motion in motions:
        parameters.update(p.name for p in _motion_parameters(sweep, motion.rigid()))
    ranges = ", ".join(
        f"{p.name} = {p.lower} + ({p.upper - p.lower}) t"
        for p in sweep.parameters
        if p.name in parameters
    )
    return ranges or "fixed"


def spec_motions(sweep: Sweep) -> tuple[TimeMotion, ...]:
    """One motion of time per motion of the spec that has a parameter (fixed ones are skipped)."""
    result = []
    for i, motion in enumerate(sweep.motions):
        if not _motion_parameters(sweep, motion.rigid()):
            continue
        label = f"{sweep.source}: motion {i + 1} ({motion.kind}, {_describe(sweep, [motion])})"
        result.append(_time_motion(sweep, [motion], label))
    return tuple(result)


def composed_motion(sweep: Sweep) -> TimeMotion | None:
    """All motions composed, where one parameter drives them (a one-parameter sweep)."""
    driving = [m for m in sweep.motions if _motion_parameters(sweep, m.rigid())]
    if len(driving) < 2 or len(_motion_parameters(sweep, composed(sweep.motions))) != 1:
        return None
    label = f"{sweep.source}: composed motion ({_describe(sweep, sweep.motions)})"
    return _time_motion(sweep, sweep.motions, label)
