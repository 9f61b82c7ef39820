"""One face part times a range of time nodes, as a closed outward triangle mesh.

A convex polygon Q (ids into the face parts' points, counter-clockwise about the face's
normal n) swept over consecutive nodes of a time grid: its copy at the first node (facing
-n), its copy at the last (facing +n), and each side's ruled wall ``{E(t) side}`` cut into
the grid's strips. On Q the Jacobian is positive (g > 0, the part moves out), so this
orientation is the outward one. Every vertex is an exact point E(t) p.

E is affine, so E(t) of a side is the segment of its moved ends: a wall is exact along its
rulings and a chord of helices along the time. A strip between two nodes is twisted: its
far side has turned by ``dt omega`` against its near side, so two triangles would miss the
wall by up to a quarter of ``|dt omega × side|``, always on one side (a volume error of
the first order in dt, which no extrapolation removes). Each strip is four triangles about
its exact centre (the side's midpoint at the half node): the miss is a sixteenth, of either
sign in turn, and no volume error of that order remains; sides are divided until it is
within the tolerance (:mod:`swept.polyhedral.faces`). The strip needs no choice of diagonal,
so the pieces on both sides of a shared wall have the same triangles.

A triangle's caps are the triangle (its start cap is then K's own face, vertex for
vertex); a larger polygon's are fans about its centre (a point strictly inside, so no
triangle is flat where points on a side are collinear).
"""

from __future__ import annotations

import numpy as np


