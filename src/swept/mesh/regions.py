"""Parameter regions whose images fill the swept solid.

The solid x(Q) is the union of the images of the 3-dimensional faces of Q (Q itself when
N = 3): through a point of x(Q) the fibre of x is an (N - 3)-manifold that runs to the
boundary of Q, and recursively to a 3-face. On a 3-face x is a local diffeomorphism away
from det x_q = 0, so each 3-face is cut along its folds (the rank analysis's solutions
``p = value``) into regions on which det keeps one sign: boxes between constant values,
and, where ``p = g(a, b)`` is a closed-form function of the face's other two parameters,
slabs between consecutive graphs (clipped to the bounds of p). The image of each region's
boundary is then a closed, consistently oriented surface around the image of the region.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import TypeVar

import numpy as np
import sympy as sp
from scipy.optimize import brentq

from swept.lambdified import lambdify, vectorise
from swept.mesh.sagitta import sagittas
from swept.model import Sweep
from swept.singular.analysis import Fold, face_name, faces

T = TypeVar("T")

INSIDE = 1e-6  # of a box's side: where its faces' one-sided limits are taken from
START_COUNT = 9  # grid points per axis a region's box starts from, before refinement
REFINEMENTS = 4  # rounds of refinement of a region's grid towards its chordal tolerance
SAFETY = 1.5  # the h^2 law's count, enlarged: the error is measured at the grid's midpoints


def triple(values: Iterable[T]) -> tuple[T, T, T]:
    """``values`` (three of them: one per axis of a region) as a typed 3-tuple."""
    a, b, c = values
    return a, b, c


@dataclass(frozen=True, eq=False)
class Region:
    """A box in three parameters (``axes``, indices into q) with the others at ``base``.

    With walls (``functions``: the ``graphs`` vectorised, or numeric roots of a fold
    that has no closed form) the region is a slab along ``axes[slab_axis]``: at each value
    of the other two it spans from the ``layer``-th to the next of the sorted values
    lower, upper and clip(g, lower, upper) for each wall g.
    """

    axes: tuple[int, int, int]
    lower: tuple[float, float, float]
    upper: tuple[float, float, float]
    base: tuple[float, ...]  # a full q; entries on ``axes`` are ignored
    graphs: tuple[sp.Expr, ...] = ()
    slab_axis: int = 2
    layer: int = 0
    functions: tuple[Callable, ...] = field(default=(), repr=False)  # the graphs, vectorise'd
    # (or numeric walls with no closed form: swept.mesh.numeric_folds)

    @property
    def slab(self) -> bool:
        """Whether the region lies between walls along ``slab_axis`` (not a plain box)."""
        return bool(self.functions)

    def points(self, unit: np.ndarray) -> np.ndarray:
        """Full q for points of the unit cube (one row per point) mapped onto the region."""
        return self._map(unit)[0]

    def thickness(self, unit: np.ndarray) -> np.ndarray:
        """The slab's extent along its axis at each point (the box's where it has none)."""
        return self._map(unit)[1]

    def _map(self, unit: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        lo, hi = np.array(self.lower), np.array(self.upper)
        local = lo + unit * (hi - lo)
        k = self.slab_axis
        thickness = np.full(len(unit), hi[k] - lo[k])
        if self.slab:
            # the box is cut where a graph's atan2 has no value (its two arguments
            # vanish): there its faces take the one-sided limit, extrapolated linearly
            # from two points a little inside (a hair inside, cos q - 1 rounds to 0 and
            # atan2 lands on the other branch, 2 pi off); elsewhere the graph at the
            # point itself, so that neighbouring boxes share their walls' vertices
            # (only the points within 2 INSIDE of the box's sides along the walls' own
            # axes have a limit to take: elsewhere both points are the point itself)
            others = [j for j in range(3) if j != k]
            edge = np.flatnonzero(
                ((unit[:, others] < 2 * INSIDE) | (unit[:, others] > 1 - 2 * INSIDE)).any(1)
            )
            at = [local[:, j] for j in others]
            inside = [lo + np.clip(unit[edge], t, 1 - t) * (hi - lo) for t in (INSIDE, 2 * INSIDE)]
            steps = [[near[:, j] for j in others] for near in inside]
            sides = [np.full(len(unit), lo[k]), np.full(len(unit), hi[k])]
            for fn in self.functions:
                g = _graph(fn, at)
                if len(edge):
                    limit = 2 * _graph(fn, steps[0]) - _graph(fn, steps[1])
                    with np.errstate(invalid="ignore"):
                        jump = ~(np.abs(g[edge] - limit) <= 1e-6 * (hi[k] - lo[k]))
                    g[edge[jump]] = limit[jump]
                sides.append(np.clip(np.nan_to_num(g, nan=hi[k]), lo[k], hi[k]))
            walls = np.sort(np.stack(sides, -1), -1)
            bottom, top = walls[:, self.layer], walls[:, self.layer + 1]
            local[:, k] = bottom + unit[:, k] * (top - bottom)
            thickness = top - bottom
        q = np.tile(np.array(self.base, dtype=float), (len(unit), 1))
        q[:, list(self.axes)] = local
        return q, thickness


def _continued(inverse: Callable) -> Callable:
    """``inverse`` (arccos, arcsin) at its argument clipped to [-1, 1]."""
    return lambda t: inverse(np.clip(t, -1.0, 1.0))


# A fold p = b +- acos(a(u, v)) exists only where |a| <= 1; beyond, the two branches are
# continued by their values at the edge (where they meet, modulo 2 pi), so that the slab
# walls stay continuous and no layer changes sides across the edge (a NaN wall sent to the
# box's end made one layer of the cut ball take both signs of det x_q).
CONTINUED = {"arccos": _continued(np.arccos), "arcsin": _continued(np.arcsin)}


def _graph(fn: Callable[[np.ndarray], np.ndarray], arguments: list[np.ndarray]) -> np.ndarray:
    """A graph's values (``fn`` from :func:`~swept.lambdified.vectorise`) at the points whose
    coordinates ``arguments`` lists, one array per argument (NaN where undefined)."""
    with np.errstate(all="ignore"):
        return fn(np.column_stack(arguments))[:, 0]


@dataclass(frozen=True)
class Cover:
    """The regions of a sweep, and what could not be cut along."""

    regions: tuple[Region, ...]
    uncut: tuple[str, ...]


def regions(sweep: Sweep, folds: tuple[Fold, ...], unfolded=()) -> Cover:
    """Regions on the 3-faces of Q, cut along their folds (on an ``unfolded`` face, whose
    det x_q = 0 has no closed form, along its numeric zero set where that is a curve in
    two of its parameters: swept.mesh.numeric_folds)."""
    from swept.mesh.numeric_folds import numeric_regions  # it builds on Region

    symbols = sweep.symbols
    mid = (sweep.lower + sweep.upper) / 2
    out: list[Region] = []
    uncut = []
    for face in faces(sweep.parameters, 3):
        axes = triple(symbols.index(s) for s in face.free)  # a 3-face: three free
        base = mid.copy()
        for s, value in face.fixed.items():
            base[symbols.index(s)] = float(value)
        if face in unfolded:
            cut = numeric_regions(sweep, axes, base)
            if cut is None:
                uncut.append(f"det x_q = 0 has no closed form on {face_name(face.fixed)}")
            else:
                out += cut
                continue
        mine = [f for f in folds if f.face == face]
        cuts: list[set[float]] = [set(), set(), set()]
        graphs: dict[int, list[sp.Expr]] = {}
        for fold in mine:
            k = face.free.index(fold.parameter)
            if not fold.value.free_symbols:
                cuts[k].add(float(fold.value))
            elif _enters(sweep, face, fold):
                graphs.setdefault(k, []).append(fold.value)
                for symbol, value in _jumps(sweep, fold):
                    cuts[face.free.index(symbol)].add(value)
        if len(graphs) > 1:
            uncut.append(f"the folds on {face_name(face.fixed)} curve along several parameters")
            graphs = {}
        lo = [sweep.lower[i] for i in axes]
        hi = [sweep.upper[i] for i in axes]
        breaks = [
            sorted({lo[k], hi[k]} | {c for c in cuts[k] if lo[k] < c < hi[k]}) for k in range(3)
        ]
        ((slab_axis, curves),) = graphs.items() if graphs else ((2, []),)
        others = [face.free[k] for k in range(3) if k != slab_axis]
        functions = tuple(
            vectorise([g], tuple(others), modules=[CONTINUED, "numpy"], cse=True) for g in curves
        )
        for i in range(len(breaks[0]) - 1):
            for j in range(len(breaks[1]) - 1):
                for k in range(len(breaks[2]) - 1):
                    for layer in range(len(curves) + 1):
                        out.append(
                            Region(
                                axes,
                                (breaks[0][i], breaks[1][j], breaks[2][k]),
                                (breaks[0][i + 1], breaks[1][j + 1], breaks[2][k + 1]),
                                tuple(base),
                                tuple(curves),
                                slab_axis,
                                layer,
                                functions,
                            )
                        )
    return Cover(tuple(out), tuple(dict.fromkeys(uncut)))


def _enters(sweep: Sweep, face, fold: Fold, count: int = 4096) -> bool:
    """Whether the graph p = g(a, b) takes values strictly inside p's bounds anywhere."""
    others = [s for s in face.free if s != fold.parameter]
    bounds = [sweep.parameters[sweep.symbols.index(s)].bounds for s in (*others, fold.parameter)]
    rng = np.random.default_rng(3)
    samples = [rng.uniform(lo, hi, count) for lo, hi in bounds[:2]]
    g = _graph(vectorise([fold.value], tuple(others)), samples)
    lo, hi = bounds[2]
    return bool(np.any((g > lo) & (g < hi)))


