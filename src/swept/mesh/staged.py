"""Solids of serial sweeps built stage by stage (swept.model.stages): cost linear in N.

The inner three-parameter solid S_0 is assembled as any sweep of three parameters. Each
further motion M(v), v in [lo, hi], gives S_k = M(lo) S_{k-1} u M(hi) S_{k-1} u the sweeps
of the strata on the boundary of S_{k-1} (Weld and Leu): for each such stratum s(a, b)
the three-parameter sweep M(v) s(a, b) is analysed and assembled like any other, its
folds (the grazing curves of the moving surface) in closed form. Only strata that reach
the boundary are swept on: internal ones lie inside S_{k-1} and so do their sweeps. The
strata of the last stage are strata of the whole map (their fixed values: limits, roots
of rank conditions), so the boundary stays closed form where each stage's is.

Every stage is built on two grids (h and 2h), so the final volume is extrapolated like a
single union's.

The last stage leaves out, within a layer ``thin`` thick over the previous boundary (the
volume the chordal tolerance leaves uncertain anyway), what costs most and adds least,
and adds it to the volume's error: sweeps whose image holds almost no volume (a strip of
a surface nearly of revolution about the last axis: the RRPRR's held 0.0098 of 13.36 in
half of its last fine union's triangles, and the union without it had the same volume),
judged by the integral of |det x_q| before any analysis; then regions of a sweep, and
pieces, that add under 2 % of their own volume to the union (the front and back of a
surface turned round, mirror strata of a wrist: on the same shells), judged on the coarse
grid, which took the fine union from 1.3 to 6.5 million triangles; only what the coarse
grid kept is built on the fine one. Only the last stage leaves any out: a thin fin left
out earlier would be swept on into a volume of its area times the motion.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, replace

import numpy as np
import sympy as sp
import trimesh
from scipy.optimize import brentq

from swept.errors import BuildError
from swept.lambdified import vectorise
from swept.mesh.classify import boundary_shares
from swept.mesh.patch import Patch
from swept.mesh.solid import (
    NO_INTERIOR,
    Pair,
    Plan,
    Solid,
    extrapolated,
    left_out_note,
    union_leaving_out,
    union_meshes,
    union_pair,
    union_plan,
    union_with_regions,
    without_membranes,
)
from swept.mesh.tessellate import tessellate
from swept.mesh.threads import each
from swept.model import Parameter, ParametricEntity, Sweep
from swept.model.stages import Stage, Stages
from swept.singular.analysis import Analysis, analyze, distinct
from swept.singular.stratum import Kind, Stratum
from swept.singular.twins import Box, covered

GRID = 2001  # samples of a solved value along its parameter, to find where it is in bounds
RETRY = 10  # times the budget for a sweep whose strata are swept on (any stage but the last)
Job = tuple[Sweep, Analysis, list[Patch]]  # a sweep, its analysis, its strata's patches
NEGLIGIBLE = 1.0  # last-stage sweeps left out hold at most a layer `thin` thick over the boundary
QUADRATURE = 16  # cells per axis of the coarser midpoint rule for a sweep's volume bound


@dataclass(frozen=True, eq=False)
class Staged:
    """What the stages give: the last stage's strata and patches, and the solid."""

    strata: tuple[Stratum, ...]
    patches: tuple[Patch, ...]
    solid: Solid
    notes: tuple[str, ...]


