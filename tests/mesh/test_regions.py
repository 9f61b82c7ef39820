"""Cutting the 3-faces of Q along their folds (swept.mesh.regions)."""

import numpy as np
import pytest
import sympy as sp

from swept import load
from swept.mesh.regions import regions
from swept.mesh.solid import _is_empty
from swept.singular.analysis import Fold, faces

SLAB = """
name = "slab"
[parameters]
d = [0.3, 1.3]
q = ["-pi/2", "pi/2"]
t = [0, 1]
[entity]
type = "parametric"
point = ["d", "q", "t"]
"""


def test_a_rational_fold_is_cut_at_its_pole_even_on_a_sample():
    """d = -cos(q) / (5 sin(q)) goes through infinity at q = 0, the middle sample of the
    symmetric range (sign 0 there, so no sign change was seen): the face is cut there."""
    sweep = load(SLAB)
    d, q, _ = sweep.symbols
    (face,) = faces(sweep.parameters, 3)
    fold = Fold(face, d, -sp.cos(q) / (5 * sp.sin(q)))
    cover = regions(sweep, (fold,))
    assert any(np.isclose(r.upper[1], 0.0) for r in cover.regions)
    assert any(np.isclose(r.lower[1], 0.0) for r in cover.regions)


def test_a_layer_whose_walls_all_lie_on_one_face_is_empty():
    """d = q + 0.3 stays under d's lower bound for q < 0: the layer below it has no
    thickness on the box q in [-pi/2, 0] (its det, taken on that face, could have either
    sign: an elbow arm's empty layers were refused as folded), but has on [0, pi/2]."""
    sweep = load(SLAB)
    d, q, _ = sweep.symbols
    (face,) = faces(sweep.parameters, 3)
    cover = regions(sweep, (Fold(face, q, sp.Integer(0)), Fold(face, d, q + sp.Rational(3, 10))))
    below = {r.upper[1] > 0: r for r in cover.regions if r.layer == 0}
    assert _is_empty(below[False]) and not _is_empty(below[True])


def test_a_fold_through_an_atan2_branch_cut_is_cut_where_it_jumps():
    """d = 0.8 + atan2(t - 1/2, -1) / 10 jumps by 2 pi / 10 at t = 1/2 (y = 0, x < 0):
    the layers above and below it would trade places there, so the face is cut at t = 1/2."""
    sweep = load(SLAB)
    d, _, t = sweep.symbols
    (face,) = faces(sweep.parameters, 3)
    fold = Fold(face, d, sp.Rational(4, 5) + sp.atan2(t - sp.Rational(1, 2), -1) / 10)
    cover = regions(sweep, (fold,))
    assert sorted({(r.lower[2], r.upper[2]) for r in cover.regions}) == [(0, 0.5), (0.5, 1)]


def test_a_wall_on_a_box_face_is_the_one_sided_limit_despite_rounding():
    """d = 0.8 + atan2(cos q - 1, sin q) / 10 at the face q = 0 of the box q in [-pi/2, 0]:
    atan2(0, 0) there has no value, and its limit from inside is -pi. A hair inside, cos q - 1
    rounds to 0 and atan2(0, -eps) is +pi instead (an elbow arm folded back lost a third of
    its volume to that). The wall must be 0.8 - pi / 10 on that face."""
    sweep = load(SLAB)
    d, q, _ = sweep.symbols
    (face,) = faces(sweep.parameters, 3)
    fold = Fold(face, d, sp.Rational(4, 5) + sp.atan2(sp.cos(q) - 1, sp.sin(q)) / 10)
    cover = regions(sweep, (fold, Fold(face, q, sp.Integer(0))))
    (below,) = [r for r in cover.regions if r.layer == 0 and r.upper[1] == 0]
    unit = np.array([[1.0, 1.0, 0.5]])  # top of the layer, on the face q = 0
    assert below.points(unit)[0, 0] == pytest.approx(0.8 - np.pi / 10, abs=1e-9)


CYLINDER = """
name = "cylinder"
[parameters]
r = [1, 2]
phi = [0, "pi"]
z = [0, 1]
[entity]
type = "parametric"
point = ["r*cos(phi)", "r*sin(phi)", "z"]
"""


def test_a_region_grid_follows_its_own_chordal_error():
    """A half shell 1 <= r <= 2 about z: the chords of its outer arc (radius 2) err by
    2 (1 - cos(h / 2)) at angle step h, its r and z edges are straight. The grid meets the
    tolerance with no more points along phi than the h^2 law and its margin ask for, and the
    fewest points along r and z; a cap of points is kept."""
    from swept.mesh.regions import SAFETY, START_COUNT, Region, chordal_counts

    sweep = load(CYLINDER)
    box = Region((0, 1, 2), (1.0, 0.0, 0.0), (2.0, np.pi, 1.0), (1.0, 0.0, 0.0))
    tolerance = 1e-3
    nr, nphi, nz = chordal_counts(sweep.evaluate, box, tolerance, (1000, 1000, 1000))
    assert (nr, nz) == (START_COUNT, START_COUNT)
    error = 2 * (1 - np.cos(np.pi / (nphi - 1) / 2))
    assert error <= tolerance
    fewest = next(n for n in range(2, 1000) if 2 * (1 - np.cos(np.pi / (n - 1) / 2)) <= tolerance)
    assert nphi <= 2 + (fewest - 1) * SAFETY
    assert chordal_counts(sweep.evaluate, box, tolerance, (5, 20, 5)) == (5, 20, 5)
