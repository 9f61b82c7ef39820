"""A mesh sweep solved: its solid built (:mod:`.assembly`), checked against the independent
membership (:mod:`.membership`) as every solid is (:func:`swept.mesh.certify.check_mesh`),
and the result that reports, prints and saves itself as ``swept run`` writes it."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np
import trimesh

from swept.errors import ArgumentError
from swept.mesh.certify import BAND, POINTS, Check, check_mesh, judged
from swept.mesh.solid import Solid
from swept.polyhedral.assembly import Built, build_bodies
from swept.polyhedral.job import MeshSweep

Progress = Callable[[str, int, int], None]
MEMBERSHIP = 0.05  # the check's membership tolerance, of the chordal one


@dataclass(frozen=True, eq=False, repr=False)
class MeshResult:
    """What :func:`sweep_mesh` found: the certified (or not) solid and how it was made."""

    job: MeshSweep
    solid: Solid
    tolerance: float  # absolute, chordal
    steps: int  # time steps of the fine grids, all segments
    pieces: int  # closed pieces united
    exact: bool  # translations only: prisms, no grid
    volumes: tuple[float, ...] = ()  # each body's own swept volume (an arm's links)
    timings: dict[str, float] = field(default_factory=dict)
    notes: tuple[str, ...] = ()

    @property
    def mesh(self) -> trimesh.Trimesh:
        return self.solid.mesh

    @property
    def volume(self) -> float:
        assert self.solid.volume is not None  # Solid.__post_init__ fills it
        return float(self.solid.volume)

    @property
    def certified(self) -> bool:
        return self.solid.certified

    @property
    def check(self) -> Check | None:
        return self.solid.check

    def contains(self, points, tolerance: float | None = None) -> np.ndarray:
        """Which (n, 3) points lie in the swept solid (the membership test, exact to
        ``tolerance``, default 1e-6 of the swept solid's diagonal)."""
        return self.job.contains(points, tolerance)

    @cached_property
    def report(self) -> dict:
        """The dict of report.json (docs/meshes.md)."""
        from swept.output.mesh_sweep import mesh_report

        return mesh_report(self)

    def save(
        self, directory: str | Path | None = None, formats=("stl",), view: bool = True
    ) -> list[Path]:
        """Write boundary.<fmt>, view.html (and its plotly.min.js), view.png and report.json."""
        from swept.output.mesh_sweep import save_mesh_sweep

        target = Path(directory) if directory else Path("swept-out") / self.job.name
        return save_mesh_sweep(target, self, formats, view)

    def __str__(self) -> str:
        from swept.output.mesh_sweep import mesh_summary

        return mesh_summary(self.report)

    def __repr__(self) -> str:
        state = "" if self.certified else ", not certified"
        bound = self.solid.volume_bound
        error = f" ± {bound:.2g}" if bound is not None else ""
        return f"<MeshResult {self.job.name}: V = {self.volume:.6g}{error}{state}>"


def sweep_mesh(
    job: MeshSweep,
    tolerance: float = 1e-3,
    resolution: int | None = None,
    progress: Progress | None = None,
    points: int = POINTS,
) -> MeshResult:
    """The solid ``job`` sweeps, within ``tolerance`` of the diagonal of its bounding box
    (chordal), ``resolution`` time steps per segment instead when given; checked at
    ``points`` random points against the membership test. An arm's links are first
    sampled into screws within a fraction of that tolerance of their true motion."""
    timings: dict[str, float] = {}
    start = time.perf_counter()
    absolute = tolerance * job.diagonal
    if job.workspace is not None:  # an arm over joint ranges: stage by stage
        if resolution is not None:
            raise ArgumentError(
                f"{job.name}: --resolution: an arm over joint ranges takes its grids from the "
                "tolerance; leave it out"
            )
        built: Built = job.workspace.build(absolute, progress)
    else:
        job = job.sampled(absolute)
        bodies = [(body.mesh, body.segments) for body in job.bodies]
        built = build_bodies(bodies, absolute, resolution, progress)
    timings["solid"] = time.perf_counter() - start
    start = time.perf_counter()
    if progress:
        progress("check", 0, 1)
    mesh = built.solid.mesh
    band = BAND * absolute
    lower = np.minimum(job.bounds[0], mesh.bounds[0]) - band
    upper = np.maximum(job.bounds[1], mesh.bounds[1]) + band
    membership = job.membership()
    # just outside its surface the membership costs ~ sqrt(speed / distance) steps a point
    # (a cube about its edge at 1e-5: 1.2 -> 43 s): walls there are the mesh's own, faces
    # with its inside on both sides (slits where the links' faces meet)
    check = check_mesh(
        lambda y: membership.contains(y, MEMBERSHIP * absolute),
        mesh,
        (lower, upper),
        absolute,
        points,
        region="the swept solid",
        own_walls=True,
    )
    solid = judged(built.solid, check)
    timings["check"] = time.perf_counter() - start
    notes = job.notes + built.notes + solid.notes
    return MeshResult(
        job, solid, absolute, built.steps, built.pieces, built.exact, built.volumes, timings, notes
    )
