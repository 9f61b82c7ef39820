"""The solid against closed forms: volume, area, bbox, components, voids, watertightness."""

import numpy as np
import pytest

import swept
from cases import CASES
from swept import examples

EXACT = sorted(CASES)


@pytest.fixture(scope="module")
def solved():
    cache = {}

    def get(name):
        if name not in cache:
            cache[name] = swept.solve(CASES[name].sweep())
        return cache[name]

    return get


@pytest.mark.parametrize("name", EXACT)
def test_volume_and_area_within_a_tenth_of_a_percent(solved, name):
    case, solid = CASES[name], solved(name).solid
    assert solid.volume == pytest.approx(case.volume, rel=1e-3)
    assert solid.area == pytest.approx(case.area, rel=1e-3)
    # the watertight mesh's own volume is within its stated error estimate (times 2)
    assert abs(solid.mesh_volume - case.volume) <= 2 * solid.volume_error + 1e-12


@pytest.mark.parametrize("name", EXACT)
def test_topology_and_bbox(solved, name):
    case, solid = CASES[name], solved(name).solid
    assert solid.watertight
    assert solid.mesh.is_winding_consistent
    assert (solid.components, solid.voids) == (case.components, case.voids)
    tolerance = solved(name).tolerance
    assert np.allclose(solid.bbox, case.bbox, atol=2 * tolerance)


def test_volume_converges_as_h_squared():
    """Halving the parameter spacing quarters the mesh volume error (order 2)."""
    case = CASES["capsule"]
    result = swept.solve(case.sweep(), solid=False)
    from swept.mesh.solid import assemble
    from swept.singular import analyze

    analysis = analyze(result.sweep)
    errors = [
        abs(
            assemble(result.sweep, analysis, result.patches, result.tolerance, r).mesh_volume
            - case.volume
        )
        for r in (1, 2, 4)
    ]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert (orders > 1.8).all(), orders


def test_internal_strata_are_classified(solved):
    """Torus: the disk at v = 0 = 2 pi and the annulus at t = 0 = 2 pi are internal."""
    result = solved("torus")
    labels = {s.condition.split(" (")[0]: result.on_boundary[s.id] for s in result.strata}
    assert labels == {"v = 0": "none", "t = 0": "none", "r = 1": "all"}


def test_capsule_ends_are_half_on_the_boundary(solved):
    result = solved("capsule")
    shares = {s.condition.split(" (")[0]: result.shares[s.id] for s in result.strata}
    assert shares["rho = 1/5, s = 0"] == pytest.approx(0.5, abs=0.1)
    labels = {s.id: result.on_boundary[s.id] for s in result.strata if s.kind == "mixed"}
    assert set(labels.values()) == {"all"}  # the cylinder


def test_report_has_the_boundary_section(solved):
    report = solved("hollow_ball").report
    boundary = report["boundary"]
    assert set(boundary) >= {"volume", "area", "bbox", "watertight", "components", "voids"}
    assert boundary["voids"] == 1
    assert {s["on_boundary"] for s in report["strata"]} <= {"all", "part", "none"}


def test_folds_not_cut_along_give_no_solid_and_say_so(solved):
    """The 3R arm's elbow-over-base fold is only partly inside its box: not yet handled."""
    result = swept.solve(swept.load(examples.path("arm-3r")))
    assert result.solid is None
    assert any("regions fold" in note for note in result.notes)


def test_degenerate_sweep_has_zero_volume():
    """All motion along one line: the image of a segment swept along itself has no interior."""
    sweep = swept.load(
        """
name = "line"
[parameters]
a = [0, 1]
b = [0, 1]
c = [0, 1]
[entity]
type = "parametric"
point = ["a + b + c", "0", "0"]
"""
    )
    result = swept.solve(sweep)
    assert result.solid.volume == 0
    assert any("no interior" in note for note in result.notes)
