"""Type 1 / type 2: Theorem 4.2 (arcs in the plane), Theorem 4.3 (polygons and disks)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import swept
from swept.sde import Arc, PlanarRegion, analyze_motion, sweep_field, sweep_type, symbolic_motion
from swept.sde.motion import T

SEGMENT = Arc(np.array([[1.0, 0.0], [2.0, 0.0]]))

EXAMPLES = Path(swept.__file__).parent / "examples"


def planar_rotation(angle):
    return sweep_field(symbolic_motion(sp.rot_ccw_axis3(angle * T)[:2, :2], [0, 0]))


def test_translation_of_an_arc_is_type_1():
    field = sweep_field(symbolic_motion(sp.eye(2), [0, T]))
    arc = Arc.curve(lambda s: np.column_stack([s, 0.3 * np.sin(3 * s)]))
    assert sweep_type(field, arc).type == 1


def test_translation_along_the_arc_is_type_2():
    verdict = sweep_type(sweep_field(symbolic_motion(sp.eye(2), [T, 0])), SEGMENT)
    assert verdict.type == 2 and verdict.condition == "transversality"


@pytest.mark.parametrize("angle, kind, periodic", [(np.pi, 1, False), (2 * sp.pi, 1, True)])
def test_rotation_with_stationary_point_off_the_arc(angle, kind, periodic):
    verdict = sweep_type(planar_rotation(angle), SEGMENT)
    assert verdict.type == kind and verdict.periodic == periodic


def test_rotation_beyond_a_full_turn_is_not_injective():
    verdict = sweep_type(planar_rotation(3 * sp.pi), SEGMENT)
    assert verdict.type == 2 and verdict.condition == "injectivity"
    assert np.isclose(verdict.t_other - verdict.t, 2 / 3, atol=0.02)


def test_rotation_tangent_to_the_arc_inside():
    """Q from (-1, 1) to (1, 1) about 0: X_sigma is tangent to Q at (0, 1)."""
    arc = Arc(np.array([[-1.0, 1.0], [1.0, 1.0]]))
    verdict = sweep_type(planar_rotation(1), arc)
    assert verdict.type == 2 and verdict.condition == "transversality"
    assert np.allclose(verdict.point, [0, 1]) and verdict.t == 0


def test_stationary_point_on_the_arc_is_reported():
    arc = Arc(np.array([[0.0, 0.0], [1.0, 0.0]]))
    verdict = sweep_type(planar_rotation(1), arc)
    assert verdict.type == 2 and verdict.condition == "injectivity"
    assert np.allclose(verdict.point, [0, 0], atol=1e-9)


def test_non_autonomous_paper_example_on_an_arc(paper_example):
    verdict = sweep_type(sweep_field(paper_example), Arc(np.array([[0.0, 2.0], [0.0, 3.0]])))
    assert verdict.type == 1


def test_translation_of_a_polygon_is_type_1():
    square = PlanarRegion.polygon([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]])
    field = sweep_field(symbolic_motion(sp.eye(3), [T, 0, 2 * T]))
    assert sweep_type(field, square).type == 1
    sliding = sweep_field(symbolic_motion(sp.eye(3), [T, T, 0]))
    assert sweep_type(sliding, square).condition == "transversality"


@pytest.mark.parametrize(
    "name, kind, condition",
    [
        ("sde-square-rotation-type1", 1, None),
        ("sde-square-rotation-type2", 2, "transversality"),
        ("sde-disk-helix-type1", 1, None),
        ("sde-disk-helix-type2", 2, "injectivity"),
    ],
)
def test_paper_figures(name, kind, condition):
    analysis = analyze_motion(swept.load(EXAMPLES / f"{name}.toml"))
    verdict = analysis.whole.sweep_type
    assert verdict.type == kind and verdict.condition == condition
    assert "Theorem 4.3" in verdict.reason


def test_fig3_fold_is_on_the_line_x_0():
    verdict = analyze_motion(swept.load(EXAMPLES / "sde-square-rotation-type2.toml")).whole
    point = verdict.sweep_type.point
    assert abs(point[0]) < 1e-9 and np.isclose(point[1], 3) and 0 < point[2] < 2


def test_helix_type_2_meets_one_turn_later():
    """Two turns in t in [0, 1]: sigma_t(Q) meets sigma_{t + 1/2}(Q) when the pitch is small."""
    analysis = analyze_motion(swept.load(EXAMPLES / "sde-disk-helix-type2.toml"))
    verdict = analysis.whole.sweep_type
    assert np.isclose(verdict.t_other - verdict.t, 0.5, atol=0.02)


@pytest.mark.parametrize("pitch, kind", [(0.5, 1), (0.35, 1), (0.25, 2), (0.05, 2)])
def test_theorem_4_3_pitch_threshold(pitch, kind):
    """Disk of radius 1 whose plane holds the axis: turns clear each other iff 2 pi p > 2."""
    disk = PlanarRegion.disk([3, 0, 0], [0, 1, 0], 1.0, count=64)
    a = sp.rot_ccw_axis3(4 * sp.pi * T)
    field = sweep_field(symbolic_motion(a, [0, 0, pitch * 4 * sp.pi * T]))
    assert sweep_type(field, disk).type == kind


def test_rotation_about_an_axis_through_q_is_type_2():
    square = PlanarRegion.polygon([[-1, 0, 0], [1, 0, 0], [1, 0, 1], [-1, 0, 1]])
    verdict = sweep_type(sweep_field(symbolic_motion(sp.rot_ccw_axis3(T), [0, 0, 0])), square)
    assert verdict.type == 2 and verdict.condition == "transversality"


def test_non_convex_polygon_is_rejected():
    with pytest.raises(ValueError, match="convex"):
        PlanarRegion.polygon([[0, 0, 0], [2, 0, 0], [1, 0.2, 0], [2, 2, 0], [0, 2, 0]])
