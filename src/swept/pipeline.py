"""``solve``: a sweep -> its strata, their meshes and the report (the flow of docs/method.md)."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import trimesh

from swept.errors import ArgumentError, BuildError
from swept.machining.job import Machining
from swept.machining.removal import Removal, machine
from swept.mesh.certify import Check, certify
from swept.mesh.classify import boundary_shares, on_boundary
from swept.mesh.hull import hull_solid
from swept.mesh.patch import Patch
from swept.mesh.solid import Solid, assemble
from swept.mesh.staged import staged_solid
from swept.mesh.tessellate import tessellate
from swept.mesh.threads import both
from swept.model import Sweep
from swept.model.stages import serial_stages
from swept.polyhedral.job import MeshSweep
from swept.singular.analysis import Analysis, analyze
from swept.singular.periods import one_period
from swept.singular.stratum import Stratum

if TYPE_CHECKING:
    from swept.polyhedral.solve import MeshResult

Progress = Callable[[str, int, int], None]
STAGED = 5  # parameters from which a serial sweep's solid is built stage by stage first
# (with four, stage by stage where the union of the 3-face regions is refused)
ALL_FACES = 5  # most parameters whose 3-faces are analysed one by one where stages fail
# (six give 160 of them, seven 560: past any time limit, and a union of their regions
# would be refused for its size anyway)


@dataclass(frozen=True, eq=False, repr=False)
class Result:
    """What ``solve`` found: strata, one patch each, the solid, notes and stage timings.

    Attributes
    ----------
    sweep : Sweep
        The sweep solved (cut to one period of its angles, where it repeats).
    strata : tuple of Stratum
        The candidate boundary surfaces, ids ``S1``, ``S2``, ...
    patches : tuple of Patch
        One triangle mesh per stratum, in order.
    notes : tuple of str
        What the user should know: numeric fallbacks, a solid that was not built and why.
    timings : dict of str to float
        Seconds per stage.
    tolerance : float
        The absolute chordal tolerance the strata were meshed to.
    solid : Solid or None
        The watertight boundary of x(Q) and its volume; None when none was built.
    shares : dict of str to float or None
        Per stratum id, the share of it on the solid's boundary.

    Examples
    --------
    >>> import swept
    >>> result = swept.solve(swept.loads('''
    ... name = "slab"
    ... [parameters]
    ... u = [0, 1]
    ... v = [0, 1]
    ... s = [0, 2]
    ... [entity]
    ... type = "parametric"
    ... point = ["u", "v", 0]
    ... [[motions]]
    ... type = "translation"
    ... offset = [0, 0, "s"]
    ... '''), solid=False)
    >>> result
    <Result slab: 6 strata, no solid>
    >>> [(s.id, s.condition) for s in result.strata[:2]]
    [('S1', 's = 0 (limits)'), ('S2', 's = 2 (limits)')]
    >>> result.contains([[0.5, 0.5, 1.0], [0.5, 0.5, 3.0]])
    array([ True, False])
    """

    sweep: Sweep
    strata: tuple[Stratum, ...]
    patches: tuple[Patch, ...]
    notes: tuple[str, ...]
    timings: dict[str, float]
    tolerance: float
    solid: Solid | None = None
    shares: dict[str, float] | None = None

    @property
    def mesh(self) -> trimesh.Trimesh | None:
        """The solid's watertight boundary (None when no solid was built: see ``notes``)."""
        return self.solid.mesh if self.solid is not None else None

    @cached_property
    def strata_mesh(self) -> trimesh.Trimesh:
        """All candidate strata together: a soup of surfaces, not a solid (no volume)."""
        from swept.output.export import concatenate_patches

        return concatenate_patches(self.patches)

    @cached_property
    def on_boundary(self) -> dict[str, str] | None:
        """stratum id -> "all" | "part" | "none" (internal)."""
        return on_boundary(self.shares) if self.shares is not None else None

    def contains(self, points, tolerance: float | None = None) -> np.ndarray:
        """Which (M, 3) points lie in x(Q): solves x(q) = y over Q (swept.mesh.contains)."""
        from swept.mesh.contains import contains

        return contains(self.sweep, np.asarray(points, dtype=float).reshape(-1, 3), tolerance)

    @property
    def volume(self) -> float | None:
        return self.solid.volume if self.solid is not None else None

    @property
    def certified(self) -> bool:
        """Whether the solid passed the membership test's check (swept.mesh.certify)."""
        return self.solid is not None and self.solid.certified

    @property
    def check(self) -> Check | None:
        """The membership test's check of the solid (None without a solid)."""
        return self.solid.check if self.solid is not None else None

    @cached_property
    def report(self) -> dict:
        """The dict of report.json (docs/report.md §4)."""
        from swept.output.report import stratum_entries

        return {
            "name": self.sweep.name,
            "description": self.sweep.description,
            "parameters": {p.name: list(p.bounds) for p in self.sweep.parameters},
            "map": [str(c) for c in self.sweep.point],
            **({"domain": self.sweep.domain.describe()} if self.sweep.domain else {}),
            "tolerance": self.tolerance,
            "strata": stratum_entries(self.strata, self.patches, self.on_boundary),
            **({"boundary": self.solid.describe()} if self.solid is not None else {}),
            "notes": list(self.notes),
            "timings": dict(self.timings),
        }

    def save(
        self, directory: str | Path | None = None, formats=("stl",), view: bool = True
    ) -> list[Path]:
        """Write report.json, boundary.<fmt>, view.html (and its plotly.min.js) and view.png
        into ``directory``."""
        from swept.output import save

        target = Path(directory) if directory else Path("swept-out") / self.sweep.name
        return save(
            target,
            self.report,
            self.strata,
            self.patches,
            formats,
            view,
            on_boundary=self.on_boundary,
            solid=self.solid.mesh if self.solid is not None else None,
        )

    def __str__(self) -> str:
        from swept.output.report import format_summary

        return format_summary(self.report)

    def __repr__(self) -> str:
        solid = "no solid" if self.solid is None else f"V = {self.solid.volume:.6g}"
        if self.solid is not None:
            solid += f" ± {self.solid.volume_bound:.2g}" + (
                "" if self.certified else ", not certified"
            )
        return f"<Result {self.sweep.name}: {len(self.strata)} strata, {solid}>"

    def _repr_html_(self) -> str:
        rows = "".join(
            f"<tr><td>{s.id}</td><td>{s.kind}</td><td>{s.condition}</td></tr>" for s in self.strata
        )
        head = "<tr><th>id</th><th>kind</th><th>condition</th></tr>"
        return f"<pre>{self}</pre><table>{head}{rows}</table>"


