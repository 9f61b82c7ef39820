"""The swept solid of a mesh: the start copy and every outward face part's sweep, united.

Per segment, a time grid fine enough for the chordal tolerance (a point at distance r from
the axis stays within the tolerance of the chord of its arc when the grid turns by
``2 acos(1 - tol / r)`` per step; a translation needs no grid: its pieces are exact
prisms), the outward parts of the faces (:mod:`.faces`), each swept as closed pieces
(:mod:`.pieces`), all united with K at the first pose in manifold3d batch unions (of
GROUP pieces in their order, then of those groups).

A piece must cover each of its points once, or its mesh intersects itself and the union is
undefined. On a part the Jacobian keeps its sign, so a point is covered twice only where
the body path of some point crosses the face's plane upward twice within the piece's time.
Along the helix of a point at distance r from the axis, the face's normal speed is
``A + B cos(angle t + theta)`` with ``A = (n · axis) advance`` and
``B = angle |n x axis| r``; between two upward crossings it must turn negative for a
whole lobe of ``2 acos(A / B) / angle``. So a piece spans at most that lobe over its
part (more than half a turn where A < 0, less where A > 0). Where A = 0 (a pure rotation,
or a face parallel to the axis) the height of a point's circle over the plane is periodic
and symmetric about the fold: two points of the plane on one circle lie on either side of
the fold line, so a piece there may span anything short of a full turn. (Pieces cut at
half a turn instead made manifold3d's union twenty times larger and slower.) Where a part
reaches radii at which B barely exceeds A (the edge of regression of the screw's
envelope, a helix) the lobe has no lower bound; its pieces then span the least the grid
allows, and a note says so.

The union is built on the grid and on every other node of it: the volume's error falls
as the square of the step, so ``(4 V_h - V_2h) / 3`` (:func:`swept.mesh.solid.extrapolated`)
removes that term and ``|V_h - V_2h| / 3`` estimates what is left.
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import manifold3d
import numpy as np
import trimesh
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from swept.errors import BuildError
from swept.mesh.manifold import solid_of, trimesh_of, unite
from swept.mesh.solid import Pair, Solid, extrapolated, richardson
from swept.polyhedral.faces import FaceParts, outward_parts
from swept.polyhedral.pieces import convex_outline, piece_arrays, region_arrays, with_midpoints
from swept.polyhedral.screw import ScrewSegment, joined

FULL_TURN = 2 * math.pi * (1 - 1e-3)  # the most one piece turns: short of a full turn
MAX_TRIANGLES = 1_500_000  # of the pieces on the fine grid, as swept.mesh.solid's limit
REFINEMENT = 1.5  # shells thinner than tolerance / REFINEMENT are membranes of the union
SAMPLES = 17  # times per segment at which the swept bounding box is estimated
GROUP = 512  # pieces united at once, then the groups (for a motion of many short segments)
ONE_STEP = 1 / 8  # of the tolerance: the sagitta under which a segment takes one step
Progress = Callable[[str, int, int], None]


@dataclass(frozen=True, eq=False)
class Plan:
    """One segment's grid and pieces: ``intervals`` steps of the fine grid (even, or 1 for
    a translation), its outward face parts, the pieces of single parts as (k, first node,
    levels) -> the polygons of size k that start there and span that many nodes, and the
    pieces of coplanar regions as (first node, levels, their polygons)."""

    segment: ScrewSegment
    intervals: int
    parts: FaceParts
    points: np.ndarray  # the parts' points, then their sides' midpoints
    pieces: dict[tuple[int, int, int], tuple[np.ndarray, np.ndarray]]  # -> (loops, mids)
    regions: tuple[tuple[int, int, tuple[tuple[np.ndarray, np.ndarray], ...]], ...]
    clamped: int  # parts swept past their lobe (near the edge of regression): the least span

    @property
    def count(self) -> int:
        """Pieces: single parts, and coplanar regions of several."""
        return sum(len(loops) for loops, _ in self.pieces.values()) + len(self.regions)

    @property
    def triangles(self) -> int:
        """Triangles of its pieces on the fine grid (a region's counted as its members')."""
        total = 0
        for (k, _, levels), (loops, _) in self.pieces.items():
            total += len(loops) * (4 * k * (levels - 1) + (2 if k == 3 else 2 * k))
        for _, levels, members in self.regions:
            for loop, _ in members:
                k = len(loop)
                total += 4 * k * (levels - 1) + (2 if k == 3 else 2 * k)
        return total


@dataclass(frozen=True, eq=False)
class Built:
    """The solid (extrapolated, not yet checked) and how it was made."""

    solid: Solid
    plans: tuple[Plan, ...]  # of every body, in order
    volumes: tuple[float, ...] = ()  # each body's own sweep, extrapolated as the solid's
    chord: float = 0.0  # the largest sagitta of the segments swept in one step

    @property
    def pieces(self) -> int:
        return sum(plan.count for plan in self.plans)

    @property
    def steps(self) -> int:
        return sum(plan.intervals for plan in self.plans)

    @property
    def exact(self) -> bool:
        """Every segment a translation: the pieces are exact prisms, no grid."""
        return all(not plan.segment.angle for plan in self.plans)

    @property
    def notes(self) -> tuple[str, ...]:
        notes: tuple[str, ...] = ()
        if self.chord:
            notes += (
                f"the turning segments are swept in one step each, their chords within "
                f"{self.chord:.3g} of the arcs (at most {ONE_STEP:g} of the tolerance): the "
                "volume is not extrapolated, its error is the solid's area times that",
            )
        clamped = sum(plan.clamped for plan in self.plans)
        if clamped:
            notes += (
                f"{clamped} face parts have a lobe shorter than the least span the time grid "
                "allows (near the edge of regression of a screw's envelope), where a piece "
                "that sweeps them may cover a thin sliver twice; they are swept in the "
                "shortest pieces the grid allows (the check judges the result)",
            )
        return notes


def swept_bounds(mesh: trimesh.Trimesh, segments: Sequence[ScrewSegment]) -> np.ndarray:
    """(2, 3) the box of K's convex hull's vertices at SAMPLES times per segment: the swept
    solid's bounding box, within the sagitta of the arcs between the samples."""
    hull = np.asarray(mesh.convex_hull.vertices, dtype=float)
    poses = (s.pose(np.linspace(0, 1, SAMPLES)) for s in segments)
    placed = [(np.einsum("nij,kj->nki", r, hull) + x[:, None]).reshape(-1, 3) for r, x in poses]
    everything = np.concatenate(placed) if placed else hull
    return np.array([everything.min(axis=0), everything.max(axis=0)])


