"""The swept solid from the envelope of the grazing curves (docs/method.md §10).

For a solid M with closed boundary dM (outward normal n) under sigma_t(x) = xi + A x, the
grazing function is

    g(x, t) = X_sigma(sigma_t(x), t) . A(t) n(x) = (b(t) + Omega(t) x) . n(x),

b = A^T xi', Omega = A^T A' (the velocity pulled back to the object, docs/method.md §10).
Where g > 0 the moving boundary advances (the front F_t), where g < 0 it trails (the back
B_t); the grazing curves C_t = {g = 0} separate them. Over [t_j, t_k] the boundary of the
swept region lies in sigma_tj(B_tj) u {sigma_t(C_t)} u sigma_tk(F_tk): a closed surface,
the trailing half at the start, the envelope band of the grazing curves, the leading half
at the end.

dM is a triangle mesh (from a parametric surface, or given). At each time sample the mesh is
cut along the piecewise-linear zero set of g (the silhouette relative to the motion), the
loops of consecutive samples are stitched into the band, and the closed pieces, one per
stretch of motion short enough not to wrap onto itself, are united with sigma_0(M) and
sigma_1(M) by manifold3d. The volume errs as c1 h^2 + c2 dt^2 (chords of the surface and of
the trajectories); built at (h, dt) and (2h, 2dt), (4 V_fine - V_coarse) / 3 removes it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import manifold3d
import numpy as np
import sympy as sp
import trimesh
from scipy.optimize import linear_sum_assignment
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from swept.errors import BuildError, EnvelopeError
from swept.lambdified import vectorise
from swept.mesh.manifold import solid_of, trimesh_of, unite
from swept.mesh.solid import Pair, Solid, extrapolated
from swept.mesh.weld import weld
from swept.model import Sweep
from swept.sde.field import SweepField, sweep_field
from swept.sde.motion import TimeMotion, composed_motion, move, spec_motions

WELD = 1e-9  # relative to the bounding-box diagonal: the welding grid's step
CLAMP = 1e-3  # crossings stay this fraction of an edge away from its ends (no slivers)
RESTING = 1e-9  # |g| below this times the largest speed counts as zero
TURN = np.pi / 3  # a piece turns the object at most this much ...
TWIST = np.pi / 4  # ... and its body twist (Omega, b) turns at most this much


@dataclass(frozen=True)
class ParametricSurface:
    """One patch G(u1, u2) of dM on a rectangle: SymPy expressions in ``symbols``, or a
    vectorised callable of two arrays returning (..., 3)."""

    point: tuple[sp.Expr, sp.Expr, sp.Expr] | Callable[[np.ndarray, np.ndarray], np.ndarray]
    bounds: tuple[tuple[float, float], tuple[float, float]]
    symbols: tuple[sp.Symbol, sp.Symbol] | None = None

    def evaluate(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """G and G_u1 x G_u2 (exact for expressions, central differences for callables)."""
        if self.symbols is None:
            f = self.point
            assert callable(f)  # a patch without symbols is given as a callable
            step = 1e-6 * max(hi - lo for lo, hi in self.bounds)
            e1, e2 = np.array([step, 0.0]), np.array([0.0, step])
            x = f(u[..., 0], u[..., 1])
            d1 = (f(*np.moveaxis(u + e1, -1, 0)) - f(*np.moveaxis(u - e1, -1, 0))) / (2 * step)
            d2 = (f(*np.moveaxis(u + e2, -1, 0)) - f(*np.moveaxis(u - e2, -1, 0))) / (2 * step)
            return np.asarray(x, dtype=float), np.cross(d1, d2)
        g = sp.Matrix(self.point)
        normal = g.diff(self.symbols[0]).cross(g.diff(self.symbols[1]))
        return vectorise(list(g), self.symbols)(u), vectorise(list(normal), self.symbols)(u)


@dataclass(frozen=True, eq=False)
class Boundary:
    """dM as a closed, outward triangle mesh with unit normals n at its vertices."""

    vertices: np.ndarray  # (V, 3)
    faces: np.ndarray  # (F, 3)
    normals: np.ndarray  # (V, 3)
    edges: np.ndarray  # (E, 2) unique edges
    face_edges: np.ndarray  # (F, 3) edge of (f0, f1), (f1, f2), (f2, f0)

    @classmethod
    def of_mesh(cls, mesh: trimesh.Trimesh, normals: np.ndarray | None = None) -> Boundary:
        """A watertight mesh, wound outward; ``normals`` (exact, any sign) or the mesh's own."""
        if not mesh.is_watertight:
            raise EnvelopeError("dM must be a closed (watertight) triangle mesh")
        mesh = mesh.copy()
        trimesh.repair.fix_normals(mesh)
        own = mesh.vertex_normals
        if normals is None:
            normals = own
        length = np.linalg.norm(normals, axis=1, keepdims=True)
        unit = np.where(length > 1e-12, normals / np.maximum(length, 1e-300), own)
        unit *= np.where(np.einsum("ij,ij->i", unit, own) < 0, -1.0, 1.0)[:, None]
        return cls(
            np.asarray(mesh.vertices, float),
            np.asarray(mesh.faces),
            unit,
            np.asarray(mesh.edges_unique),
            np.asarray(mesh.faces_unique_edges),
        )

    def moved(self, a: np.ndarray, xi: np.ndarray) -> Boundary:
        """The same boundary placed by x -> xi + a x."""
        return replace(self, vertices=xi + self.vertices @ a.T, normals=self.normals @ a.T)


