"""The interactive view: view.html and, beside it, the plotly.js it loads (plotly.min.js,
the copy that the installed plotly ships), so it works offline and the page itself stays
small: the bundle is a file of its own, the meshes' arrays are binary (base64 typed arrays)
and meshes above :data:`VIEW_MAX_TRIANGLES` are shown coarser."""

from __future__ import annotations

import html
import os
import textwrap
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import plotly.graph_objects as go
import trimesh

from swept.mesh.patch import Patch
from swept.output.atomic import write_text_atomic
from swept.output.colours import DIMMED_OPACITY, ROLE_COLOURS, ROLE_LABELS, kind_colour
from swept.output.decimate import decimate
from swept.output.scene import Piece, face_budgets, view_pieces
from swept.output.shells import compact, void_faces
from swept.singular.stratum import Stratum

# Above this many triangles in all (the strata, and the solid apart), the view gets a coarser
# copy: about 20 bytes a triangle in the page, so both within about 1.5 MB.
VIEW_MAX_TRIANGLES = 40_000
# The plotly.js bundle beside view.html (the name plotly's include_plotlyjs="directory" loads).
PLOTLY_SCRIPT = "plotly.min.js"
PAGE_CONFIG = {"displaylogo": False, "responsive": True}
_HOVER_WIDTH = 70
_HOVER_MAX_CHARS = 400
_LIGHTING = {"ambient": 0.55, "diffuse": 0.65, "specular": 0.1, "roughness": 0.6, "fresnel": 0.1}
# Far above and in front of plotly's default camera (eye at (1.25, 1.25, 1.25)).
_LIGHT_POSITION = {"x": 5e4, "y": 2e4, "z": 1e5}
# The plot fills the window: no body margin, so no scroll bars.
_PAGE_STYLE = "<style>html, body { margin: 0; height: 100%; overflow: hidden; }</style>"


def hover_text(piece: Piece) -> str:
    """The hover label: id, kind, boundary status when known, and the (wrapped) condition."""
    stratum = piece.stratum
    condition = stratum.condition
    if len(condition) > _HOVER_MAX_CHARS:
        condition = condition[: _HOVER_MAX_CHARS - 1] + "…"
    lines = [f"<b>{html.escape(stratum.id)}</b> · {stratum.kind}"]
    if piece.on_boundary is not None:
        lines.append(f"on boundary: {html.escape(piece.on_boundary)}")
    lines += [html.escape(line) for line in textwrap.wrap(condition, _HOVER_WIDTH)]
    return "<br>".join(lines)


def mesh_trace(
    vertices: np.ndarray, faces: np.ndarray, face_rgb: np.ndarray | None = None, **style: object
) -> go.Mesh3d:
    """A Mesh3d of float32 vertices and integer faces, as base64 typed arrays in the page
    (int64 indices: plotly stores them in the smallest integer type that holds them).

    ``face_rgb`` ((n, 3) in [0, 1], shaded by the caller) colours each face as given, with
    plotly's lighting off: its per-vertex normals darken long thin triangles (a machined
    part's floor) where faces meet at sharp edges. One hue shaded (each face's colour a
    multiple of the brightest's, as :func:`swept.output.picture.shade` gives) goes in as
    an 8-bit intensity per face, a base64 array on a linear scale of that colour (under 2
    bytes a face; an ``rgb(r,g,b)`` string each is about 18).
    """
    v = np.asarray(vertices, dtype=np.float32)
    f = np.asarray(faces, dtype=np.int64)
    if face_rgb is not None:
        style |= {"flatshading": True, **_face_colours(np.clip(face_rgb, 0.0, 1.0))}
        lighting = {"ambient": 1.0, "diffuse": 0.0, "specular": 0.0, "fresnel": 0.0}
    else:
        style |= {"flatshading": False}
        lighting = _LIGHTING
    return go.Mesh3d(
        x=v[:, 0],
        y=v[:, 1],
        z=v[:, 2],
        i=f[:, 0],
        j=f[:, 1],
        k=f[:, 2],
        lighting=lighting,
        lightposition=_LIGHT_POSITION,
        **style,
    )


def _rgb_text(rgb: np.ndarray) -> str:
    r, g, b = np.round(255 * np.asarray(rgb)).astype(int)
    return f"rgb({r},{g},{b})"


def _face_colours(rgb: np.ndarray) -> dict[str, object]:
    """Mesh3d style for per-face colours ``rgb`` (n, 3) in [0, 1]: where they are one
    colour's multiples (to within half a step of 8 bits), an 8-bit intensity per face (one
    byte, as the colour strings had 8 bits a channel) on a linear scale from the darkest
    face's colour to the brightest's; else a colour string per face."""
    brightest = rgb[int(np.argmax(rgb.sum(axis=1)))] if len(rgb) else np.zeros(3)
    total = float(brightest.sum())
    level = rgb.sum(axis=1) / total if total > 0 else np.zeros(len(rgb))
    if total > 0 and np.abs(rgb - np.outer(level, brightest)).max(initial=0.0) <= 0.5 / 255:
        steps = np.round(255 * level).astype(np.uint8)
        foot = min(int(steps.min()), 254)  # the scale's foot (and the legend's colour)
        return {
            "intensity": steps,
            "intensitymode": "cell",
            "colorscale": [[0.0, _rgb_text(foot / 255 * brightest)], [1.0, _rgb_text(brightest)]],
            "cmin": foot,
            "cmax": 255,
            "showscale": False,
        }
    return {"facecolor": [_rgb_text(c) for c in rgb]}


