"""The parts of a mesh's faces that move outward under a constant twist, cut conformingly.

Under ``E(t) = exp(t xi)`` a body point p moves with velocity ``v(p) = omega × p + v0`` in
the body's own frame at every time, so a face of outward unit normal n moves out of K where
``g(p) = n · v(p) = (n × omega) · p + n · v0`` is positive: an affine function, whose zero
set on the face is a straight line, the same at every time (the fold). On either side of
it the map (p, t) -> E(t) p has a Jacobian of one sign (it is |a × b| g(p) for the face's
frame a, b), so the image of (part × [t0, t1]) is bounded by the image of its boundary.

Only the outward parts are needed: a point y of the swept solid outside K(0) is M(t) k for
some t, and the path t -> M(t)^-1 y first enters K through a face point where it moves
inward, -v · n <= 0, that is g >= 0. So the solid is ``K(0) ∪ sweep(outward parts)``.

A face's part is the convex polygon {g >= 0} of its triangle. Two faces that share an edge
may cut it at different points (their normals differ); each face's polygon takes the cuts
of both on its stretch of the edge, so neighbouring pieces have the same walls, vertex for
vertex. A wall strip twists past its triangles by a sixteenth of the normal component of
``dt omega × side`` (:mod:`swept.polyhedral.pieces`), so the sides whose walls can bound
the solid are divided evenly until that is under half the tolerance: the fold chords and
the stretches of edges where the other face does not move out. A wall between two parts
that both move out lies inside the union of their pieces (they lie on either side of it:
``(e × v) · (n × e) = -|e|² g``), so its twist does not matter and it is not divided.
Vectorised over faces: each triangle's boundary is a row of slots (each corner, then the
points of the edge from it), of which the polygon keeps those where g >= 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

ZERO = 1e-9  # |g| below this share of the largest speed is 0: the vertex is on the fold
MERGE = 1e-9  # points of one edge closer than this (of the edge) are one point


@dataclass(frozen=True, eq=False)
class FaceParts:
    """The outward parts: ``points`` (the mesh's vertices, then the points added on edges
    and chords), each polygon as ids into them (convex, counter-clockwise about its face's
    normal), grouped by size: ``polygons[k]`` is (P, k), ``face[k]`` (P,) its faces."""

    points: np.ndarray
    polygons: dict[int, np.ndarray]
    face: dict[int, np.ndarray]
    normals: np.ndarray  # (F, 3) unit outward normals of the mesh's faces

    @property
    def count(self) -> int:
        return sum(len(p) for p in self.polygons.values())


def outward_parts(
    vertices: np.ndarray,
    faces: np.ndarray,
    omega: np.ndarray,
    velocity: np.ndarray,
    step: float = 0.0,
    tolerance: float = math.inf,
) -> FaceParts:
    """The parts of the faces of the closed outward mesh (``vertices``, ``faces``) where
    the twist (``omega``, ``velocity``) moves them outward (g > 0), as convex polygons;
    sides whose walls may bound the solid are divided so that a strip of ``step`` (the
    time grid's) twists by at most half the ``tolerance`` (edges alike for both faces)."""
    vertices = np.asarray(vertices, dtype=float)
    faces = np.asarray(faces, dtype=np.int64)
    corners = vertices[faces]  # (F, 3, 3)
    cross = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    area2 = np.linalg.norm(cross, axis=1)
    normals = cross / np.where(area2 > 0, area2, 1.0)[:, None]
    speed = float(np.linalg.norm(np.cross(omega, vertices) + velocity, axis=1).max(initial=0))
    g = np.einsum("fj,fij->fi", np.cross(normals, omega), corners) + (normals @ velocity)[:, None]
    g[np.abs(g) <= ZERO * speed] = 0.0
    g[area2 == 0] = 0.0  # a degenerate triangle bounds nothing

    # the points of each edge (of the closed mesh: two faces each), as shares of the edge
    # from its lower vertex id: the cuts of both faces, and the divisions of a long edge
    start, end = faces, np.roll(faces, -1, axis=1)  # edge i runs from corner i to i + 1
    g_end = np.roll(g, -1, axis=1)
    lower = np.minimum(start, end)
    pairs = np.stack([lower, np.maximum(start, end)], -1).reshape(-1, 2)
    keys, edge = np.unique(pairs, axis=0, return_inverse=True)
    edge = edge.reshape(-1, 3)
    ascending = start == lower  # the face runs along its edge from the lower id
    with np.errstate(divide="ignore", invalid="ignore"):
        share = g / (g - g_end)  # from corner i
    cut = g * g_end < 0
    share = np.where(ascending, share, 1 - share)
    # an edge's wall can bound the solid where one of its faces does not move out there
    out = np.zeros(len(keys), dtype=np.int64)
    np.add.at(out, edge.ravel(), ((g >= 0) & (g_end >= 0) & (g + g_end > 0)).ravel())
    pieces = np.ones(len(keys), dtype=np.int64)
    border = out < 2
    if step and math.isfinite(tolerance) and border.any():
        p, q = vertices[keys[border, 0]], vertices[keys[border, 1]]
        pieces[border] = divisions(p, q, omega, velocity, step, tolerance)
    owner = np.repeat(np.arange(len(keys)), pieces - 1)
    rank = np.arange(len(owner)) - np.repeat(np.cumsum(pieces - 1) - (pieces - 1), pieces - 1)
    on_edge = np.concatenate([edge[cut], owner])
    at = np.concatenate([share[cut], (rank + 1) / pieces[owner]])
    order = np.lexsort((at, on_edge))
    on_edge, at = on_edge[order], at[order]
    fresh = np.ones(len(on_edge), dtype=bool)
    fresh[1:] = (on_edge[1:] != on_edge[:-1]) | (np.diff(at) > MERGE)
    on_edge, at = on_edge[fresh], at[fresh]
    slot = np.arange(len(on_edge)) - np.searchsorted(on_edge, on_edge)
    width = int(slot.max(initial=-1)) + 1
    shares = np.full((len(keys), width), np.nan)
    ids = np.full((len(keys), width), -1, dtype=np.int64)
    shares[on_edge, slot] = at
    ids[on_edge, slot] = len(vertices) + np.arange(len(on_edge))
    a, b = vertices[keys[on_edge, 0]], vertices[keys[on_edge, 1]]
    points = np.concatenate([vertices, a + at[:, None] * (b - a)])

    # each face's boundary: corner i, then edge i's points in the face's direction
    count = (ids >= 0).sum(axis=1)[edge]  # (F, 3)
    index = np.arange(width)[None, None, :]
    reverse = np.where(index < count[..., None], count[..., None] - 1 - index, index)
    pick = np.where(ascending[..., None], index, reverse)
    edge_ids = np.take_along_axis(ids[edge], pick, axis=2)  # (F, 3, width)
    edge_at = np.take_along_axis(shares[edge], pick, axis=2)
    along = np.where(ascending[..., None], edge_at, 1 - edge_at)  # from corner i
    edge_g = (1 - along) * g[..., None] + along * g_end[..., None]
    slot_ids = np.concatenate([faces[..., None], edge_ids], axis=2).reshape(len(faces), -1)
    slot_g = np.concatenate([g[..., None], edge_g], axis=2).reshape(len(faces), -1)
    valid = slot_ids >= 0
    keep = valid & (slot_g >= -10 * ZERO * speed)
    moving = (g > 0).any(axis=1) & (area2 > 0)
    size = np.where(moving, keep.sum(axis=1), 0)
    order = np.argsort(~keep, axis=1, kind="stable")  # the kept slots first, in order
    loops = np.take_along_axis(slot_ids, order, axis=1)
    # the fold chord closes a polygon where a valid slot was dropped: divide it too
    dropped = np.cumsum(valid & ~keep, axis=1)
    kept_at = np.take_along_axis(np.arange(slot_ids.shape[1])[None].repeat(len(faces), 0), order, 1)
    rows = np.flatnonzero((size >= 3) & (dropped[:, -1] > 0))
    polygons_by_face: dict[int, np.ndarray] = {}
    if len(rows) and step and math.isfinite(tolerance):
        chords = []  # per row: the index in its loop after which the chord runs
        for r in rows:  # the faces the fold crosses: a line of them, not every face
            where = kept_at[r, : size[r]]
            after = np.concatenate([dropped[r, where[1:]], [dropped[r, -1] + dropped[r, where[0]]]])
            chords.append(int(np.argmax(after - dropped[r, where] > 0)))
        first = loops[rows, chords]
        second = loops[rows, (np.array(chords) + 1) % size[rows]]
        p, q = points[first], points[second]
        parts = divisions(p, q, omega, velocity, step, tolerance)
        extra, total = [], len(points)
        for r, i, a, b, n in zip(rows, chords, p, q, parts):
            if n == 1:
                continue
            extra.append(a + np.arange(1, n)[:, None] / n * (b - a))
            loop = loops[r, : size[r]]
            new = total + np.arange(n - 1)
            total += n - 1
            polygons_by_face[int(r)] = np.concatenate([loop[: i + 1], new, loop[i + 1 :]])
        if extra:
            points = np.concatenate([points, *extra])
    polygons, owners = _grouped(loops, size, polygons_by_face)
    for k in list(polygons):
        xyz = points[polygons[k]]
        fan = np.cross(xyz[:, 1:-1] - xyz[:, :1], xyz[:, 2:] - xyz[:, :1])
        area = np.einsum("pkj,pj->p", fan, normals[owners[k]])
        solid = area > 1e-12 * area2[owners[k]]
        polygons[k], owners[k] = polygons[k][solid], owners[k][solid]
        if not len(owners[k]):
            del polygons[k], owners[k]
    return FaceParts(points, polygons, owners, normals)


def _grouped(
    loops: np.ndarray, size: np.ndarray, replaced: dict[int, np.ndarray]
) -> tuple[dict[int, np.ndarray], dict[int, np.ndarray]]:
    """Polygons of at least 3 points grouped by size: the rows of ``loops`` (their first
    ``size`` entries), those in ``replaced`` by their longer loops."""
    polygons: dict[int, list[np.ndarray]] = {}
    owners: dict[int, list[np.ndarray]] = {}
    plain = (size >= 3) & ~np.isin(np.arange(len(size)), list(replaced))
    for k in np.unique(size[plain]):
        rows = np.flatnonzero(plain & (size == k))
        polygons.setdefault(int(k), []).append(loops[rows, :k])
        owners.setdefault(int(k), []).append(rows)
    for r, loop in replaced.items():
        polygons.setdefault(len(loop), []).append(loop[None])
        owners.setdefault(len(loop), []).append(np.array([r]))
    return (
        {k: np.concatenate(v) for k, v in polygons.items()},
        {k: np.concatenate(v) for k, v in owners.items()},
    )


def divisions(
    p: np.ndarray,
    q: np.ndarray,
    omega: np.ndarray,
    velocity: np.ndarray,
    step: float,
    tolerance: float,
    samples: int = 9,
) -> np.ndarray:
    """(m,) how many equal parts each side p -> q needs so that a wall strip of time
    ``step`` twists past its four triangles by at most ``tolerance / 2``.

    The strip's far side is turned by D = step omega × side against its near one; what
    counts is D along the wall's normal e × v, ``step |(omega·e)(e·v) - omega·v| / |e × v|``
    per unit length (e the side's unit direction; the same at every time), at most
    ``step |omega × e|``; its largest value over ``samples`` points of the side is taken
    (0 where the numerator vanishes: a strip of a pure rotation in a plane normal to the
    axis is flat even where it narrows to nothing at the axis). The four triangles miss by
    a sixteenth of it.
    """
    side = q - p
    length = np.linalg.norm(side, axis=1)
    e = side / np.where(length > 0, length, 1.0)[:, None]
    bound = np.linalg.norm(np.cross(omega, e), axis=1)
    oe = e @ omega
    twist = np.zeros(len(p))
    for u in np.linspace(0.0, 1.0, samples):
        v = np.cross(omega, p + u * side) + velocity
        numerator = np.abs(oe * np.einsum("ij,ij->i", e, v) - v @ omega)
        across = np.linalg.norm(np.cross(e, v), axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(across > 0, numerator / across, bound)
        ratio = np.where(numerator <= 1e-12 * np.maximum(bound, 1e-300), 0.0, ratio)
        twist = np.maximum(twist, np.minimum(bound, ratio))
    miss = step * twist * length / 16
    return np.maximum(1, np.ceil(miss / (tolerance / 2))).astype(np.int64)