def mesh_surfaces(surfaces: Sequence[ParametricSurface], resolution: int) -> Boundary:
    """Grid-triangulate the patches (``resolution`` cells along the longest parameter line,
    the others in proportion), weld coincident points (seams, poles, shared patch edges)."""
    samples = [_grid(s, 9, 9)[0] for s in surfaces]
    lengths = [_line_lengths(x) for x in samples]
    longest = max(max(pair) for pair in lengths) or 1.0
    point_parts, normal_parts, face_parts = [], [], []
    offset = 0
    for surface, (l1, l2) in zip(surfaces, lengths, strict=True):
        n1, n2 = (max(2, int(np.ceil(resolution * length / longest))) for length in (l1, l2))
        x, normal = _grid(surface, n1 + 1, n2 + 1)
        i, j = np.meshgrid(np.arange(n1), np.arange(n2), indexing="ij")
        corner = (i * (n2 + 1) + j).ravel()
        quads = np.stack([corner, corner + n2 + 1, corner + n2 + 2, corner + 1], -1)
        face_parts.append(offset + np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]]))
        point_parts.append(x.reshape(-1, 3))
        normal_parts.append(normal.reshape(-1, 3))
        offset += len(point_parts[-1])
    points = np.concatenate(point_parts)
    normals, faces = np.concatenate(normal_parts), np.concatenate(face_parts)
    label, first = weld(points, WELD)
    faces = label[faces]
    faces = faces[(faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2])]
    faces = faces[faces[:, 0] != faces[:, 2]]
    unit = normals / np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-300)
    summed = np.zeros((len(first), 3))
    np.add.at(
        summed, label, unit * np.sign(np.einsum("ij,ij->i", unit, unit[first[label]]))[:, None]
    )
    mesh = trimesh.Trimesh(points[first], faces, process=False)
    mesh.remove_unreferenced_vertices()
    used = np.unique(faces)
    return Boundary.of_mesh(mesh, summed[used])


def _grid(surface: ParametricSurface, n1: int, n2: int) -> tuple[np.ndarray, np.ndarray]:
    (a1, b1), (a2, b2) = surface.bounds
    u = np.stack(np.meshgrid(np.linspace(a1, b1, n1), np.linspace(a2, b2, n2), indexing="ij"), -1)
    return surface.evaluate(u)


def _line_lengths(x: np.ndarray) -> tuple[float, float]:
    """Mean length of the u1 lines and of the u2 lines of a sampled patch."""
    l1 = np.linalg.norm(np.diff(x, axis=0), axis=-1).sum(0).mean()
    l2 = np.linalg.norm(np.diff(x, axis=1), axis=-1).sum(1).mean()
    return float(l1), float(l2)