def with_midpoints(
    points: np.ndarray, polygons: dict[int, np.ndarray]
) -> tuple[np.ndarray, dict[int, np.ndarray]]:
    """``points`` followed by the midpoint of every polygon side (one per side, whichever
    polygons share it), and for each group of polygons (P, k) the ids of its sides'
    midpoints (side i runs from corner i to i + 1)."""
    sides = {k: np.stack([loops, np.roll(loops, -1, axis=1)], -1) for k, loops in polygons.items()}
    if not sides:
        return points, {}
    every = np.concatenate([s.reshape(-1, 2) for s in sides.values()])
    ordered = np.sort(every, axis=1)
    unique, inverse = np.unique(ordered, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    middle = (points[unique[:, 0]] + points[unique[:, 1]]) / 2
    mids, start = {}, 0
    for k, s in sides.items():
        count = s.shape[0] * k
        mids[k] = len(points) + inverse[start : start + count].reshape(-1, k)
        start += count
    return np.concatenate([points, middle]), mids


def piece_arrays(
    table: np.ndarray,
    loops: np.ndarray,
    mids: np.ndarray,
    first: int,
    levels: int,
    stride: int,
) -> tuple[np.ndarray, np.ndarray]:
    """(P, n, 3) vertices and (P, m, 3) faces of P pieces of one shape.

    ``table`` is (half nodes, points, 3): every point at every node and half node of the
    finest grid; the pieces' nodes are rows ``first + stride l`` for l < ``levels`` (at
    least 2), each strip's centre at the row halfway. ``loops`` (P, k) are the polygons,
    ``mids`` (P, k) their sides' midpoints. A piece's vertices: its k loop points per
    level, level by level, then the (levels - 1) k strip centres, then (for k > 3) its two
    cap centres.
    """
    count, k = loops.shape
    rows = first + stride * np.arange(levels)
    ring = table[rows[None, :, None], loops[:, None, :]].reshape(count, levels * k, 3)
    centres = table[(rows[:-1] + stride // 2)[None, :, None], mids[:, None, :]]
    parts = [ring, centres.reshape(count, (levels - 1) * k, 3)]
    if k > 3:
        parts += [ring[:, :k].mean(axis=1, keepdims=True), ring[:, -k:].mean(axis=1, keepdims=True)]
    vertices = np.concatenate(parts, axis=1)
    return vertices, np.broadcast_to(_faces(k, levels), (count, *_faces(k, levels).shape))


def _faces(k: int, levels: int) -> np.ndarray:
    """(m, 3) local faces of a piece: four per strip about its centre, then the caps."""
    i = np.arange(k)
    j = (i + 1) % k
    level = np.arange(levels - 1)[:, None] * k  # (L - 1, 1)
    a, b = level + i, level + j
    a1, b1 = a + k, b + k
    c = levels * k + level + i  # the strip's centre
    walls = np.stack(
        [np.stack(t, -1) for t in ((a, b, c), (b, b1, c), (b1, a1, c), (a1, a, c))], -2
    ).reshape(-1, 3)
    last = (levels - 1) * k
    if k == 3:
        caps = np.array([[0, 2, 1], [last, last + 1, last + 2]])
    else:
        centre = (2 * levels - 1) * k
        caps = np.concatenate(
            [
                np.stack([np.full(k, centre), j, i], -1),  # the start copy faces -n
                np.stack([np.full(k, centre + 1), last + i, last + j], -1),
            ]
        )
    return np.concatenate([walls, caps])


def convex_outline(
    members: list[tuple[np.ndarray, np.ndarray]], points: np.ndarray, normal: np.ndarray
) -> tuple[np.ndarray, np.ndarray] | None:
    """The boundary of polygons of one plane (``members``, (loop, mids) pairs, as for
    :func:`region_arrays`) as one polygon, its ids and its sides' midpoints, counter-
    clockwise about ``normal``, where it is a single convex loop (its sides the members'
    unshared ones; points on a straight side allowed), which :func:`piece_arrays` sweeps
    as it sweeps a part (its caps fans about its centre); None otherwise."""
    starts = np.concatenate([loop for loop, _ in members])
    ends = np.concatenate([np.roll(loop, -1) for loop, _ in members])
    middles = np.concatenate([mids for _, mids in members])
    span = int(max(starts.max(), ends.max())) + 1
    outer = ~np.isin(starts * span + ends, ends * span + starts)
    starts, ends, middles = starts[outer], ends[outer], middles[outer]
    if len(np.unique(starts)) != len(starts):
        return None  # a point the boundary passes twice
    following = dict(zip(starts.tolist(), range(len(starts))))
    order = [0]
    while len(order) <= len(starts):
        step = following.get(int(ends[order[-1]]))
        if step is None or step == 0:
            break
        order.append(step)
    if len(order) != len(starts) or ends[order[-1]] != starts[0]:
        return None  # more than one loop
    loop, sides = starts[order], middles[order]
    edges = points[np.roll(loop, -1)] - points[loop]
    turns = np.cross(edges, np.roll(edges, -1, axis=0)) @ normal
    sizes = np.linalg.norm(edges, axis=1) * np.linalg.norm(np.roll(edges, -1, axis=0), axis=1)
    if (turns < -1e-9 * sizes).any():
        return None  # not convex
    return loop, sides


def region_arrays(
    table: np.ndarray,
    members: list[tuple[np.ndarray, np.ndarray]],
    first: int,
    levels: int,
    stride: int,
) -> tuple[np.ndarray, np.ndarray]:
    """(n, 3) vertices and (m, 3) faces of one piece that sweeps several polygons of one
    plane at once, as :func:`piece_arrays` sweeps one: its caps are all the polygons' caps,
    its walls only the sides that no other member shares (the others lie inside the
    piece). ``members`` are (loop, mids) pairs."""
    loops = [loop for loop, _ in members]
    starts = np.concatenate(loops)
    ends = np.concatenate([np.roll(loop, -1) for loop in loops])
    middles = np.concatenate([mids for _, mids in members])
    span = int(max(starts.max(), ends.max())) + 1
    outer = ~np.isin(starts * span + ends, ends * span + starts)
    ids = np.unique(starts)
    rows = first + stride * np.arange(levels)
    ring = table[rows[:, None], ids[None, :]].reshape(-1, 3)
    count = len(ids)
    a, b = np.searchsorted(ids, starts[outer]), np.searchsorted(ids, ends[outer])
    sides = len(a)
    centres = table[(rows[:-1] + stride // 2)[:, None], middles[outer][None, :]].reshape(-1, 3)
    level = np.arange(levels - 1)[:, None]
    a0, b0 = level * count + a, level * count + b
    a1, b1 = a0 + count, b0 + count
    c = levels * count + level * sides + np.arange(sides)
    walls = np.stack(
        [np.stack(t, -1) for t in ((a0, b0, c), (b0, b1, c), (b1, a1, c), (a1, a0, c))], -2
    ).reshape(-1, 3)
    vertices = [ring, centres]
    caps = []
    extra = levels * count + (levels - 1) * sides
    last = (levels - 1) * count
    for loop in loops:
        local = np.searchsorted(ids, loop)
        if len(loop) == 3:
            caps += [local[[0, 2, 1]][None], (last + local)[None]]
            continue
        k = len(loop)
        i, j = np.arange(k), (np.arange(k) + 1) % k
        bottom, top = ring[local].mean(axis=0), ring[last + local].mean(axis=0)
        vertices.append(np.stack([bottom, top]))
        caps.append(np.stack([np.full(k, extra), local[j], local[i]], -1))
        caps.append(np.stack([np.full(k, extra + 1), last + local[i], last + local[j]], -1))
        extra += 2
    return np.concatenate(vertices), np.concatenate([walls, *caps])