def staged_solid(
    sweep: Sweep,
    stages: Stages,
    tolerance: float,
    refinement: float = 1.5,
    budget: float = 3.0,
    resolution: int | None = None,
    progress: Callable[[str, int, int], None] | None = None,
) -> Staged:
    """The solid of ``sweep`` by its ``stages``; ``tolerance`` is absolute (chordal).
    ``progress(label, i, n)`` is told of each stage's three-parameter sweeps as they end.
    A sweep whose folds have no closed form is analysed again with ``RETRY`` times the
    budget before the last stage (its strata are swept on), and cut by numbers in the
    last.

    Raises :class:`BuildError` where a stage cannot be built this way (a stratum solved as
    a function of both its free parameters, folds with no closed form).
    """
    count = 1 + len(stages.outer)
    first_label = f"stage 1 of {count} ({', '.join(p.name for p in stages.inner.parameters)})"
    if progress:
        progress(first_label, -1, 1)
    analysis = analyze(stages.inner, budget, diagonal=sweep.diagonal)
    if not _is_closed(analysis):  # its strata are swept on: worth more time
        analysis = analyze(stages.inner, RETRY * budget, diagonal=sweep.diagonal)
    _closed(analysis, "the first stage")
    strata = list(analysis.strata)
    patches = [tessellate(s, tolerance, resolution) for s in strata]
    pair = union_pair(stages.inner, analysis, patches, tolerance, refinement)
    thin = tolerance / refinement
    solid, coarse_body = _solid_of(pair, thin, strata)
    first = "a solid" if solid is not None else "a surface"
    if progress:
        progress(first_label, 0, 1)
    # a surface's flatness is no note: the stages after it sweep its strata on
    notes = list(analysis.notes) + [n for n in pair.notes if solid is not None or n != NO_INTERIOR]
    skipped = 0.0  # volume bound of the sweeps left out
    for k, stage in enumerate(stages.outer):
        after = stages.sweep_after(k + 1)
        # the last stage's folds need no closed form (its strata are not swept again)
        last = k + 1 == len(stages.outer)
        fine, coarse = [], []
        if solid is None:
            kept = strata
        else:
            shares = boundary_shares(solid, strata, patches, tolerance)
            kept = [s for s in strata if shares[s.id] > 0]
            for value in (stage.parameter.lower, stage.parameter.upper):
                fine.append(_moved(solid.mesh, stage, value))
                coarse.append(_moved(coarse_body, stage, value))
        swept: list[Stratum] = []
        numeric: list[Stratum] = []
        plans, shared = [], 0
        earlier: list[tuple[Stratum, list[Box]]] = []
        for stratum in kept:
            whole = _boxes(stratum)
            boxes = _uncovered(stratum, whole, earlier)
            shared += boxes != whole
            earlier.append((stratum, boxes))
            plans.append((stratum, [_sweep(sweep, stratum, stage, box) for box in boxes]))
        if shared:
            notes.append(
                f"stage {k + 2}: {shared} of {len(kept)} strata lie on earlier ones' surfaces "
                "with a free angle shifted (a wrist's flip); only what those do not cover "
                "is swept"
            )
        left_out: set[int] = set()
        bounds: list[float] = []  # of the volumes of the images of the last stage's sweeps
        layer = 0.0  # the volume the last stage may leave out: a layer over the boundary
        if last and solid is not None:
            layer = NEGLIGIBLE * thin * float(solid.mesh.area)
            subs = [sub for _, subs in plans for sub in subs]
            bounds = [image_volume(s) for s in subs]
            left_out, held = _negligible(bounds, layer)
            if left_out:
                skipped += held
                notes.append(
                    f"stage {k + 2}: {len(left_out)} of {len(subs)} sweeps left out, their "
                    f"images holding at most {held:.3g} (the integral of |det x_q|), which "
                    "the volume's error includes"
                )
        label = f"stage {k + 2} of {count} ({stage.parameter.name})"
        total = sum(len(subs) for _, subs in plans) - len(left_out)
        if progress:
            progress(label, -1, total)
        every = [(stratum, sub) for stratum, subs in plans for sub in subs]
        items = [item for i, item in enumerate(every) if i not in left_out]  # to analyse
        jobs: list[Job] = []
        analysed = _analysed(items, last, budget, sweep.diagonal, tolerance, resolution, jobs)
        done = _ended(progress, label, total) if progress else None
        if last:  # regions, then pieces, on the union's surfaces but for slivers
            kept_bounds = [bound for i, bound in enumerate(bounds) if i not in left_out]
            fine_union, coarse_union, held, more = _leaving_out(
                analysed,
                kept_bounds,
                fine,
                coarse,
                layer - skipped if solid is not None else None,
                tolerance,
                refinement,
                done,
            )
            skipped += held
            notes += [f"stage {k + 2}: {note}" for note in more]
        else:
            sub_pairs = each(lambda job: union_pair(*job, tolerance, refinement), analysed, done)
            fine += [p.fine for p in sub_pairs]
            coarse += [p.coarse for p in sub_pairs]
            fine_union, coarse_union = each(union_meshes, [fine, coarse])
        analyses = iter(job[1] for job in jobs)
        index = -1
        for stratum, subs in plans:
            for limit in (stage.parameter.lower, stage.parameter.upper):
                swept.append(_extended(stratum, {stage.parameter.symbol: limit}, after))
            for _ in subs:
                index += 1
                if index in left_out:
                    continue
                sub_analysis = next(analyses)
                swept += [
                    _joined(stratum, s, after)
                    for s in sub_analysis.strata
                    if s.samples is None and stage.parameter.symbol not in s.fixed  # M(lo) s,
                ]  # M(hi) s: above
                numeric += [  # zero sets (a root found by numbers is a surface as above)
                    _numeric_joined(stratum, s, after)
                    for s in sub_analysis.strata
                    if s.samples is not None
                ]
        pair = Pair(fine_union, coarse_union, pair.notes)
        if progress:
            progress(label, total - 1, total)
        found = distinct(swept, sweep.diagonal) + numeric
        strata = [replace(s, id=f"S{i + 1}") for i, s in enumerate(found)]
        if k + 1 < len(stages.outer):
            patches = [tessellate(s, tolerance, resolution) for s in strata]
            solid, coarse_body = _solid_of(pair, thin, strata)
    notes.append(
        f"built in stages: {first} of {', '.join(p.name for p in stages.inner.parameters)}, "
        f"then swept by {', '.join(s.parameter.name for s in stages.outer)} in turn"
    )
    final = [_in(sweep, s) for s in strata]
    body = extrapolated(Pair(pair.fine, pair.coarse), thin)
    if skipped:
        body = replace(body, volume_error=(body.volume_error or 0.0) + skipped)
    return Staged(
        tuple(final),
        tuple(tessellate(s, tolerance, resolution) for s in final),
        body,
        tuple(notes),
    )


