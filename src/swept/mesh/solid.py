"""The swept solid: the union of the images of the parameter regions, watertight.

Each region of :mod:`swept.mesh.regions` is a box on which det x_q keeps its sign, so the
image of the box's boundary grid is a closed surface around the image of the box, oriented
outward once the triangles are flipped where det < 0. manifold3d unites them: what is
inside another piece (internal strata) disappears, cavities no piece reaches stay as
voids. Box faces that coincide in space (a revolution by 2 pi, the seam of a sphere's
parametrisation) are put in different pieces by halving the box along such an axis, and
coordinates that agree to rounding are snapped together first, so the union sees them
as the same surface. Every grid vertex is an exact point x(q) of a stratum; vertices the
union adds lie on the intersection of two triangulated strata.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np
import trimesh

from swept.errors import BuildError
from swept.mesh.certify import Check
from swept.mesh.lattice import Lattice, every_other, graded, lattice_triangles
from swept.mesh.manifold import (
    arrays_of,
    solid_of,
    trimesh_of,
    unite,
    unite_in_turn,
    unite_in_turn_leaving_out,
)
from swept.mesh.proximity import within
from swept.mesh.regions import (
    Region,
    box_surface,
    chordal_counts,
    counts_for,
    parameter_spacing,
    regions,
    triple,
)
from swept.mesh.shell_measures import shell_measures
from swept.mesh.threads import each
from swept.mesh.weld import align, weld
from swept.mesh.winding import winding_numbers
from swept.model import Sweep

MAX_TRIANGLES = 1_500_000
MAX_PIECES = 100  # pieces one union takes: manifold3d's time grows with their overlaps
SNAP = 1e-10  # relative to the bounding-box diagonal
FLAT = 1e-9  # |det| / (|x_a| |x_b| |x_c|) below this everywhere: a region of no volume
MAX_SPLITS = 6  # bisections of a region towards one-to-one parts (up to 64 parts)
COVER = 0.01  # share of sampled points of x(Q) allowed outside the union (its chordal band)
OVERLAP = 2.0  # regions whose volumes pass this many times their box's leave out slivers
NO_INTERIOR = "the image has no interior (every region is flat): zero volume"  # a note
DUPLICATE = 0.02  # a piece adding under this share of its volume lies on the union but slivers


@dataclass(frozen=True, eq=False)
class Solid:
    """The watertight boundary of x(Q): outer shells and void shells.

    :func:`swept.solve` builds it (``Result.solid``); its volume comes from two grids.

    Attributes
    ----------
    mesh : trimesh.Trimesh
        The boundary, outward-facing, watertight; (V, 3) ``vertices``, (F, 3) ``faces``.
    components : int
        Outer shells: the connected pieces of the solid.
    voids : int
        Inner shells: the cavities.
    volume : float
        Extrapolated from the meshes of spacing h and 2h, (4 V_h - V_2h) / 3 (the mesh's
        own volume when not given).
    area : float
        As ``volume``, for the boundary's area.
    volume_error : float or None
        The estimate |V_h - V_2h| / 3 of the mesh volume's tessellation error.
    area_error : float or None
        As ``volume_error``, for the area.
    notes : tuple of str
        How it was built, and anything refused on the way.
    check : Check or None
        The membership test's verdict on the mesh (swept.mesh.certify); None before it ran.

    Examples
    --------
    >>> import trimesh
    >>> from swept.mesh.solid import Solid
    >>> box = Solid(trimesh.creation.box(extents=(1.0, 1.0, 2.0)), components=1, voids=0)
    >>> round(box.volume, 12), box.watertight, box.bbox
    (2.0, True, [[-0.5, -0.5, -1.0], [0.5, 0.5, 1.0]])
    >>> box.certified, box.volume_bound  # no membership check ran
    (False, None)
    """

    mesh: trimesh.Trimesh
    components: int
    voids: int
    volume: float | None = None  # extrapolated; the mesh's own when not given
    area: float | None = None
    volume_error: float | None = None  # estimate of the mesh volume's tessellation error
    area_error: float | None = None  # estimate of the mesh area's tessellation error
    notes: tuple[str, ...] = ()
    check: Check | None = None  # the membership test's verdict (swept.mesh.certify)

    def __post_init__(self):
        if self.volume is None:
            object.__setattr__(self, "volume", self.mesh_volume)
        if self.area is None:
            object.__setattr__(self, "area", self.mesh_area)

    @cached_property
    def mesh_volume(self) -> float:
        return float(self.mesh.volume) if len(self.mesh.faces) else 0.0

    @cached_property
    def mesh_area(self) -> float:
        return float(self.mesh.area)

    @property
    def bbox(self) -> list[list[float]]:
        if not len(self.mesh.vertices):
            return [[0.0] * 3, [0.0] * 3]
        return [list(map(float, self.mesh.bounds[0])), list(map(float, self.mesh.bounds[1]))]

    @property
    def certified(self) -> bool:
        return self.check is not None and self.check.certified and self.watertight

    @property
    def volume_bound(self) -> float | None:
        """A bound on |volume - true volume|: the larger of the two grids' difference and
        the interval of the membership test's paired estimate (None before the check)."""
        if self.check is None:
            return None
        assert self.volume is not None  # __post_init__ sets it (the mesh's) when not given
        return max(self.volume_error or 0.0, self.check.bound(self.volume))

    @property
    def area_bound(self) -> float | None:
        """As :attr:`volume_bound`, for the area: the larger of the grids' difference and
        the interval of the check's estimate (the mesh's area less its walls)."""
        if self.check is None:
            return None
        assert self.area is not None  # __post_init__ sets it (the mesh's) when not given
        bound = self.check.area_bound(self.area)
        return None if bound is None else max(self.area_error or 0.0, bound)

    @property
    def watertight(self) -> bool:
        return bool(len(self.mesh.faces) == 0 or self.mesh.is_watertight)

    def describe(self) -> dict:
        """report.json's ``boundary`` section (DESIGN.md)."""
        return {
            "volume": self.volume,
            "area": self.area,
            "bbox": self.bbox,
            "watertight": self.watertight,
            "components": self.components,
            "voids": self.voids,
            "mesh_volume": self.mesh_volume,
            "mesh_area": self.mesh_area,
            "mesh_volume_error": self.volume_error,
            "volume_error": self.volume_bound,
            "mesh_area_error": self.area_error,
            "area_error": self.area_bound,
            "triangles": len(self.mesh.faces),
            "certified": self.certified,
            "check": self.check.describe() if self.check is not None else None,
        }


