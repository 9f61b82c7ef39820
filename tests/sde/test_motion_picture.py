"""motion.png: the screw axis drawn where the closed form puts it, one scale on all axes,
labelled axes, five faded poses of the entity; the PNG itself."""

from __future__ import annotations

import io

import numpy as np
import pytest
from PIL import Image

import swept
from swept.output.motion import run_motion_command
from swept.output.motion_picture import (
    SECTIONS,
    _coordinates,
    axis_line,
    equal_limits,
    motion_figure,
)
from swept.sde import analyze_motion

W = 3.0 * np.array([1.0, 1.0, 1.0]) / np.sqrt(3.0)  # |w| = 3 rad per unit time
P = np.array([1.0, -2.0, 0.5])  # a point of the axis
ADVANCE = 0.6  # along u per unit time: pitch 0.2


def distance_to_axis(x: np.ndarray, point: np.ndarray, u: np.ndarray) -> np.ndarray:
    d = np.atleast_2d(x) - point
    return np.linalg.norm(d - np.outer(d @ u, u), axis=1)


@pytest.fixture
def screw_entry(make_screw):
    return analyze_motion(make_screw(W, P, ADVANCE)).entries[0]


def test_the_drawn_axis_is_the_closed_form_one(screw_entry):
    u = W / np.linalg.norm(W)
    screw = screw_entry.screw
    assert screw.kind == "twist" and np.isclose(screw.pitch, ADVANCE / 3.0)
    lo, hi = np.array([-3.0, -4.0, -2.0]), np.array([4.0, 3.0, 5.0])
    line = axis_line(screw, lo, hi)
    np.testing.assert_allclose(line.direction, u, atol=1e-9)
    assert distance_to_axis(line.segment, P, u).max() < 1e-7
    for end in line.segment:  # clipped to the box: each end on one of its faces
        assert np.all((end >= lo - 1e-9) & (end <= hi + 1e-9))
        assert np.isclose(np.minimum(abs(end - lo), abs(end - hi)).min(), 0.0, atol=1e-9)
    assert (line.segment[1] - line.segment[0]) @ u > 0  # from tail to head along u
    assert "pitch 0.2" in line.label


def test_a_translation_is_drawn_through_the_box_centre():
    spec = swept.examples.path("capsule")
    entry = analyze_motion(swept.load(spec)).entries[0]
    lo, hi = np.array([-1.0, -1.0, -1.0]), np.array([3.0, 1.0, 1.0])
    line = axis_line(entry.screw, lo, hi)
    np.testing.assert_allclose(line.direction, [1.0, 0.0, 0.0])
    np.testing.assert_allclose(line.segment, [[-1.0, 0.0, 0.0], [3.0, 0.0, 0.0]], atol=1e-12)
    assert line.label == "translation, direction (1, 0, 0)"


def test_figure_axes_scale_poses_and_axis(screw_entry):
    disk = np.array([[np.cos(a), np.sin(a), 0.0] for a in np.linspace(0, 2 * np.pi, 12)])
    points = np.concatenate([disk * r for r in np.linspace(0, 0.5, 4)])  # a 4 x 12 grid
    figure = motion_figure(screw_entry, points, "a twist", (4, 12))
    (ax,) = figure.axes
    assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()) == ("x", "y", "z")
    extents = np.array([np.ptp(ax.get_xlim()), np.ptp(ax.get_ylim()), np.ptp(ax.get_zlim())])
    aspect = np.asarray(ax.get_box_aspect())
    np.testing.assert_allclose(aspect / aspect[0], extents / extents[0], rtol=1e-9)  # one scale
    labels = [text.get_text() for text in ax.get_legend().get_texts()]
    assert labels[: len(SECTIONS)] == [f"entity at t = {t:g}" for t in SECTIONS]
    (axis,) = [line for line in ax.get_lines() if line.get_label().startswith("screw axis")]
    drawn = np.array(axis.get_data_3d()).T
    assert distance_to_axis(drawn, P, W / np.linalg.norm(W)).max() < 1e-7
    assert any("units" in text.get_text() for text in figure.texts)


def test_equal_limits_keep_a_flat_box_visible():
    lo, hi = equal_limits(np.array([[0.0, 0.0, 0.0], [10.0, 4.0, 0.0]]))
    extent = hi - lo
    assert extent[0] > 10 and extent[1] > 4 and extent[2] >= 0.15 * 10
    np.testing.assert_allclose((lo + hi) / 2, [5.0, 2.0, 0.0])


def test_motion_png_is_a_sensible_picture(tmp_path):
    spec = swept.examples.path("sde-disk-helix-type1")
    _, paths = run_motion_command(str(spec), None, None, tmp_path / "out")
    data = (tmp_path / "out" / "motion.png").read_bytes()
    image = Image.open(io.BytesIO(data))
    assert image.format == "PNG" and image.size == (880, 770)
    assert 20_000 < len(data) < 2_000_000
    pixels = np.asarray(image.convert("RGB")).reshape(-1, 3).astype(int)
    crimson = (pixels[:, 0] > 180) & (pixels[:, 1] < 60) & (pixels[:, 2] < 90)
    assert crimson.sum() > 200  # the screw axis and its arrow are drawn
    assert len(np.unique(pixels // 16, axis=0)) > 50  # not a blank canvas


def test_one_point_gets_a_unit_box_and_coordinates_have_no_minus_zero():
    lo, hi = equal_limits(np.array([[1e-12, 2.0, 0.0]] * 3))
    np.testing.assert_allclose(hi - lo, 1.1)  # a unit box and its margins
    assert _coordinates(np.array([3.0, -0.0, -1e-17])) == "3, 0, 0"
    assert _coordinates(np.array([-2.5, 1 / 3, 1e-5])) == "-2.5, 0.333, 1e-05"
