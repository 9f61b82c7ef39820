"""Trajectories of the SDE against the closed-form flow sigma_t(x0)."""

from __future__ import annotations

import numpy as np
import pytest

from swept.sde import integrate_frame, sweep_field, trajectories
from swept.sde.flow import METHODS

POINTS = np.random.default_rng(3).normal(size=(40, 3))


@pytest.mark.parametrize("isometric", [True, False])
def test_dop853_tight_tolerance_matches_exact_flow(general, isometric):
    result = trajectories(
        sweep_field(general),
        POINTS,
        51,
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
        isometric=isometric,
    )
    assert result.error < 1e-8
    assert np.allclose(result.positions[0], POINTS)


@pytest.mark.parametrize("method", METHODS)
def test_every_method_converges(twist, method):
    result = trajectories(
        sweep_field(twist), POINTS[:10], 21, method=method, rtol=1e-9, atol=1e-11, isometric=False
    )
    assert result.error < 1e-5
    assert result.nfev > 0


def test_planar_paper_example(paper_example):
    points = np.array([[0.0, 0.0], [1.0, 2.0]])
    result = trajectories(sweep_field(paper_example), points, 11, rtol=1e-12, atol=1e-12)
    assert result.error < 1e-9


def test_isometric_path_keeps_distances(general):
    a, xi, _ = integrate_frame(sweep_field(general), np.linspace(0, 1, 11))
    assert np.allclose(np.swapaxes(a, 1, 2) @ a, np.eye(3), atol=1e-14)
    moved = trajectories(sweep_field(general), POINTS, 11).positions
    d0 = np.linalg.norm(POINTS[0] - POINTS[1])
    assert np.allclose(np.linalg.norm(moved[:, 0] - moved[:, 1], axis=1), d0, atol=1e-12)


def test_unknown_method_is_an_error(twist):
    with pytest.raises(ValueError, match="method"):
        trajectories(sweep_field(twist), POINTS[:2], 3, method="Euler")