def intervals(
    segment: ScrewSegment, vertices: np.ndarray, tolerance: float, resolution: int | None
) -> int:
    """Steps of the segment's fine time grid: even, turning by at most the chordal step
    ``2 acos(1 - tolerance / r)`` at the farthest vertex from the axis (``resolution``
    steps instead when given); one for a translation or a still segment."""
    if not segment.angle:
        return 1
    if resolution is not None:
        count = resolution
    else:
        radius = _radius(segment, vertices)
        step = 2 * math.acos(1 - tolerance / radius) if tolerance < radius else math.pi / 2
        count = math.ceil(segment.angle / step)
    count = max(2, count)
    return count + count % 2


def sagitta(segment: ScrewSegment, vertices: np.ndarray) -> float:
    """How far the chord of the whole segment passes from the helix of the vertex farthest
    from its axis, ``r (1 - cos(angle / 2))``: the most any point of the body is from the
    chord of its path (0 for a translation)."""
    if not segment.angle:
        return 0.0
    return _radius(segment, vertices) * (1 - math.cos(segment.angle / 2))


def _radius(segment: ScrewSegment, vertices: np.ndarray) -> float:
    """The largest distance of a vertex from the segment's axis."""
    assert segment.axis is not None  # of a turning segment
    rel = vertices - segment.centre
    radial = rel - (rel @ segment.axis)[:, None] * segment.axis
    return float(np.linalg.norm(radial, axis=1).max(initial=0.0))


