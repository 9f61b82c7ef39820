"""The inverse problem: the motion from noisy markers, and the convergence order."""

from __future__ import annotations

import numpy as np
import pytest

from swept.errors import SpecError
from swept.sde import (
    analyze_time_motion,
    convergence_study,
    fit_markers,
    load_markers,
    markers_of,
    sweep_field,
)

BASE = np.array([2.0, 1.0, 0.5])
ARMS = 0.5 * np.array([[1.0, 0.0, 0.0], [0.0, 0.6, 0.8]])
GRID = np.linspace(0, 1, 201)


def test_noisy_markers_of_a_twist(twist):
    """Noise sd 1e-4 on arms of 0.5, 41 times: B within 0.1, b within 0.3 (|B|, |b| ~ 2 pi),
    and the axis (direction within 1e-3, point within 1e-3) and pitch (within 1e-2)."""
    times = np.linspace(0, 1, 41)
    base, markers = markers_of(twist, times, BASE, ARMS, noise=1e-4, seed=7)
    fit = fit_markers(times, base, markers)
    assert fit.residual_rms < 3e-4 and abs(fit.angle_deg - 90) < 0.1
    field, truth = sweep_field(fit.motion), sweep_field(twist)
    assert np.abs(field.B(GRID) - truth.B(GRID)).max() < 0.1
    assert np.abs(field.b(GRID) - truth.b(GRID)).max() < 0.3
    entry = analyze_time_motion(fit.motion)
    assert entry.autonomy.autonomous and entry.kind == "twist"
    assert np.allclose(entry.screw.axis_direction, [0, 0, 1], atol=1e-3)
    assert np.allclose(entry.screw.axis_point[:2], [1, 0], atol=1e-3)
    assert abs(entry.screw.pitch - 0.3) < 1e-2


def test_convergence_order_noise_free(general):
    """Quaternion + cubic splines: A and xi converge at order ~4, B and b at ~3."""
    study = convergence_study(general, BASE, ARMS, intervals=(8, 16, 32, 64))
    assert study.orders["A"] > 3.5 and study.orders["xi"] > 3.5
    assert study.orders["B"] > 2.5 and study.orders["b"] > 2.5
    assert study.errors["A"][-1] < 1e-6


def test_rotation_spline_converges_at_second_order(general):
    study = convergence_study(general, BASE, ARMS, (8, 16, 32), interpolation="spline")
    assert 1.7 < study.orders["A"] < 2.5


def test_planar_markers(paper_example):
    times = np.linspace(0, 1, 21)
    base, markers = markers_of(paper_example, times, np.array([0.5, 0.0]), np.array([[0, 1.0]]))
    fit = fit_markers(times, base, markers)
    assert fit.angle_deg is None
    entry = analyze_time_motion(fit.motion)
    assert not entry.autonomy.autonomous


def test_markers_not_on_orthogonal_lines(twist):
    times = np.linspace(0, 1, 11)
    skew = np.array([[0.5, 0.0, 0.0], [0.3, 0.4, 0.0]])
    base, markers = markers_of(twist, times, BASE, skew)
    with pytest.raises(SpecError, match="not on orthogonal lines.*53.130 degrees"):
        fit_markers(times, base, markers)


def test_marker_csv(tmp_path, twist):
    times = np.linspace(0, 1, 21)
    base, markers = markers_of(twist, times, BASE, ARMS)
    rows = np.column_stack([times, base, markers.reshape(len(times), -1)])
    path = tmp_path / "markers.csv"
    np.savetxt(path, rows, delimiter=",", header="t,x0,y0,z0,x1,y1,z1,x2,y2,z2", comments="")
    fit = load_markers(path)
    assert fit.samples == 21 and np.allclose(fit.lengths, [0.5, 0.5])
    np.savetxt(path, rows[::-1], delimiter=",")
    with pytest.raises(SpecError, match="times not increasing"):
        load_markers(path)
