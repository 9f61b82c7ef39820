"""Outputs of a machining job: report.json with its ``stock`` section, part.stl,
removed.stl, swept.stl (what the tool passes through), and views of the part with the
tool path. Written as one folder, atomically, as ``swept run`` writes a sweep's.
"""

from __future__ import annotations

import io
import os
import time
from collections import Counter
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import trimesh

from swept.machining.removal import Removal
from swept.mplconfig import private_config
from swept.output.atomic import write_bytes_atomic, write_text_atomic
from swept.output.decimate import drawable
from swept.output.folder import write_folder
from swept.output.picture import camera_direction, cube_axes, shade
from swept.output.report import agreement
from swept.output.viewer import mesh_trace, plotly_page, write_plotly_script

if TYPE_CHECKING:
    from mpl_toolkits.mplot3d import Axes3D

VIEW_TRIANGLES = 40_000  # view.html: about 20 bytes a triangle, so under 1 MB
PICTURE_TRIANGLES = 120_000
PATH_POINTS = 20_000  # points of the drawn tool path
PART_COLOUR = np.array([0.72, 0.74, 0.78])
REMOVED_COLOUR = "#e4572e"


def machining_report(removal: Removal) -> dict:
    """The dict of report.json for a machining job (docs/report.md, ``stock``)."""
    job, check = removal.job, removal.check
    program = job.program
    kinds = Counter(s.kind for s in program.segments)
    report: dict = {
        "name": job.name,
        "description": job.description,
        "cutter": {
            "shape": job.cutter.shape,
            "diameter": job.cutter.diameter,
            "length": job.cutter.length,
            "corner_radius": job.cutter.corner_radius,
            "angle": job.cutter.angle,
            "volume": job.cutter.volume,
        },
        "program": {
            "source": program.source,
            "units": program.units,
            "pivot_length": program.pivot,
            "moves": len(program.segments),
            "rapid": kinds["rapid"],
            "line": kinds["line"],
            "arc": kinds["arc"],
            "length": float(sum(s.length for s in program.segments)),
            "warnings": list(program.warnings),
        },
        "tolerance": removal.tolerance,
        "swept": {
            "volume": float(removal.swept.volume),
            "area": float(removal.swept.area),
            "bbox": np.asarray(removal.swept.bounds).tolist(),
            "watertight": bool(removal.swept.is_watertight),
        },
        "certified": removal.certified,
        "check": check.describe(),
        "notes": list(removal.notes),
        "timings": dict(removal.timings),
    }
    if removal.rotary is not None:
        report["rotary"] = dict(removal.rotary)
    if job.stock is not None:
        stock = float(job.stock.mesh.volume)
        report["stock"] = {
            "source": job.stock.source,
            "bbox": job.stock.bounds.tolist(),
            "volume": stock,
            "removed_volume": removal.volume,
            "removed_volume_error": removal.volume_error,
            "part_volume": stock - removal.volume,
            "removed_by_segment": [
                {"line": line, "volume": volume} for line, volume in removal.by_segment
            ],
            "collisions": [c.describe() for c in removal.collisions],
        }
    else:
        report["swept"]["volume_error"] = removal.volume_error
    return report


def machining_summary(report: dict) -> str:
    """The lines ``swept run`` prints for a machining job."""
    program, swept = report["program"], report["swept"]
    lines = [
        f"{report['name']}: a {report['cutter']['shape']} cutter of diameter "
        f"{report['cutter']['diameter']:g} mm along {program['moves']} moves "
        f"({program['line']} lines, {program['arc']} arcs, {program['rapid']} rapids), "
        f"{program['length']:.6g} mm of path",
        f"swept region: volume {swept['volume']:.6g} mm^3, watertight: {swept['watertight']}",
    ]
    stock = report.get("stock")
    if stock is not None:
        lines.append(
            f"removed: {stock['removed_volume']:.6g} ± {stock['removed_volume_error']:.2g} mm^3 "
            f"of the stock's {stock['volume']:.6g}; the part keeps {stock['part_volume']:.6g}"
        )
        collisions = stock["collisions"]
        if collisions:
            where = ", ".join(f"line {c['line']} ({c['volume']:.3g} mm^3)" for c in collisions[:5])
            more = f" and {len(collisions) - 5} more" if len(collisions) > 5 else ""
            lines.append(f"COLLISIONS: {len(collisions)} rapid moves cut material: {where}{more}")
        else:
            lines.append("no rapid move cuts material")
    check = report["check"]
    if report["certified"]:
        lines.append(f"certified: the exact membership of the moves agrees {agreement(check)}")
    else:
        lines.append(f"NOT CERTIFIED: {check['reason']}")
    return "\n".join(lines)