def _jumps(sweep: Sweep, fold: Fold) -> list[tuple[sp.Symbol, float]]:
    """Where a graph p = g(a, b) jumps along one parameter, so the face is cut there too:
    "below the graph" changes sides at a pole of a rational g = N / D (D = 0), and the
    layers between a family of folds g + k pi are renumbered where an atan2(y, x) in g
    crosses its branch cut (y = 0 with x < 0) and jumps by 2 pi."""
    out = _roots(sweep, sp.denom(sp.together(fold.value)))
    for atan in fold.value.atoms(sp.atan2):
        y, x = atan.args
        out += _roots(sweep, y, where=x)
    return out


def _roots(
    sweep: Sweep, expr: sp.Expr, where: sp.Expr | None = None
) -> list[tuple[sp.Symbol, float]]:
    """The zeros of ``expr`` where it depends on one parameter (and ``where`` < 0 there,
    if given), by sign changes on 4001 samples and Brent's method."""
    symbols = expr.free_symbols | (where.free_symbols if where is not None else set())
    if len(symbols) != 1 or not expr.free_symbols:
        return []
    (symbol,) = symbols
    lo, hi = sweep.parameters[sweep.symbols.index(symbol)].bounds
    t = np.linspace(lo, hi, 4001)
    values = _graph(vectorise([expr], (symbol,)), [t])
    fn = lambdify(symbol, expr, modules="math")
    crossings = np.flatnonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0)
    roots = [brentq(fn, t[i], t[i + 1], xtol=1e-14) for i in crossings]
    # a sample on the zero itself (sin q = 0 at the middle of a symmetric range) has
    # sign 0, and the products beside it are 0, not negative
    roots += [float(t[i]) for i in np.flatnonzero(values[1:-1] == 0) + 1]
    if where is not None and roots:
        side = _graph(vectorise([where], (symbol,)), [np.array(roots)])
        roots = [r for r, below in zip(roots, side < 0) if below]
    return [(symbol, root) for root in sorted(roots)]


