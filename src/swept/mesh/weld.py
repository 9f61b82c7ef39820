"""Vertex welding, the one way swept does it: points that agree to rounding become one.

Seams, poles and shared patch edges of a tessellation, and the pieces a union takes, meet
at points computed twice; unless those are made identical, the mesh has cracks and
manifold3d sees two surfaces where there is one.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components


def weld(points: np.ndarray, tolerance: float) -> tuple[np.ndarray, np.ndarray]:
    """(label (n,), first (k,)) for (n, 3) ``points``: a label 0..k-1 per point, and the
    index of each label's first point (whose coordinates the welded vertex takes).

    Points are linked when they share a cell of a grid of step ``tolerance`` times the
    bounding-box diagonal, or of the same grid shifted by half a step (so near neighbours
    across a cell wall still meet); linked points share a label, transitively. A grid, not
    a radius search: O(n log n) however many points coincide (a collapsed face of a box
    has thousands at one place, and a radius search lists every pair of them).
    """
    n = len(points)
    step = tolerance * (np.linalg.norm(points.max(0) - points.min(0)) or 1.0)
    cols = [
        n * (1 + k) + _cell_index(np.floor(points / step + shift).astype(np.int64))
        for k, shift in enumerate((0.0, 0.5))
    ]  # the graph's nodes: the n points, then the cells of each grid
    rows = np.tile(np.arange(n), 2)
    graph = coo_matrix((np.ones(2 * n), (rows, np.concatenate(cols))), shape=(3 * n, 3 * n))
    label = connected_components(graph, directed=False)[1][:n]
    first = np.full(label.max() + 1, n)
    np.minimum.at(first, label, np.arange(n))
    return label, first


def align(points: np.ndarray, tolerance: float) -> np.ndarray:
    """(n, 3) ``points`` with each coordinate that agrees to rounding with others made
    identical, axis by axis: values of one axis that follow each other in sorted order
    within ``tolerance`` times the bounding-box diagonal take the value of the group's
    first point, where the group spans at most four such steps (a long chain of close
    values is a dense surface, not one value computed twice).

    Surfaces on the same axis-aligned plane computed twice (a disk at the start and at
    the end of a full turn, sin(2 pi) = -2.4e-16) are then the same plane, which
    manifold3d unites exactly; 1e-16 apart, it kept both as a slit inside the solid, and
    the screw of a disk reported 2.46 of area (3 %) that was no boundary.

    Examples
    --------
    >>> import numpy as np
    >>> from swept.mesh.weld import align
    >>> align(np.array([[1.0, 0.0, 0.0], [2.0, -2.4e-16, 1.0], [0.0, 0.5, 2.0]]), 1e-10)[:, 1]
    array([0. , 0. , 0.5])
    """
    step = tolerance * (np.linalg.norm(points.max(0) - points.min(0)) or 1.0)
    aligned = np.array(points, dtype=float)
    for column in aligned.T:  # views: assigning to one changes ``aligned``
        order = np.argsort(column, kind="stable")
        ordered = column[order]
        group = np.concatenate([[0], np.cumsum(np.diff(ordered) > step)])
        lowest = np.full(group[-1] + 1, np.inf)
        highest = np.full(group[-1] + 1, -np.inf)
        np.minimum.at(lowest, group, ordered)
        np.maximum.at(highest, group, ordered)
        first = np.full(group[-1] + 1, len(order))
        np.minimum.at(first, group, order)
        short = (highest - lowest <= 4 * step)[group]
        column[order] = np.where(short, column[first[group]], ordered)
    return aligned


def _cell_index(cells: np.ndarray) -> np.ndarray:
    """(n,) the index of each (n, 3) integer cell among the distinct ones: rows sorted by
    np.lexsort, a new index where a row differs from the one before (np.unique's axis=0
    compares rows as bytes, several times slower)."""
    order = np.lexsort(cells.T)
    ordered = cells[order]
    new = np.ones(len(cells), dtype=bool)
    new[1:] = (ordered[1:] != ordered[:-1]).any(axis=1)
    index = np.empty(len(cells), dtype=np.int64)
    index[order] = np.cumsum(new) - 1
    return index
