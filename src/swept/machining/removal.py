"""What a program removes: the exact sweep of every move, united, cut from the stock.

Each move's region is exact (:mod:`swept.machining.segment_sweep`: a hull for a line, a
revolved meridian region for an arc about the tool axis, chords within the tolerance
otherwise), meshed inscribed within the chordal tolerance. The moves are united as a tree:
chunks of consecutive moves united at once (manifold3d's batch union), then the chunks'
solids united in groups, so no boolean ever sees the whole program; with ``workers`` or a
``scheduler`` the chunks and groups are dask tasks (:mod:`swept.machining.distributed`).
Every union is simplified (:func:`compact`: manifold3d drops the vertices its booleans
leave on flat faces and straight edges, moving no surface by more than ``SIMPLIFY`` of the
tolerance), and in this process the tree is reduced as the chunks come (at most GROUP
solids wait on each level), so memory follows the swept region's shape, not the number of
moves.
Rapid moves are part of the sweep (the tool is there), and a rapid that meets material
still present at its time is a collision. The removed volume is checked at run time
against the exact membership of the moves (:func:`inside_program`) at random points of the
stock, a computation that shares nothing with the meshes.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from pathlib import Path

import manifold3d
import numpy as np
import trimesh

from swept.machining.cutter import Cutter
from swept.machining.gcode import Segment
from swept.machining.job import Machining, Stock
from swept.machining.rotary import (
    in_rotary_move,
    keeps_axis,
    orientation,
    pivot_offset,
    rotary_bounds,
    rotary_solid,
    rotary_summary,
    tilted_solid,
    tool_frame,
    upright,
)
from swept.machining.segment_sweep import arc_sweep, in_arc_sweep, in_line_sweep
from swept.mesh.certify import Check, check_mesh, jittered
from swept.mesh.manifold import arrays_of, solid_of, trimesh_of, unite

CHUNK = 64  # consecutive moves united in one task
GROUP = 8  # solids united at once above the chunks
BY_SEGMENT = 20  # rows of removed_by_segment
DISTRIBUTED_FROM = 5000  # moves from which the unions run on dask by default
POINTS = 20_000  # the check's random points (the membership of moves is cheap)
COLLISION_POINTS = 4096  # per rapid that meets the stock
SIMPLIFY = 1e-6  # of the chordal tolerance: how far compact() may move a surface
Progress = Callable[[str, int, int], None]
Arrays = tuple[np.ndarray, np.ndarray]  # (vertices, faces): what crosses process borders


@lru_cache(maxsize=8)
def _cutter_solid(cutter: Cutter, tolerance: float) -> manifold3d.Manifold:
    return cutter.manifold(tolerance)


def _manifold(mesh: trimesh.Trimesh) -> manifold3d.Manifold:
    return solid_of(mesh.vertices, mesh.faces, "a mesh of the program")


def move_solid(cutter: Cutter, move: Segment, tolerance: float) -> manifold3d.Manifold:
    """The region ``move`` sweeps, meshed inscribed within ``tolerance`` (mm): a tilted
    cutter's in its own frame (:mod:`swept.machining.rotary`), a turning one's by the mesh
    engine."""
    if not upright(move):
        if not keeps_axis(move):
            return rotary_solid(cutter, move, tolerance)
        rotation, local = tool_frame(move)
        return tilted_solid(rotation, move_solid(cutter, local, tolerance))
    body = _cutter_solid(cutter, tolerance)
    if move.kind != "arc":
        copies = [body.translate(move.start), body.translate(move.end)]
        return manifold3d.Manifold.batch_hull(copies)
    mesh, _ = arc_sweep(
        cutter, move.centre, move.normal, move.start, move.angle, move.advance, tolerance
    )
    return _manifold(mesh)


def _arrays(solid: manifold3d.Manifold) -> Arrays:
    vertices, faces = arrays_of(solid)
    return vertices[:, :3].copy(), faces


def _from_arrays(arrays: Arrays) -> manifold3d.Manifold:
    return solid_of(*arrays, "a union of moves")


def compact(solid: manifold3d.Manifold, tolerance: float) -> manifold3d.Manifold:
    """``solid`` with the vertices that a boolean leaves on its flat faces and straight
    edges removed: as_original forgets which input each triangle came from (so coplanar
    triangles of different moves form one face), then manifold3d's simplify collapses
    what is flat or straight to within ``SIMPLIFY * tolerance`` (the result's vertices are
    a subset of the solid's). Without it a pocket's walls keep a vertex for every row end
    of every layer: the union of 4122 moves had 164,068 triangles, compacted 1,030 (the
    volume moved by 3e-7 mm^3 of 26,310)."""
    return solid.as_original().simplify(SIMPLIFY * tolerance)


def chunk_solid(cutter: Cutter, moves: Sequence[Segment], tolerance: float) -> Arrays:
    """The union of the regions of ``moves`` (one task of the tree); a flat cutter's runs of
    level lines at one height as one extruded section (:func:`level_run_solid`)."""
    solids = []
    for run in _runs(cutter, moves):
        if len(run) > 1:
            solids.append(level_run_solid(cutter, run, tolerance))
        else:
            solids.append(move_solid(cutter, run[0], tolerance))
    union = unite(solids)
    del solids
    return _arrays(compact(union, tolerance))


def _runs(cutter: Cutter, moves: Sequence[Segment]) -> list[list[Segment]]:
    """``moves`` cut into runs of consecutive level lines at one height (flat cutters only)
    and single other moves."""
    runs: list[list[Segment]] = []
    for move in moves:
        last = runs[-1][-1] if runs else None
        if last and _level(cutter, move) and _level(cutter, last) and last.end[2] == move.start[2]:
            runs[-1].append(move)
        else:
            runs.append([move])
    return runs


def _level(cutter: Cutter, move: Segment) -> bool:
    return (
        cutter.shape == "flat"
        and move.kind != "arc"
        and move.start[2] == move.end[2]
        and upright(move)
    )


def level_run_solid(
    cutter: Cutter, run: Sequence[Segment], tolerance: float
) -> manifold3d.Manifold:
    """A flat cutter (a disc of radius R times [0, L]) along level lines at height z sweeps
    exactly (the disc's sweep in the plane) x [z, z + L]: the union of the stadiums, each
    the hull of two copies of the disc's inscribed polygon (as :meth:`Cutter.mesh` has it),
    extruded once; no 3-D boolean of the run's hulls."""
    n = cutter.segments(tolerance / 2)
    angles = 2 * math.pi * np.arange(n) / n
    ring = cutter.R * np.column_stack([np.cos(angles), np.sin(angles)])
    stadiums = [
        manifold3d.CrossSection.batch_hull(
            [
                manifold3d.CrossSection([ring + m.start[:2]]),
                manifold3d.CrossSection([ring + m.end[:2]]),
            ]
        )
        for m in run
    ]
    section = manifold3d.CrossSection.batch_boolean(stadiums, manifold3d.OpType.Add)
    return manifold3d.Manifold.extrude(section, cutter.length).translate(
        (0.0, 0.0, run[0].start[2])
    )


def united(parts: Sequence[Arrays], tolerance: float) -> Arrays:
    """The union of solids (one task of the tree above the chunks), compacted."""
    union = unite([_from_arrays(p) for p in parts])
    return _arrays(compact(union, tolerance))


def chunks(moves: Sequence[Segment], size: int | None = None) -> list[Sequence[Segment]]:
    """``moves`` in consecutive runs of ``size`` (CHUNK), the last the rest."""
    size = size or CHUNK
    return [moves[i : i + size] for i in range(0, len(moves), size)]


def united_locally(
    cutter: Cutter, moves: Sequence[Segment], tolerance: float, progress: Progress | None
) -> Arrays:
    """The tree of unions in this process, reduced as the chunks come: level k holds at
    most GROUP - 1 solids waiting (each the union of GROUP^k chunks), so at most
    (GROUP - 1) log_GROUP(chunks) solids are alive at once. The tree is the one the dask
    path builds level by level (:mod:`swept.machining.distributed`): groups of GROUP
    consecutive solids, the last group of a level the rest."""
    levels: list[list[Arrays]] = [[]]
    count = -(-len(moves) // CHUNK)
    for i, part in enumerate(chunks(moves)):
        levels[0].append(chunk_solid(cutter, part, tolerance))
        _carry(levels, tolerance, full=True)
        if progress:
            progress("moves", i, count)
    _carry(levels, tolerance, full=False)
    return levels[-1][0]


def _carry(levels: list[list[Arrays]], tolerance: float, full: bool) -> None:
    """Unite each level's GROUP waiting solids into one on the level above; with ``full``
    False (the last chunk is in) also the partial groups, bottom up, until one solid is
    left: the last partial group of each level."""
    k = 0
    while k < len(levels):
        level = levels[k]
        top = k == len(levels) - 1
        if len(level) == GROUP or (not full and level and not (top and len(level) == 1)):
            if top:
                levels.append([])
            levels[k + 1].append(united(level, tolerance))
            level.clear()
        k += 1


def inside_move(points: np.ndarray, cutter: Cutter, move: Segment) -> np.ndarray:
    """(n, 3) -> (n,) bool: exactly, whether the move's region holds each point."""
    if not upright(move):
        if not keeps_axis(move):
            return in_rotary_move(points, cutter, move)
        rotation, local = tool_frame(move)
        return inside_move(np.asarray(points, dtype=float) @ rotation, cutter, local)
    if move.kind != "arc":
        return in_line_sweep(points, cutter, move.start, move.end)
    return in_arc_sweep(
        points, cutter, move.centre, move.normal, move.start, move.angle, move.advance
    )


def move_bounds(cutter: Cutter, move: Segment) -> np.ndarray:
    """(2, 3) a box holding the move's region: its path's box grown by the cutter's (a
    tilted cutter's box of its turned bounding cylinder; a turning one's ball of reach)."""
    if not keeps_axis(move):
        return rotary_bounds(cutter, move)
    rotation = orientation(np.array(move.rotary_start))[0] if not upright(move) else np.eye(3)
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (0, 1)])
    box = (corners * [cutter.R, cutter.R, cutter.length]) @ rotation.T
    box = box + pivot_offset(rotation, move.pivot)  # the tip's constant shift (rotary.py)
    u = np.linspace(0.0, 1.0, 65)
    path = move.point(u) if move.kind == "arc" else np.array([move.start, move.end])
    slack = move.radius * (1 - math.cos(move.angle / 128)) if move.kind == "arc" else 0.0
    lower = path.min(axis=0) - slack + box.min(axis=0)
    upper = path.max(axis=0) + slack + box.max(axis=0)
    return np.array([lower, upper])


def program_bounds(cutter: Cutter, moves: Sequence[Segment]) -> np.ndarray:
    """(n, 2, 3) the boxes of :func:`move_bounds` for every move: the upright lines' (a
    2.5-D program's nearly every move) at once, the others one by one."""
    out = np.empty((len(moves), 2, 3))
    plain = np.array([m.kind != "arc" and upright(m) for m in moves], dtype=bool)
    if plain.any():
        ends = np.array([(m.start, m.end) for m, p in zip(moves, plain) if p], dtype=float)
        out[plain, 0] = ends.min(axis=1) - [cutter.R, cutter.R, 0.0]
        out[plain, 1] = ends.max(axis=1) + [cutter.R, cutter.R, cutter.length]
    for i in np.flatnonzero(~plain):
        out[i] = move_bounds(cutter, moves[int(i)])
    return out


REBUILD = 256  # moves between rebuilds of inside_program's grid of the points left


def inside_program(
    points: np.ndarray,
    cutter: Cutter,
    moves: Sequence[Segment],
    bounds: np.ndarray | None = None,
) -> np.ndarray:
    """(n, 3) -> (n,) bool: whether any move's region holds each point.

    The moves are taken in order; each tests, by :func:`inside_move`, the points not yet
    found inside that lie in its box (``bounds``, :func:`program_bounds`), found in a grid
    of cells about one point each, rebuilt every REBUILD moves from the points still
    left. A point is tested by the moves whose box holds it until one holds it, so a
    pocket's points cost the few moves of the layer that cuts them, not every layer's."""
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    inside = np.zeros(len(points), dtype=bool)
    if not len(points) or not len(moves):
        return inside
    if bounds is None:
        bounds = program_bounds(cutter, moves)
    for i, move in enumerate(moves):
        if i % REBUILD == 0:  # the first move builds the grid
            grid = _Grid(points, np.flatnonzero(~inside))
        lower, upper = bounds[i]
        near = grid.near(lower, upper)
        if not len(near):
            continue
        box = points[near]
        near = near[np.all((box >= lower) & (box <= upper), axis=1) & ~inside[near]]
        if len(near):
            inside[near] = inside_move(points[near], cutter, move)
    return inside


class _Grid:
    """The points of ``index`` binned in a box of cells (about one point a cell): the
    points in the cells a box meets, by one gather."""

    def __init__(self, points: np.ndarray, index: np.ndarray):
        self.index = index
        if not len(index):
            return
        p = points[index]
        self.lo = p.min(axis=0)
        extent = p.max(axis=0) - self.lo
        wide = max(float(extent.max()), 1e-9)
        side = float(np.prod(np.maximum(extent, 1e-3 * wide)) / len(p)) ** (1 / 3)
        while True:  # about one point a cell, and never many more cells than points
            shape = np.floor(extent / side).astype(np.int64) + 1
            if int(np.prod(shape)) <= 8 * len(p) + 8:
                break
            side *= 2
        self.side, self.shape = side, shape
        cell = self._cell(p)
        key = (cell[:, 0] * self.shape[1] + cell[:, 1]) * self.shape[2] + cell[:, 2]
        order = np.argsort(key, kind="stable")
        self.index = index[order]
        self.starts = np.searchsorted(key[order], np.arange(int(np.prod(self.shape)) + 1))

    def _cell(self, p: np.ndarray) -> np.ndarray:
        return np.clip(((p - self.lo) / self.side).astype(np.int64), 0, self.shape - 1)

    def near(self, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
        if not len(self.index):
            return self.index
        hi_limit = self.lo + self.side * self.shape
        if np.any(upper < self.lo) or np.any(lower > hi_limit):
            return self.index[:0]
        (i0, j0, k0), (i1, j1, k1) = self._cell(np.array([lower, upper]))
        rows = np.arange(i0, i1 + 1)[:, None] * self.shape[1]
        column = (rows + np.arange(j0, j1 + 1)).ravel() * self.shape[2]
        first, last = self.starts[column + k0], self.starts[column + k1 + 1]
        counts = last - first
        total = int(counts.sum())
        if not total:
            return self.index[:0]
        offsets = np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts)
        return self.index[np.repeat(first, counts) + offsets]


@dataclass(frozen=True)
class Collision:
    """A rapid move through material still there when it runs."""

    line: int
    volume: float  # mm^3 of material it meets, estimated from COLLISION_POINTS points

    def describe(self) -> dict:
        return {"line": self.line, "volume": self.volume}


@dataclass(frozen=True, eq=False, repr=False)
class Removal:
    """What :func:`machine` found."""

    job: Machining
    tolerance: float  # mm, chordal
    swept: trimesh.Trimesh  # the region every move sweeps
    removed: trimesh.Trimesh | None  # stock & swept
    part: trimesh.Trimesh | None  # stock - swept
    by_segment: tuple[tuple[int, float], ...]  # (line, volume removed first by that move)
    collisions: tuple[Collision, ...]
    check: Check
    timings: dict[str, float] = field(default_factory=dict)
    notes: tuple[str, ...] = ()
    rotary: dict | None = None  # rotary_summary: the moves that turn the cutter's axis

    @property
    def volume(self) -> float:
        """The removed volume (mm^3): the swept region's where there is no stock."""
        return float((self.removed if self.removed is not None else self.swept).volume)

    @property
    def volume_error(self) -> float:
        """How far the exact volume can be (the membership check's bound)."""
        return self.check.bound(self.volume)

    @property
    def certified(self) -> bool:
        return self.check.certified

    @cached_property
    def report(self) -> dict:
        """The dict of report.json (docs/report.md: machining jobs)."""
        from swept.output.machining import machining_report

        return machining_report(self)

    def save(
        self, directory: str | Path | None = None, formats=("stl",), view: bool = True
    ) -> list[Path]:
        """Write part, removed and swept meshes, view.html (and its plotly.min.js), view.png
        and report.json."""
        from swept.output.machining import save_removal

        target = Path(directory) if directory else Path("swept-out") / self.job.name
        return save_removal(target, self, formats, view)

    def __str__(self) -> str:
        from swept.output.machining import machining_summary

        return machining_summary(self.report)

    def __repr__(self) -> str:
        moves = len(self.job.program.segments)
        state = "" if self.certified else ", not certified"
        return (
            f"<Removal {self.job.name}: {moves} moves, removed {self.volume:.6g} ± "
            f"{self.volume_error:.2g}{state}>"
        )


def machine(
    job: Machining,
    tolerance: float = 1e-3,
    progress: Progress | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    points: int = POINTS,
) -> Removal:
    """The swept region, removed material and part of ``job``, checked.

    ``tolerance`` is the chordal error relative to the cutter's diameter (a volume error
    of about its 1.3-fold share of each wall; the size of the part does not make a small
    cutter coarse). ``workers`` above 1 (a LocalCluster of that many) or a dask
    ``scheduler`` address run the unions as dask tasks; 1 runs them in this process; by
    default a program of ``DISTRIBUTED_FROM`` moves or more gets a LocalCluster of one
    worker per core (a script that starts one must guard its code with
    ``if __name__ == "__main__":``, as multiprocessing requires).
    """
    timings: dict[str, float] = {}
    start = time.perf_counter()
    cutter, moves = job.cutter, job.program.segments
    reach = program_bounds(cutter, moves)
    extent = np.array([reach[:, 0].min(axis=0), reach[:, 1].max(axis=0)])
    absolute = tolerance * cutter.diameter
    notes: tuple[str, ...] = ()
    rotary = rotary_summary(cutter, moves, absolute)
    if rotary is not None:
        notes += (
            f"{rotary['moves']} moves turn the cutter's axis (A, B, C): swept by the mesh "
            f"engine along {rotary['screws']} screws ({rotary['exact_screws']} moves exactly "
            f"one screw), within {rotary['bound']:.3g} mm of the true motion",
        )
    if workers is None and scheduler is None and len(moves) >= DISTRIBUTED_FROM:
        workers = os.cpu_count() or 1
    if scheduler is not None or (workers or 1) > 1:
        from swept.machining.distributed import united_on_dask

        arrays = united_on_dask(cutter, moves, absolute, progress, workers, scheduler)
    else:
        arrays = united_locally(cutter, moves, absolute, progress)
    swept = _from_arrays(arrays)
    swept_mesh = trimesh.Trimesh(*arrays, process=False)
    timings["moves"] = time.perf_counter() - start
    start = time.perf_counter()
    removed = part = None
    by_segment: tuple[tuple[int, float], ...] = ()
    collisions: tuple[Collision, ...] = ()
    if job.stock is not None:
        stock = _manifold(job.stock.mesh)
        removed, part = trimesh_of(stock ^ swept), trimesh_of(stock - swept)
        by_segment = _first_removals(cutter, moves, stock, absolute)
        collisions = _collisions(cutter, moves, reach, job.stock, absolute)
        if removed.volume == 0:
            notes += ("the program does not meet the stock: nothing is removed",)
    timings["stock"] = time.perf_counter() - start
    start = time.perf_counter()
    checked = removed if removed is not None else swept_mesh
    if job.stock is not None:
        stock_of = job.stock

        def inside(p: np.ndarray) -> np.ndarray:
            within = stock_of.contains(p)
            within[within] = inside_program(p[within], cutter, moves, reach)
            return within

        region = "the stock's swept part"
        bounds = job.stock.bounds
        limits = np.array([np.maximum(bounds[0], extent[0]), np.minimum(bounds[1], extent[1])])
        limits[1] = np.maximum(limits[1], limits[0])
    else:

        def inside(p: np.ndarray) -> np.ndarray:
            return inside_program(p, cutter, moves, reach)

        region, limits = "the swept region", extent
    band = 3 * absolute
    check = check_mesh(
        inside, checked, (limits[0] - band, limits[1] + band), absolute, points, region=region
    )
    timings["check"] = time.perf_counter() - start
    if not check.certified:
        notes += (f"NOT CERTIFIED: {check.reason}",)
    return Removal(
        job,
        absolute,
        swept_mesh,
        removed,
        part,
        by_segment,
        collisions,
        check,
        timings,
        notes,
        rotary,
    )


def _first_removals(
    cutter: Cutter, moves: Sequence[Segment], stock: manifold3d.Manifold, tolerance: float
) -> tuple[tuple[int, float], ...]:
    """(line, volume) of the stock each of the first moves removes that none before did."""
    rows = []
    so_far = manifold3d.Manifold()
    removed = 0.0
    for move in moves[:BY_SEGMENT]:
        so_far = so_far + move_solid(cutter, move, tolerance)
        now = (stock ^ so_far).volume()
        rows.append((move.line, max(0.0, now - removed)))
        removed = max(removed, now)
    return tuple(rows)


def _collisions(
    cutter: Cutter,
    moves: Sequence[Segment],
    reach: np.ndarray,
    stock: Stock,
    tolerance: float,
    points: int = COLLISION_POINTS,
) -> tuple[Collision, ...]:
    """Rapids that meet material: stock in a rapid's region that no move before it has
    cut, found by the exact memberships at stratified points of the box of that stock
    (the moves before it whose boxes meet that box only), its volume estimated from
    them. Exact on both sides, a retract along a column already cut finds nothing there;
    below a layer of one tolerance over the cutter's section a graze is not reported."""
    found = []
    threshold = tolerance * math.pi * cutter.R**2
    for i, move in enumerate(moves):
        if move.kind != "rapid":
            continue
        lower = np.maximum(reach[i, 0], stock.bounds[0])
        upper = np.minimum(reach[i, 1], stock.bounds[1])
        if np.any(upper <= lower):
            continue
        y = lower + (upper - lower) * jittered(points, seed=i)
        share = float(np.prod(upper - lower)) / len(y)  # of the box, per point
        y = y[stock.contains(y)]
        y = y[inside_move(y, cutter, move)]
        if not len(y):
            continue
        meets = np.all(reach[:i, 0] <= upper, axis=1) & np.all(reach[:i, 1] >= lower, axis=1)
        earlier = [moves[int(j)] for j in np.flatnonzero(meets)]
        uncut = int((~inside_program(y, cutter, earlier, reach[:i][meets])).sum())
        volume = share * uncut
        if volume > threshold:
            found.append(Collision(move.line, volume))
    return tuple(found)