@dataclass(frozen=True, eq=False)
class Pair:
    """The union of a sweep's regions on two grids, h and 2h (raw: membranes kept)."""

    fine: trimesh.Trimesh
    coarse: trimesh.Trimesh
    notes: tuple[str, ...] = ()


def assemble(
    sweep: Sweep,
    analysis,
    patches,
    tolerance: float,
    refinement: float = 1.5,
    max_triangles: int = MAX_TRIANGLES,
) -> Solid:
    """The solid x(Q), its regions meshed ``refinement`` times finer than the strata.

    The union is built twice, at the strata's spacing h and at 2h (:func:`union_pair`);
    its volume and area err as c h^2 (tessellation of exact surfaces), so
    (4 V_h - V_2h) / 3 removes that term (:func:`extrapolated`). ``tolerance`` (absolute,
    chordal) is the thickness under which a shell is a sliver of the union, not a void or
    a component.
    """
    thin = tolerance / refinement
    plan = union_plan(sweep, analysis, patches, tolerance, refinement, max_triangles)
    pair, left = plan.pair_leaving_out(thin)
    if len(sweep.parameters) >= 5 and len(pair.fine.faces):
        _check_cover(sweep, _without_membranes(pair.fine, thin).mesh)
    body = extrapolated(pair, thin)
    if left:
        body = replace(body, volume_error=(body.volume_error or 0.0) + left)
    return body


def union_pair(
    sweep: Sweep,
    analysis,
    patches,
    tolerance: float,
    refinement: float = 1.5,
    max_triangles: int = MAX_TRIANGLES,
) -> Pair:
    """The unions of the images of the regions at the strata's spacing / ``refinement``
    and at twice that (:func:`union_plan`, then :meth:`Plan.pair`)."""
    return union_plan(sweep, analysis, patches, tolerance, refinement, max_triangles).pair()


