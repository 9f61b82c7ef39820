"""The inverse problem (docs/method.md §10): the motion, and so the SDE, from tracked markers.

A base point x0 of the object and n - 1 points on mutually orthogonal lines through it are
tracked at times t_0 < ... < t_m. In body coordinates they are q_0 = 0 and q_i = l_i e_i, with
the arm lengths l_i averaged over all times. At each t_k the pose (R_k, T_k) minimising
sum_i |R q_i + T - p_i(t_k)|^2 is orthogonal Procrustes (Kabsch): R_k is the rotation nearest
to sum_i (p_i - p_mean)(q_i - q_mean)^T and T_k = p_mean - R_k q_mean, the least-squares
answer under noise. The poses are interpolated (by default the quaternion cubic spline,
fourth order, rather than scipy's RotationSpline, second order at the ends; a cubic spline
for xi; see :mod:`swept.sde.keyframes`) and re-based, sigma_t = pose_t o pose_0^-1, giving
xi(t), A(t), their derivatives and the SDE; the partition is refined in
:func:`convergence_study`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from swept.errors import MotionError
from swept.sde.field import sweep_field
from swept.sde.keyframes import checked_times, keyframe_motion
from swept.sde.motion import TimeMotion
from swept.sde.rotations import nearest_rotation
from swept.sde.table import read_table

ANGLE_TOL_DEG = 2.0
LAYOUTS = {5: "t, base x y, marker x y", 10: "t, base x y z, marker 1 x y z, marker 2 x y z"}


@dataclass(frozen=True, eq=False)
class MarkerFit:
    """The recovered motion with what the fit measured."""

    motion: TimeMotion
    lengths: np.ndarray
    angle_deg: float | None
    residual_rms: float
    samples: int

    def __str__(self) -> str:
        angle = (
            "" if self.angle_deg is None else f", angle between the lines {self.angle_deg:.3f} deg"
        )
        return (
            f"{self.samples} marker samples, arm lengths {np.round(self.lengths, 6).tolist()}"
            f"{angle}, Procrustes residual rms {self.residual_rms:.3g}"
        )


def fit_markers(
    times: np.ndarray,
    base: np.ndarray,
    markers: np.ndarray,
    *,
    interpolation: str = "quaternion",
    angle_tol_deg: float = ANGLE_TOL_DEG,
    label: str = "<markers>",
) -> MarkerFit:
    """Recover sigma_t from base positions (k, n) and markers (k, n - 1, n) at ``times``."""
    times = checked_times(times, label, "marker samples")
    base, markers = np.asarray(base, dtype=float), np.asarray(markers, dtype=float)
    k, n = base.shape
    if n not in (2, 3) or markers.shape != (k, n - 1, n):
        raise MotionError(f"{label}: need a base point and {n - 1} marker(s) per time in {n}-D")
    arms = markers - base[:, None, :]
    lengths = np.linalg.norm(arms, axis=-1).mean(axis=0)
    scale = float(np.abs(base).max() + lengths.max())
    if lengths.min() <= 1e-9 * scale:
        raise MotionError(f"{label}: marker {int(lengths.argmin()) + 1} sits on the base point")
    angle = None
    if n == 3:
        cosine = np.einsum("ki,ki->k", arms[:, 0], arms[:, 1]) / np.prod(
            np.linalg.norm(arms, axis=-1), axis=1
        )
        angle = float(np.degrees(np.arccos(np.clip(np.median(cosine), -1.0, 1.0))))
        if abs(angle - 90.0) > angle_tol_deg:
            raise MotionError(
                f"{label}: markers not on orthogonal lines: the lines through the base point "
                f"meet at {angle:.3f} degrees (median over {k} times), not 90"
            )
    body = np.vstack([np.zeros(n), lengths[:, None] * np.eye(n)[: n - 1]])
    world = np.concatenate([base[:, None, :], markers], axis=1)
    q = body - body.mean(axis=0)
    p = world - world.mean(axis=1, keepdims=True)
    rotations, _ = nearest_rotation(np.einsum("kia,ib->kab", p, q))
    positions = world.mean(axis=1) - rotations @ body.mean(axis=0)
    fitted = positions[:, None, :] + np.einsum("kab,ib->kia", rotations, body)
    residual = float(np.sqrt(np.mean(np.sum((fitted - world) ** 2, axis=-1))))
    motion = keyframe_motion(times, positions, rotations, interpolation=interpolation, label=label)
    tolerance = _tolerance(motion, times, positions, rotations, interpolation)
    return MarkerFit(replace(motion, tolerance=tolerance), lengths, angle, residual, k)


def _tolerance(motion, times, positions, rotations, interpolation) -> float:
    """How far B(t), b(t) of the fit may be off, relative to their size.

    Estimated as the difference from the fit on every other sample (the end kept), which
    carries both the interpolation error and the noise amplified by differentiation.
    """
    if len(times) < 3:
        return motion.tolerance
    keep = np.unique(np.append(np.arange(0, len(times), 2), len(times) - 1))
    coarse = keyframe_motion(
        times[keep], positions[keep], rotations[keep], interpolation=interpolation
    )
    fine, rough = sweep_field(motion), sweep_field(coarse)
    grid = np.linspace(0.0, 1.0, 129)
    big, small = fine.B(grid), fine.b(grid)
    gap = max(np.abs(big - rough.B(grid)).max(), np.abs(small - rough.b(grid)).max())
    scale = 1.0 + np.abs(big).max() + np.abs(small).max()
    return max(motion.tolerance, 2.0 * float(gap) / scale)


def load_markers(path: str | Path, interpolation: str = "quaternion") -> MarkerFit:
    """A marker CSV: t, then the base point, then the n - 1 markers (see :data:`LAYOUTS`)."""
    data, _ = read_table(path, LAYOUTS)
    n = 2 if data.shape[1] == 5 else 3
    points = data[:, 1:].reshape(len(data), n, n)
    return fit_markers(
        data[:, 0], points[:, 0], points[:, 1:], interpolation=interpolation, label=str(path)
    )


def markers_of(
    motion: TimeMotion,
    times: np.ndarray,
    base_point: np.ndarray,
    axes: np.ndarray,
    noise: float = 0.0,
    seed: int = 0,
) -> tuple[np.ndarray, np.ndarray]:
    """Synthetic markers: sigma_t of x0 and of x0 + axes[i], with Gaussian noise of sd ``noise``."""
    points = np.vstack([base_point, np.asarray(base_point) + np.asarray(axes)])
    tracked = motion.apply(points, np.asarray(times, dtype=float))
    tracked = tracked + np.random.default_rng(seed).normal(scale=noise, size=tracked.shape)
    return tracked[:, 0], tracked[:, 1:]


@dataclass(frozen=True, eq=False)
class ConvergenceStudy:
    """Max errors of the recovered A, xi, B, b over [0, 1] per partition, and fitted orders."""

    intervals: tuple[int, ...]
    errors: dict[str, tuple[float, ...]]
    orders: dict[str, float]

    def __str__(self) -> str:
        rows = [f"{'m':>6} " + " ".join(f"{name:>10}" for name in self.errors)]
        for i, m in enumerate(self.intervals):
            rows.append(f"{m:>6} " + " ".join(f"{e[i]:10.3g}" for e in self.errors.values()))
        rows.append("order  " + " ".join(f"{o:10.2f}" for o in self.orders.values()))
        return "\n".join(rows)


def convergence_study(
    motion: TimeMotion,
    base_point: np.ndarray,
    axes: np.ndarray,
    intervals: tuple[int, ...] = (8, 16, 32, 64),
    noise: float = 0.0,
    interpolation: str = "quaternion",
) -> ConvergenceStudy:
    """Recover ``motion`` from markers at m + 1 equal times, for each m.

    The order is the least-squares slope -d log(error) / d log(m).
    """
    grid = np.linspace(0.0, 1.0, 401)
    truth = sweep_field(motion)
    exact = (*motion.frame(grid), truth.B(grid), truth.b(grid))
    errors: dict[str, list[float]] = {"A": [], "xi": [], "B": [], "b": []}
    for m in intervals:
        times = np.linspace(0.0, 1.0, m + 1)
        base, markers = markers_of(motion, times, base_point, axes, noise)
        fit = fit_markers(times, base, markers, interpolation=interpolation).motion
        field = sweep_field(fit)
        got = (*fit.frame(grid), field.B(grid), field.b(grid))
        for name, e, g in zip(errors, exact, got, strict=True):
            errors[name].append(float(np.abs(e - g).max()))
    slopes = {
        name: float(-np.polyfit(np.log(intervals), np.log(values), 1)[0])
        for name, values in errors.items()
    }
    return ConvergenceStudy(tuple(intervals), {k: tuple(v) for k, v in errors.items()}, slopes)
