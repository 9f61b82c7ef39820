"""Parameter regions whose images fill the swept solid.

The solid x(Q) is the union of the images of the 3-dimensional faces of Q (Q itself when
N = 3): through a point of x(Q) the fibre of x is an (N - 3)-manifold that runs to the
boundary of Q, and recursively to a 3-face. On a 3-face x is a local diffeomorphism away
from det x_q = 0, so each 3-face is cut along its closed-form rank-deficiency planes
(interior and mixed strata with one solved parameter at a constant value) into boxes on
which det keeps one sign; the image of each box's boundary is then a closed, consistently
oriented surface around the image of the box.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swept.model import Sweep
from swept.singular.analysis import faces
from swept.singular.stratum import Stratum


@dataclass(frozen=True)
class Region:
    """A box in three parameters (``axes``, indices into q) with the others at ``base``."""

    axes: tuple[int, int, int]
    lower: tuple[float, float, float]
    upper: tuple[float, float, float]
    base: tuple[float, ...]  # a full q; entries on ``axes`` are ignored


@dataclass(frozen=True)
class Cover:
    """The regions of a sweep, and the folds that could not be cut along (curved ones)."""

    regions: tuple[Region, ...]
    uncut: tuple[str, ...]


def regions(sweep: Sweep, strata: tuple[Stratum, ...]) -> Cover:
    """Boxes on 3-faces of Q, cut at constant rank-deficiency values."""
    symbols = sweep.symbols
    mid = (sweep.lower + sweep.upper) / 2
    out: list[Region] = []
    uncut: list[str] = []
    for face in faces(sweep.parameters, 3):
        axes = tuple(symbols.index(s) for s in face.free)
        cuts: list[set[float]] = [set(), set(), set()]
        for stratum in strata:
            if stratum.face != face.free or stratum.kind == "face":
                continue
            limits = {k: v for k, v in stratum.fixed.items() if k not in face.free}
            if limits != face.fixed:
                continue
            solved = [s for s in stratum.solved if s in face.free]
            for s in solved:
                value = stratum.fixed[s]
                if value.free_symbols or not stratum.closed_form and len(solved) > 1:
                    uncut.append(f"{stratum.id}: {s} = {value}")
                    continue
                cuts[face.free.index(s)].add(float(value))
            if stratum.samples is not None:
                uncut.append(f"{stratum.id}: numeric zero set")
        base = mid.copy()
        for s, value in face.fixed.items():
            base[symbols.index(s)] = float(value)
        lo = [sweep.lower[i] for i in axes]
        hi = [sweep.upper[i] for i in axes]
        breaks = [
            sorted({lo[k], hi[k]} | {c for c in cuts[k] if lo[k] < c < hi[k]}) for k in range(3)
        ]
        for i in range(len(breaks[0]) - 1):
            for j in range(len(breaks[1]) - 1):
                for k in range(len(breaks[2]) - 1):
                    out.append(
                        Region(
                            axes,
                            (breaks[0][i], breaks[1][j], breaks[2][k]),
                            (breaks[0][i + 1], breaks[1][j + 1], breaks[2][k + 1]),
                            tuple(base),
                        )
                    )
    return Cover(tuple(out), tuple(dict.fromkeys(uncut)))


def box_surface(region: Region, counts: tuple[int, int, int]) -> tuple[np.ndarray, np.ndarray]:
    """(q (n, N), triangles (m, 3)): the boundary of the region's box, outward in q-space.

    A structured grid on each of the six faces, sharing the lattice points of the edges,
    so the surface is closed; (e1 x e2) = +d on the face normal to axis d for the cyclic
    order (d, e1, e2), flipped on the lower side.
    """
    lattice = [np.linspace(lo, hi, n) for lo, hi, n in zip(region.lower, region.upper, counts)]
    na, nb, nc = counts
    index = np.arange(na * nb * nc).reshape(na, nb, nc)
    triangles = []
    for d in range(3):
        e1, e2 = (d + 1) % 3, (d + 2) % 3
        for side in (0, -1):
            ids = np.moveaxis(index, (d, e1, e2), (0, 1, 2))[side]
            a, b = ids[:-1, :-1].ravel(), ids[1:, :-1].ravel()
            c, e = ids[1:, 1:].ravel(), ids[:-1, 1:].ravel()
            tris = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, e], 1)])
            triangles.append(tris[:, ::-1] if side == 0 else tris)
    triangles = np.concatenate(triangles)
    used, remap = np.unique(triangles, return_inverse=True)
    ia, ib, ic = np.unravel_index(used, (na, nb, nc))
    q = np.tile(np.array(region.base, dtype=float), (len(used), 1))
    for axis, values, idx in zip(region.axes, lattice, (ia, ib, ic)):
        q[:, axis] = values[idx]
    return q, remap.reshape(-1, 3)


def counts_for(region: Region, spacing: np.ndarray) -> tuple[int, int, int]:
    """Grid points per axis for the region's box, from a parameter spacing per axis."""
    return tuple(
        max(2, int(np.ceil((hi - lo) / spacing[axis])) + 1)
        for axis, lo, hi in zip(region.axes, region.lower, region.upper)
    )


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