def solve(
    sweep: Sweep | Machining | MeshSweep,
    tolerance: float = 1e-3,
    resolution: int | None = None,
    budget: float = 3.0,
    progress: Progress | None = None,
    solid: bool = True,
    refinement: float = 1.5,
    method: str = "jacobian",
    workers: int | None = None,
    scheduler: str | None = None,
) -> Result | Removal | MeshResult:
    """Strata of ``sweep`` in closed form where possible, meshed, and the solid they bound.

    A :class:`Machining` job (a cutter along G-code) goes to
    :func:`swept.machining.removal.machine`, a :class:`MeshSweep` (a triangle mesh moved by
    screws) to :func:`swept.polyhedral.solve.sweep_mesh`; a :class:`Sweep` is analysed here.

    Parameters
    ----------
    sweep : Sweep or Machining or MeshSweep
        What :func:`swept.load` returns.
    tolerance : float, default 1e-3
        The chordal error, relative to the diagonal of x(Q)'s bounding box (for a machining
        job, to the cutter's diameter).
    resolution : int, optional
        An N x N grid per stratum instead of the tolerance's (for a mesh sweep, the time
        steps per segment).
    budget : float, default 3.0
        Symbolic seconds per face of Q before falling back to numbers.
    progress : callable, optional
        Called as ``progress(stage, i, n)`` while a stage runs: ``"singular"``, ``"mesh"``,
        ``"solid"`` and ``"check"`` for a sweep (a stage's label when its solid is built
        stage by stage), ``"moves"`` for a machining job; ``i`` is -1 as a stage begins
        (nothing done yet), then the index of each step as it ends.
    solid : bool, default True
        Trim the strata to the watertight boundary of x(Q) and measure it; False stops at the
        meshed strata.
    refinement : float, default 1.5
        The solid's parameter grids are this many times finer than the strata's (the mesh's
        volume error falls as its square; the reported volume is extrapolated from two
        grids).
    method : {"jacobian", "envelope"}
        How the solid is built: from the regions of Q cut along the Jacobian's folds, or
        from the grazing curves of the entity's boundary (swept.mesh.envelope; one-parameter
        motions of a solid entity).
    workers : int, optional
        For a machining job: its unions as dask tasks on a local cluster of this many
        workers (1: in this process; default one per core for long programs).
    scheduler : str, optional
        For a machining job: the address of a dask scheduler to run its unions on.

    Returns
    -------
    Result or Removal or MeshResult
        For a sweep, a :class:`Result`: strata, patches, the solid (None, with a note
        saying why, when it cannot be built), notes and timings.

    Raises
    ------
    ArgumentError
        ``method`` is not one of :data:`BUILDERS`.
    SpecError
        x(Q) has no finite point, or reaches beyond the floating-point range.
    BuildError
        A serial sweep of more than :data:`ALL_FACES` parameters whose stages cannot be
        built (the message says why): its 3-faces are too many to analyse instead.

    Examples
    --------
    >>> import swept
    >>> sweep = swept.loads('''
    ... name = "slab"
    ... [parameters]
    ... u = [0, 1]
    ... v = [0, 1]
    ... s = [0, 2]
    ... [entity]
    ... type = "parametric"
    ... point = ["u", "v", 0]
    ... [[motions]]
    ... type = "translation"
    ... offset = [0, 0, "s"]
    ... ''')
    >>> result = swept.solve(sweep)
    >>> result
    <Result slab: 6 strata, V = 2 ± ...>
    >>> round(result.volume, 9), result.certified
    (2.0, True)
    >>> swept.solve(sweep, method="sampling")
    Traceback (most recent call last):
        ...
    swept.errors.ArgumentError: method must be one of 'jacobian', 'envelope', not 'sampling'
    """
    if method not in BUILDERS:
        raise ArgumentError(
            f"method must be one of {', '.join(map(repr, BUILDERS))}, not {method!r}"
        )
    if isinstance(sweep, Machining):
        return machine(sweep, tolerance, progress, workers, scheduler)
    if isinstance(sweep, MeshSweep):
        from swept.polyhedral.solve import sweep_mesh

        return sweep_mesh(sweep, tolerance, resolution, progress)
    timings: dict[str, float] = {}
    start = time.perf_counter()
    sweep, period_notes = one_period(sweep)
    absolute = tolerance * sweep.diagonal
    stages = serial_stages(sweep) if len(sweep.parameters) > 3 else None
    staged = solid and method == "jacobian" and stages is not None
    if staged and len(sweep.parameters) >= STAGED:
        try:
            return _staged(sweep, stages, absolute, refinement, budget, resolution, progress)
        except BuildError as exc:
            n = len(sweep.parameters)
            if n > ALL_FACES:
                faces = math.comb(n, 3) * 2 ** (n - 3)
                raise BuildError(
                    f"{exc}; the {faces} 3-faces of Q ({n} parameters) are too many to "
                    "analyse instead: no solid built"
                ) from None
            period_notes += (f"{exc}; the solid is built from all of Q's faces instead",)
            staged = False
    analysis = analyze(
        sweep, budget, progress=(lambda i, n: progress("singular", i, n)) if progress else None
    )
    notes = period_notes + analysis.notes
    timings["singular"] = time.perf_counter() - start
    start = time.perf_counter()
    tessellated = []
    for i, stratum in enumerate(analysis.strata):
        if progress:
            progress("mesh", i, len(analysis.strata))
        tessellated.append(tessellate(stratum, absolute, resolution))
    timings["mesh"] = time.perf_counter() - start
    patches = tuple(tessellated)
    if not solid:
        return Result(sweep, analysis.strata, patches, notes, timings, absolute)
    start = time.perf_counter()
    if progress:
        progress("solid", -1, 1)  # started, nothing done: the bar runs until it is built
    # With 5 or more parameters no union of 3-face images is sure to cover x(Q) (a point's
    # preimage can miss every 3-face): where x(Q) is convex its strata's hull is, first.
    first = method == "jacobian" and len(sweep.parameters) >= 5
    hull = hull_solid(sweep, analysis.strata, patches, absolute, refinement) if first else None
    try:
        body = (
            hull
            if hull is not None
            else BUILDERS[method](sweep, analysis, patches, absolute, refinement)
        )
    except BuildError as exc:
        if staged:  # four parameters: the union of the 3-face regions first, then stages
            try:
                return _staged(
                    sweep,
                    stages,
                    absolute,
                    refinement,
                    budget,
                    resolution,
                    progress,
                    notes,
                    timings,
                )
            except BuildError as staged_exc:
                exc = BuildError(f"{exc}; stage by stage: {staged_exc}")
        if method == "jacobian" and not first:
            hull = hull_solid(sweep, analysis.strata, patches, absolute, refinement)
        if hull is None:
            timings["classify"] = time.perf_counter() - start
            notes += (f"{exc}; strata.stl holds the candidate strata (no volume)",)
            return Result(sweep, analysis.strata, patches, notes, timings, absolute)
        refused = str(exc).removesuffix("; no solid built")
        body = replace(hull, notes=(f"no union of 3-face regions: {refused}", *hull.notes))
    timings["solid"] = time.perf_counter() - start
    if progress:
        progress("solid", 0, 1)
    return _finished(sweep, analysis.strata, patches, notes, timings, absolute, body, progress)


