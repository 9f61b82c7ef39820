"""The interactive view and the picture: content, colours, budgets, offline HTML."""

from __future__ import annotations

import re
import time
from pathlib import Path

import numpy as np
import plotly.graph_objects as go
import pytest
import trimesh
from PIL import Image
from plotly.offline import get_plotlyjs

from swept.output.colours import DIMMED_OPACITY, KIND_COLOURS, ROLE_COLOURS, hex_to_rgb
from swept.output.picture import camera_direction, shade, write_view_png
from swept.output.scene import face_budgets
from swept.output.shells import solid_parts, void_faces
from swept.output.viewer import (
    PLOTLY_SCRIPT,
    VIEW_MAX_TRIANGLES,
    mesh_trace,
    plotly_page,
    view_figure,
    write_view_html,
)


def test_one_trace_per_stratum_in_its_kind_colour(strata, patches) -> None:
    figure = view_figure(strata, patches, "demo")
    assert [t.name for t in figure.data] == ["S1 (face)", "S2 (interior)", "S3 (mixed)"]
    assert [t.color for t in figure.data] == list(KIND_COLOURS.values())
    assert len(set(KIND_COLOURS.values())) == 3
    for trace, patch in zip(figure.data, patches, strict=True):
        assert trace.type == "mesh3d" and trace.showlegend and trace.opacity == 1.0
        assert len(trace.i) == len(patch.faces) and len(trace.x) == len(patch.vertices)
    assert figure.layout.scene.aspectmode == "data"
    assert figure.layout.legend.groupclick == "toggleitem"


def test_hover_shows_id_kind_and_condition(strata, patches) -> None:
    hover = view_figure(strata, patches, "demo").data[1].hovertext
    assert hover.startswith("<b>S2</b> · interior")
    assert "det(J) = 0 &lt; x &amp; y &gt; 0" in hover  # escaped: plotly reads it as HTML


def test_patches_follow_strata_order_and_empty_ones_are_skipped(strata, patches) -> None:
    empty = type(patches[0])("S2", np.zeros((0, 3)), np.zeros((0, 3), int), np.zeros((0, 3)))
    figure = view_figure(strata, [patches[2], empty, patches[0]], "demo")
    assert [t.name for t in figure.data] == ["S1 (face)", "S3 (mixed)"]


def test_patch_of_unknown_stratum_is_an_error(strata, patches) -> None:
    with pytest.raises(ValueError, match="unknown strata: S1"):
        view_figure(strata[1:], patches, "demo")


def hollow_ball(subdivisions: int = 3) -> trimesh.Trimesh:
    """A ball of radius 2 with a void of radius 1, both shells outward from the material."""
    outer = trimesh.creation.icosphere(subdivisions=subdivisions, radius=2.0)
    hole = trimesh.creation.icosphere(subdivisions=subdivisions, radius=1.0)
    return trimesh.util.concatenate([outer, hole.invert()])


def test_internal_strata_are_dimmed_and_the_solid_is_shown_by_role(strata, patches) -> None:
    solid = hollow_ball(2)
    figure = view_figure(strata, patches, "demo", on_boundary={"S2": "none"}, solid=solid)
    assert [t.opacity for t in figure.data[:3]] == [1.0, DIMMED_OPACITY, 1.0]
    assert figure.data[1].name == "S2 (interior, internal)"
    assert "on boundary: none" in figure.data[1].hovertext
    assert [t.visible for t in figure.data[:3]] == ["legendonly"] * 3  # under the solid
    outer, void = figure.data[3:]
    assert outer.name == "solid: outer boundary" and void.name == "solid: void boundary"
    assert outer.visible is None and void.visible is None  # shown
    assert len(outer.i) == len(void.i) == len(solid.faces) // 2
    assert outer.color == ROLE_COLOURS["outer"] and void.color == ROLE_COLOURS["void"]
    alone = view_figure(strata, patches, "demo")
    assert [t.visible for t in alone.data] == [True] * 3  # no solid: the strata are the view


def test_void_faces_are_those_of_shells_of_negative_volume() -> None:
    solid = hollow_ball(2)
    void = void_faces(solid.vertices, solid.faces)
    half = len(solid.faces) // 2
    assert not void[:half].any() and void[half:].all()
    moved = trimesh.creation.box().apply_translation([1e6, 0, 0])  # far from the origin
    assert not void_faces(moved.vertices, moved.faces).any()