def surfaces_of_sweep(sweep: Sweep) -> tuple[ParametricSurface, ...]:
    """dM of a solid entity G(q1, q2, q3): the faces of its parameter box, less those whose
    image has no area (a pole, an axis) and the pairs whose images coincide (glued seams)."""
    entity = set().union(*(sp.sympify(c).free_symbols for c in sweep.entity_point))
    params = [p for p in sweep.parameters if p.symbol in entity]
    if len(params) != 3:
        raise EnvelopeError(f"{sweep.source}: the envelope needs a solid entity (3 parameters)")
    faces = []
    for p in params:
        rest = [q for q in params if q is not p]
        for value in (p.lower, p.upper):
            point = tuple(sp.sympify(c).subs(p.symbol, value) for c in sweep.entity_point)
            bounds = (rest[0].bounds, rest[1].bounds)
            faces.append(ParametricSurface(point, bounds, (rest[0].symbol, rest[1].symbol)))
    samples = [_grid(face, 7, 7) for face in faces]
    scale = max(np.abs(x).max() for x, _ in samples) or 1.0
    images = [np.sort(x.reshape(-1, 3), axis=0) for x, _ in samples]
    keep = []
    for i, (_, normal) in enumerate(samples):
        if np.linalg.norm(normal, axis=-1).max() <= 1e-12 * scale**2:
            continue  # no area: a pole, an axis
        twins = [j for j in range(len(faces)) if j != i and _same(images[i], images[j], scale)]
        if not twins:
            keep.append(faces[i])
    if not keep:
        raise EnvelopeError(f"{sweep.source}: the entity's parameter box has no boundary faces")
    return tuple(keep)


def _same(a: np.ndarray, b: np.ndarray, scale: float) -> bool:
    return bool(np.abs(a - b).max() <= 1e-9 * scale)


def motion_of_sweep(sweep: Sweep) -> TimeMotion:
    """The one motion of time of a one-parameter sweep (several motions composed)."""
    composed = composed_motion(sweep)
    if composed is not None:
        return composed
    motions = spec_motions(sweep)
    if len(motions) != 1:
        raise EnvelopeError(f"{sweep.source}: the envelope needs a sweep driven by one parameter")
    return motions[0]


@dataclass(frozen=True, eq=False)
class Section:
    """dM cut along C_t at one time: crossing points (on edges), the back and front faces
    (indices into vertices then points) and the grazing loops (front on their left)."""

    time: float
    points: np.ndarray  # (C, 3), body coordinates
    back: np.ndarray  # (nb, 3)
    front: np.ndarray  # (nf, 3)
    loops: tuple[np.ndarray, ...]  # indices into points


def grazing(field: SweepField, boundary: Boundary, t: float) -> tuple[np.ndarray, np.ndarray]:
    """g(x, t) = (b(t) + Omega(t) x) . n(x) at the vertices (= X_sigma . n_t, pulled back),
    and the velocities b(t) + Omega(t) x there."""
    b, omega = field.b(np.array([t]))[0], field.Omega(np.array([t]))[0]
    velocity = boundary.vertices @ omega.T + b
    return np.einsum("ij,ij->i", velocity, boundary.normals), velocity