def _analysed(
    items: list[tuple[Stratum, Sweep]],
    last: bool,
    budget: float,
    diagonal: float,
    tolerance: float,
    resolution: int | None,
    into: list[Job],
) -> Iterator[Job]:
    """Each sweep of ``items`` (with the stratum it sweeps) analysed and its strata
    tessellated, one at a time in this thread (the symbolic budget is the main thread's)
    while the threads of :func:`each` unite those before; each job kept in ``into`` too.
    A sweep before the last stage needs closed forms (its strata are swept again)."""
    for stratum, sub in items:
        sub_analysis = analyze(sub, budget, diagonal=diagonal)
        if not last and not _is_closed(sub_analysis):
            # its strata are swept again as surfaces of two parameters: worth more time
            # than one face of a single sweep (a KUKA iiwa's wrist strata needed 5 to 9 s,
            # against a budget of 3)
            sub_analysis = analyze(sub, RETRY * budget, diagonal=diagonal)
        if not last:
            _closed(sub_analysis, f"the sweep of {stratum.condition}")
        patches = [tessellate(s, tolerance, resolution) for s in sub_analysis.strata]
        into.append((sub, sub_analysis, patches))
        yield into[-1]


def _leaving_out(
    jobs: Iterable[Job],
    bounds: list[float],
    fine: list[trimesh.Trimesh],
    coarse: list[trimesh.Trimesh],
    budget: float | None,
    tolerance: float,
    refinement: float,
    done: Callable[[int], None] | None,
) -> tuple[trimesh.Trimesh, trimesh.Trimesh, float, list[str]]:
    """The last stage's fine and coarse unions of the moved solids ``fine``, ``coarse``
    and the sweeps of ``jobs``, leaving out what adds under ``DUPLICATE`` of its own volume
    on the coarse grid: first the regions of each sweep, in slivers thinner than ``thin``
    only, within a share of ``budget`` as its image's volume bound (``bounds``,
    :func:`image_volume`) is of theirs (the sweeps run side by side, so none can wait for
    what another used), then whole pieces by their share alone, within what the regions
    left. Only what is kept is built on the fine grid, which costs four times the coarse
    one.

    Where the stage before was a surface (``budget`` None: no solid's area to lay the
    layer on), no region is left out, and the pieces' layer lies over the area of a ball
    of the largest piece's volume, which bounds the union's from below (at a tolerance of
    0.1 the RRPRR's first two stages are thinner than that: its 28 sweeps united whole
    took 30 s, against 4 s at 1e-2).

    Returns the two unions, the volume left out (coarse), and notes saying so.
    """
    thin = tolerance / refinement  # what is left out lies in slivers thinner than this
    if budget is None:
        budgets: Iterable[float] = itertools.repeat(0.0)
    else:
        finite = np.where(np.isfinite(bounds), bounds, 0.0)
        budgets = budget * finite / max(float(finite.sum()), 1e-300)

    def planned(job_budget: tuple) -> tuple[Plan, tuple[trimesh.Trimesh, list[int], float]]:
        (sub, sub_analysis, sub_patches), budget = job_budget
        plan = union_plan(sub, sub_analysis, sub_patches, tolerance, refinement)
        _cut([plan], "the last stage")
        return plan, plan.coarse_leaving_out(budget, thin)

    # one pass of planning and coarse union per sweep: its Python beside another's C++
    results = each(planned, zip(jobs, budgets), done)
    plans, firsts = [plan for plan, _ in results], [first for _, first in results]
    regions = sum(len(p.boxes) for p in plans)
    kept_regions = [kept for _, kept, _ in firsts]
    held = sum(left for _, _, left in firsts)
    notes = []
    if sum(map(len, kept_regions)) < regions:
        notes.append(
            left_out_note(
                regions - sum(map(len, kept_regions)), regions, "regions of its sweeps", held
            )
        )
    moved = len(coarse)
    if budget is None:
        largest = max((abs(mesh.volume) for mesh, _, _ in firsts), default=0.0)
        budget = NEGLIGIBLE * thin * float((36 * np.pi * largest**2) ** (1 / 3))
    # the pieces by their share alone: their thickness would take one more union of the
    # size of the stage's (the RRPRR at both levels: 55 -> 90 s); the membership test checks
    coarse_union, united, near = union_leaving_out(
        coarse + [mesh for mesh, _, _ in firsts], budget - held, None
    )
    pieces = moved + sum(1 for mesh, _, _ in firsts if len(mesh.faces))
    if len(united) < pieces:
        held += near
        notes.append(left_out_note(pieces - len(united), pieces, "pieces", near, " of the union"))
    fine_union = union_with_regions(
        [fine[i] for i in united if i < moved],
        [(plans[i - moved], kept_regions[i - moved]) for i in united if i >= moved],
    )
    return fine_union, coarse_union, held, notes