def test_the_cut_away_opens_the_voids_and_caps_the_cut() -> None:
    parts = solid_parts(hollow_ball(), azimuth=-60.0)
    area = {role: trimesh.Trimesh(*parts[role]).area for role in parts}
    sphere = trimesh.creation.icosphere(subdivisions=3)  # its area, as tessellated, per r^2
    assert area["outer"] == pytest.approx(0.75 * 4 * sphere.area, rel=2e-3)  # a quarter gone
    assert area["void"] == pytest.approx(0.75 * sphere.area, rel=2e-3)
    assert area["section"] == pytest.approx(np.pi * (4 - 1), rel=1e-2)  # two half annuli
    x, y = parts["section"][0][:, 0], parts["section"][0][:, 1]
    assert np.all((np.abs(x) < 1e-9) | (np.abs(y) < 1e-9))  # the cut planes through the centre
    assert set(solid_parts(trimesh.creation.box(), azimuth=-60.0)) == {"outer"}  # no voids: whole


def test_picture_of_a_solid_shows_its_roles(tmp_path: Path, strata, patches) -> None:
    path = write_view_png(tmp_path / "view.png", strata, patches, "t", solid=hollow_ball())
    image = np.asarray(Image.open(path))
    for role in ("outer", "void"):
        assert colour_share(image, ROLE_COLOURS[role]) > 0.01, f"no {role} boundary drawn"
    for kind, colour in KIND_COLOURS.items():
        assert colour_share(image, colour) < 1e-3, f"{kind} strata drawn over the solid"


def test_big_patches_are_decimated_for_the_view_only(strata, fine_patches) -> None:
    before = fine_patches[0].faces.copy()
    figure = view_figure(strata, fine_patches, "fine")
    assert sum(len(t.i) for t in figure.data) <= VIEW_MAX_TRIANGLES
    assert len(figure.data[0].i) > VIEW_MAX_TRIANGLES / 2
    assert [len(t.i) for t in figure.data[1:]] == [len(p.faces) for p in fine_patches[1:]]
    np.testing.assert_array_equal(fine_patches[0].faces, before)


def test_html_loads_plotly_from_beside_it(tmp_path: Path, strata, fine_patches) -> None:
    path = write_view_html(tmp_path / "view.html", strata, fine_patches, "demo <1>")
    text = path.read_text(encoding="utf-8")
    assert "<html>" in text[:100] and text.rstrip().endswith("</html>")
    sources = re.findall(r"<script[^>]*\bsrc=\"([^\"]+)\"", text)
    assert sources == [PLOTLY_SCRIPT]  # one script, a relative path: offline, no CDN
    script = tmp_path / PLOTLY_SCRIPT
    assert script.read_text(encoding="utf-8") == get_plotlyjs()
    assert "Plotly.newPlot" in text and "demo &lt;1&gt;" in text
    assert '"bdata"' in text  # the meshes' arrays as base64 typed arrays, not JSON numbers
    assert path.stat().st_size < 2e6
    assert sorted(p.name for p in tmp_path.iterdir()) == [PLOTLY_SCRIPT, "view.html"]


def colour_share(image: np.ndarray, colour: str) -> float:
    """The share of pixels of ``colour``'s hue under any shading."""
    rgb = image[..., :3].reshape(-1, 3).astype(float)
    base = hex_to_rgb(colour) * 255
    cosine = rgb @ base / (np.linalg.norm(rgb, axis=1) * np.linalg.norm(base) + 1e-9)
    return float(((cosine > 0.995) & (rgb.max(axis=1) - rgb.min(axis=1) > 30)).mean())


def test_picture_size_colours_and_speed(tmp_path: Path, strata, fine_patches) -> None:
    start = time.perf_counter()
    path = write_view_png(tmp_path / "view.png", strata, fine_patches, "fine")
    assert time.perf_counter() - start < 10
    image = np.asarray(Image.open(path))
    assert image.shape[:2] == (900, 1200)
    for kind, colour in KIND_COLOURS.items():
        assert colour_share(image, colour) > 0.01, f"no {kind} surface in the picture"


def test_picture_without_strata(tmp_path: Path) -> None:
    image = np.asarray(Image.open(write_view_png(tmp_path / "view.png", [], [], "nothing")))
    assert image.shape[:2] == (900, 1200)