@dataclass(frozen=True, eq=False)
class Plan:
    """A sweep's regions ready to be meshed and united, on either grid: the boxes, which
    of them det x_q < 0 turns inward, their fine lattices (the coarse one is every other
    line), and the chordal ``tolerance`` a lifted vertex may move."""

    sweep: Sweep
    boxes: tuple[Region, ...]
    inward: tuple[bool, ...]
    lattices: tuple[Lattice, ...]
    tolerance: float
    notes: tuple[str, ...] = ()

    def pair(self, coarse: tuple[list, np.ndarray] | None = None) -> Pair:
        """The union of every region on both grids (in threads); ``coarse``: the coarse
        grid's solids and vertices (:meth:`_solids`) where already built."""
        if not self.boxes:
            return Pair(trimesh.Trimesh(), trimesh.Trimesh(), self.notes)
        fine, rough = each(
            lambda grid: self.union(grid, built=coarse if grid else None), [False, True]
        )
        return Pair(fine, rough, self.notes)

    def union(
        self,
        coarse: bool,
        keep: list[int] | None = None,
        built: tuple[list, np.ndarray] | None = None,
    ) -> trimesh.Trimesh:
        """The union of the regions ``keep`` (all by default; ``built``: their solids and
        vertices, :meth:`_solids`) on the fine or coarse grid, the vertices it adds on
        box edges lifted onto their crease (:func:`_lifted_union`)."""
        keep = list(range(len(self.boxes))) if keep is None else keep
        solids, inputs = built or self._solids(coarse, keep)
        return _lifted_union(unite(solids), inputs, [(self, 0)], coarse)

    def pair_leaving_out(self, thin: float) -> tuple[Pair, float]:
        """:meth:`pair`, but where the regions overlap heavily (their volumes add up to
        more than ``OVERLAP`` times what their bounding box holds) those that add only
        slivers thinner than ``thin`` are left out (:meth:`coarse_leaving_out`), within a
        layer ``thin`` thick over the union's boundary (its area bounded below by a
        ball's of the largest region's volume): the pair and the volume left out (coarse).

        A cylinder tumbled about a diameter has 17 regions, 8 of them on one image (3.2
        times its box): united whole it took 39 to 57 s, leaving out 12 of them 6 to 7 s,
        the same volume and error. A ball under two screw turns that overlap a little
        (1.07 times its box) gained 1.2 times, and its error grew 2.6 times with what was
        left out (the coarse grid's slivers, where its surfaces meet): not worth it.
        """
        if len(self.boxes) < 2:
            return self.pair(), 0.0
        solids, inputs = self._solids(True, list(range(len(self.boxes))))
        volumes = np.array([s.volume() for s in solids])
        corners = np.array([s.bounding_box() for s in solids])
        box = np.prod(corners[:, 3:].max(axis=0) - corners[:, :3].min(axis=0))
        if volumes.sum() <= OVERLAP * box:
            return self.pair(coarse=(solids, inputs)), 0.0
        budget = thin * float((36 * np.pi * volumes.max() ** 2) ** (1 / 3))
        coarse, kept, left = self._united_leaving_out(solids, inputs, budget, thin)
        notes = self.notes
        if len(kept) < len(self.boxes):
            count, total = len(self.boxes) - len(kept), len(self.boxes)
            notes += (left_out_note(count, total, "regions, which overlap,", left, thin=thin),)
        return Pair(self.union(False, kept), coarse, notes), left

    def coarse_leaving_out(
        self, budget: float, thin: float, share: float = DUPLICATE
    ) -> tuple[trimesh.Trimesh, list[int], float]:
        """The coarse union, united in turn from the largest region, leaving out regions
        that add at most ``share`` of their own volume in slivers thinner than ``thin``,
        within ``budget`` in all
        (:func:`swept.mesh.manifold.unite_in_turn_leaving_out`): the union, the indices
        of the regions in it, the volume left out.

        The regions of one sweep overlap most where the last motion is a turn: the front
        and back of a surface swept round cover the same shell (four regions of 0.8 each
        of the RRPRR united to 0.86), and each such union cut the shell's walls into
        slivers (71 000 triangles in, 207 000 out).
        """
        if not self.boxes:
            return trimesh.Trimesh(), [], 0.0
        solids, inputs = self._solids(True, list(range(len(self.boxes))))
        return self._united_leaving_out(solids, inputs, budget, thin, share)

    def _united_leaving_out(
        self, solids: list, inputs: np.ndarray, budget: float, thin: float, share: float = DUPLICATE
    ) -> tuple[trimesh.Trimesh, list[int], float]:
        """:meth:`coarse_leaving_out` of the coarse ``solids`` (and their ``inputs``) of
        :meth:`_solids`."""
        order = [int(i) for i in np.argsort([-s.volume() for s in solids], kind="stable")]
        union, kept, left = unite_in_turn_leaving_out(
            [solids[i] for i in order], budget, share, thin
        )
        lifted = _lifted_union(union, inputs, [(self, 0)], True)
        return lifted, sorted(order[k] for k in kept), left

    def _pieces(self, coarse: bool, keep: list[int]) -> list[Piece]:
        """The boundaries of the regions ``keep`` on the fine or coarse grid, oriented out:
        their points x(q) (not yet snapped), parameters q, triangles and box indices."""
        pieces = []
        for i in keep:
            lattice = every_other(self.lattices[i]) if coarse else self.lattices[i]
            q, triangles = box_surface(self.boxes[i], lattice)
            if self.inward[i]:
                triangles = triangles[:, ::-1]
            pieces.append((self.sweep.evaluate(q), q, triangles, i))
        return pieces

    def _solids(self, coarse: bool, keep: list[int]) -> tuple[list, np.ndarray]:
        """manifold3d solids of the regions ``keep`` (:func:`_piece_solids`) and all their
        vertices (exact points x(q), after snapping)."""
        pieces = self._pieces(coarse, keep)
        return _piece_solids(pieces), np.concatenate([x for x, _, _, _ in pieces])

    def _lift(self, points: np.ndarray, properties: np.ndarray, coarse: bool) -> np.ndarray:
        """``points`` a union added, those on box edges moved onto their exact crease.

        manifold3d interpolates each vertex's parameters q where it cuts a triangle
        (``properties``: q, then the box's index; :func:`_lifted`). Two pieces with grids
        out of phase whose edges cross (a swept square's two halves) otherwise leave the
        union of two chord polygons, whose error depends on the phase and does not fall
        as h^2 (Richardson then fails). A point moves by the grid's chordal tolerance at
        most: where manifold3d cut a degenerate triangle (a collapsed face of the box)
        the interpolated q means nothing.
        """
        if not len(points):
            return points
        reach = 4 * self.tolerance if coarse else self.tolerance
        lifted = _lifted(self.sweep, list(self.boxes), points, properties)
        near = np.linalg.norm(lifted - points, axis=1) <= reach
        return np.where(near[:, None], lifted, points)


Piece = tuple[np.ndarray, np.ndarray, np.ndarray, int]  # x(q), q, triangles, box index