def _cut(pairs: list, stage: str) -> None:
    """Raise :class:`BuildError` where the last stage's numeric folds were not cut along
    (``pairs``: its sweeps' pairs or plans): their union is no solid to stand on."""
    uncut = [note for p in pairs for note in p.notes if "not cut along" in note]
    if uncut:
        raise BuildError(f"{stage}: {uncut[0]}; not swept stage by stage")


def _negligible(bounds: list[float], budget: float) -> tuple[set[int], float]:
    """The indices of the sweeps to leave out, smallest image first while their volume
    ``bounds`` (:func:`image_volume`) add up to at most ``budget``; and that sum."""
    chosen, held = set(), 0.0
    for i in np.argsort(bounds, kind="stable"):
        if held + bounds[i] > budget:
            break
        chosen.add(int(i))
        held += bounds[i]
    return chosen, held


def image_volume(sweep: Sweep) -> float:
    """A bound on the volume of the image of a three-parameter sweep: the integral of
    |det x_q| over its box, which counts points reached twice twice (the area formula).

    The midpoint rule on QUADRATURE^3 and (2 QUADRATURE)^3 cells; the larger value plus
    their difference is returned, inf where x_q is not finite at every node.

    >>> import swept
    >>> from swept.mesh.staged import image_volume
    >>> turned = swept.loads('''
    ... name = "quarter-ring"
    ... [parameters]
    ... r = [1, 2]
    ... z = [0, 1]
    ... t = [0, "pi/2"]
    ... [entity]
    ... type = "parametric"
    ... point = ["r", 0, "z"]
    ... [[motions]]
    ... type = "rotation"
    ... axis = [0, 0, 1]
    ... angle = "t"
    ... ''')
    >>> round(image_volume(turned), 6)  # (pi / 4) (2^2 - 1^2)
    2.356194
    """
    jacobian = sweep.evaluate_jacobian
    size = sweep.upper - sweep.lower
    estimates = []
    for n in (QUADRATURE, 2 * QUADRATURE):
        t = (np.arange(n) + 0.5) / n
        unit = np.stack(np.meshgrid(t, t, t, indexing="ij"), -1).reshape(-1, 3)
        with np.errstate(all="ignore"):
            det = np.linalg.det(jacobian(sweep.lower + unit * size))
        if not np.isfinite(det).all():
            return np.inf
        estimates.append(float(np.abs(det).mean() * np.prod(size)))
    return max(estimates) + abs(estimates[1] - estimates[0])


