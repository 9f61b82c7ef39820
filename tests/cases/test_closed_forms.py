"""Each closed form against the spec it belongs to.

Volume: uniform points in the exact bounding box, classified by the membership test; the hit
fraction times the box volume estimates V with standard error ``box sqrt(p (1 - p) / n)``.
Agreement within 4 standard errors checks the spec, the formula and the membership test at
once (a wrong formula, or membership wrong on more than ~1 % of V, fails).
"""

import numpy as np
import pytest
from scipy.optimize import minimize

from cases import CASES, constants
from swept.mesh.contains import contains

SAMPLES = 20_000


@pytest.mark.parametrize("name", sorted(CASES))
def test_monte_carlo_volume_matches_the_closed_form(name):
    case = CASES[name]
    lo, hi = np.array(case.bbox)
    points = np.random.default_rng(7).uniform(lo, hi, (SAMPLES, 3))
    p = contains(case.sweep(), points).mean()
    estimate = p * case.box_volume
    error = case.box_volume * np.sqrt(p * (1 - p) / SAMPLES)
    assert abs(estimate - case.volume) < 4 * error, (estimate, case.volume, error)


@pytest.mark.parametrize("name", sorted(CASES))
def test_the_bbox_is_exact(name):
    """max of x . w over Q for w = +-e_k (best of a sample, polished) is the box's face."""
    case = CASES[name]
    sweep = case.sweep()
    q = sweep.sample(20_000)
    x = sweep.evaluate(q)
    bounds = list(zip(sweep.lower, sweep.upper, strict=True))
    faces = np.concatenate([case.bbox[1], -np.array(case.bbox[0])])
    for w, face in zip(np.vstack([np.eye(3), -np.eye(3)]), faces, strict=True):
        best = minimize(
            lambda p, w: -sweep.evaluate(p) @ w,
            q[np.argmax(x @ w)],
            args=(w,),
            jac=lambda p, w: -w @ sweep.evaluate_jacobian(p),
            bounds=bounds,
            options={"ftol": 1e-15, "gtol": 1e-12},
        )
        assert -best.fun == pytest.approx(face, abs=1e-6), w


def test_the_hollow_ball_has_its_void():
    """The lens between the two end cavities is outside; the shell around it is inside."""
    c = constants("hollow_ball")
    centre = c["d"] / 2
    points = np.array([[centre, 0, 0], [centre, 0, (c["r1"] + c["r2"]) / 2], [-c["r2"], 0, 0]])
    assert contains(CASES["hollow_ball"].sweep(), points).tolist() == [False, True, True]
