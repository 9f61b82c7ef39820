"""SVF, SDE and Theorem 3.2: autonomy, symbolic and numeric."""

from __future__ import annotations

import numpy as np
import sympy as sp
from scipy.linalg import expm

from swept.sde import (
    autonomy_of,
    callable_motion,
    planar_time_change,
    sweep_field,
    symbolic_motion,
)
from swept.sde.motion import T

TIMES = np.linspace(0, 1, 9)


def test_paper_example_is_not_autonomous(paper_example):
    field = sweep_field(paper_example)
    big_b, b, d = field.symbolic
    assert big_b == sp.Matrix([[0, -1], [1, 0]])
    assert sp.simplify(b - sp.Matrix([sp.cos(T), -sp.sin(T)])) == sp.zeros(2, 1)
    verdict = autonomy_of(field)
    assert not verdict.autonomous and verdict.method == "symbolic"
    assert "A^T xi'" in verdict.reason


def test_paper_example_numeric_verdict_agrees(paper_example):
    motion = callable_motion(
        lambda t: np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]]),
        lambda t: np.array([t, 0.0]),
    )
    verdict = autonomy_of(sweep_field(motion))
    assert not verdict.autonomous and verdict.method == "numeric"


def test_svf_is_the_velocity_of_the_flow(general):
    field = sweep_field(general)
    x0 = np.array([[0.3, -1.0, 2.0], [1.0, 1.0, 1.0]])
    h = 1e-6
    for t in (0.2, 0.7):
        moving = general.apply(x0, t)
        velocity = (general.apply(x0, t + h) - general.apply(x0, t - h)) / (2 * h)
        assert np.allclose(field(moving, t), velocity, atol=1e-7)
    assert field.skew_error < 1e-12


def test_theorem_3_2_autonomous_sweeps(twist):
    """(ii) B, b constant <=> (iii) A = exp(tB), xi' = exp(tB) b <=> (iv) x' = Bx + b."""
    field = sweep_field(twist)
    verdict = autonomy_of(field)
    assert verdict.autonomous and verdict.method == "symbolic"
    for t in TIMES:
        a, _ = twist.frame(t)
        assert np.allclose(a, expm(t * verdict.B))
        assert np.allclose(twist.velocity(np.array([t]))[0], expm(t * verdict.B) @ verdict.b)
        assert np.allclose(field.d(np.array([t]))[0], verdict.b)


def test_pure_translations_and_rotations_are_autonomous():
    assert autonomy_of(sweep_field(symbolic_motion(sp.eye(3), [T, 2 * T, -T]))).autonomous
    rotation = symbolic_motion(
        sp.rot_ccw_axis3(3 * T)[:2, :2],
        sp.Matrix([1, 1]) - sp.rot_ccw_axis3(3 * T)[:2, :2] * sp.Matrix([1, 1]),
    )
    assert autonomy_of(sweep_field(rotation)).autonomous


def test_planar_change_of_time_makes_rotation_autonomous():
    """alpha = t^2 + t: with dtau/dt = alpha', y = x - xi solves dy/dtau = J y."""
    alpha = T**2 + T
    motion = symbolic_motion(sp.rot_ccw_axis3(alpha)[:2, :2], [sp.sin(T), T])
    field = sweep_field(motion)
    change = planar_time_change(field)
    assert change.rate == "2*t + 1" and change.intervals == ((0.0, 1.0),)
    assert np.isclose(change.total, 2.0)
    x0 = np.array([[1.0, 0.5]])
    h = 1e-6
    for t in (0.1, 0.5, 0.9):
        y = lambda s: motion.apply(x0, s)[0] - motion.frame(s)[1]  # noqa: E731
        dy_dtau = (y(t + h) - y(t - h)) / (2 * h) / (2 * t + 1)
        assert np.allclose(dy_dtau, np.array([[0, -1], [1, 0]]) @ y(t), atol=1e-6)
        assert np.isclose(change.alpha(np.array(t)), t**2 + t)


def test_change_of_time_splits_where_alpha_prime_vanishes():
    field = sweep_field(symbolic_motion(sp.rot_ccw_axis3(sp.sin(6 * T))[:2, :2], [0, 0]))
    intervals = planar_time_change(field).intervals
    assert len(intervals) == 3
    assert np.allclose([intervals[0][1], intervals[1][1]], [np.pi / 12, np.pi / 4], atol=1e-3)