def _ended(
    progress: Callable[[str, int, int], None], label: str, total: int
) -> Callable[[int], None]:
    """The progress of a stage's sweeps told, as :func:`each` counts them ended."""
    return lambda ended: progress(label, ended - 1, total)


def _solid_of(
    pair: Pair, thin: float, strata: list[Stratum]
) -> tuple[Solid | None, trimesh.Trimesh]:
    """A stage's solid, or None where its image is a surface (a spherical wrist: the tool a
    fixed distance from its centre), whose strata are then all swept on; and its coarse
    union without membranes (the solid's mesh is the fine one's).

    The next stage moves both: the RRPRR's third stage left 822 bubbles in a third of its
    union's triangles, which every union after cut again."""
    bodies = without_membranes(pair, thin)
    solid = extrapolated(pair, thin, bodies)
    if len(solid.mesh.faces):
        return solid, bodies[1].mesh
    if not strata:
        raise BuildError("a stage's image has neither volume nor a surface")
    return None, bodies[1].mesh


def _moved(mesh: trimesh.Trimesh, stage: Stage, value: sp.Expr) -> trimesh.Trimesh:
    """``mesh`` carried by the stage's motions at ``parameter = value``."""
    if not len(mesh.faces):
        return mesh
    points = np.asarray(mesh.vertices, dtype=float)
    for motion in stage.motions:
        rotation, translation = motion.rigid()
        at = {stage.parameter.symbol: value}
        r = np.array(rotation.xreplace(at).evalf(), dtype=float)
        y = np.array(translation.xreplace(at).evalf(), dtype=float).ravel()
        points = points @ r.T + y
    return trimesh.Trimesh(points, mesh.faces, process=False)


def _sweep(sweep: Sweep, stratum: Stratum, stage: Stage, box: Box) -> Sweep:
    """The three-parameter sweep of the stratum over ``box`` by the stage's motion."""
    (a0, a1), (b0, b1) = box
    a, b = stratum.free
    return Sweep(
        name=sweep.name,
        parameters=(Parameter(a.name, a0, a1), Parameter(b.name, b0, b1), stage.parameter),
        entity=ParametricEntity(tuple(stratum.point)),
        motions=stage.motions,
        constants=sweep.constants,
        source=sweep.source,
    )


def _boxes(stratum: Stratum) -> list[Box]:
    """The boxes of the stratum's domain on which its solved values stay within their
    bounds, with exact ends."""
    a, b = stratum.free
    return [
        (_exact(stratum, a, a0, a1), _exact(stratum, b, b0, b1))
        for (a0, a1), (b0, b1) in _valid_boxes(stratum)
    ]


def _uncovered(
    stratum: Stratum, boxes: list[Box], earlier: list[tuple[Stratum, list[Box]]]
) -> list[Box]:
    """``boxes`` less what the ``earlier`` strata's boxes already sweep under a shift of a
    free angle (:func:`swept.singular.twins.covered`)."""
    out = []
    for box in boxes:
        cuts = covered(stratum, box, earlier)
        pieces = [box]
        for axis in (0, 1):
            along = [(lo, hi) for k, lo, hi in cuts if k == axis]
            pieces = [
                (part, piece[1]) if axis == 0 else (piece[0], part)
                for piece in pieces
                for part in _minus(piece[axis], along)
            ]
        out += pieces
    return out