def _piece_solids(pieces: list[Piece]) -> list:
    """manifold3d solids of ``pieces``, their points snapped across all of them
    (:func:`_snap`, in place), each vertex carrying q and its box's index as properties
    (:func:`_lifted`)."""
    _snap([x for x, _, _, _ in pieces])
    return [
        solid_of(np.hstack([x, q, np.full((len(q), 1), float(i))]), t, f"region {i}")
        for x, q, t, i in pieces
    ]


def union_with_regions(
    meshes: list[trimesh.Trimesh], plans: list[tuple[Plan, list[int]]]
) -> trimesh.Trimesh:
    """The union of closed, outward ``meshes`` and, on the fine grid, of the regions
    ``keep`` of each ``(plan, keep)``, united in turn in that order
    (:func:`swept.mesh.manifold.unite_in_turn`: the meshes first, which hold most), the
    vertices it adds on the regions' box edges lifted onto their creases
    (:func:`_lifted_union`).

    One pass: each plan's union (:meth:`Plan.union`) then the union of those with the
    meshes (:func:`union_meshes`) cut the shells twice; the RRPRR's last stage took
    22.9 s that way, 15.1 s in one.
    """
    width = max((len(plan.sweep.parameters) for plan, _ in plans), default=0)
    pieces: list[Piece] = [
        (np.array(m.vertices, dtype=np.float64), np.zeros((len(m.vertices), width)), m.faces, -1)
        for m in meshes
        if len(m.faces)
    ]
    offsets = np.cumsum([0] + [len(plan.boxes) for plan, _ in plans])
    built = each(lambda plan_keep: plan_keep[0]._pieces(False, plan_keep[1]), plans)
    for regions_of, offset in zip(built, offsets):
        for x, q, t, i in regions_of:
            pieces.append((x, np.pad(q, ((0, 0), (0, width - q.shape[1]))), t, offset + i))
    if not pieces:
        return trimesh.Trimesh()
    union = unite_in_turn(_piece_solids(pieces))
    inputs = np.concatenate([x for x, _, _, _ in pieces])
    return _lifted_union(union, inputs, [(plan, o) for (plan, _), o in zip(plans, offsets)], False)


def _lifted_union(
    union, inputs: np.ndarray, plans: list[tuple[Plan, int]], coarse: bool
) -> trimesh.Trimesh:
    """The union as a trimesh, the vertices it added (not among ``inputs``) on a region's
    box edges lifted onto their exact crease (:meth:`Plan._lift`): each ``(plan, offset)``
    owns the box indices from ``offset`` on (the last property; q before it)."""
    properties, faces = arrays_of(union)
    vertices = properties[:, :3].copy()
    added = np.flatnonzero(~_known(vertices, inputs))
    index = np.rint(np.nan_to_num(properties[added, -1], nan=-1.0))
    for plan, offset in plans:
        mine = added[(index >= offset) & (index < offset + len(plan.boxes))]
        q = properties[mine, 3 : 3 + len(plan.sweep.parameters)]
        local = np.hstack([q, properties[mine, -1:] - offset])
        vertices[mine] = plan._lift(vertices[mine], local, coarse)
    return trimesh.Trimesh(vertices, faces, process=False)


def left_out_note(
    count: int, total: int, what: str, amount: float, where: str = "", thin: float | None = None
) -> str:
    """The note that ``count`` of ``total`` ``what`` were left out (``where``), adding
    ``amount`` in all, in slivers thinner than ``thin`` where that was judged."""
    slivers = "" if thin is None else f" in slivers thinner than {thin:.3g}"
    return (
        f"{count} of {total} {what} left out{where}, each adding under {DUPLICATE:.0%} of "
        f"its own volume{slivers} on the coarse grid ({amount:.3g} in all, which the "
        "volume's error includes)"
    )


def union_plan(
    sweep: Sweep,
    analysis,
    patches,
    tolerance: float,
    refinement: float = 1.5,
    max_triangles: int = MAX_TRIANGLES,
) -> Plan:
    """The regions of the sweep and their lattices, for unions at the strata's spacing /
    ``refinement`` and at twice that. A union of more than ``max_triangles`` input
    triangles is not attempted (its time grows faster than its size): :class:`BuildError`
    says so."""
    cover = regions(sweep, analysis.folds, analysis.unfolded)
    spacing = parameter_spacing(sweep, analysis.strata, patches) / refinement
    notes = [
        f"a fold is not cut along ({u}): the solid may be incomplete there" for u in cover.uncut
    ]
    boxes = [
        piece
        for region in _distinct(
            sweep, [r for r in cover.regions if not _is_empty(r) and not _is_flat(sweep, r)]
        )
        for part in _halves(sweep, region)
        for whole in _one_to_one(sweep, part)
        for piece in _halves(sweep, whole)  # a turn that _one_to_one left whole
    ]
    if not boxes:
        notes.append(NO_INTERIOR)
        return Plan(sweep, (), (), (), tolerance, tuple(notes))
    if len(boxes) > MAX_PIECES:  # one C++ call for minutes, which no time limit stops
        raise BuildError(
            f"the union would take {len(boxes)} pieces, over the limit of {MAX_PIECES}; "
            "no solid built"
        )
    spacing = _chordal_spacing(sweep, boxes, tolerance / refinement**2, spacing)
    lattices = graded(
        sweep.evaluate,
        boxes,
        tolerance / refinement**2,
        [_even(counts_for(box, spacing)) for box in boxes],
    )
    triangles = sum(lattice_triangles(lattice) for lattice in lattices)
    if triangles > max_triangles:
        raise BuildError(
            f"the union would take {len(boxes)} pieces of {triangles} triangles in all, "
            f"over the limit of {max_triangles}; no solid built"
        )
    dets = [_dets(sweep, box) for box in boxes]
    folded = [d for d in dets if _folds(d)]
    if folded:
        raise BuildError(
            f"{len(folded)} of {len(boxes)} parameter regions fold (det x_q changes sign "
            "along a curved rank-deficiency set they are not cut along); no solid built"
        )
    inward = tuple(bool(np.median(d) < 0) for d in dets)
    return Plan(sweep, tuple(boxes), inward, tuple(lattices), tolerance, tuple(notes))


