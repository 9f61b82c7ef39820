"""Outputs of a mesh sweep: report.json (``entity``, ``motion``, ``boundary``), the swept
solid as boundary.<fmt>, and views of the solid with the part at its first and last pose
and the path of its centroid. Written as one folder, atomically, as a sweep's is.
"""

from __future__ import annotations

import io
import os
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import trimesh

from swept.mplconfig import private_config
from swept.output import view_title
from swept.output.atomic import write_bytes_atomic, write_text_atomic
from swept.output.colours import hex_to_rgb
from swept.output.decimate import drawable
from swept.output.folder import write_folder
from swept.output.picture import camera_direction, cube_axes, shade
from swept.output.report import agreement, counted
from swept.output.viewer import mesh_trace, plotly_page, write_plotly_script
from swept.polyhedral.trajectory import FRACTION

if TYPE_CHECKING:
    from mpl_toolkits.mplot3d import Axes3D

    from swept.polyhedral.job import Body
    from swept.polyhedral.solve import MeshResult
    from swept.polyhedral.workspace import ArmWorkspace

VIEW_TRIANGLES = 40_000  # view.html: about 20 bytes a triangle, so under 1.5 MB
POSE_TRIANGLES = 8_000  # each pose of the part in view.html
PICTURE_TRIANGLES = 60_000
SCREWS = 20  # segments described one by one in report.json
PATH_POINTS = 2000
SWEPT_COLOUR = "#0072B2"  # Okabe-Ito blue, as the viewer's face strata
PART_COLOUR = "#D55E00"  # vermillion
PATH_COLOUR = "#009E73"  # bluish green
ELEVATION, AZIMUTH = 30.0, -60.0
FEATURE = 0.35  # radians between faces that make an edge of the drawn outline


def mesh_report(result: MeshResult) -> dict:
    """The dict of report.json for a mesh sweep (docs/meshes.md)."""
    job = result.job
    if job.workspace is not None:
        return _workspace_report(result, job.workspace)
    segments = [s for body in job.bodies for s in body.segments]
    motion: dict[str, Any] = {
        "kind": job.motion,
        "source": job.keyframes if job.trajectory is None else job.trajectory.file,
        "parameter": {job.parameter[0]: list(job.parameter[1:])} if job.parameter else None,
        "segments": len(segments),
        "turn": max(float(sum(abs(s.angle) for s in body.segments)) for body in job.bodies),
        "centroid_path": max(_centroid_path(body) for body in job.bodies),
        "steps": result.steps,
        "pieces": result.pieces,
        "exact": result.exact,
        "screws": [s.describe() for s in segments[:SCREWS]],
    }
    if job.trajectory is not None:
        assert job.sampling is not None  # of_arm samples its trajectory
        table = job.trajectory.table
        motion["trajectory"] = {
            "file": job.trajectory.file,
            "rows": len(table.times),
            "joints": list(table.names),
            "subsamples": len(segments),
            "fraction": FRACTION,
            "interpolation_bound": job.sampling.bound,
        }
    return {
        "name": job.name,
        "description": job.description,
        "entity": job.describe_entity(result.volumes),
        "motion": motion,
        "tolerance": result.tolerance,
        "boundary": result.solid.describe(),
        "notes": list(result.notes),
        "timings": dict(result.timings),
    }


def _workspace_report(result: MeshResult, arm: ArmWorkspace) -> dict:
    """report.json of an arm over joint ranges (``arm``, the job's workspace):
    ``motion.workspace`` holds the joints' ranges and what each stage took (docs/meshes.md)."""
    job = result.job
    segments = [s for row in arm.moving for s in arm.segments(row)]
    ranges = {j.name: [j.lower, j.upper] for j in arm.joints if j.name is not None}
    motion = {
        "kind": "workspace",
        "source": None,
        "parameter": ranges,
        "segments": len(segments),
        "turn": float(sum(abs(s.angle) for s in segments)),
        "centroid_path": float(
            np.linalg.norm(np.diff(centroid_path(result), axis=0), axis=1).sum()
        ),
        "steps": result.steps,
        "pieces": result.pieces,
        "exact": result.exact,
        "screws": [s.describe() for s in segments[:SCREWS]],
        "workspace": {
            "joints": list(ranges),
            "stage_tolerance": arm.share(result.tolerance),
            "hausdorff_bound": result.tolerance,
            "stages": [stage.describe() for stage in arm.stages],
        },
    }
    return {
        "name": job.name,
        "description": job.description,
        "entity": job.describe_entity(),
        "motion": motion,
        "tolerance": result.tolerance,
        "boundary": result.solid.describe(),
        "notes": list(result.notes),
        "timings": dict(result.timings),
    }


def _centroid_path(body: Body) -> float:
    """The length of the path of the body's centroid (the turn of its segments for a still
    one: none)."""
    centroid = np.asarray(body.mesh.centroid, dtype=float)[None]
    return float(sum(s.speed(centroid)[0] for s in body.segments))


