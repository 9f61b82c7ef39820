"""The membership test's check of a solid: right solids pass, wrong ones say why."""

from dataclasses import replace

import numpy as np
import pytest
import trimesh

import swept
from cases import CASES
from swept.mesh.certify import (
    POINTS,
    SURFACE,
    _poisson_upper,
    certify,
    check_mesh,
    check_solid,
    judged,
)
from swept.mesh.solid import Solid


@pytest.fixture(scope="module")
def torus():
    return swept.solve(CASES["torus"].sweep())


def test_a_right_solid_is_certified_and_its_bound_holds(torus):
    solid, truth = torus.solid, CASES["torus"].volume
    assert solid.certified and torus.certified
    check = solid.check
    assert check.disagree == 0 and check.reason == ""
    assert abs(check.mc_volume - truth) < 4 * check.mc_stderr
    assert abs(solid.volume - truth) <= solid.volume_bound
    assert torus.report["boundary"]["certified"] is True
    assert torus.report["boundary"]["volume_error"] == solid.volume_bound
    assert check.walls == 0 and check.surface_points == POINTS // SURFACE
    assert abs(solid.area - CASES["torus"].area) <= solid.area_bound
    assert torus.report["boundary"]["area_error"] == solid.area_bound


def test_a_shrunken_solid_is_not_certified(torus):
    mesh = torus.solid.mesh.copy()
    mesh.apply_scale(0.97)
    check = check_solid(torus.sweep, mesh, torus.tolerance)
    assert not check.certified
    assert "in x(Q) but outside the mesh" in check.reason
    assert check.estimate == pytest.approx(CASES["torus"].volume, rel=0.01)


def test_a_missing_piece_is_found(torus):
    mesh = torus.solid.mesh
    shells = mesh.split(only_watertight=False)  # one shell: drop the triangles of x < 0
    (shell,) = shells
    keep = shell.triangles_center[:, 0] > 0
    open_half = trimesh.Trimesh(shell.vertices, shell.faces[keep])
    check = check_solid(torus.sweep, open_half, torus.tolerance)
    assert not check.certified and check.disagree > 1000


def test_a_doubled_mesh_is_caught_by_its_winding_numbers(torus):
    mesh = torus.solid.mesh
    doubled = trimesh.util.concatenate([mesh, mesh.copy().apply_translation([0.3, 0, 0])])
    check = check_solid(torus.sweep, doubled, torus.tolerance)
    assert "wraps" in check.reason and not check.certified


def test_an_uncertified_solid_says_so_in_its_notes(torus):
    wrong = torus.solid.mesh.copy().apply_scale(1.05)
    from dataclasses import replace

    solid = certify(torus.sweep, replace(torus.solid, mesh=wrong, check=None), torus.tolerance)
    assert not solid.certified
    assert any(n.startswith("NOT CERTIFIED:") for n in solid.notes)
    assert np.isfinite(solid.volume_bound)


def test_a_band_wide_enough_to_hide_the_solid_does_not_certify_it(torus):
    """With no faces and a band (here 1/2 of the diagonal) covering all of x(Q), every
    disagreement is inside the band: the volumes must still agree (a spec run at
    --tolerance 0.2 once came out 'volume 0, certified' for a solid of volume 2)."""
    band = torus.sweep.diagonal / 6  # BAND = 3 tolerances: half the diagonal
    empty = replace(torus.solid, mesh=trimesh.Trimesh(), volume=0.0)
    solid = certify(torus.sweep, empty, band, strata=torus.strata_mesh)
    assert solid.check.disagree == 0  # the band excuses every point ...
    assert not solid.certified and "standard errors from" in solid.check.reason  # ... not V
    assert solid.check.estimate == pytest.approx(CASES["torus"].volume, rel=0.05)


def test_the_paired_error_counts_the_disagreements_as_poisson_upper_limits():
    """A count k of disagreements stands for a Poisson mean up to lambda with P(X <= k) =
    2.5 % there (a coarse screw saw 1 where 7 were due; sqrt(k + 1) then failed it)."""
    from scipy.stats import poisson

    for k in (0, 1, 7, 40):
        assert poisson.cdf(k, _poisson_upper(k)) == pytest.approx(0.025, rel=1e-9)
    assert _poisson_upper(0) == pytest.approx(-np.log(0.025))


def test_walls_inside_the_solid_are_found_and_taken_off_its_area():
    """Two unit cubes stacked as one mesh but not united: watertight, the volume right,
    their shared face doubled inside (2 of the area 12 is walls). The points just
    outside that face are in the box: the check estimates the area without it, its error
    takes the walls in, and a note says so (the volume and every point's side are right)."""
    lower = trimesh.creation.box(bounds=((0, 0, 0), (1, 1, 1)))
    upper = trimesh.creation.box(bounds=((0, 0, 1), (1, 1, 2)))
    stacked = trimesh.util.concatenate([lower, upper])
    assert stacked.is_watertight and stacked.volume == pytest.approx(2.0)

    def in_the_box(y):
        return np.all((y >= 0) & (y <= (1, 1, 2)), axis=1)

    box = (np.array([-0.1] * 3), np.array([1.1, 1.1, 2.1]))
    check = check_mesh(in_the_box, stacked, box, 1e-3)
    assert check.certified
    assert check.walls == pytest.approx(check.surface_points / 6, rel=0.2)
    assert abs(check.area_estimate - 10.0) <= 3 * check.area_stderr
    solid = judged(Solid(stacked, components=1, voids=0), check)
    assert solid.certified and solid.area == pytest.approx(12.0)
    assert solid.area - solid.area_bound <= 10.0 <= solid.area + solid.area_bound
    assert any("walls inside it" in note for note in solid.notes)
    united = check_mesh(in_the_box, trimesh.creation.box(bounds=((0, 0, 0), (1, 1, 2))), box, 1e-3)
    assert united.certified and united.walls == 0
    assert united.area_bound(10.0) < 0.05