def _chordal_spacing(
    sweep: Sweep, boxes: list[Region], chord: float, spacing: np.ndarray
) -> np.ndarray:
    """The parameter step along each axis at which every box's surface is within
    ``chord`` of its image (:func:`chordal_counts`), at least ``spacing``.

    One step per axis for all boxes, so that neighbours share the lattice of a common wall
    (walls on different lattices leave slivers). The strata's own spacing is often finer
    than the regions need: a stratum whose domain is partly invalid starts at 65 points.
    """
    needed = np.array(sweep.upper - sweep.lower, dtype=float)
    for box in boxes:
        counts = chordal_counts(sweep.evaluate, box, chord, counts_for(box, spacing))
        for axis, lo, hi, n in zip(box.axes, box.lower, box.upper, counts):
            if n > 2:  # a box that needs only its two ends asks for no step (a sliver
                # 1e-9 wide beside a branch point set a step of 1e-10 for all: 8.4e9 points)
                needed[axis] = min(needed[axis], (hi - lo) / (n - 1))
    return needed


def extrapolated(pair: Pair, thin: float, bodies: tuple[Solid, Solid] | None = None) -> Solid:
    """The fine union as a solid (membranes under ``thin`` dropped), its volume and area
    extrapolated from the two grids (Richardson: (4 V_h - V_2h) / 3).

    The coarse grid's membranes are those under ``2 thin`` (its slivers are coarser),
    unless that drops a shell the fine grid kept (a solid about as thin as the tolerance:
    a cut ball's hull, 0.16 thick at a tolerance of 0.29, was kept fine and dropped
    coarse, and the extrapolation from 0.68 and 0 said 0.91); then both are judged at
    ``thin``. Where the grids still disagree on the shells, nothing is extrapolated: the
    fine mesh's volume is given, with their whole difference as its error. ``bodies``:
    :func:`without_membranes` of ``pair``, where already taken.
    """
    fine, coarse = bodies or without_membranes(pair, thin)
    if not len(fine.mesh.faces):
        return replace(fine, notes=pair.notes)
    if (coarse.components, coarse.voids) != (fine.components, fine.voids):
        note = (
            f"the grids of spacing h and 2h give {fine.components} and {coarse.components} "
            f"components, {fine.voids} and {coarse.voids} voids: the volume is not "
            "extrapolated, and its error is their difference"
        )
        return replace(
            fine,
            volume_error=abs(fine.mesh_volume - coarse.mesh_volume),
            area_error=abs(fine.mesh_area - coarse.mesh_area),
            notes=(*pair.notes, note),
        )
    volume = richardson(fine.mesh_volume, coarse.mesh_volume)
    area = richardson(fine.mesh_area, coarse.mesh_area)
    return replace(
        fine,
        volume=volume,
        area=area,
        volume_error=abs(volume - fine.mesh_volume),  # |V_h - V_2h| / 3
        area_error=abs(area - fine.mesh_area),
        notes=pair.notes,
    )


def without_membranes(pair: Pair, thin: float) -> tuple[Solid, Solid]:
    """Both unions of ``pair`` as solids, their membranes dropped (:func:`_without_membranes`):
    the fine grid's under ``thin``, the coarse grid's under ``2 thin`` (its slivers are
    coarser) unless that leaves other shells than the fine grid's, then under ``thin``."""
    fine = _without_membranes(pair.fine, thin)
    if not len(fine.mesh.faces):
        return fine, fine
    coarse = _without_membranes(pair.coarse, 2 * thin)
    if (coarse.components, coarse.voids) != (fine.components, fine.voids):
        coarse = _without_membranes(pair.coarse, thin)
    return fine, coarse


def richardson(fine: float, coarse: float) -> float:
    """(4 f - c) / 3: a quantity measured at steps h and 2h, its h^2 error term removed
    (tessellations of exact surfaces err as c h^2 in volume and area)."""
    return (4 * fine - coarse) / 3


def union_meshes(meshes: list[trimesh.Trimesh]) -> trimesh.Trimesh:
    """The union of closed, outward meshes (manifold3d), as one mesh, united in the order
    given (:func:`swept.mesh.manifold.unite_in_turn`)."""
    _, solids = _solids(meshes)
    return trimesh_of(unite_in_turn(solids)) if solids else trimesh.Trimesh()