def section(field: SweepField, boundary: Boundary, t: float, nudge: float) -> Section:
    """Cut dM along the zero set of g(., t), linear on each triangle; where the object is at
    rest at t (g ~ 0 all over) the cut of t +- ``nudge`` is taken (the limit of the loops)."""
    g, velocity = grazing(field, boundary, t)
    rest = RESTING * max(np.linalg.norm(velocity, axis=1).max(), 1e-300)
    if np.abs(g).max() <= rest and nudge:
        g, velocity = grazing(field, boundary, t + nudge if t + nudge <= 1.0 else t - nudge)
        rest = RESTING * max(np.linalg.norm(velocity, axis=1).max(), 1e-300)
    front = g > rest
    faces, n = boundary.faces, len(boundary.vertices)
    crossed = front[boundary.edges[:, 0]] != front[boundary.edges[:, 1]]
    ends = boundary.edges[crossed]
    g0, g1 = g[ends[:, 0]], g[ends[:, 1]]
    lam = np.clip(g0 / np.where(g0 == g1, 1.0, g0 - g1), CLAMP, 1 - CLAMP)[:, None]
    x = boundary.vertices
    points = x[ends[:, 0]] + lam * (x[ends[:, 1]] - x[ends[:, 0]])
    point_id = np.full(len(boundary.edges), -1)
    point_id[crossed] = np.arange(crossed.sum())

    count = front[faces].sum(1)
    mixed = (count == 1) | (count == 2)
    odd_front = count[mixed] == 1
    flags = front[faces[mixed]]
    odd = np.where(odd_front, np.argmax(flags, 1), np.argmin(flags, 1))
    roll = (odd[:, None] + np.arange(3)) % 3
    a, b, c = np.take_along_axis(faces[mixed], roll, 1).T
    edge = np.take_along_axis(boundary.face_edges[mixed], roll, 1)
    pa, pc = point_id[edge[:, 0]], point_id[edge[:, 2]]  # on edges (a, b) and (c, a)
    tip = np.stack([a, n + pa, n + pc], -1)
    quad = np.concatenate([np.stack([n + pa, b, c], -1), np.stack([n + pa, c, n + pc], -1)])
    quad_front = np.tile(~odd_front, 2)
    back = np.concatenate([faces[count == 0], tip[~odd_front], quad[~quad_front]])
    front_faces = np.concatenate([faces[count == 3], tip[odd_front], quad[quad_front]])
    start = np.where(odd_front, pa, pc)
    end = np.where(odd_front, pc, pa)
    successor = np.empty(len(points), dtype=np.int64)
    successor[start] = end
    return Section(t, points, back, front_faces, _cycles(successor))


def _cycles(successor: np.ndarray) -> tuple[np.ndarray, ...]:
    """The cycles of a permutation, each in order from its least element (list ranking by
    pointer doubling, log2 n vectorised rounds)."""
    n = len(successor)
    if n == 0:
        return ()
    graph = coo_matrix((np.ones(n), (np.arange(n), successor)), shape=(n, n))
    _, label = connected_components(graph, directed=False)
    root = np.full(label.max() + 1, n)
    np.minimum.at(root, label, np.arange(n))
    tail = successor == root[label]
    jump = np.where(tail, np.arange(n), successor)
    rank = (~tail).astype(np.int64)
    for _ in range(int(np.ceil(np.log2(n))) + 1):
        rank = rank + rank[jump]
        jump = jump[jump]
    size = np.bincount(label)
    position = size[label] - 1 - rank
    order = np.lexsort((position, label))
    return tuple(np.split(order, np.cumsum(size)[:-1]))


def band(p: np.ndarray, q: np.ndarray, pp: np.ndarray, qp: np.ndarray) -> np.ndarray:
    """Triangles joining loop p (vertex ids, body points pp) to loop q: q rolled to start
    nearest p[0], both parametrised by arc length, the two sequences merged. Oriented so that
    each p edge runs forward and each q edge backward (the back part ends on p, the front part
    begins on q)."""
    shift = int(np.argmin(np.linalg.norm(qp - pp[0], axis=1)))
    q, qp = np.roll(q, -shift), np.roll(qp, -shift, axis=0)
    sp_, sq = _arc(pp), _arc(qp)
    keys = np.concatenate([sp_[1:], sq[1:]])
    is_p = np.concatenate([np.ones(len(p), bool), np.zeros(len(q), bool)])[
        np.argsort(keys, kind="stable")
    ]
    i = np.cumsum(is_p) - is_p
    j = np.cumsum(~is_p) - ~is_p
    n, m = len(p), len(q)
    pi, pn, qj, qn = p[i % n], p[(i + 1) % n], q[j % m], q[(j + 1) % m]
    return np.where(is_p[:, None], np.stack([pi, pn, qj], -1), np.stack([pi, qn, qj], -1))


def _arc(x: np.ndarray) -> np.ndarray:
    """Normalised arc length at the vertices of a closed polyline, 0 .. 1 (back at the start)."""
    steps = np.linalg.norm(np.diff(np.vstack([x, x[:1]]), axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(steps)])
    return s / (s[-1] or 1.0)


