"""Strata that are one surface with a free angle shifted (swept.singular.twins): a
wrist's flip, swept once."""

import numpy as np
import sympy as sp

import swept
from swept.mesh.staged import _uncovered
from swept.singular.stratum import Stratum

WRIST = """
name = "wrist"
[parameters]
a = [0, 1]
b = ["-17*pi/18", "17*pi/18"]
c = ["-pi/2", "pi/2"]
[entity]
type = "parametric"
point = ["cos(b)*sin(c)", "sin(b)*sin(c)", "cos(c) + a"]
"""


def _at(sweep, value):
    """The stratum c = value of the wrist, free (a, b) over their whole ranges."""
    a, b, c = sweep.symbols
    return Stratum(
        id="",
        kind="face",
        fixed={c: value},
        free=(a, b),
        domain=((0.0, 1.0), (-17 * np.pi / 18, 17 * np.pi / 18)),
        condition=f"c = {value}",
        face=(a, b),
        sweep=sweep,
    )


def test_the_flipped_wrist_is_swept_only_where_the_first_does_not_reach():
    """(b, c) and (b + pi, -c) are the same point: the stratum at c = pi/2 is the one at
    c = -pi/2 with b shifted by pi, and only the 20 degrees that one misses are left."""
    sweep = swept.load(WRIST)
    first, flipped = _at(sweep, -sp.pi / 2), _at(sweep, sp.pi / 2)
    box = ((sp.Integer(0), sp.Integer(1)), (-17 * sp.pi / 18, 17 * sp.pi / 18))
    assert _uncovered(first, [box], []) == [box]
    left = _uncovered(flipped, [box], [(first, [box])])
    assert left == [((0, 1), (-sp.pi / 18, sp.pi / 18))]
    # what was left out is on the first stratum, inside its box: b + pi or b - pi in range
    b = np.linspace(-17 * np.pi / 18, 17 * np.pi / 18, 401)
    gone = np.abs(b) > np.pi / 18
    uv = np.stack([np.full(gone.sum(), 0.5), b[gone]], -1)
    points, _, _ = flipped.evaluate(uv)
    back = np.where(uv[:, 1] > 0, uv[:, 1] - np.pi, uv[:, 1] + np.pi)
    assert (np.abs(back) <= 17 * np.pi / 18 + 1e-12).all()
    there, _, valid = first.evaluate(np.stack([uv[:, 0], back], -1))
    assert valid.all() and np.allclose(points, there, atol=1e-12)


def test_a_stratum_on_another_surface_is_left_whole():
    """c = pi/4 is no shift of c = -pi/2 (another cone): nothing is covered."""
    sweep = swept.load(WRIST)
    box = ((sp.Integer(0), sp.Integer(1)), (-17 * sp.pi / 18, 17 * sp.pi / 18))
    other = _at(sweep, sp.pi / 4)
    assert _uncovered(other, [box], [(_at(sweep, -sp.pi / 2), [box])]) == [box]


def test_a_twin_whose_box_is_narrower_along_the_other_axis_covers_nothing():
    """The earlier stratum covers b only over a in [0, 1/2]: the twin's whole a-range is not
    inside it, so its box is left whole (a cover must span the other axis)."""
    sweep = swept.load(WRIST)
    box = ((sp.Integer(0), sp.Integer(1)), (-17 * sp.pi / 18, 17 * sp.pi / 18))
    half = ((sp.Integer(0), sp.Rational(1, 2)), box[1])
    flipped = _at(sweep, sp.pi / 2)
    assert _uncovered(flipped, [box], [(_at(sweep, -sp.pi / 2), [half])]) == [box]
