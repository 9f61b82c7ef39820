"""The built-in implicit-cut-ball: a unit ball cut by x + y + z <= 1/2, slid 1 along z.

V = cap + shadow = pi (2/3 + d - d^3/3) + 2.870261 (d = 1/(2 sqrt 3); the shadow by
quadrature) = 5.846364. Its folds on the faces phi_y = +-pi/2 are acos branches in phi_x,
defined only where the acos argument is within [-1, 1]; the slab walls continue them past
that edge (swept.mesh.regions.CONTINUED), else one layer takes both signs of det x_q and no
solid is built.
"""

import pytest

import swept
from swept import examples

VOLUME = 5.846364


def test_the_cut_ball_slid_has_its_closed_form_volume():
    result = swept.solve(swept.load(examples.path("implicit-cut-ball")))
    assert result.solid is not None, result.notes
    assert result.solid.certified
    assert result.solid.volume == pytest.approx(VOLUME, rel=1e-3)
