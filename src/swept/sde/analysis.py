"""The motion analysis of a sweep: per motion, the SVF, autonomy, normal form and type.

For a spec, each motion that has a parameter becomes a motion of time (its parameters mapped
affinely onto [0, 1]); where one parameter drives all motions, their composition is analysed
too. The entry that is the whole sweep of the entity (the only motion, or the composition)
also gets the type 1 / type 2 decision when the entity is a convex planar region.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from swept.lambdified import vectorise
from swept.model import Sweep
from swept.sde.autonomy import Autonomy, autonomy_of
from swept.sde.field import SweepField, sweep_field
from swept.sde.motion import TimeMotion, composed_motion, spec_motions
from swept.sde.normal_form import (
    ScrewForm,
    TimeChange,
    instantaneous_screws,
    planar_time_change,
    screw_form,
)
from swept.sde.sweep_type import Arc, PlanarRegion, SweepType, region_of_entity, sweep_type

INSTANT_TIMES = np.linspace(0.0, 1.0, 11)


@dataclass(frozen=True, eq=False)
class MotionEntry:
    """Everything the SDE says about one motion of time."""

    motion: TimeMotion
    field: SweepField
    autonomy: Autonomy
    screw: ScrewForm | None
    instantaneous: tuple[tuple[float, ScrewForm], ...]
    time_change: TimeChange | None
    sweep_type: SweepType | None

    @property
    def kind(self) -> str:
        return "general" if self.screw is None else self.screw.kind

    def __str__(self) -> str:
        lines = [f"{self.motion.label}", f"  {self.autonomy}"]
        if self.screw is not None:
            lines.append(f"  {self.screw}")
        else:
            lines.append("  general motion; instantaneous screw axes:")
            lines += [f"    t = {t:.2f}: {s}" for t, s in self.instantaneous[::5]]
        if self.time_change is not None:
            lines.append(f"  change of time: {self.time_change}")
        if self.sweep_type is not None:
            lines.append(f"  {self.sweep_type}")
        lines += [f"  note: {n}" for n in self.motion.notes]
        return "\n".join(lines)


def analyze_time_motion(
    motion: TimeMotion, region: Arc | PlanarRegion | None = None, tol: float | None = None
) -> MotionEntry:
    """Field, autonomy (Thm 3.2), normal form or instantaneous screws, change of time, type.

    Parameters
    ----------
    motion : TimeMotion
        sigma_t(x) = xi(t) + A(t) x for t in [0, 1].
    region : Arc or PlanarRegion, optional
        The moving set Q at its t = 0 place: with it, the type 1 / type 2 decision.
    tol : float, optional
        The size below which a derived quantity counts as zero (default the motion's).

    Returns
    -------
    MotionEntry
        ``field`` (the sweep vector field), ``autonomy``, ``screw`` (the normal form of an
        autonomous motion, else None), ``instantaneous`` (time, screw) pairs of a general
        one, ``time_change`` (planar motions) and ``sweep_type`` (with a region).

    Raises
    ------
    MotionError
        B = A'A^T is not skew-symmetric (the motion is not rigid).

    Examples
    --------
    >>> import sympy as sp
    >>> from swept.sde import symbolic_motion
    >>> t = sp.Symbol("t")
    >>> c, s = sp.cos(sp.pi * t / 2), sp.sin(sp.pi * t / 2)
    >>> motion = symbolic_motion([[c, -s, 0], [s, c, 0], [0, 0, 1]], [0, 0, t])  # a screw
    >>> from swept.sde import analyze_time_motion
    >>> entry = analyze_time_motion(motion)
    >>> entry.kind, entry.autonomy.autonomous, round(entry.screw.pitch, 6)
    ('twist', True, 0.63662)
    """
    svf = sweep_field(motion)
    autonomy = autonomy_of(svf, tol)
    tol = motion.tolerance if tol is None else tol
    # B and b: set exactly where the sweep is autonomous
    screw = (
        screw_form(autonomy.B, autonomy.b, tol)
        if autonomy.B is not None and autonomy.b is not None
        else None
    )
    instantaneous = () if screw else instantaneous_screws(svf, INSTANT_TIMES, tol)
    change = planar_time_change(svf, tol) if motion.dim == 2 else None
    kind = sweep_type(svf, region, screw) if region is not None else None
    return MotionEntry(motion, svf, autonomy, screw, instantaneous, change, kind)


@dataclass(frozen=True, eq=False)
class MotionAnalysis:
    """The analysis of a sweep's motions (report.json's dict is the output side's:
    :func:`swept.output.motion_report.analysis_report`)."""

    name: str
    entries: tuple[MotionEntry, ...]
    composed: MotionEntry | None = None
    points: np.ndarray | None = field(default=None, repr=False)
    shape: tuple[int, ...] | None = None  # the grid ``points`` come in (see entity_grid)

    @property
    def whole(self) -> MotionEntry | None:
        """The entry that moves the entity as the sweep does, if there is one."""
        if self.composed is not None:
            return self.composed
        return self.entries[0] if len(self.entries) == 1 else None

    def __str__(self) -> str:
        parts = [f"motion analysis of {self.name}"] + [str(e) for e in self.entries]
        if self.composed is not None:
            parts.append(str(self.composed))
        return "\n".join(parts)


def entity_grid(sweep: Sweep, per_axis: int | None = None) -> tuple[np.ndarray, tuple[int, ...]]:
    """A grid of the entity's points over its parameter box (for pictures), row-major, and
    its shape: ``per_axis`` points along each parameter the entity depends on (default 13
    for a curve or a surface, 9 for a solid)."""
    symbols = set().union(*(c.free_symbols for c in sweep.entity_point))
    params = [p for p in sweep.parameters if p.symbol in symbols]
    if not params:
        return np.array([[float(c) for c in sweep.entity_point]]), ()
    per_axis = per_axis or (13 if len(params) <= 2 else 9)
    axes = [np.linspace(*p.bounds, per_axis) for p in params]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, len(params))
    points = vectorise(list(sweep.entity_point), tuple(p.symbol for p in params))(grid)
    return points, (per_axis,) * len(params)


def entity_points(sweep: Sweep, per_axis: int | None = 7) -> np.ndarray:
    """A grid of the entity's points over its parameter box (for pictures)."""
    return entity_grid(sweep, per_axis)[0]