def view_figure(
    strata: Sequence[Stratum],
    patches: Sequence[Patch],
    title: str,
    *,
    on_boundary: Mapping[str, str] | None = None,
    solid: trimesh.Trimesh | None = None,
    max_triangles: int = VIEW_MAX_TRIANGLES,
) -> go.Figure:
    """The plotly figure that :func:`write_view_html` writes (also handy in a notebook)."""
    drawn = solid if solid is not None and len(solid.faces) > 0 else None
    traces = []
    titled: set[str] = set()
    for piece in view_pieces(strata, patches, max_triangles, on_boundary):
        kind = piece.stratum.kind
        traces.append(
            mesh_trace(
                piece.vertices,
                piece.faces,
                name=f"{piece.stratum.id} ({kind}{', internal' if piece.internal else ''})",
                color=kind_colour(kind),
                opacity=DIMMED_OPACITY if piece.internal else 1.0,
                legendgroup=kind,
                legendgrouptitle_text=None if kind in titled else kind,
                showlegend=True,
                visible="legendonly" if drawn is not None else True,
                hovertext=hover_text(piece),
                hoverinfo="text",
            )
        )
        titled.add(kind)
    if drawn is not None:
        traces += _solid_traces(drawn, max_triangles)
    figure = go.Figure(traces)
    figure.update_layout(
        title={"text": html.escape(title)},
        scene={"aspectmode": "data"},
        legend={"groupclick": "toggleitem", "itemsizing": "constant"},
        margin={"l": 0, "r": 0, "t": 48, "b": 0},
        template="plotly_white",
    )
    return figure


def _solid_traces(solid: trimesh.Trimesh, max_triangles: int) -> list[go.Mesh3d]:
    """The solid by role, shown: its outer boundary and its voids' (hide the outer one in
    the legend to see them)."""
    vertices = np.asarray(solid.vertices, dtype=float)
    faces = np.asarray(solid.faces, dtype=np.int64)
    void = void_faces(vertices, faces)
    parts = {"outer": faces[~void], "void": faces[void]}
    parts = {role: f for role, f in parts.items() if len(f)}
    budgets = face_budgets([len(f) for f in parts.values()], max_triangles)
    traces = []
    for (role, part), budget in zip(parts.items(), budgets, strict=True):
        shown = decimate(*compact(vertices, part), budget)
        traces.append(
            mesh_trace(
                *shown,
                name=f"solid: {ROLE_LABELS[role]}",
                color=ROLE_COLOURS[role],
                showlegend=True,
                hovertext=f"watertight solid, {ROLE_LABELS[role]}",
                hoverinfo="text",
            )
        )
    return traces


def plotly_page(figure: go.Figure, config: Mapping[str, object] = PAGE_CONFIG) -> str:
    """The full HTML page of ``figure``, loading plotly.js from :data:`PLOTLY_SCRIPT` beside it
    (see :func:`write_plotly_script`); the plot fills the window."""
    page = figure.to_html(include_plotlyjs="directory", full_html=True, config=dict(config))
    return page.replace("</head>", _PAGE_STYLE + "</head>", 1)


def write_plotly_script(folder: str | os.PathLike[str]) -> Path:
    """Write :data:`PLOTLY_SCRIPT` (the installed plotly's own bundle) into ``folder``,
    atomically; returns its path."""
    from plotly.offline import get_plotlyjs

    return write_text_atomic(Path(folder) / PLOTLY_SCRIPT, get_plotlyjs())


def write_plotly_page(
    path: str | os.PathLike[str],
    figure: go.Figure,
    config: Mapping[str, object] = PAGE_CONFIG,
) -> list[Path]:
    """Write ``figure`` as the page ``path`` and the plotly.js it loads beside it; returns
    both paths (the page first)."""
    path = Path(path)
    return [write_text_atomic(path, plotly_page(figure, config)), write_plotly_script(path.parent)]


def write_view_html(
    path: str | os.PathLike[str],
    strata: Sequence[Stratum],
    patches: Sequence[Patch],
    title: str,
    *,
    on_boundary: Mapping[str, str] | None = None,
    solid: trimesh.Trimesh | None = None,
    max_triangles: int = VIEW_MAX_TRIANGLES,
) -> Path:
    """Write the interactive view: a Mesh3d per stratum in its kind's colour and the solid's
    by role, legend toggles; and :data:`PLOTLY_SCRIPT` beside it, which the page loads.

    ``on_boundary`` (stratum id -> all | part | none) dims the strata off the true boundary;
    ``solid`` is shown by its roles (outer and void boundaries), the strata then in the
    legend only (they lie on it: drawn together, both would fight for the same pixels).
    Patches above ``max_triangles`` in all are shown coarser, and so is a solid above it;
    exported mesh files never are. Returns the page's path.
    """
    figure = view_figure(
        strata, patches, title, on_boundary=on_boundary, solid=solid, max_triangles=max_triangles
    )
    return write_plotly_page(path, figure)[0]