def _minus(interval: tuple[sp.Expr, sp.Expr], cuts: list[tuple[sp.Expr, sp.Expr]]):
    """The parts of ``interval`` outside every cut, those of negligible width dropped."""
    pieces = [interval]
    for c0, c1 in cuts:
        left = []
        for p0, p1 in pieces:
            if float(c1) <= float(p0) or float(c0) >= float(p1):
                left.append((p0, p1))
                continue
            if float(c0) > float(p0):
                left.append((p0, c0))
            if float(c1) < float(p1):
                left.append((c1, p1))
        pieces = left
    width = max(float(interval[1] - interval[0]), 1.0)
    return [(p0, p1) for p0, p1 in pieces if float(p1 - p0) > 1e-9 * width]


def _exact(stratum: Stratum, symbol: sp.Symbol, lo: float, hi: float) -> tuple[sp.Expr, sp.Expr]:
    """The bounds as exact numbers: the parameter's own where they are its limits."""
    p = stratum.sweep.parameters[stratum.sweep.symbols.index(symbol)]
    exact = {float(p.lower): p.lower, float(p.upper): p.upper}
    return tuple(exact.get(v, sp.Rational(v).limit_denominator(10**12)) for v in (lo, hi))


def _valid_boxes(stratum: Stratum) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """Boxes of the stratum's domain where every solved value lies within its bounds.

    A value solved as a function of one free parameter bounds that one to intervals (its
    ends by root finding where it meets a bound, by bisection where it stops being
    defined, as acos past 1); one of both free parameters is :class:`BuildError`.
    """
    intervals = [[stratum.domain[0]], [stratum.domain[1]]]
    for q, value in stratum.fixed.items():
        used = value.free_symbols & set(stratum.free)
        if not used:
            continue
        if len(used) > 1:
            raise BuildError(
                f"{q} = {value} depends on both free parameters of a stratum; "
                "not swept stage by stage"
            )
        (p,) = used
        k = stratum.free.index(p)
        lo, hi = stratum.sweep.parameters[stratum.sweep.symbols.index(q)].bounds
        runs = _runs(vectorise([value], (p,)), *stratum.domain[k], lo, hi)
        intervals[k] = _intersect(intervals[k], runs)
    return [(i, j) for i in intervals[0] for j in intervals[1] if i[1] > i[0] and j[1] > j[0]]


def _runs(
    curve: Callable[[np.ndarray], np.ndarray], start: float, stop: float, lo: float, hi: float
) -> list[tuple[float, float]]:
    """The maximal intervals of [start, stop] where lo <= curve(t) <= hi (and defined), for
    ``curve`` a function of the one parameter t from :func:`~swept.lambdified.vectorise`."""

    def fn(t: float | np.ndarray) -> np.ndarray:
        return curve(np.asarray(t)[..., None])[..., 0]

    def inside(t: np.ndarray) -> np.ndarray:
        with np.errstate(all="ignore"):
            v = fn(t)
        slack = 1e-12 * max(hi - lo, 1.0)
        return np.isfinite(v) & (v >= lo - slack) & (v <= hi + slack)

    t = np.linspace(start, stop, GRID)
    ok = inside(t)
    edges = np.flatnonzero(ok[1:] != ok[:-1])
    cuts = [_edge(fn, inside, t[i], t[i + 1], lo, hi) for i in edges]
    bounds = [start, *cuts, stop]
    states = [bool(ok[0])] + [not bool(ok[i]) for i in edges]
    return [(bounds[i], bounds[i + 1]) for i, state in enumerate(states) if state]


def _edge(fn, inside, t0: float, t1: float, lo: float, hi: float) -> float:
    """Where ``inside`` changes between t0 and t1: a root of fn - bound, else bisection."""
    with np.errstate(all="ignore"):
        v0, v1 = float(fn(t0)), float(fn(t1))
    for bound in (lo, hi):
        if np.isfinite(v0) and np.isfinite(v1) and (v0 - bound) * (v1 - bound) < 0:
            return brentq(lambda t, b=bound: float(fn(t)) - b, t0, t1, xtol=1e-14)
    first = bool(inside(np.array([t0]))[0])
    for _ in range(60):
        mid = (t0 + t1) / 2
        if bool(inside(np.array([mid]))[0]) == first:
            t0 = mid
        else:
            t1 = mid
    return t0 if first else t1


def _intersect(a: list[tuple[float, float]], b: list[tuple[float, float]]):
    out = []
    for a0, a1 in a:
        for b0, b1 in b:
            lo, hi = max(a0, b0), min(a1, b1)
            if hi > lo:
                out.append((lo, hi))
    return out


