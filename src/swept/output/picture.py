"""The static picture: a shaded matplotlib rendering of the strata, drawn headless."""

from __future__ import annotations

import io
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from swept.mesh.patch import Patch
from swept.mplconfig import private_config
from swept.output.atomic import write_bytes_atomic
from swept.output.colours import DIMMED_OPACITY, KIND_COLOURS, hex_to_rgb, kind_colour
from swept.output.scene import view_pieces
from swept.singular.stratum import Stratum

if TYPE_CHECKING:
    from mpl_toolkits.mplot3d import Axes3D

# Matplotlib sorts and fills polygons one by one: this many keeps a picture to a second or two.
PICTURE_MAX_TRIANGLES = 40_000
_ELEVATION, _AZIMUTH = 25.0, -60.0
# A key light above and to the right of the camera, so horizontal faces are not dull.
_LIGHT = (55.0, -30.0)
_AMBIENT = 0.35


def camera_direction(elevation: float, azimuth: float) -> np.ndarray:
    """The unit vector toward a viewer at matplotlib's (elevation, azimuth), in degrees."""
    e, a = np.radians(elevation), np.radians(azimuth)
    return np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])


def shade(triangles: np.ndarray, rgb: np.ndarray, light: np.ndarray) -> np.ndarray:
    """Per-triangle RGB: ambient plus two-sided Lambert light from the unit vector ``light``."""
    normals = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    cosine = np.abs(normals @ light)[:, None] / np.where(length > 0, length, 1.0)
    return np.clip(rgb * (_AMBIENT + (1.0 - _AMBIENT) * cosine), 0.0, 1.0)


def _equal_axes(axes: Axes3D, points: np.ndarray) -> None:
    """Limits around ``points`` with one scale on all three axes (flat extents kept visible)."""
    points = points[np.isfinite(points).all(axis=1)]
    if not len(points):
        return
    low, high = points.min(axis=0), points.max(axis=0)
    span = np.maximum(high - low, 1e-3 * max(float((high - low).max()), 1e-12))
    centre = (low + high) / 2
    axes.set_xlim(centre[0] - span[0] / 2, centre[0] + span[0] / 2)
    axes.set_ylim(centre[1] - span[1] / 2, centre[1] + span[1] / 2)
    axes.set_zlim(centre[2] - span[2] / 2, centre[2] + span[2] / 2)
    axes.set_box_aspect(span, zoom=1.0)


def cube_axes(axes: Axes3D, points: np.ndarray) -> None:
    """Limits of one cube around ``points`` (n, 3), drawn as a cube: one scale on all axes."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    centre, half = (lo + hi) / 2, max(float((hi - lo).max()) / 2, 1e-9)
    for setter, c in zip((axes.set_xlim, axes.set_ylim, axes.set_zlim), centre):
        setter(c - half, c + half)
    axes.set_box_aspect((1, 1, 1))


def write_view_png(
    path: str | os.PathLike[str],
    strata: Sequence[Stratum],
    patches: Sequence[Patch],
    title: str,
    *,
    on_boundary: Mapping[str, str] | None = None,
    size: tuple[int, int] = (1200, 900),
    max_triangles: int = PICTURE_MAX_TRIANGLES,
) -> Path:
    """Write a PNG of the strata in their kinds' colours, equal axes, with a legend of kinds.

    All triangles go in one Poly3DCollection so that matplotlib's depth sort spans strata
    (one collection per stratum would be sorted as whole blocks and overlap wrongly);
    strata with ``on_boundary`` "none" are drawn faint. The Agg canvas is used directly,
    so no display is needed and pyplot's global backend is left alone.
    """
    private_config()
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch as LegendPatch
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    pieces = view_pieces(strata, patches, max_triangles, on_boundary)
    light = camera_direction(*_LIGHT)
    triangles = [p.vertices[p.faces] for p in pieces]
    colours = [
        np.hstack(
            [
                shade(tri, hex_to_rgb(kind_colour(p.stratum.kind)), light),
                np.full((len(tri), 1), DIMMED_OPACITY if p.internal else 1.0),
            ]
        )
        for p, tri in zip(pieces, triangles, strict=True)
    ]

    dpi = 100
    figure = Figure(figsize=(size[0] / dpi, size[1] / dpi), dpi=dpi)
    FigureCanvasAgg(figure)
    axes = figure.add_axes((0.0, 0.0, 1.0, 0.95), projection="3d")
    axes.view_init(elev=_ELEVATION, azim=_AZIMUTH)
    axes.set_title(title)
    axes.set_xlabel("x")
    axes.set_ylabel("y")
    axes.set_zlabel("z")
    if pieces:
        tri = np.concatenate(triangles)
        rgba = np.concatenate(colours)
        # Opaque faces get a hairline edge of their own colour to hide the seams between
        # triangles; faint ones none, or the overlapping edges would draw a wireframe.
        edges = np.where(rgba[:, 3:] < 1.0, 0.0, rgba)
        axes.add_collection3d(
            Poly3DCollection(
                tri, facecolors=rgba, edgecolors=edges, linewidths=0.3, antialiaseds=False
            )
        )
        _equal_axes(axes, tri.reshape(-1, 3))
    shown = {p.stratum.kind for p in pieces}
    handles = [LegendPatch(color=c, label=k) for k, c in KIND_COLOURS.items() if k in shown]
    if any(p.internal for p in pieces):
        handles.append(LegendPatch(color="0.6", alpha=DIMMED_OPACITY, label="internal (faint)"))
    if handles:
        axes.legend(handles=handles, loc="upper left")
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi)
    return write_bytes_atomic(path, buffer.getvalue())
