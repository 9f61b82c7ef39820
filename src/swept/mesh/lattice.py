"""Graded grids for the box surfaces of a sweep's regions: fine where the image bends,
coarse where it is flat.

A region's surface is meshed on a lattice, one sorted set of unit positions per axis of
its box. A uniform lattice takes the finest step any part of the box needs everywhere:
a fold wall p = atan(...) that turns steeply over a few degrees of one parameter set
the step of the whole range (the RRPRR's wrist sweep: 203 points along q4 where 50
meet the tolerance). Here each parameter axis gets one global grid whose local step
follows the chordal error measured along it (the h^2 law: h = h0 sqrt(chord / e)),
refined until every interval meets the tolerance; each box takes the global points
inside its range, so boxes share the lattice of every wall they have in common, as the
uniform one did. The grid is built coarse and refined by midpoints, so the coarse grid
of the Richardson pair is exactly every other line (step ratio 2 everywhere).
Along a slab's graph axis the lattice stays uniform (its unit runs between the walls).

Every box end along an axis is a point of its grid, and between two such cuts the
points are equidistributed in the wanted density, a whole number of coarse steps: the
placement is the same read from either end, so boxes either side of a fold whose images
coincide by a symmetry (q in [-pi, 0] and [0, pi]) get mirrored points and one surface
(a grid marched from the lower end crossed its mirror image everywhere: the 4-joint
arm's union returned 88 634 triangles, not 22 880).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from swept.mesh.regions import SAFETY, Region, grid_images
from swept.mesh.sagitta import sagittas

Lattice = tuple[np.ndarray, np.ndarray, np.ndarray]  # unit positions per axis, 0 ... 1
ROUNDS = 3  # refinements of the graded grids where an interval still exceeds the chord
FINEST = 1.0  # a graded step never finer than the first (uniform) grid's over this


def uniform(counts: tuple[int, int, int]) -> Lattice:
    """The uniform lattice of these point counts."""
    a, b, c = (np.linspace(0.0, 1.0, n) for n in counts)
    return a, b, c


def every_other(lattice: Lattice) -> Lattice:
    """Every other line: the grid of step 2h for the extrapolation."""
    a, b, c = (axis[::2] for axis in lattice)
    return a, b, c


def lattice_triangles(lattice: Lattice) -> int:
    """Triangles of a box surface on this lattice."""
    a, b, c = (len(axis) - 1 for axis in lattice)
    return 4 * (a * b + b * c + a * c)


def graded(
    evaluate: Callable, boxes: list[Region], chord: float, counts: list[tuple[int, int, int]]
) -> list[Lattice]:
    """The fine lattice of each box: graded along each parameter axis from the chordal
    errors measured on the uniform grids of ``counts`` (odd counts: an even number of
    intervals), refined where an interval still exceeds ``chord``, never finer than
    those grids (which :func:`swept.mesh.solid.union_pair` chose, as before)."""
    lattices = [uniform(c) for c in counts]
    steps: dict[int, list[tuple[float, float, float]]] = {}  # axis: (start, end, step)
    cuts: dict[int, set[float]] = {}  # axis: the boxes' ends along it
    for box in boxes:
        for k, axis in enumerate(box.axes):
            cuts.setdefault(axis, set()).update((box.lower[k], box.upper[k]))
    for round_ in range(ROUNDS + 1):
        over = False
        for box, lattice, first_counts in zip(boxes, lattices, counts):
            for k, axis in enumerate(box.axes):
                if box.slab and k == box.slab_axis:
                    continue
                errors = interval_errors(evaluate, box, lattice, k)
                t = box.lower[k] + lattice[k] * (box.upper[k] - box.lower[k])
                widths = np.diff(t)
                over |= bool((errors > chord).any())
                with np.errstate(divide="ignore"):
                    wanted = widths * np.sqrt(chord / np.maximum(errors, 1e-300)) / SAFETY
                first = (box.upper[k] - box.lower[k]) / (first_counts[k] - 1)
                wanted = np.maximum(wanted, first / FINEST)
                steps.setdefault(axis, []).extend(zip(t[:-1], t[1:], wanted))
        if round_ and not over:
            break
        grids = {axis: _grid(cells, sorted(cuts[axis])) for axis, cells in steps.items()}
        lattices = [_lattice(box, lattice, grids) for box, lattice in zip(boxes, lattices)]
    return lattices


def interval_errors(evaluate: Callable, box: Region, lattice: Lattice, k: int) -> np.ndarray:
    """The largest chordal error of each interval of the lattice along its axis k: the
    distance between the image of the interval's midpoint and its chord's, over the
    four faces of the box that axis runs along, at the lattice lines of the other axis."""
    along = lattice[k]
    mids = np.empty(2 * len(along) - 1)
    mids[::2], mids[1::2] = along, (along[:-1] + along[1:]) / 2
    grids = []
    for d in range(3):
        if d == k:
            continue
        (other,) = {0, 1, 2} - {d, k}
        u, v = np.meshgrid(mids, lattice[other], indexing="ij")
        for side in (0.0, 1.0):
            unit = np.empty((*u.shape, 3))
            unit[..., d], unit[..., k], unit[..., other] = side, u, v
            grids.append(unit)
    errors = np.zeros(len(along) - 1)
    for x in grid_images(evaluate, box, grids):
        gap = sagittas(x, 0)
        gap = np.where(np.isfinite(gap), gap, 0.0)
        errors = np.maximum(errors, gap.max(axis=1))
    return errors


def _grid(cells: list[tuple[float, float, float]], cuts: list[float]) -> np.ndarray:
    """The global coarse grid of an axis: cells (start, end, wanted fine step) from every
    box, the step at a point the smallest any cell over it wants; every cut (a box's end)
    is a point, and between two cuts a whole number of coarse steps (two fine ones
    each), equidistributed in the count of fine steps."""
    array = np.array(cells)
    edges = np.unique(np.concatenate([array[:, :2].ravel(), cuts]))
    middles = (edges[:-1] + edges[1:]) / 2
    step = np.full(len(middles), np.inf)
    for start, end, wanted in array:
        covered = (middles > start) & (middles < end)
        step[covered] = np.minimum(step[covered], wanted)
    step = np.where(np.isfinite(step), step, np.diff(edges))  # gaps no box measured
    count = np.concatenate([[0.0], np.cumsum(np.diff(edges) / step)])
    at = np.interp(cuts, edges, count)
    steps = np.maximum(np.ceil(np.diff(at) / 2 - 1e-9), 1).astype(np.int64)
    inner = steps - 1  # points strictly between two cuts
    interval = np.repeat(np.arange(len(steps)), inner)
    k = 1 + np.arange(len(interval)) - np.repeat(np.cumsum(inner) - inner, inner)
    marks = at[interval] + np.diff(at)[interval] * k / steps[interval]
    return np.unique(np.concatenate([cuts, np.interp(marks, count, edges)]))


def _lattice(box: Region, lattice: Lattice, grids: dict[int, np.ndarray]) -> Lattice:
    """The box's fine lattice from the global coarse grids: along each graded axis, the
    grid's points from one end of the box to the other (both are points of it), refined
    by midpoints."""
    out = list(lattice)
    for k, axis in enumerate(box.axes):
        if (box.slab and k == box.slab_axis) or axis not in grids:
            continue
        lo, hi = box.lower[k], box.upper[k]
        if hi <= lo:
            continue
        grid = grids[axis]
        points = np.concatenate([[lo], grid[(grid > lo) & (grid < hi)], [hi]])
        fine = np.empty(2 * len(points) - 1)
        fine[::2], fine[1::2] = points, (points[:-1] + points[1:]) / 2
        out[k] = (fine - lo) / (hi - lo)
    a, b, c = out
    return a, b, c
