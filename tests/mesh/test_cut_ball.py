"""The built-in implicit-cut-ball: a unit ball cut by x + y + z <= 1/2, slid 1 along z.

V = cap + shadow = pi (2/3 + d - d^3/3) + 2.870261 (d = 1/(2 sqrt 3); the shadow by
quadrature) = 5.846364. a5718a6 built it to -3e-6; since 5e976f8 (circle-aware factoring)
its folds inside the box are solved as acos branches in phi_x, one region is left folded,
and no solid is built (a note says so).
"""

import pytest

import swept
from swept import examples

VOLUME = 5.846364


@pytest.mark.xfail(strict=True, reason="since 5e976f8: one region folds, no solid")
def test_the_cut_ball_slid_has_its_closed_form_volume():
    result = swept.solve(swept.load(examples.path("implicit-cut-ball")))
    assert result.solid is not None, result.notes
    assert result.solid.certified
    assert result.solid.volume == pytest.approx(VOLUME, rel=1e-3)