def _matched(a: Section, b: Section) -> list[tuple[int, int]]:
    """Pairs of loops of consecutive sections (nearest centroids); their number must agree."""
    if len(a.loops) != len(b.loops):
        raise EnvelopeError(
            f"the grazing curves change from {len(a.loops)} to {len(b.loops)} loops between "
            f"t = {a.time:.4g} and t = {b.time:.4g} (a fold or a reversal of the motion)"
        )
    if not a.loops:
        return []
    ca = np.array([a.points[loop].mean(0) for loop in a.loops])
    cb = np.array([b.points[loop].mean(0) for loop in b.loops])
    rows, cols = linear_sum_assignment(np.linalg.norm(ca[:, None] - cb[None], axis=-1))
    return list(zip(rows.tolist(), cols.tolist(), strict=True))


def _pieces(field: SweepField, times: np.ndarray, nudge: float) -> list[tuple[int, int]]:
    """Ranges [j, k] of time samples short enough that their piece does not wrap onto itself:
    the object turns at most TURN from sigma_tj, its body twist (Omega, b) at most TWIST.
    Where the twist reverses within a step (a motion going back), no band crosses it: the
    ranges part there, and sigma_tk(M), sigma_tk+1(M) cover that step to O(dt^2)."""
    a, _ = field.motion.frame(times)
    twist = _twist(field, times)
    resting = np.linalg.norm(twist, axis=1) == 0
    twist[resting] = _twist(field, np.where(times + nudge <= 1, times + nudge, times - nudge))[
        resting
    ]
    ranges, start = [], 0
    for k in range(1, len(times)):
        if twist[k - 1] @ twist[k] < 0:
            ranges.append((start, k - 1))
            start = k
            continue
        turn = np.arccos(np.clip((np.trace(a[start].T @ a[k]) - 1) / 2, -1, 1))
        bend = np.arccos(np.clip(twist[start] @ twist[k], -1, 1))
        if k > start + 1 and (turn > TURN or bend > TWIST):
            ranges.append((start, k - 1))
            start = k - 1
    ranges.append((start, len(times) - 1))
    return ranges


def _twist(field: SweepField, times: np.ndarray) -> np.ndarray:
    """Unit body twists (omega, b) at the times (zero where the object is at rest)."""
    omega = field.Omega(times)
    twist = np.concatenate(
        [np.stack([omega[:, 2, 1], omega[:, 0, 2], omega[:, 1, 0]], -1), field.b(times)], 1
    )
    length = np.linalg.norm(twist, axis=1, keepdims=True)
    scale = RESTING * max(length.max(), 1e-300)
    return np.where(length > scale, twist / np.maximum(length, 1e-300), 0.0)


def _piece(
    boundary: Boundary, sections: list[Section], motion: TimeMotion, j: int, k: int
) -> manifold3d.Manifold:
    """sigma_tj(B_tj) u bands(t_j .. t_k) u sigma_tk(F_tk) as one closed manifold."""
    span = sections[j : k + 1]
    a, xi = motion.frame(np.array([s.time for s in span]))
    n = len(boundary.vertices)
    blocks, bases, total = [], [], 0
    for i, s in enumerate(span):
        ends = i in (0, len(span) - 1)
        body = np.vstack([boundary.vertices, s.points]) if ends else s.points
        blocks.append(move(a[i : i + 1], xi[i : i + 1], body)[0])
        bases.append(total + (n if ends else 0))
        total += len(body)
    pieces = [span[0].back, span[-1].front + bases[-1] - n]
    for i, (s, t) in enumerate(zip(span[:-1], span[1:], strict=True)):
        for la, lb in _matched(s, t):
            p, q = s.loops[la], t.loops[lb]
            pieces.append(band(p + bases[i], q + bases[i + 1], s.points[p], t.points[q]))
    used, faces = np.unique(np.concatenate(pieces), return_inverse=True)
    what = f"t in [{span[0].time:.4g}, {span[-1].time:.4g}]"
    return _manifold(np.vstack(blocks)[used], faces.reshape(-1, 3), what)


def _manifold(vertices: np.ndarray, faces: np.ndarray, what: str) -> manifold3d.Manifold:
    try:
        return solid_of(vertices, faces, f"the envelope piece for {what}")
    except BuildError as exc:
        raise EnvelopeError(str(exc)) from None


