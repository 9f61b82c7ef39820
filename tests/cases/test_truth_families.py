"""The fuzzer's random families (tests/cases/truths/families.py), a few draws each: the
spec is the model, every image point is inside, and the truth agrees with a cheap Monte
Carlo of the model's membership (closed forms within 4 standard errors of it; estimates
within 4 combined standard errors)."""

from __future__ import annotations

import numpy as np
import pytest

from cases.truths.consistency import check_spec
from cases.truths.families import FAMILIES, draw
from cases.truths.models import SurfaceArm, plain_monte_carlo

DRAWS = 3


@pytest.mark.parametrize("index", range(DRAWS))
@pytest.mark.parametrize("family", sorted(FAMILIES))
def test_a_random_case_has_a_sound_truth(family, index):
    case = draw(2024, index, family)
    check_spec(case.model, case.spec)
    volume, error = case.truth(100_000, np.random.default_rng(1))
    if isinstance(case.model, SurfaceArm):
        assert volume == 0 and error == 0
        return
    rng = np.random.default_rng(2)
    assert case.model.contains(case.model.point(case.model.sample(3000, rng))).all()
    estimate, spread = plain_monte_carlo(case.model, 60_000, rng)
    assert abs(estimate - volume) < 4 * np.hypot(spread, error), (estimate, volume, spread)
