"""A convex swept region as the hull of its strata (swept.mesh.hull)."""

from __future__ import annotations

import pytest

import swept
from cases import CASES
from swept.mesh.hull import convex_image, hull_solid
from swept.mesh.tessellate import tessellate
from swept.singular.analysis import analyze


def test_a_capsule_is_convex_and_its_hull_is_its_volume() -> None:
    sweep = CASES["capsule"].sweep()
    assert convex_image(sweep)
    tolerance = 1e-3 * sweep.diagonal
    strata = analyze(sweep).strata
    solid = hull_solid(sweep, strata, [tessellate(s, tolerance) for s in strata], tolerance)
    assert solid is not None and solid.watertight
    assert solid.volume == pytest.approx(CASES["capsule"].volume, rel=2e-4)
    assert "convex hull of its strata" in solid.notes[0]


def test_a_torus_is_not_convex_and_gets_no_hull() -> None:
    """The midpoint of two points across the hole lies in the hole: not in x(Q)."""
    sweep = swept.load("torus")
    assert not convex_image(sweep)
    assert hull_solid(sweep, [], [], 1e-3) is None
