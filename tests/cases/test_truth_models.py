"""The truths themselves: each spec is its model, each model's membership is right, each
number is re-derived (fast) by a second route.

- The spec's map and bounds (as swept parses them, its map only: nothing of swept's
  geometry) equal the model's at random parameters; its constraints admit what the
  model's do.
- Membership: every image point x(q) is inside (no false negative); every inverse
  kinematics solution (a redundant arm's: from its witness) maps back to its point (no
  false positive).
- Closed forms: a cheap Monte Carlo of the model's membership agrees within 4 standard
  errors. Monte Carlo truths: the estimator with fresh points, and that cheap Monte Carlo,
  agree within 4 combined standard errors.
- Exact bounding boxes: no image point outside, and each face reached (sampled, then
  polished by a local optimiser).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import minimize

from cases.truths import STALE, TRUTHS
from cases.truths.catalog import CATALOG, DIRECTORY
from cases.truths.consistency import check_spec
from cases.truths.geometry import in_range_mod
from cases.truths.models import (
    BaseRevoluteArm,
    PlanarArm,
    SRSArm,
    SurfaceArm,
    chain_point,
    plain_monte_carlo,
)

NAMES = sorted(CATALOG)
ZERO = [n for n in NAMES if isinstance(CATALOG[n].model, (PlanarArm, SurfaceArm))]
SOLID = [n for n in NAMES if n not in ZERO]
CLOSED = [n for n in SOLID if CATALOG[n].kind == "closed"]
ESTIMATED = [n for n in SOLID if CATALOG[n].kind == "estimate"]
ARMS = [n for n in NAMES if isinstance(CATALOG[n].model, BaseRevoluteArm)]
REDUNDANT = [n for n in NAMES if isinstance(CATALOG[n].model, SRSArm)]
BOXED = [n for n in NAMES if CATALOG[n].bbox is not None]


def test_the_registry_is_complete_and_fresh():
    assert STALE == [], f"run tests/cases/truths/compute.py: stale {STALE}"
    assert set(TRUTHS) == set(CATALOG)
    assert {p.stem for p in DIRECTORY.glob("*.toml")} == set(CATALOG)
    assert len(TRUTHS) >= 25
    for truth in TRUTHS.values():
        assert truth.volume >= 0 and truth.stderr >= 0 and truth.method
        assert (truth.stderr == 0) == (CATALOG[truth.name].kind == "closed")


@pytest.mark.parametrize("name", NAMES)
def test_the_spec_is_the_model(name):
    check_spec(CATALOG[name].model, CATALOG[name].spec)


@pytest.mark.parametrize("name", SOLID)
def test_every_image_point_is_inside(name):
    model = CATALOG[name].model
    points = model.point(model.sample(5000, np.random.default_rng(5)))
    assert model.contains(points).all()


@pytest.mark.parametrize("name", ARMS)
def test_every_inverse_kinematics_solution_reaches_its_point(name):
    """No false positive: each valid branch's q is within the limits (mod 2 pi for a
    revolute joint) and its forward kinematics gives the point back."""
    model = CATALOG[name].model
    lo, hi = (np.array(b) for b in model.box)
    points = np.random.default_rng(6).uniform(lo, hi, (20_000, 3))
    found = 0
    for q, ok in model.solutions(points):
        if not ok.any():
            continue
        found += int(ok.sum())
        np.testing.assert_allclose(
            chain_point(model.joints, model.tool, q[ok]), points[ok], atol=1e-9
        )
        for k, joint in enumerate(model.joints):
            if joint.kind == "R":
                assert in_range_mod(q[ok, k], *model.bounds[k]).all()
            else:
                assert (
                    (q[ok, k] >= model.bounds[k][0] - 1e-9)
                    & (q[ok, k] <= model.bounds[k][1] + 1e-9)
                ).all()
    assert found > 1000


@pytest.mark.parametrize("name", REDUNDANT)
def test_every_witness_of_a_redundant_arm_reaches_its_point(name):
    """No false positive: each point found inside gets joint values, built from its
    witness, within every limit, whose forward kinematics gives the point back."""
    model = CATALOG[name].model
    lo, hi = (np.array(b) for b in model.box)
    points = np.random.default_rng(6).uniform(lo, hi, (4000, 3))
    q, found = model.solutions(points)
    assert found.sum() > 1000
    np.testing.assert_allclose(
        chain_point(model.joints, model.tool, q[found]), points[found], atol=1e-9
    )
    for k in range(len(model.joints)):
        assert in_range_mod(q[found, k], *model.bounds[k]).all()


@pytest.mark.parametrize("name", CLOSED)
def test_the_closed_form_matches_a_monte_carlo_of_the_membership(name):
    model, truth = CATALOG[name].model, TRUTHS[name]
    count = CATALOG[name].checks
    estimate, error = plain_monte_carlo(model, count, np.random.default_rng(11))
    assert abs(estimate - truth.volume) < 4 * error, (estimate, truth.volume, error)
    second = model.estimate(count, np.random.default_rng(12))
    if second is not None:  # the estimator, where the model has one, agrees too
        assert abs(second[0] - truth.volume) < 4 * second[1], (second, truth.volume)


@pytest.mark.parametrize("name", ESTIMATED)
def test_the_monte_carlo_truth_is_rederived(name):
    model, truth = CATALOG[name].model, TRUTHS[name]
    count = CATALOG[name].checks
    for value, error in (
        model.estimate(count, np.random.default_rng(13)),
        plain_monte_carlo(model, count, np.random.default_rng(14)),
    ):
        combined = np.hypot(error, truth.stderr)
        assert abs(value - truth.volume) < 4 * combined, (value, truth.volume, combined)
    assert truth.stderr < 5e-4 * truth.volume  # the stored value is tight enough to test by


@pytest.mark.parametrize("name", ZERO)
def test_a_zero_volume_truth_is_degenerate(name):
    model = CATALOG[name].model
    assert TRUTHS[name].volume == 0
    if isinstance(model, PlanarArm):
        z = model.point(model.sample(5000, np.random.default_rng(8)))[:, 2]
        assert np.ptp(z) < 1e-12
    else:
        assert len(model.names) == 2 == len(model.joints)


def _polish(model, w0, direction):
    bounds, lift = model.chart()
    has_inequalities = model.inequalities(lift(w0[None])).shape[1] > 0

    def objective(w):
        return -float(model.point(lift(w[None]))[0] @ direction)

    constraints = ()
    if has_inequalities:
        constraints = ({"type": "ineq", "fun": lambda w: model.inequalities(lift(w[None]))[0]},)
    best = minimize(
        objective,
        w0,
        bounds=bounds,
        constraints=constraints,
        method="SLSQP" if has_inequalities else "L-BFGS-B",
        options={"ftol": 1e-15, "maxiter": 500},
    )
    ok = not has_inequalities or (model.inequalities(lift(best.x[None])) >= -1e-9).all()
    return max(-best.fun if ok else -np.inf, -objective(w0))


@pytest.mark.parametrize("name", BOXED)
def test_the_bbox_is_exact(name):
    entry = CATALOG[name]
    model = entry.model
    lo, hi = (np.array(b) for b in entry.bbox)
    bounds, lift = model.chart()
    rng = np.random.default_rng(9)
    if lift(np.zeros((1, len(bounds)))).shape[1] == len(bounds):
        w = model.sample(40_000, rng)
    else:
        w = rng.uniform([b[0] for b in bounds], [b[1] for b in bounds], (40_000, len(bounds)))
    points = model.point(lift(w))
    assert (points >= lo - 1e-9).all() and (points <= hi + 1e-9).all()
    faces = np.concatenate([hi, -lo])
    for direction, face in zip(np.vstack([np.eye(3), -np.eye(3)]), faces):
        best = _polish(model, w[np.argmax(points @ direction)], direction)
        assert best == pytest.approx(face, abs=1e-6), direction