def union_leaving_out(
    meshes: list[trimesh.Trimesh],
    budget: float,
    thin: float | None,
    share: float = DUPLICATE,
) -> tuple[trimesh.Trimesh, list[int], float]:
    """As :func:`union_meshes`, leaving out the pieces that add at most ``share`` of their
    own volume in slivers thinner than ``thin`` (where given), within ``budget`` of volume
    in all
    (:func:`swept.mesh.manifold.unite_in_turn_leaving_out`): the union, the indices into
    ``meshes`` of the pieces in it, and the volume left out."""
    indices, solids = _solids(meshes)
    if not solids:
        return trimesh.Trimesh(), [], 0.0
    union, kept, left = unite_in_turn_leaving_out(solids, budget, share, thin)
    return trimesh_of(union), [indices[k] for k in kept], left


def _solids(meshes: list[trimesh.Trimesh]) -> tuple[list[int], list]:
    """The non-empty meshes' indices and their manifold3d solids, vertices that agree to
    rounding made identical across all of them (:func:`_snap`)."""
    indices = [i for i, m in enumerate(meshes) if len(m.faces)]
    points = [np.array(meshes[i].vertices, dtype=np.float64) for i in indices]
    if points:
        _snap(points)
    solids = [solid_of(x, meshes[i].faces, "a piece of the solid") for x, i in zip(points, indices)]
    return indices, solids


def _check_cover(sweep: Sweep, mesh: trimesh.Trimesh, count: int = 400) -> None:
    """Raise :class:`BuildError` where points x(q) of random q lie outside the union.

    With N >= 5 parameters the preimage of a point is a surface or more, and it can meet
    the box's boundary only on faces of one kind (a ball carried over a triangle of
    translations: the preimage of a point deep in the slab is a circle on the sphere's
    face, never on a 3-face), so the images of the 3-faces need not cover x(Q).
    """
    points = sweep.evaluate(sweep.sample(count, seed=11))
    points = points[np.isfinite(points).all(1)]
    outside = float(np.mean(winding_numbers(mesh.vertices, mesh.faces, points) < 0.5))
    if outside > COVER:
        raise BuildError(
            f"{100 * outside:.1f} % of sampled points of x(Q) lie outside the union of the "
            "3-face images (with 5 or more parameters a point's preimage can miss every "
            "3-face); no solid built"
        )


def _even(counts: tuple[int, int, int]) -> tuple[int, int, int]:
    """Grid counts with an even number of intervals per axis, so that the coarse grid of
    the extrapolation is exactly every other line (a step ratio of 2 on every axis, which
    Richardson's (4 V_h - V_2h) / 3 assumes)."""
    return triple(n + (n - 1) % 2 for n in counts)


def _lifted(sweep: Sweep, boxes: list[Region], points: np.ndarray, properties: np.ndarray):
    """Points on the chords of box edges, moved onto x(q), the exact crease (q interpolated
    by manifold3d, the last property the box's index).

    Only creases move: a point on a chord of one face of the box stays, since moving it
    along the face's normal onto the surface (tried) mixes chord and exact points in one
    triangle, whose volume error then no longer falls as h^2 (the paper's revolved
    surface: +0.14 % after Richardson instead of -0.02 %). Points on a slab's graph walls
    (not faces of the box) stay.
    """
    q, index = properties[:, :-1], np.rint(np.nan_to_num(properties[:, -1])).astype(np.int64)
    index = np.clip(index, 0, len(boxes) - 1)
    lower = np.array([b.lower for b in boxes])[index]
    upper = np.array([b.upper for b in boxes])[index]
    axes = np.array([b.axes for b in boxes])[index]
    local = np.take_along_axis(q, axes, axis=1)
    span = np.maximum(upper - lower, 1e-300)
    at = (np.abs(local - lower) <= 1e-9 * span) | (np.abs(local - upper) <= 1e-9 * span)
    graphs = np.array([b.slab for b in boxes])[index]
    slab = np.array([b.slab_axis for b in boxes])[index]
    at[graphs, slab[graphs]] = False  # a slab's ends along its axis are its graph walls
    moved = points.copy()
    with np.errstate(all="ignore"):
        exact = sweep.evaluate(q)
    crease = np.flatnonzero((at.sum(1) == 2) & np.isfinite(exact).all(1))
    moved[crease] = exact[crease]
    return moved


def _known(points: np.ndarray, inputs: np.ndarray) -> np.ndarray:
    """Which output vertices are input vertices (exact already: snapped grid points of
    x(q)); the others manifold3d made on chords."""
    from scipy.spatial import cKDTree

    if not len(points):
        return np.zeros(0, dtype=bool)
    distance, _ = cKDTree(inputs).query(points)
    return distance == 0


