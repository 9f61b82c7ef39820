"""The static picture: a shaded matplotlib rendering of the solid (its outer boundary, its
voids' boundaries and, where it has voids, a cut-away section) or, without a solid, of the
candidate strata in their kinds' colours; drawn headless."""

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
from swept.output.colours import (
    DIMMED_OPACITY,
    KIND_COLOURS,
    ROLE_COLOURS,
    ROLE_LABELS,
    hex_to_rgb,
    kind_colour,
)
from swept.output.decimate import decimate
from swept.output.scene import face_budgets, view_pieces
from swept.output.shells import solid_parts
from swept.singular.stratum import Stratum

if TYPE_CHECKING:
    import trimesh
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
    solid: trimesh.Trimesh | None = None,
    size: tuple[int, int] = (1200, 900),
    max_triangles: int = PICTURE_MAX_TRIANGLES,
) -> Path:
    """Write a PNG of the ``solid`` by role or, without one, of the strata by kind (strata
    with ``on_boundary`` "none" faint); equal axes, a legend.

    All triangles go in one Poly3DCollection so that matplotlib's depth sort spans them
    (one collection per surface would be sorted as whole blocks and overlap wrongly). The
    solid is drawn rather than its strata, which coincide with it and with each other
    along shared edges and would fight for the same pixels. The Agg canvas is used
    directly, so no display is needed and pyplot's global backend is left alone.
    """
    private_config()
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch as LegendPatch
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    light = camera_direction(*_LIGHT)
    if solid is not None and len(solid.faces):
        triangles, colours, handles = _solid_layers(solid, max_triangles, light)
    else:
        triangles, colours, handles = _strata_layers(
            strata, patches, on_boundary, max_triangles, light
        )

    dpi = 100
    figure = Figure(figsize=(size[0] / dpi, size[1] / dpi), dpi=dpi)
    FigureCanvasAgg(figure)
    # add_axes is typed to return Axes; with projection="3d" it is an Axes3D
    axes: Axes3D = figure.add_axes((0.0, 0.0, 1.0, 0.95), projection="3d")
    axes.view_init(elev=_ELEVATION, azim=_AZIMUTH)
    axes.set_title(title)
    axes.set_xlabel("x")
    axes.set_ylabel("y")
    axes.set_zlabel("z")
    if triangles:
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
    if handles:
        axes.legend(
            handles=[LegendPatch(color=c, alpha=a, label=k) for k, c, a in handles],
            loc="upper left",
        )
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi)
    return write_bytes_atomic(path, buffer.getvalue())


Layers = tuple[list[np.ndarray], list[np.ndarray], list[tuple[str, str, float]]]


def _solid_layers(solid: trimesh.Trimesh, max_triangles: int, light: np.ndarray) -> Layers:
    """The solid's parts by role (:func:`swept.output.shells.solid_parts`), shaded, within
    the triangle budget; legend entries (label, colour, opacity)."""
    parts = solid_parts(solid, _AZIMUTH)
    budgets = face_budgets([len(f) for _, f in parts.values()], max_triangles)
    triangles, colours, handles = [], [], []
    for (role, (vertices, faces)), budget in zip(parts.items(), budgets, strict=True):
        vertices, faces = decimate(vertices, faces, budget)
        tri = vertices[faces]
        rgb = shade(tri, hex_to_rgb(ROLE_COLOURS[role]), light)
        triangles.append(tri)
        colours.append(np.hstack([rgb, np.ones((len(tri), 1))]))
        handles.append((ROLE_LABELS[role], ROLE_COLOURS[role], 1.0))
    return triangles, colours, handles


def _strata_layers(
    strata: Sequence[Stratum],
    patches: Sequence[Patch],
    on_boundary: Mapping[str, str] | None,
    max_triangles: int,
    light: np.ndarray,
) -> Layers:
    """The strata in their kinds' colours, internal ones faint; legend entries."""
    pieces = view_pieces(strata, patches, max_triangles, on_boundary)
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
    shown = {p.stratum.kind for p in pieces}
    handles: list[tuple[str, str, float]] = [
        (k, c, 1.0) for k, c in KIND_COLOURS.items() if k in shown
    ]
    if any(p.internal for p in pieces):
        handles.append(("internal (faint)", "#999999", DIMMED_OPACITY))
    return triangles, colours, handles