def _staged(
    sweep: Sweep,
    stages,
    absolute: float,
    refinement: float,
    budget: float,
    resolution: int | None,
    progress: Progress | None,
    notes: tuple[str, ...] = (),
    timings: dict[str, float] | None = None,
) -> Result:
    """The solid built stage by stage (swept.mesh.staged), classified and certified."""
    start = time.perf_counter()
    built = staged_solid(sweep, stages, absolute, refinement, budget, resolution, progress)
    timings = {**(timings or {}), "stages": time.perf_counter() - start}
    return _finished(
        sweep,
        built.strata,
        built.patches,
        notes + built.notes,
        timings,
        absolute,
        built.solid,
        progress,
    )


def _finished(
    sweep: Sweep,
    strata: tuple[Stratum, ...],
    patches: tuple[Patch, ...],
    notes: tuple[str, ...],
    timings: dict[str, float],
    tolerance: float,
    body: Solid,
    progress: Progress | None,
) -> Result:
    """Classify the strata against the solid and certify it, side by side (neither needs
    the other), and gather the result."""
    from swept.output.export import concatenate_patches

    soup = concatenate_patches(patches) if not len(body.mesh.faces) else None

    def classify() -> dict[str, float]:
        start = time.perf_counter()
        shares = boundary_shares(body, strata, patches, tolerance)
        timings["classify"] = time.perf_counter() - start
        return shares

    def check() -> Solid:
        start = time.perf_counter()
        checked = certify(sweep, body, tolerance, strata=soup)
        timings["check"] = time.perf_counter() - start
        return checked

    if progress:
        progress("check", -1, 1)
    shares, body = both(classify, check)
    if progress:
        progress("check", 0, 1)
    return Result(sweep, strata, patches, notes + body.notes, timings, tolerance, body, shares)


def _envelope(
    sweep: Sweep, analysis: Analysis, patches: tuple[Patch, ...], absolute: float, refinement: float
) -> Solid:
    """The envelope path's solid; a sweep it cannot take (EnvelopeError) or whose motion
    the sweep differential equation cannot use (MotionError) is a :class:`BuildError`."""
    from swept.errors import MotionError
    from swept.mesh.envelope import sweep_envelope

    try:
        return sweep_envelope(sweep, tolerance=absolute / sweep.diagonal)
    except (BuildError, MotionError) as exc:
        raise BuildError(f"envelope method: {exc}") from None


Builder = Callable[[Sweep, Analysis, tuple[Patch, ...], float, float], Solid]
BUILDERS: dict[str, Builder] = {"jacobian": assemble, "envelope": _envelope}
"""The ways to build a solid from a sweep's analysis and its meshed strata (absolute
chordal tolerance, refinement): by name, as ``solve(method=...)`` and ``--method`` take."""