def box_surface(
    region: Region, grid: tuple[int | np.ndarray, int | np.ndarray, int | np.ndarray]
) -> tuple[np.ndarray, np.ndarray]:
    """(q (n, N), triangles (m, 3)): the boundary of the region, outward in q-space.

    A structured grid on each of the six faces of the unit cube, sharing the lattice
    points of the edges, so the surface is closed; (e1 x e2) = +d on the face normal to
    axis d for the cyclic order (d, e1, e2), flipped on the lower side; then mapped onto
    the region (:meth:`Region.points`), which keeps the orientation. ``grid`` gives per
    axis a point count (uniform) or the sorted unit positions, 0 first and 1 last.
    """
    positions = [np.linspace(0.0, 1.0, g) if isinstance(g, int) else np.asarray(g) for g in grid]
    na, nb, nc = (len(p) for p in positions)
    index = np.arange(na * nb * nc).reshape(na, nb, nc)
    pieces = []
    for d in range(3):
        e1, e2 = (d + 1) % 3, (d + 2) % 3
        for side in (0, -1):
            ids = np.moveaxis(index, (d, e1, e2), (0, 1, 2))[side]
            a, b = ids[:-1, :-1].ravel(), ids[1:, :-1].ravel()
            c, e = ids[1:, 1:].ravel(), ids[:-1, 1:].ravel()
            tris = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, e], 1)])
            pieces.append(tris[:, ::-1] if side == 0 else tris)
    triangles = np.concatenate(pieces)
    used, remap = np.unique(triangles, return_inverse=True)
    ia, ib, ic = np.unravel_index(used, (na, nb, nc))
    unit = np.stack([positions[0][ia], positions[1][ib], positions[2][ic]], -1)
    return region.points(unit), remap.reshape(-1, 3)