def save_removal(
    directory: str | os.PathLike[str],
    removal: Removal,
    formats: tuple[str, ...] | list[str] = ("stl",),
    view: bool = True,
) -> list[Path]:
    """Write ``directory``: part/removed/swept meshes per format, view.html (and the
    plotly.min.js it loads), view.png and report.json (last), as one atomic folder. Returns
    the final paths, in order."""
    start = time.perf_counter()
    report = removal.report
    meshes = {"swept": removal.swept}
    if removal.part is not None:
        assert removal.removed is not None  # a stock gives both the part and the removed
        meshes = {"part": removal.part, "removed": removal.removed, **meshes}

    def views(work: Path) -> list[Path]:
        return [
            write_text_atomic(work / "view.html", machining_html(removal)),
            write_plotly_script(work),
            write_bytes_atomic(work / "view.png", machining_png(removal)),
        ]

    return write_folder(directory, report, meshes, formats, views if view else None, start)


def tool_path(removal: Removal) -> tuple[np.ndarray, np.ndarray]:
    """(k, 3) points along the program, and (k,) whether the move to each is a rapid; NaN
    rows break the line between moves of different kinds."""
    moves = removal.job.program.segments
    per = max(2, min(24, PATH_POINTS // max(1, len(moves))))
    rows, rapid = [], []
    for move in moves:
        u = np.linspace(0.0, 1.0, per if move.kind == "arc" else 2)
        rows.append(move.point(u))
        rapid.append(np.full(len(u), move.kind == "rapid"))
    return np.concatenate(rows), np.concatenate(rapid)


def _shown(removal: Removal, budget: int, pieces: int | None = None) -> trimesh.Trimesh:
    """The part (or the swept region, without stock) as drawn."""
    return drawable(removal.part if removal.part is not None else removal.swept, budget, pieces)


def machining_html(removal: Removal) -> str:
    """The interactive view: the part (or the swept region), the cut moves and the rapids."""
    import plotly.graph_objects as go

    shown = _shown(removal, VIEW_TRIANGLES)
    name = "part" if removal.part is not None else "swept region"
    rgb = shade(shown.vertices[shown.faces], PART_COLOUR, camera_direction(35.0, -60.0))
    traces = [mesh_trace(shown.vertices, shown.faces, rgb, name=name, showlegend=True)]
    points, rapid = tool_path(removal)
    for label, mask, style in (
        ("cutting moves", ~rapid, {"color": REMOVED_COLOUR, "width": 3}),
        ("rapid moves", rapid, {"color": "#2e86de", "width": 2, "dash": "dash"}),
    ):
        if mask.any():
            path = np.where(mask[:, None], points, np.nan)
            traces.append(
                go.Scatter3d(
                    x=path[:, 0], y=path[:, 1], z=path[:, 2], mode="lines", name=label, line=style
                )
            )
    title = _title(removal.report)
    figure = go.Figure(traces)
    figure.update_layout(
        title=title, scene={"aspectmode": "data"}, margin={"l": 0, "r": 0, "t": 40, "b": 0}
    )
    return plotly_page(figure)  # loads plotly.min.js, written beside it


def _title(report: dict) -> str:
    stock = report.get("stock")
    if stock is None:
        return f"{report['name']}: swept V = {report['swept']['volume']:.6g} mm^3"
    return (
        f"{report['name']}: removed V = {stock['removed_volume']:.6g} ± "
        f"{stock['removed_volume_error']:.2g} mm^3, part {stock['part_volume']:.6g} mm^3"
    )


def machining_png(removal: Removal, size: tuple[int, int] = (1200, 900)) -> bytes:
    """A shaded picture of the part (or swept region) with the tool path, equal axes."""
    private_config()
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    shown = _shown(removal, PICTURE_TRIANGLES, pieces=30)
    elevation, azimuth = 35.0, -60.0
    triangles = shown.vertices[shown.faces]
    rgb = shade(triangles, PART_COLOUR, camera_direction(elevation, azimuth))
    dpi = 100
    figure = Figure(figsize=(size[0] / dpi, size[1] / dpi), dpi=dpi)
    FigureCanvasAgg(figure)
    # add_axes is typed to return Axes; with projection="3d" it is an Axes3D
    axes: Axes3D = figure.add_axes((0.0, 0.0, 1.0, 0.95), projection="3d")
    axes.view_init(elev=elevation, azim=azimuth)
    axes.computed_zorder = False  # the path over the part, always
    axes.add_collection3d(
        Poly3DCollection(triangles, facecolors=rgb, edgecolors=rgb, linewidths=0.2, zorder=1)
    )
    points, rapid = tool_path(removal)
    cut = np.where(~rapid[:, None], points, np.nan)
    fast = np.where(rapid[:, None], points, np.nan)
    axes.plot(*cut.T, color=REMOVED_COLOUR, lw=1.2, label="cutting moves", zorder=3)
    if rapid.any():
        axes.plot(*fast.T, color="#2e86de", lw=0.9, ls="--", label="rapid moves", zorder=3)
    cube_axes(axes, np.concatenate([shown.vertices, points]))
    axes.set_xlabel("x (mm)")
    axes.set_ylabel("y (mm)")
    axes.set_zlabel("z (mm)")
    axes.set_title(_title(removal.report))
    axes.legend(loc="upper left")
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi)
    return buffer.getvalue()