def _without_membranes(mesh: trimesh.Trimesh, thin: float) -> Solid:
    """Drop shells thinner than ``thin`` (sheets the union left doubled, slivers where
    pieces meet: mean thickness 2 |V| / A) or smaller than it, and count the rest.

    A shell of positive volume is an outer boundary; of negative volume (oriented inward),
    the boundary of a void.
    """
    if not len(mesh.faces):
        return Solid(mesh, 0, 0)
    shell = trimesh.graph.connected_component_labels(mesh.face_adjacency, len(mesh.faces))
    corners = mesh.vertices[mesh.faces]  # (F, 3, 3)
    volumes, areas = shell_measures(corners, shell)
    lower = np.full((len(volumes), 3), np.inf)
    upper = np.full((len(volumes), 3), -np.inf)
    np.minimum.at(lower, shell, corners.min(axis=1))
    np.maximum.at(upper, shell, corners.max(axis=1))
    extent = np.linalg.norm(upper - lower, axis=1)
    kept_shells = (2 * np.abs(volumes) > thin * areas) & (extent > thin)
    keep = kept_shells[shell]
    faces = mesh.faces[keep]
    used = np.unique(faces)
    remap = np.zeros(len(mesh.vertices), dtype=np.int64)
    remap[used] = np.arange(len(used))
    solid = trimesh.Trimesh(mesh.vertices[used], remap[faces], process=False)
    outer = int((volumes[kept_shells] > 0).sum())
    return Solid(solid, outer, int(kept_shells.sum()) - outer)


def _probe(sweep: Sweep, region: Region, count: int = 64, seed: int = 0) -> np.ndarray:
    """Random full parameter vectors inside the region, where it has thickness (a slab
    clipped to its box's face has none there)."""
    unit = np.random.default_rng(seed).uniform(0, 1, (count, 3))
    solid = _thick(region, unit)
    return region.points(unit[solid] if solid.any() else unit)


def _thick(region: Region, unit: np.ndarray) -> np.ndarray:
    """Where the region has thickness at points of the unit cube (beyond rounding)."""
    span = max(region.upper[region.slab_axis] - region.lower[region.slab_axis], 1e-300)
    return region.thickness(unit) > 1e-9 * span


def _is_empty(region: Region, count: int = 64) -> bool:
    """A slab of no thickness anywhere: a layer between graphs that all lie clipped to the
    same face of its box (its det x_q, on that face, can take both signs).

    Judged on a ``count`` x ``count`` grid of the slab's other two axes (its thickness
    depends on those alone): a numeric wall is solved once per value of its free
    parameter (swept.mesh.numeric_folds), and 4096 random points asked for 4096 of them,
    12 of the RRPRR's 56 s.
    """
    if not region.slab:
        return False
    t = (np.arange(count) + 0.5) / count
    unit = np.full((count * count, 3), 0.5)
    across = [j for j in range(3) if j != region.slab_axis]
    unit[:, across] = np.stack(np.meshgrid(t, t, indexing="ij"), -1).reshape(-1, 2)
    return not _thick(region, unit).any()


def _dets(sweep: Sweep, region: Region, count: int = 256, seed: int = 2) -> np.ndarray:
    """det x_q in the region's three parameters at random points inside it."""
    jac = sweep.evaluate_jacobian(_probe(sweep, region, count, seed))
    return np.linalg.det(jac[..., list(region.axes)])


def _is_flat(sweep: Sweep, region: Region) -> bool:
    """det x_q ~ 0 all over the box (against the largest column cubed): no volume."""
    jac = sweep.evaluate_jacobian(_probe(sweep, region))[..., list(region.axes)]
    scale = np.linalg.norm(jac, axis=-2).max(axis=-1) ** 3
    return bool((np.abs(np.linalg.det(jac)) <= FLAT * np.maximum(scale, 1e-300)).all())


def _folds(dets: np.ndarray) -> bool:
    """det x_q takes both signs inside the region (beyond rounding against its scale)."""
    scale = np.abs(dets).max()
    return bool(scale > 0 and dets.min() < -1e-9 * scale and dets.max() > 1e-9 * scale)


def _distinct(sweep: Sweep, regions: list[Region]) -> list[Region]:
    """Regions less the ones whose image is another's (the same box reached twice, e.g. a
    sphere's seam at phi = 0 and phi = 2 pi swept alike)."""
    kept: list[Region] = []
    images: list[np.ndarray] = []
    for region in regions:
        image = np.sort(sweep.evaluate(_box_points(region)), axis=0)
        scale = max(np.abs(image).max(), 1.0)
        if any(np.abs(image - other).max() <= 1e-9 * scale for other in images):
            continue
        kept.append(region)
        images.append(image)
    return kept


def _box_points(region: Region, n: int = 5) -> np.ndarray:
    """A small lattice of the region, in a fixed order of region-relative positions."""
    t = np.linspace(0, 1, n)
    return region.points(np.stack(np.meshgrid(t, t, t, indexing="ij"), -1).reshape(-1, 3))


def _halves(sweep: Sweep, region: Region) -> list[Region]:
    """Split the box in two along every axis whose two end faces map to the same points,
    or onto each other in part (:func:`_ends_meet`)."""
    parts = [region]
    q = _probe(sweep, region, 16, seed=1)
    for k, axis in enumerate(region.axes):
        if region.slab and k == region.slab_axis:
            continue  # the slab's walls are graphs, not the box's faces
        low, high = q.copy(), q.copy()
        low[:, axis], high[:, axis] = region.lower[k], region.upper[k]
        a, b = sweep.evaluate(low), sweep.evaluate(high)
        scale = max(np.abs(a).max(), 1.0)
        if np.abs(a - b).max() > 1e-9 * scale and not _ends_meet(sweep, region, k):
            continue
        parts = [half for part in parts for half in _halved(part, k)]
    return parts


