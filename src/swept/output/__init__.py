"""Outputs of a run: report.json, boundary meshes, the interactive view and a picture.

:func:`save` writes them all as one folder, atomically: a failed run leaves no half folder.
"""

from __future__ import annotations

import os
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import trimesh

from swept.mesh.patch import Patch
from swept.output.atomic import atomic_directory, write_bytes_atomic, write_text_atomic
from swept.output.export import MESH_FORMATS, concatenate_patches, export_mesh
from swept.output.folder import write_folder
from swept.output.picture import write_view_png
from swept.output.report import format_summary, stratum_entries, to_json, write_report
from swept.output.viewer import PLOTLY_SCRIPT, view_figure, write_view_html
from swept.singular.stratum import Stratum

__all__ = [
    "MESH_FORMATS",
    "atomic_directory",
    "concatenate_patches",
    "export_mesh",
    "format_summary",
    "save",
    "stratum_entries",
    "to_json",
    "view_figure",
    "view_title",
    "write_bytes_atomic",
    "write_report",
    "write_text_atomic",
    "write_view_html",
    "write_view_png",
]


def view_title(report: Mapping[str, Any]) -> str:
    """The pictures' title: the name, and the solid's volume with its error when built, in
    the spec's units cubed (swept does not know which units they are).

    >>> view_title({"name": "capsule", "boundary": {"volume": 0.134038, "volume_error": 5.2e-4,
    ...     "certified": True}})
    'capsule: V = 0.134038 ± 0.00052 units³'
    """
    title = str(report.get("name", "swept"))
    boundary = report.get("boundary")
    if boundary and boundary.get("volume") is not None:
        title += f": V = {boundary['volume']:.6g}"
        if boundary.get("volume_error") is not None:
            title += f" ± {boundary['volume_error']:.2g}"
        title += " units³" + ("" if boundary.get("certified") else " (not certified)")
    return title


def save(
    directory: str | os.PathLike[str],
    report: Mapping[str, Any],
    strata: Sequence[Stratum],
    patches: Sequence[Patch],
    formats: Sequence[str] = ("stl",),
    view: bool = True,
    *,
    on_boundary: Mapping[str, str] | None = None,
    solid: trimesh.Trimesh | None = None,
) -> list[Path]:
    """Write ``directory`` with report.json, boundary.<fmt> per format, view.html (and the
    plotly.min.js it loads), view.png.

    The boundary mesh is ``solid``; without one, the candidate strata are written
    together as strata.<fmt> instead (a soup of surfaces is no boundary). The folder is
    built beside ``directory`` and moved into place only when every file is written (an
    old folder there is replaced then). report.json is written last, with
    ``timings.output`` set to the seconds this took. Returns the final paths, in order.
    """
    start = time.perf_counter()
    mesh = solid if solid is not None else concatenate_patches(patches)
    stem = "boundary" if solid is not None else "strata"
    title = view_title(report)

    def views(work: Path) -> list[Path]:
        html = write_view_html(
            work / "view.html", strata, patches, title, on_boundary=on_boundary, solid=solid
        )
        png = write_view_png(
            work / "view.png", strata, patches, title, on_boundary=on_boundary, solid=solid
        )
        return [html, html.with_name(PLOTLY_SCRIPT), png]  # the script: beside the page

    return write_folder(directory, report, {stem: mesh}, formats, views if view else None, start)
