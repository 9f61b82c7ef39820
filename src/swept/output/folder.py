"""The run folder, written the same way for every kind of run (a sweep, a machining job, a
mesh sweep): each mesh in each format, then the views, then report.json last with
``timings.output``, all in one folder that appears whole or not at all
(:func:`swept.output.atomic.atomic_directory`)."""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import trimesh

from swept.output.atomic import atomic_directory
from swept.output.export import check_format, export_mesh
from swept.output.report import write_report


def write_folder(
    directory: str | os.PathLike[str],
    report: Mapping[str, Any],
    meshes: Mapping[str, trimesh.Trimesh],
    formats: Sequence[str],
    views: Callable[[Path], Sequence[Path]] | None,
    start: float,
) -> list[Path]:
    """Write ``directory``: ``stem.<fmt>`` for each of ``meshes`` and ``formats``, the files
    ``views`` writes into the working folder (None: no views), and report.json with
    ``timings.output`` the seconds since ``start`` (a ``time.perf_counter()``). Returns the
    final paths, in order. A format swept cannot write is refused before any file is."""
    names = list(dict.fromkeys(check_format(f) for f in formats))
    target = Path(directory)
    written: list[str] = []
    with atomic_directory(target) as work:
        for stem, mesh in meshes.items():
            for name in names:
                written.append(export_mesh(mesh, work / f"{stem}.{name}").name)
        if views is not None:
            written += [path.name for path in views(work)]
        timings = {**report.get("timings", {}), "output": time.perf_counter() - start}
        written.append(write_report(work / "report.json", {**report, "timings": timings}).name)
    return [target / name for name in written]