def _ends_meet(sweep: Sweep, region: Region, k: int, n: int = 9) -> bool:
    """Whether the images of the box's two faces across its k-th axis lie on each other
    over an area: at least two points inside the upper face, off its lattice, within
    rounding of the lower face's chords.

    A screw's full turn puts its end disk on the plane of its start, shifted: the part's
    mesh then touches itself there, and the union keeps both sides (a slit inside the
    solid, 3 % of a screwed disk's area; section 9's walls); halves meet other halves,
    which the union joins.
    """
    others = [j for j in range(3) if j != k]

    def face(side: float, t: np.ndarray, u: np.ndarray) -> np.ndarray:
        a, b = np.meshgrid(t, u, indexing="ij")
        unit = np.empty((a.size, 3))
        unit[:, k], unit[:, others[0]], unit[:, others[1]] = side, a.ravel(), b.ravel()
        return sweep.evaluate(region.points(unit))

    t = np.linspace(0.0, 1.0, n)
    lower = face(0.0, t, t)
    corner = np.arange(n * n).reshape(n, n)[:-1, :-1].ravel()
    triangles = np.concatenate(
        [
            np.stack([corner, corner + n, corner + n + 1], 1),
            np.stack([corner, corner + n + 1, corner + 1], 1),
        ]
    )
    inside = np.array([0.13, 0.29, 0.47, 0.61, 0.78, 0.91])
    upper = face(1.0, inside, inside[::-1] * 0.97)
    if not (np.isfinite(lower).all() and np.isfinite(upper).all()):
        return False
    scale = max(float(np.abs(lower).max()), 1.0)
    surface = trimesh.Trimesh(lower, triangles, process=False)
    return int(within(surface, upper, 1e-9 * scale).sum()) >= 2


def _one_to_one(sweep: Sweep, region: Region, depth: int = MAX_SPLITS) -> list[Region]:
    """The region bisected until x is one-to-one on each part.

    det x_q keeps its sign on a region, so x is a local diffeomorphism there, but a long
    range (a revolution past 2 pi, the turns of a small-pitch screw) can still cover a
    point twice: the image of the region's boundary then intersects itself, and the union
    of such a mesh is undefined (3 pi of a torus came out 88.8, not 59.2). By degree
    theory the winding number of the boundary's image at x(q) counts the preimages of
    x(q) in the region, so a part is one-to-one where it is 1 at points well inside.
    """
    if depth == 0 or _covers_once(sweep, region):
        return [region]
    return [
        piece for half in _bisect(sweep, region) for piece in _one_to_one(sweep, half, depth - 1)
    ]


def _covers_once(sweep: Sweep, region: Region, counts: int = 17, inner: int = 7) -> bool:
    """|winding number| of the region's (coarse) boundary image below 1.5 at the images of
    an inner lattice, from a twentieth of the way in from each side: a screw's turn whose
    end overlaps its start covers points twice only near the ends of its range (probed
    from a fifth of the way in, two turns of a ball were passed as one-to-one)."""
    q, triangles = box_surface(region, (counts,) * 3)
    t = np.linspace(0.05, 0.95, inner)
    unit = np.stack(np.meshgrid(t, t, t, indexing="ij"), -1).reshape(-1, 3)
    points = sweep.evaluate(region.points(unit))
    winding = winding_numbers(sweep.evaluate(q), triangles, points[np.isfinite(points).all(1)])
    return bool(np.abs(winding).max(initial=0) < 1.5)


def _bisect(sweep: Sweep, region: Region) -> list[Region]:
    """Two halves of the region, cut across the axis along which its image is longest (a
    slab is cut across its other axes only: its walls are graphs)."""
    t = np.linspace(0, 1, 9)
    lengths = []
    for k in range(3):
        if region.slab and k == region.slab_axis:
            lengths.append(-1.0)
            continue
        unit = np.full((len(t), 3), 0.5)
        unit[:, k] = t
        x = sweep.evaluate(region.points(unit))
        lengths.append(float(np.linalg.norm(np.diff(x, axis=0), axis=1).sum()))
    return _halved(region, int(np.argmax(lengths)))


def _halved(region: Region, k: int) -> list[Region]:
    """The region's two halves across its k-th axis."""
    mid = (region.lower[k] + region.upper[k]) / 2
    upper, lower = list(region.upper), list(region.lower)
    upper[k], lower[k] = mid, mid
    return [replace(region, upper=triple(upper)), replace(region, lower=triple(lower))]


def _snap(points: list[np.ndarray]) -> None:
    """Make coordinates that agree to rounding identical, across all pieces (in place):
    each group :func:`swept.mesh.weld.weld` finds (on a grid of step ``SNAP`` times the
    diagonal) takes the coordinates of its first point, then each coordinate that agrees
    with others on its axis takes theirs (:func:`swept.mesh.weld.align`: caps on one plane
    become coplanar)."""
    stacked = np.concatenate(points)
    label, first = weld(stacked, SNAP)
    snapped = align(stacked[first[label]], SNAP)
    start = 0
    for p in points:
        p[:] = snapped[start : start + len(p)]
        start += len(p)