def mesh_summary(report: dict) -> str:
    """The lines ``swept run`` prints for a mesh sweep."""
    entity, motion, boundary = report["entity"], report["motion"], report["boundary"]
    segments = motion["segments"]
    if motion["kind"] == "workspace":
        space, links = motion["workspace"], entity["links"]
        ranges = ", ".join(
            f"{n} in [{a:.4g}, {b:.4g}]" for n, (a, b) in motion["parameter"].items()
        )
        stages = "; ".join(
            f"{s['joint'] or 'fixed'}: {s['body_triangles']} -> {s['triangles']} triangles, "
            f"{s['pieces']} pieces, {s['seconds']:.2f} s"
            for s in space["stages"]
        )
        lines = [
            f"{report['name']}: an arm of {len(links)} meshes ({entity['faces']} faces: "
            f"{', '.join(link['file'] for link in links)}) over {ranges}, stage by stage "
            f"(innermost first, each within {space['stage_tolerance']:.3g}: {stages})",
        ]
    elif entity["type"] == "arm":
        path = motion["trajectory"]
        links = entity["links"]
        lines = [
            f"{report['name']}: an arm of {len(links)} meshes ({entity['faces']} faces: "
            f"{', '.join(link['file'] for link in links)}) along {path['file']} "
            f"({path['rows']} rows of {', '.join(path['joints'])}, linear in the joints), "
            f"in {segments} screws; every point of every link within "
            f"{path['interpolation_bound']:.3g} of its true pose (at most "
            f"{path['fraction']:g} of the tolerance {report['tolerance']:.3g})",
        ]
    else:
        lines = [
            f"{report['name']}: a mesh of {entity['faces']} faces ({entity['file']}, volume "
            f"{entity['volume']:.6g}), {motion['kind']} in "
            f"{counted(segments, 'segment', 'segments')}, turning {motion['turn']:.6g} rad, its "
            f"centroid moving {motion['centroid_path']:.6g}",
        ]
    lines += [
        f"boundary: volume {boundary['volume']:.6g} ± {boundary['volume_error']:.2g}, area "
        f"{boundary['area']:.6g}"
        + (f" ± {boundary['area_error']:.2g}" if boundary.get("area_error") is not None else "")
        + f", {'watertight' if boundary['watertight'] else 'not watertight'}"
        f", {counted(boundary['components'], 'component', 'components')}"
        f", {counted(boundary['voids'], 'void', 'voids')}; "
        + (
            "exact prisms (translations)"
            if motion["exact"]
            else f"{motion['pieces']} pieces on {motion['steps']} time steps"
        ),
    ]
    check = boundary["check"]
    if boundary["certified"]:
        lines.append(f"certified: the membership test agrees {agreement(check)}")
    else:
        lines.append(f"NOT CERTIFIED: {check['reason'] or 'the mesh is not watertight'}")
    timings = report["timings"]
    stages = ", ".join(f"{stage} {seconds:.2f} s" for stage, seconds in timings.items())
    lines.append(f"timings: {stages} (total {sum(timings.values()):.2f} s)")
    return "\n".join(lines)


def save_mesh_sweep(
    directory: str | os.PathLike[str],
    result: MeshResult,
    formats: tuple[str, ...] | list[str] = ("stl",),
    view: bool = True,
) -> list[Path]:
    """Write ``directory``: boundary.<fmt> per format, view.html (and the plotly.min.js it
    loads), view.png and report.json (last), as one atomic folder. Returns the final paths,
    in order."""
    start = time.perf_counter()

    def views(work: Path) -> list[Path]:
        return [
            write_text_atomic(work / "view.html", mesh_sweep_html(result)),
            write_plotly_script(work),
            write_bytes_atomic(work / "view.png", mesh_sweep_png(result)),
        ]

    meshes = {"boundary": result.mesh}
    return write_folder(directory, result.report, meshes, formats, views if view else None, start)