Surface = ParametricSurface | Sequence[ParametricSurface] | trimesh.Trimesh


def envelope_solid(
    surface: Surface,
    motion: TimeMotion,
    resolution: int = 48,
    steps: int | None = None,
    tolerance: float = 1e-3,
) -> Solid:
    """S(M) of the solid bounded by ``surface`` under ``motion``, from its grazing curves.

    A parametric dM is meshed with ``resolution`` cells along its longest parameter line; a
    mesh is taken as it is (a polyhedral M). ``steps`` time steps (default: the trajectories'
    chord sag |x''| dt^2 / 8 under ``tolerance`` times the diagonal of dM). Built at (h, dt)
    and (2h, 2dt) (only dt for a mesh); ``volume``/``area`` are Richardson's (4 V_h - V_2h)/3,
    ``volume_error`` |V_h - V_2h| / 3.
    """
    if motion.dim != 3:
        raise EnvelopeError("the envelope of a surface needs a 3-D motion")
    field = sweep_field(motion)
    if isinstance(surface, trimesh.Trimesh):
        fine = coarse = _placed(Boundary.of_mesh(surface), motion)
    else:
        patches = (surface,) if isinstance(surface, ParametricSurface) else tuple(surface)
        fine = _placed(mesh_surfaces(patches, resolution), motion)
        coarse = _placed(mesh_surfaces(patches, max(resolution // 2, 4)), motion)
    steps = steps or default_steps(motion, fine, tolerance)
    steps += steps % 2
    notes = (
        f"envelope: {steps} time steps, {len(fine.faces)} boundary triangles; "
        f"pieces turn at most {np.degrees(TURN):.0f} degrees",
    )
    pair = Pair(_build(fine, field, steps), _build(coarse, field, steps // 2), motion.notes + notes)
    return extrapolated(pair, thin=0.0)  # every shell kept, as the union left it


def sweep_envelope(
    sweep: Sweep, resolution: int = 48, steps: int | None = None, tolerance: float = 1e-3
) -> Solid:
    """The envelope solid of a spec's sweep: dM from the entity's box (surfaces_of_sweep),
    the motion of its one parameter (motion_of_sweep)."""
    return envelope_solid(
        surfaces_of_sweep(sweep), motion_of_sweep(sweep), resolution, steps, tolerance
    )


def default_steps(motion: TimeMotion, boundary: Boundary, tolerance: float) -> int:
    """Steps with chord sag max |x''| dt^2 / 8 of the vertex trajectories under the tolerance."""
    times = np.linspace(0.0, 1.0, 65)
    rate, velocity = motion.rotation_rate(times), motion.velocity(times)
    speeds = move(rate, velocity, boundary.vertices)  # x' = xi' + A' x, (65, V, 3)
    acceleration = np.linalg.norm(np.diff(speeds, axis=0), axis=-1).max() * (len(times) - 1)
    extent = np.linalg.norm(np.ptp(boundary.vertices, axis=0))
    return max(8, int(np.ceil(np.sqrt(acceleration / (8 * tolerance * extent)))))


def _placed(boundary: Boundary, motion: TimeMotion) -> Boundary:
    """The object the motion moves: sigma_0(M) of the spec's motion where it was re-based."""
    return boundary if motion.start is None else boundary.moved(*motion.start)


def _build(boundary: Boundary, field: SweepField, steps: int) -> trimesh.Trimesh:
    """The union of sigma_0(M), sigma_1(M) and the pieces."""
    motion = field.motion
    times = np.linspace(0.0, 1.0, steps + 1)
    nudge = 1e-2 / steps
    sections = [section(field, boundary, t, nudge) for t in times]
    ranges = _pieces(field, times, nudge)
    pieces = [_piece(boundary, sections, motion, j, k) for j, k in ranges]
    for t in (0.0, 1.0):
        a, xi = motion.frame(t)
        pieces.append(_manifold(xi + boundary.vertices @ a.T, boundary.faces, f"sigma_{t:g}(M)"))
    return trimesh_of(unite(pieces))