def _is_closed(analysis: Analysis) -> bool:
    return not analysis.unfolded and all(s.closed_form for s in analysis.strata)


def _closed(analysis: Analysis, what: str) -> None:
    """A stage before the last needs closed-form folds: the next stage sweeps each stratum
    as a surface of two parameters (a fold known only as a numeric zero set inside a box
    has three)."""
    if not _is_closed(analysis):
        raise BuildError(f"{what} has folds with no closed form; not swept stage by stage")


def _extended(stratum: Stratum, fixed: dict, after: Sweep) -> Stratum:
    """The stratum of the next stage at a limit of its parameter: M(limit) s."""
    values = {**stratum.fixed, **fixed}
    return _stratum(after, values, stratum.free, stratum.domain, stratum.condition, stratum)


def _joined(stratum: Stratum, sub: Stratum, after: Sweep) -> Stratum:
    """A stratum of the sweep of ``stratum`` as a stratum of the next stage: its fixed
    values, and the stratum's own with the sweep's fixed ones put in."""
    values = {q: v.xreplace(sub.fixed) for q, v in stratum.fixed.items()}
    values.update(sub.fixed)
    condition = f"{stratum.condition}; swept: {sub.condition}"
    return _stratum(after, values, sub.free, sub.domain, condition, stratum, sub)


def _numeric_joined(stratum: Stratum, sub: Stratum, after: Sweep) -> Stratum:
    """A numeric stratum of the sweep of ``stratum`` (a fold with no closed form: the last
    stage's, cut by swept.mesh.numeric_folds) as a stratum of ``after``: its samples'
    parameters completed with the stratum's fixed values."""
    assert sub.samples is not None  # a numeric stratum has its samples
    params, triangles = sub.samples
    columns = sub.sweep.symbols  # the stratum's two free parameters and the stage's
    q = np.empty((len(params), len(after.symbols)))
    for j, symbol in enumerate(columns):
        q[:, after.symbols.index(symbol)] = params[:, j]
    free = params[:, [columns.index(p) for p in stratum.free]]
    for symbol, value in stratum.fixed.items():
        with np.errstate(all="ignore"):
            at = vectorise([value], stratum.free)(free)[:, 0] if value.free_symbols else value
        q[:, after.symbols.index(symbol)] = at
    values = {p: v.xreplace(sub.fixed) for p, v in stratum.fixed.items()}
    values.update(sub.fixed)
    joined = _stratum(after, values, sub.free, sub.domain, "", stratum, sub)
    condition = f"{stratum.condition}; swept: {sub.condition}"
    kind: Kind = "interior" if joined.kind == "interior" else "mixed"  # a fold: not a face
    return replace(
        joined, kind=kind, condition=condition, closed_form=False, samples=(q, triangles)
    )


def _in(sweep: Sweep, stratum: Stratum) -> Stratum:
    """The last stage's stratum as one of ``sweep`` (the same parameters, maybe in another
    order: a numeric stratum's samples are reordered)."""
    if stratum.samples is None:
        return replace(stratum, sweep=sweep)
    q, triangles = stratum.samples
    order = [stratum.sweep.symbols.index(symbol) for symbol in sweep.symbols]
    return replace(stratum, sweep=sweep, samples=(q[:, order], triangles))


def _stratum(after: Sweep, fixed: dict, free, domain, condition: str, *sources) -> Stratum:
    order = {q: i for i, q in enumerate(after.symbols)}
    fixed = dict(sorted(fixed.items(), key=lambda kv: order[kv[0]]))
    bounds = {p.symbol: (p.lower, p.upper) for p in after.parameters}
    at_limit = [not v.free_symbols and v in bounds[q] for q, v in fixed.items()]
    kind: Kind = "face" if all(at_limit) else "interior" if not any(at_limit) else "mixed"
    return Stratum(
        id="",
        kind=kind,
        fixed=fixed,
        free=free,
        domain=domain,
        condition=condition,
        face=tuple(q for q in after.symbols if q not in fixed or fixed[q].free_symbols),
        sweep=after,
        closed_form=all(s.closed_form for s in sources),
        solved=tuple(q for s in sources for q in s.solved),
    )
