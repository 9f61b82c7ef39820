"""Cutting the 3-faces of Q along their folds (swept.mesh.regions)."""

import numpy as np
import sympy as sp

from swept import load
from swept.mesh.regions import regions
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