def plan(segment: ScrewSegment, mesh: trimesh.Trimesh, steps: int, tolerance: float) -> Plan:
    """The segment's face parts (their bounding sides divided for the ``tolerance`` at a
    step of 1 / ``steps``), joined into one piece where they are adjacent and coplanar
    (one plane has one fold line, and the argument above never needs a part to be convex),
    and how each piece is cut in time (see the module)."""
    step = 1.0 / steps if segment.angle else 0.0
    parts = outward_parts(
        mesh.vertices, mesh.faces, segment.omega, segment.velocity, step, tolerance
    )
    points, mids = with_midpoints(parts.points, parts.polygons)
    labels = coplanar_regions(parts, float(np.linalg.norm(np.ptp(mesh.vertices, axis=0))))
    spans, clamped = {}, 0
    for k in parts.polygons:
        if not segment.angle:
            spans[k] = np.ones(len(parts.polygons[k]), dtype=np.int64)
            continue
        turn = _turns(segment, parts, k)
        spans[k] = _spans(turn, segment.angle, steps)
        clamped += int((turn < spans[k] * segment.angle / steps).sum())
    every: np.ndarray | list[int] = (
        np.concatenate([labels[k] for k in parts.polygons]) if parts.polygons else []
    )
    region_size = np.bincount(every) if len(every) else np.zeros(0, dtype=np.int64)
    region_span = np.full(len(region_size), np.iinfo(np.int64).max)
    for k in parts.polygons:
        np.minimum.at(region_span, labels[k], spans[k])
    pieces: dict[tuple[int, int, int], list[tuple[np.ndarray, np.ndarray]]] = defaultdict(list)
    members: dict[int, list[tuple[np.ndarray, np.ndarray]]] = defaultdict(list)
    planes: dict[int, np.ndarray] = {}
    for k, loops in parts.polygons.items():
        single = region_size[labels[k]] == 1
        for width in np.unique(spans[k][single]):
            chosen = single & (spans[k] == width)
            for first, levels in _ranges(steps, int(width)):
                pieces[(k, first, levels)].append((loops[chosen], mids[k][chosen]))
        for row in np.flatnonzero(~single):
            members[int(labels[k][row])].append((loops[row], mids[k][row]))
            planes[int(labels[k][row])] = parts.normals[parts.face[k][row]]
    regions = []
    for label, group in members.items():
        outline = convex_outline(group, points, planes[label])
        for first, levels in _ranges(steps, int(region_span[label])):
            if outline is None:
                regions.append((first, levels, tuple(group)))
            else:
                loop, sides = outline
                pieces[(len(loop), first, levels)].append((loop[None], sides[None]))
    merged = {
        key: (np.concatenate([a for a, _ in v]), np.concatenate([b for _, b in v]))
        for key, v in pieces.items()
    }
    return Plan(segment, steps, parts, points, merged, tuple(regions), clamped)


def _ranges(steps: int, width: int) -> list[tuple[int, int]]:
    """(first node, levels) of the pieces that cover a grid of ``steps`` in spans of
    ``width`` steps (one piece of two levels for a translation's single step)."""
    if steps == 1:
        return [(0, 2)]
    return [(first, min(width, steps - first) + 1) for first in range(0, steps, width)]


def coplanar_regions(parts: FaceParts, size: float) -> dict[int, np.ndarray]:
    """A region label for every polygon (per size k, like ``parts.polygons``): polygons of
    one plane (normals and offsets equal to 1e-9, offsets of ``size``) that share a side
    are one region; every other polygon is a region of its own."""
    keys, owner = [], []
    start = 0
    for k, loops in parts.polygons.items():
        normals = parts.normals[parts.face[k]]
        offset = np.einsum("ij,ij->i", normals, parts.points[loops[:, 0]])
        plane = np.rint(np.column_stack([normals, offset / max(size, 1e-300)]) * 1e9)
        plane = plane.astype(np.int64)
        pairs = np.stack([loops, np.roll(loops, -1, axis=1)], -1).reshape(-1, 2)
        rows = np.repeat(np.arange(len(loops)), k)
        keys.append(np.column_stack([plane[rows], np.sort(pairs, axis=1)]))
        owner.append(start + rows)
        start += len(loops)
    if not start:
        return {}
    keys_all, owner_all = np.concatenate(keys), np.concatenate(owner)
    _, side = np.unique(keys_all, axis=0, return_inverse=True)
    side = side.reshape(-1)
    order = np.argsort(side, kind="stable")
    same = side[order][1:] == side[order][:-1]
    a, b = owner_all[order][:-1][same], owner_all[order][1:][same]
    graph = coo_matrix((np.ones(len(a)), (a, b)), shape=(start, start))
    label = connected_components(graph, directed=False)[1]
    out, start = {}, 0
    for k, loops in parts.polygons.items():
        out[k] = label[start : start + len(loops)]
        start += len(loops)
    return out