def test_budgets_spare_small_patches() -> None:
    assert face_budgets([10, 1000, 50], 10_000) == [10, 1000, 50]
    assert face_budgets([10, 1000, 50, 400], 500) == [10, 220, 50, 220]
    assert sum(face_budgets([7, 3000, 3000], 1000)) <= 1000


def test_non_finite_corners_are_left_out_of_the_views(tmp_path: Path, strata, patches) -> None:
    vertices = patches[1].vertices.copy()
    vertices[0] = np.nan
    broken = type(patches[1])("S2", vertices, patches[1].faces, patches[1].parameters)
    trace = view_figure(strata, [patches[0], broken], "nan").data[1]
    kept = ~np.isin(patches[1].faces, [0]).any(axis=1)
    assert len(trace.i) == kept.sum() and len(trace.x) == len(vertices) - 1
    assert np.isfinite(trace.x).all()
    write_view_png(tmp_path / "view.png", strata, [patches[0], broken], "nan")


def test_picture_draws_internal_strata_faint(tmp_path: Path, strata, patches) -> None:
    def mixed_share(on_boundary: dict[str, str] | None) -> float:
        path = write_view_png(tmp_path / "view.png", strata, patches, "t", on_boundary=on_boundary)
        return colour_share(np.asarray(Image.open(path)), KIND_COLOURS["mixed"])

    assert mixed_share({"S3": "none"}) < 0.2 * mixed_share(None)


def test_a_big_solid_and_big_strata_keep_the_page_under_2_mb(
    tmp_path: Path, strata, big_patches
) -> None:
    """Both budgets full (strata and solid, each above VIEW_MAX_TRIANGLES): the page stays
    small, and the solid is shown coarser while the exported mesh is not touched."""
    big = big_patches
    solid = trimesh.creation.icosphere(subdivisions=7)  # 327 680 triangles
    faces = solid.faces.copy()
    path = write_view_html(tmp_path / "view.html", strata, big, "big", solid=solid)
    assert path.stat().st_size < 2e6
    figure = view_figure(strata, big, "big", solid=solid)
    solid_trace = [t for t in figure.data if t.name.startswith("solid")]
    assert 0.5 * VIEW_MAX_TRIANGLES < sum(len(t.i) for t in solid_trace) <= VIEW_MAX_TRIANGLES
    np.testing.assert_array_equal(solid.faces, faces)


def test_one_shaded_hue_goes_in_as_intensities_and_stays_small() -> None:
    sphere = trimesh.creation.icosphere(subdivisions=5)  # 20,480 triangles, 10,242 vertices
    light = camera_direction(30.0, -60.0)
    rgb = shade(sphere.vertices[sphere.faces], hex_to_rgb("#0072B2"), light)
    trace = mesh_trace(sphere.vertices, sphere.faces, rgb, name="solid")
    assert trace.facecolor is None and trace.intensitymode == "cell"
    (low, foot), (high, top) = trace.colorscale
    assert (low, high) == (0.0, 1.0)
    ends = [np.array([int(c) for c in re.findall(r"\d+", text)]) for text in (foot, top)]
    level = (np.asarray(trace.intensity, dtype=float) - trace.cmin) / (trace.cmax - trace.cmin)
    shown = ends[0] + np.outer(level, ends[1] - ends[0])  # what plotly draws for each face
    assert np.abs(shown - 255 * rgb).max() <= 1.0  # as the 8-bit colour strings were
    page = plotly_page(go.Figure([trace]))
    # base64 of float32 vertices, int16 indices and an 8-bit intensity: about 18 bytes a face
    assert (len(page) - len(plotly_page(go.Figure()))) / len(sphere.faces) < 20
    assert '"bdata"' in page and "rgb(" in page[:200_000] and page.count("rgb(") < 10


def test_faces_of_several_hues_keep_a_colour_each() -> None:
    box = trimesh.creation.box()
    rgb = np.tile([[0.9, 0.1, 0.1], [0.1, 0.1, 0.9]], (6, 1))
    trace = mesh_trace(box.vertices, box.faces, rgb)
    assert trace.intensity is None
    assert list(trace.facecolor[:2]) == ["rgb(230,26,26)", "rgb(26,26,230)"]