def analyze_motion(source: Sweep | TimeMotion, tol: float | None = None) -> MotionAnalysis:
    """Analyse a spec's sweep (each motion, and the composition) or one motion of time.

    Parameters
    ----------
    source : Sweep or TimeMotion
        A spec's sweep (:func:`swept.load`): each motion with a parameter becomes a motion
        of time, its parameter mapped affinely onto [0, 1]; or one motion of time
        (:func:`~swept.sde.symbolic_motion`, :func:`~swept.sde.keyframe_motion`, ...).
    tol : float, optional
        The size below which a derived quantity counts as zero; default each motion's own
        ``tolerance``.

    Returns
    -------
    MotionAnalysis
        One :class:`MotionEntry` per motion (``entries``), the composed motion where one
        parameter drives them all (``composed``), ``whole`` (the entry that moves the entity
        as the sweep does: it carries the type 1 / type 2 verdict when the entity is a convex
        planar region), and the entity's (P, 3) grid ``points`` at its starting place
        (:func:`swept.output.motion_report.analysis_report` makes ``swept motion``'s
        report.json of it).

    Raises
    ------
    MotionError
        A motion that is not rigid (A(t) not a rotation, B = A'A^T not skew).

    Examples
    --------
    >>> import swept
    >>> analysis = swept.analyze_motion(swept.load("sde-square-rotation-type1"))
    >>> entry = analysis.whole
    >>> entry.kind, entry.autonomy.autonomous, entry.sweep_type.type
    ('rotation', True, 1)
    >>> print(entry.screw)
    rotation about L through [0.0, 0.0, 0.0] along [0.0, 0.0, 1.0], omega = 4.71239
    """
    if isinstance(source, TimeMotion):
        return MotionAnalysis(source.label, (analyze_time_motion(source, tol=tol),))
    motions = spec_motions(source)
    composed = composed_motion(source)
    whole = composed if composed is not None else (motions[0] if len(motions) == 1 else None)
    region = None
    if whole is not None:
        region = region_of_entity(source)
        if region is not None and whole.start is not None:
            region = region.moved(*whole.start)
    entries = tuple(analyze_time_motion(m, region if m is whole else None, tol) for m in motions)
    entry = analyze_time_motion(composed, region, tol) if composed is not None else None
    points, shape = entity_grid(source)
    if whole is not None:
        points = whole.placed(points)
    return MotionAnalysis(source.name, entries, entry, points, shape=shape)