def _turns(segment: ScrewSegment, parts: FaceParts, k: int) -> np.ndarray:
    """How far each polygon of size k may be swept in one piece (radians; 0 where it
    reaches the edge of regression).

    The lobe ``2 acos(A / B)`` is shortest at the part's largest B where A < 0 (it is over
    half a turn there), at its smallest where A > 0 (under half a turn); where A = 0 the
    piece may turn by anything short of a full turn."""
    axis, angle = segment.axis, segment.angle
    assert axis is not None  # of a turning segment
    normals = parts.normals[parts.face[k]]
    xyz = parts.points[parts.polygons[k]]  # (P, k, 3)
    normal_advance = (normals @ axis) * segment.advance  # A
    tilt = np.linalg.norm(np.cross(normals, axis), axis=1)  # |n x axis|
    rel = xyz - segment.centre
    radial = np.linalg.norm(rel - (rel @ axis)[..., None] * axis, axis=2)  # (P, k)
    centre = xyz.mean(axis=1)
    reach = np.linalg.norm(xyz - centre[:, None], axis=2).max(axis=1)
    rel_c = centre - segment.centre
    r_centre = np.linalg.norm(rel_c - (rel_c @ axis)[:, None] * axis, axis=1)
    low = angle * tilt * np.maximum(r_centre - reach, 0.0)  # B at the nearest, at least
    high = angle * tilt * radial.max(axis=1)  # B at the farthest (a vertex: r is convex)
    level = np.abs(normal_advance) <= 1e-12 * angle * radial.max(initial=1.0)  # A = 0
    turn = np.full(len(xyz), FULL_TURN)
    with np.errstate(divide="ignore", invalid="ignore"):
        falling = ~level & (normal_advance < 0)
        lobe = 2 * np.arccos(np.clip(normal_advance / high, -1.0, 1.0))
        turn[falling] = np.minimum(FULL_TURN, lobe[falling])
        rising = ~level & (normal_advance > 0)
        clear = rising & (low > normal_advance)
        lobe = 2 * np.arccos(np.clip(normal_advance / low, -1.0, 1.0))
        turn[clear] = lobe[clear]
    turn[rising & ~clear & (high > normal_advance)] = 0.0  # the edge of regression
    return turn


def _spans(turn: np.ndarray, angle: float, steps: int) -> np.ndarray:
    """The fine steps each polygon is swept over in one piece, of a segment turning by
    ``angle`` in ``steps``: its lobe's, even and at least 2 (all of a grid of one step)."""
    if steps == 1:
        return np.ones(len(turn), dtype=np.int64)
    span = np.floor(turn / angle * steps).astype(np.int64)
    span -= span % 2
    return np.clip(span, 2, steps + steps % 2)


def positions(
    segment: ScrewSegment, points: np.ndarray, intervals: int, start: np.ndarray | None = None
) -> np.ndarray:
    """(2 intervals + 1, n, 3): the points at each node and half node of the grid; the
    first rows of node 0 replaced by ``start`` (the previous segment's last node, so the
    two agree to the bit)."""
    halves = 2 * intervals
    table = np.stack([segment.place(points, j / halves) for j in range(halves + 1)])
    if start is not None:
        table[0, : len(start)] = start
    return table


def union(
    mesh: trimesh.Trimesh, plans: Sequence[Plan], every: int, progress: Progress | None = None
) -> manifold3d.Manifold:
    """The union of K at the first pose and the pieces of every plan, on the grids of
    ``every``-th node (1: the fine grid, 2: the coarse one): GROUP pieces at a time in
    their order (each group near in time, so near in space), then the groups' unions."""
    vertices = np.asarray(mesh.vertices, dtype=float)
    start = None
    solids: list[manifold3d.Manifold] = []
    for number, item in enumerate(plans):
        table = positions(item.segment, item.points, item.intervals, start)
        if number == 0:
            solids.append(solid_of(table[0, : len(vertices)], mesh.faces, "the mesh"))
        start = table[-1, : len(vertices)]
        stride = 2 * every if item.intervals > 1 else 2
        for (_, first, levels), (loops, mids) in item.pieces.items():
            span = (levels - 1) // every + 1 if item.intervals > 1 else levels
            xyz, faces = piece_arrays(table, loops, mids, 2 * first, span, stride)
            solids += [solid_of(x, f, "a face's sweep") for x, f in zip(xyz, faces)]
        for first, levels, members in item.regions:
            span = (levels - 1) // every + 1 if item.intervals > 1 else levels
            xyz, faces = region_arrays(table, list(members), 2 * first, span, stride)
            solids.append(solid_of(xyz, faces, "a plane's sweep"))
        if progress:
            progress("pieces", number, len(plans))
    if len(solids) <= GROUP:
        return unite(solids)
    return unite([unite(solids[i : i + GROUP]) for i in range(0, len(solids), GROUP)])