def centroid_path(result: MeshResult) -> np.ndarray:
    """(k, 3) the path of the centroid of the part (of an arm's last link) through every
    segment; over joint ranges, as every joint goes from its lower bound to its upper."""
    arm = result.job.workspace
    if arm is not None:
        link = arm.links[-1]
        u = np.linspace(0.0, 1.0, PATH_POINTS // 10)[:, None]
        q = arm.corner(0.0) + u * (arm.corner(1.0) - arm.corner(0.0))
        rotation, shift = arm.chain.frame(link.frame, q)
        return rotation @ np.asarray(link.mesh.centroid, dtype=float) + shift
    body = result.job.bodies[-1]
    centroid = np.asarray(body.mesh.centroid, dtype=float)[None]
    per = max(2, min(64, PATH_POINTS // max(1, len(body.segments))))
    rows = [s.place(centroid, t)[0] for s in body.segments for t in np.linspace(0, 1, per)]
    return np.array(rows) if rows else centroid


def _poses(result: MeshResult) -> list[trimesh.Trimesh]:
    """The part (every body) at its first and its last pose; an arm over joint ranges at
    its joints' lower and upper bounds."""
    arm = result.job.workspace
    if arm is not None:
        shown = []
        for which in (0.0, 1.0):
            placed = []
            for link in arm.links:
                rotation, shift = arm.chain.frame(link.frame, arm.corner(which))
                vertices = np.asarray(link.mesh.vertices, dtype=float) @ rotation[0].T + shift[0]
                placed.append(trimesh.Trimesh(vertices, link.mesh.faces, process=False))
            shown.append(_joined(placed))
        return shown
    shown = []
    for end, t in ((0, 0.0), (-1, 1.0)):
        placed = [
            trimesh.Trimesh(
                body.segments[end].place(body.mesh.vertices, t),
                body.mesh.faces,
                process=False,
            )
            for body in result.job.bodies
        ]
        shown.append(_joined(placed))
    return shown


def _joined(meshes: list[trimesh.Trimesh]) -> trimesh.Trimesh:
    """The meshes as one (trimesh types its concatenate as any Geometry)."""
    joined = trimesh.util.concatenate(meshes)
    assert isinstance(joined, trimesh.Trimesh)
    return joined


def mesh_sweep_html(result: MeshResult) -> str:
    """The interactive view: the swept solid, the part at its first and last pose, the
    centroid's path."""
    import plotly.graph_objects as go

    light = camera_direction(ELEVATION, AZIMUTH)
    shown = drawable(result.mesh, VIEW_TRIANGLES)
    rgb = shade(shown.vertices[shown.faces], hex_to_rgb(SWEPT_COLOUR), light)
    traces = [mesh_trace(shown.vertices, shown.faces, rgb, name="swept solid", showlegend=True)]
    for label, pose in zip(_pose_labels(result), _poses(result)):
        part = drawable(pose, POSE_TRIANGLES)
        tint = shade(part.vertices[part.faces], hex_to_rgb(PART_COLOUR), light)
        traces.append(
            mesh_trace(
                part.vertices, part.faces, tint, name=label, showlegend=True, visible="legendonly"
            )
        )
    path = centroid_path(result)
    traces.append(
        go.Scatter3d(
            x=path[:, 0],
            y=path[:, 1],
            z=path[:, 2],
            mode="lines",
            name="centroid's path",
            line={"color": PATH_COLOUR, "width": 4},
        )
    )
    figure = go.Figure(traces)
    figure.update_layout(
        title=view_title(result.report),
        scene={"aspectmode": "data"},
        margin={"l": 0, "r": 0, "t": 40, "b": 0},
    )
    return plotly_page(figure)  # loads plotly.min.js, written beside it


def _pose_labels(result: MeshResult) -> tuple[str, str]:
    """What the two poses drawn are: the part's first and last, or an arm's at its joints'
    lower and upper bounds (over joint ranges nothing comes first)."""
    if result.job.workspace is not None:
        return ("arm at the joints' lower bounds", "arm at the joints' upper bounds")
    return ("part at the start", "part at the end")


def outline(mesh: trimesh.Trimesh, angle: float = FEATURE) -> np.ndarray:
    """(m, 2, 3) the mesh's feature edges: where its faces meet at more than ``angle``
    radians (a box's twelve edges, a hole's rims), the edges of one face only too."""
    sharp = mesh.face_adjacency_edges[mesh.face_adjacency_angles > angle]
    return np.asarray(mesh.vertices, dtype=float)[sharp]


def mesh_sweep_png(result: MeshResult, size: tuple[int, int] = (1200, 900)) -> bytes:
    """A shaded picture of the swept solid with the outlines of the part at its first and
    last pose and the centroid's path drawn over it, equal axes."""
    private_config()
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

    light = camera_direction(ELEVATION, AZIMUTH)
    shown = drawable(result.mesh, PICTURE_TRIANGLES, pieces=30)
    triangles = shown.vertices[shown.faces]
    rgb = shade(triangles, hex_to_rgb(SWEPT_COLOUR), light)
    dpi = 100
    figure = Figure(figsize=(size[0] / dpi, size[1] / dpi), dpi=dpi)
    FigureCanvasAgg(figure)
    # add_axes is typed to return Axes; with projection="3d" it is an Axes3D
    axes: Axes3D = figure.add_axes((0.0, 0.0, 1.0, 0.95), projection="3d")
    axes.view_init(elev=ELEVATION, azim=AZIMUTH)
    axes.computed_zorder = False  # the outlines and the path over the solid, always
    axes.add_collection3d(
        Poly3DCollection(triangles, facecolors=rgb, edgecolors=rgb, linewidths=0.2, zorder=1)
    )
    for label, style, part in zip(_pose_labels(result), ("-", "--"), _poses(result)):
        axes.add_collection3d(
            Line3DCollection(
                outline(part),
                colors=PART_COLOUR,
                linewidths=1.2,
                linestyles=style,
                zorder=2,
                label=label,
            )
        )
    path = centroid_path(result)
    axes.plot(*path.T, color=PATH_COLOUR, lw=1.8, label="centroid's path", zorder=3)
    cube_axes(axes, np.concatenate([shown.vertices, path]))
    axes.set_xlabel("x")
    axes.set_ylabel("y")
    axes.set_zlabel("z")
    axes.set_title(view_title(result.report))
    axes.legend(loc="upper left")
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi)
    return buffer.getvalue()