def counts_for(region: Region, spacing: np.ndarray) -> tuple[int, int, int]:
    """Grid points per axis for the region's box, from a parameter spacing per axis."""
    return triple(
        max(2, int(np.ceil((hi - lo) / spacing[axis])) + 1)
        for axis, lo, hi in zip(region.axes, region.lower, region.upper)
    )


def chordal_counts(
    evaluate: Callable, region: Region, tolerance: float, most: tuple[int, int, int]
) -> tuple[int, int, int]:
    """Grid points per axis for the region's box surface whose chords stay within
    ``tolerance`` of its image, at most ``most``.

    As :func:`swept.mesh.tessellate.tessellate` does for a stratum: the error along an
    axis is the largest distance between the image of an edge's midpoint and the chord's,
    over the four box faces that axis runs along; the worst axis is doubled until none is
    over. A region needs its own curvature's grid, not the finest any stratum of the
    sweep chose (a stratum whose domain is partly invalid starts at 65 points).
    """
    counts = [min(START_COUNT, n) for n in most]
    for _ in range(REFINEMENTS):
        errors = _box_chordal_errors(evaluate, region, counts)
        over = [a for a in range(3) if errors[a] > tolerance and counts[a] < most[a]]
        if not over:
            break
        for a in over:  # the chordal error falls as h^2
            wanted = 1 + (counts[a] - 1) * np.sqrt(errors[a] / tolerance) * SAFETY
            counts[a] = min(max(int(np.ceil(wanted)), counts[a] + 1), most[a])
    return triple(counts)


def _box_chordal_errors(evaluate: Callable, region: Region, counts: list[int]) -> np.ndarray:
    """The largest chordal error along each of the box's three axes, on its six faces."""
    grids, axes = [], []
    for d in range(3):
        e1, e2 = (d + 1) % 3, (d + 2) % 3
        n1, n2 = 2 * counts[e1] - 1, 2 * counts[e2] - 1
        u1, u2 = np.meshgrid(np.linspace(0, 1, n1), np.linspace(0, 1, n2), indexing="ij")
        for side in (0.0, 1.0):
            unit = np.empty((n1, n2, 3))
            unit[..., d], unit[..., e1], unit[..., e2] = side, u1, u2
            grids.append(unit)
            axes.append((e1, e2))
    errors = np.zeros(3)
    for x, (e1, e2) in zip(grid_images(evaluate, region, grids), axes):
        for axis, distances in ((e1, sagittas(x[:, ::2], 0)), (e2, sagittas(x[::2], 1))):
            finite = distances[np.isfinite(distances)]
            if finite.size:
                errors[axis] = max(errors[axis], float(finite.max()))
    return errors


def grid_images(evaluate: Callable, region: Region, grids: list[np.ndarray]) -> list[np.ndarray]:
    """The images x(q) of grids of unit points of the region's box, each (..., 3), in one
    call: a slab's walls are solved once for all of them, not once per face."""
    flat = np.concatenate([grid.reshape(-1, 3) for grid in grids])
    with np.errstate(all="ignore"):
        x = np.asarray(evaluate(region.points(flat)), dtype=float)
    ends = np.cumsum([grid.size // 3 for grid in grids])[:-1]
    return [part.reshape(grid.shape) for part, grid in zip(np.split(x, ends), grids)]


def parameter_spacing(sweep: Sweep, strata, patches) -> np.ndarray:
    """The finest grid step the tessellation chose along each parameter, over all strata."""
    spacing = sweep.upper - sweep.lower
    for stratum, patch in zip(strata, patches):
        if stratum.samples is not None:
            continue
        for symbol, (lo, hi) in zip(stratum.free, stratum.domain):
            axis = sweep.symbols.index(symbol)
            count = len(np.unique(np.round(patch.parameters[:, axis], 12)))
            if count > 1:
                spacing[axis] = min(spacing[axis], (hi - lo) / (count - 1))
    return spacing