def build(
    mesh: trimesh.Trimesh,
    segments: Sequence[ScrewSegment],
    tolerance: float,
    resolution: int | None = None,
    progress: Progress | None = None,
    max_triangles: int = MAX_TRIANGLES,
) -> Built:
    """The solid swept by ``mesh`` (closed, outward) along ``segments``, within the absolute
    chordal ``tolerance``; :class:`BuildError` when its pieces would take more than
    ``max_triangles`` triangles."""
    return build_bodies([(mesh, segments)], tolerance, resolution, progress, max_triangles)


def build_bodies(
    bodies: Sequence[tuple[trimesh.Trimesh, Sequence[ScrewSegment]]],
    tolerance: float,
    resolution: int | None = None,
    progress: Progress | None = None,
    max_triangles: int = MAX_TRIANGLES,
) -> Built:
    """The solid swept by several closed, outward meshes, each along its own segments (an
    arm's links; consecutive segments of one screw joined, :func:`joined`): each body's
    pieces united on both grids, then the bodies united (so each body's own swept volume
    comes too); the limit of :func:`build` is on all of them. A body whose every segment
    is swept in one step (:func:`one_step`) has one grid: its volume is not extrapolated,
    and the area of the solid times the largest sagitta of those steps is added to the
    volume's error."""
    chosen: list[tuple[Plan, ...]] = []
    chord = 0.0
    for mesh, segments in bodies:
        moving = [s for s in joined(segments) if not s.still]
        vertices = np.asarray(mesh.vertices, dtype=float)
        own = one_step(mesh, moving, tolerance) if resolution is None else None
        if own is None:
            own = tuple(
                plan(s, mesh, intervals(s, vertices, tolerance, resolution), tolerance)
                for s in moving
            )
        else:
            chord = max([chord, *(sagitta(s, vertices) for s in moving)])
        chosen.append(own)
    plans = tuple(p for body in chosen for p in body)
    triangles = sum(p.triangles for p in plans)
    if triangles > max_triangles:
        raise BuildError(
            f"the sweep would take {sum(p.count for p in plans)} "
            f"pieces of {triangles} triangles in all, over the limit of {max_triangles}; use a "
            "coarser --tolerance, fewer keyframes or a coarser mesh"
        )
    fine, coarse, volumes = [], [], []
    for (mesh, segments), own in zip(bodies, chosen):
        if not own:  # a body that does not move: K at its pose
            placed = segments[0].place(mesh.vertices, 0.0) if segments else mesh.vertices
            still = solid_of(placed, mesh.faces, "the mesh")
            pair = (still, still)
        else:
            first = union(mesh, own, 1, progress)
            exact = all(p.intervals == 1 for p in own)
            pair = (first, first if exact else union(mesh, own, 2))
        fine.append(pair[0])
        coarse.append(pair[1])
        volumes.append(richardson(pair[0].volume(), pair[1].volume()))
    united = trimesh_of(unite(fine))
    same = all(a is b for a, b in zip(fine, coarse))  # one grid for every body
    meshes = Pair(united, united if same else trimesh_of(unite(coarse)))
    solid = extrapolated(meshes, tolerance / REFINEMENT)
    if chord:
        solid = replace(solid, volume_error=(solid.volume_error or 0.0) + chord * solid.mesh_area)
    return Built(solid, plans, tuple(volumes), chord)


def one_step(
    mesh: trimesh.Trimesh, segments: Sequence[ScrewSegment], tolerance: float
) -> tuple[Plan, ...] | None:
    """The plans of the segments each swept in one step, where every turning one's
    sagitta (:func:`sagitta`) is within ONE_STEP of the ``tolerance`` (a motion sampled
    into many short screws, whose grid of two steps would gain little from the
    extrapolation it pays a second union for; a piece spans its segment either way);
    None otherwise, or where no segment turns (a translation's pieces are exact)."""
    vertices = np.asarray(mesh.vertices, dtype=float)
    turning = [s for s in segments if s.angle]
    if not turning or any(sagitta(s, vertices) > ONE_STEP * tolerance for s in turning):
        return None
    return tuple(plan(s, mesh, 1, tolerance) for s in segments)
