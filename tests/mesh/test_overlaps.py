"""Sweeps that cover space more than once without folding: multi-turn revolutions, screws
whose turns overlap, joints past a full turn. Each against its closed form."""

from math import acos, pi, sqrt
from pathlib import Path

import pytest
import sympy

import swept
from swept import examples
from swept.mesh.solid import assemble
from swept.mesh.tessellate import tessellate
from swept.singular import analyze
from swept.singular.periods import one_period

TORUS = """
name = "torus-turns"
[constants]
R = 3
a = 1
[parameters]
r = [0, "a"]
t = [0, "2*pi"]
v = [0, "{turns}*pi"]
[entity]
type = "parametric"
point = ["R + r*cos(t)", "0", "r*sin(t)"]
[[motions]]
type = "rotation"
axis = [0, 0, 1]
angle = "v"
"""

CUBE = """
name = "cube-turns"
[parameters]
u1 = [0, 1]
u2 = [0, 1]
u3 = [0, 1]
phi = [0, "3*pi"]
[entity]
type = "parametric"
point = ["u1", "u2", "u3"]
[[motions]]
type = "rotation"
axis = [0, 0, 1]
angle = "phi"
"""


@pytest.mark.parametrize("turns", [3, 4])
def test_a_torus_revolved_past_a_full_turn_is_the_torus(turns):
    result = swept.solve(swept.load(TORUS.format(turns=turns)))
    assert result.volume == pytest.approx(2 * pi**2 * 3, rel=1e-3)
    assert any("period" in n for n in result.notes)


def test_without_the_period_cut_the_overlapping_region_is_split_one_to_one():
    """The union path alone (no period reduction): v over 3 pi is bisected until each part
    covers every point once."""
    sweep = swept.load(TORUS.format(turns=3))
    analysis = analyze(sweep)
    tolerance = 1e-3 * sweep.diagonal
    patches = [tessellate(s, tolerance, None) for s in analysis.strata]
    solid = assemble(sweep, analysis, patches, tolerance)
    assert solid.volume == pytest.approx(2 * pi**2 * 3, rel=1e-3)


def test_a_screw_whose_turns_overlap_counts_each_point_once():
    """Two turns of pitch 1/20 carry the meridian disk (radius 1, centre 3) to itself
    raised by pi/10: each meridian section is two disks pi/10 apart (Pappus on their
    union: 2 pi 3 (2 pi - lens))."""
    result = swept.solve(swept.load(examples.path("sde-disk-helix-type2")))
    d = pi / 10
    lens = 2 * acos(d / 2) - d / 2 * sqrt(4 - d * d)
    assert result.volume == pytest.approx(2 * pi * 3 * (2 * pi - lens), rel=1e-3)


def test_a_cube_turned_one_and_a_half_turns_about_its_edge_is_a_cylinder():
    result = swept.solve(swept.load(CUBE))
    assert result.volume == pytest.approx(2 * pi, rel=1e-3)


def test_only_a_periodic_parameter_is_cut():
    """A screw's angle also advances along the axis: not periodic, its range stays."""
    screw = swept.load(examples.path("sde-disk-helix-type2"))
    assert one_period(screw) == (screw, ())
    reduced, (note,) = one_period(swept.load(TORUS.format(turns=4)))
    assert reduced.parameters[2].bounds == pytest.approx((0, 2 * pi))
    assert "v spans" in note


def test_under_a_domain_only_the_free_angle_is_cut_and_the_constraint_limits_stay():
    """An implicit ball turned 9 pi / 4: v is cut to [0, 2 pi] with its own limit; the
    box parameters of phi keep the constraint surfaces their faces lie on."""
    spec = Path(__file__).parents[1] / "cases" / "found" / "implicit_ball_past_full_turn.toml"
    sweep = swept.load(spec)
    cut, notes = one_period(sweep)
    v = sweep.symbols[-1]
    assert len(notes) == 1 and cut.parameters[-1].upper == 2 * sympy.pi
    assert cut.domain.parameters[-1].upper == cut.domain.original[-1].upper == 2 * sympy.pi
    for symbol, (lower, upper) in sweep.domain.limits.items():
        kept = cut.domain.limits[symbol]
        assert kept[0] == lower and (kept[1] == upper) == (symbol != v)
