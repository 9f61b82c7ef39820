"""Cutting the 3-faces of Q along their folds (swept.mesh.regions)."""

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from swept import load
from swept.mesh.regions import regions
from swept.mesh.solid import _is_empty
from swept.singular.analysis import Fold, faces

SLAB = """
name = "slab"
[parameters]
d = [0.3, 1.3]
q = ["-pi/2", "pi/2"]
t = [0, 1]
[entity]
type = "parametric"
point = ["d", "q", "t"]
"""


def test_a_rational_fold_is_cut_at_its_pole_even_on_a_sample():
    """d = -cos(q) / (5 sin(q)) goes through infinity at q = 0, the middle sample of the
    symmetric range (sign 0 there, so no sign change was seen): the face is cut there."""
    sweep = load(SLAB)
    d, q, _ = sweep.symbols
    (face,) = faces(sweep.parameters, 3)
    fold = Fold(face, d, -sp.cos(q) / (5 * sp.sin(q)))
    cover = regions(sweep, (fold,))
    assert any(np.isclose(r.upper[1], 0.0) for r in cover.regions)
    assert any(np.isclose(r.lower[1], 0.0) for r in cover.regions)


def test_a_layer_whose_walls_all_lie_on_one_face_is_empty():
    """d = q + 0.3 stays under d's lower bound for q < 0: the layer below it has no
    thickness on the box q in [-pi/2, 0] (its det, taken on that face, could have either
    sign: an elbow arm's empty layers were refused as folded), but has on [0, pi/2]."""
    sweep = load(SLAB)
    d, q, _ = sweep.symbols
    (face,) = faces(sweep.parameters, 3)
    cover = regions(sweep, (Fold(face, q, sp.Integer(0)), Fold(face, d, q + sp.Rational(3, 10))))
    below = {r.upper[1] > 0: r for r in cover.regions if r.layer == 0}
    assert _is_empty(below[False]) and not _is_empty(below[True])


def test_a_fold_through_an_atan2_branch_cut_is_cut_where_it_jumps():
    """d = 0.8 + atan2(t - 1/2, -1) / 10 jumps by 2 pi / 10 at t = 1/2 (y = 0, x < 0):
    the layers above and below it would trade places there, so the face is cut at t = 1/2."""
    sweep = load(SLAB)
    d, _, t = sweep.symbols
    (face,) = faces(sweep.parameters, 3)
    fold = Fold(face, d, sp.Rational(4, 5) + sp.atan2(t - sp.Rational(1, 2), -1) / 10)
    cover = regions(sweep, (fold,))
    assert sorted({(r.lower[2], r.upper[2]) for r in cover.regions}) == [(0, 0.5), (0.5, 1)]


def test_a_wall_on_a_box_face_is_the_one_sided_limit_despite_rounding():
    """d = 0.8 + atan2(cos q - 1, sin q) / 10 at the face q = 0 of the box q in [-pi/2, 0]:
    atan2(0, 0) there has no value, and its limit from inside is -pi. A hair inside, cos q - 1
    rounds to 0 and atan2(0, -eps) is +pi instead (an elbow arm folded back lost a third of
    its volume to that). The wall must be 0.8 - pi / 10 on that face."""
    sweep = load(SLAB)
    d, q, _ = sweep.symbols
    (face,) = faces(sweep.parameters, 3)
    fold = Fold(face, d, sp.Rational(4, 5) + sp.atan2(sp.cos(q) - 1, sp.sin(q)) / 10)
    cover = regions(sweep, (fold, Fold(face, q, sp.Integer(0))))
    (below,) = [r for r in cover.regions if r.layer == 0 and r.upper[1] == 0]
    unit = np.array([[1.0, 1.0, 0.5]])  # top of the layer, on the face q = 0
    assert below.points(unit)[0, 0] == pytest.approx(0.8 - np.pi / 10, abs=1e-9)


CYLINDER = """
name = "cylinder"
[parameters]
r = [1, 2]
phi = [0, "pi"]
z = [0, 1]
[entity]
type = "parametric"
point = ["r*cos(phi)", "r*sin(phi)", "z"]
"""


def test_a_region_grid_follows_its_own_chordal_error():
    """A half shell 1 <= r <= 2 about z: the chords of its outer arc (radius 2) err by
    2 (1 - cos(h / 2)) at angle step h, its r and z edges are straight. The grid meets the
    tolerance with no more points along phi than the h^2 law and its margin ask for, and the
    fewest points along r and z; a cap of points is kept."""
    from swept.mesh.regions import SAFETY, START_COUNT, Region, chordal_counts

    sweep = load(CYLINDER)
    box = Region((0, 1, 2), (1.0, 0.0, 0.0), (2.0, np.pi, 1.0), (1.0, 0.0, 0.0))
    tolerance = 1e-3
    nr, nphi, nz = chordal_counts(sweep.evaluate, box, tolerance, (1000, 1000, 1000))
    assert (nr, nz) == (START_COUNT, START_COUNT)
    error = 2 * (1 - np.cos(np.pi / (nphi - 1) / 2))
    assert error <= tolerance
    fewest = next(n for n in range(2, 1000) if 2 * (1 - np.cos(np.pi / (n - 1) / 2)) <= tolerance)
    assert nphi <= 2 + (fewest - 1) * SAFETY
    assert chordal_counts(sweep.evaluate, box, tolerance, (5, 20, 5)) == (5, 20, 5)


# Unit tests of each function on its own, against hand-derived values.

BOX4 = """
name = "four"
[parameters]
a = [0, 1]
b = [-1, 1]
c = [0, 2]
w = [0, 3]
[entity]
type = "parametric"
point = ["a", "b", "c + w"]
"""


def test_triple_takes_exactly_three():
    from swept.mesh.regions import triple

    assert triple(x * x for x in range(3)) == (0, 1, 4)
    with pytest.raises(ValueError):
        triple([1, 2])


def test_a_box_region_maps_the_unit_cube_affinely_and_keeps_the_base():
    """Axes (0, 2, 3) of a 4-parameter q: the unit cube's corners go to the box's corners,
    the point (1/4, 1/2, 1) to lower + (1/4, 1/2, 1) (upper - lower), and q_1 stays at the
    base; a box's thickness is its side along the slab axis."""
    from swept.mesh.regions import Region

    box = Region((0, 2, 3), (0.0, 1.0, -2.0), (1.0, 2.0, 2.0), (9.0, 7.0, 9.0, 9.0))
    unit = np.array([[0, 0, 0], [1, 1, 1], [0.25, 0.5, 1.0]])
    assert box.points(unit) == pytest.approx(
        np.array([[0, 7, 1, -2], [1, 7, 2, 2], [0.25, 7, 1.5, 2]])
    )
    assert box.thickness(unit) == pytest.approx([4, 4, 4])


def slab(graphs, layer, lower=(0.0, 0.0, 0.0), upper=(1.0, 1.0, 1.0)):
    """A region of the 3-box sliced along its third axis by graphs of the first two."""
    from swept.lambdified import vectorise
    from swept.mesh.regions import CONTINUED, Region

    x, y = sp.symbols("x y", real=True)
    exprs = tuple(sp.sympify(g, locals={"x": x, "y": y}) for g in graphs)
    functions = tuple(vectorise([g], (x, y), modules=[CONTINUED, "numpy"]) for g in exprs)
    return Region((0, 1, 2), lower, upper, (0.0, 0.0, 0.0), exprs, 2, layer, functions)


def test_slab_layers_lie_between_the_sorted_clipped_graphs():
    """Graphs z = 0.2 + 0.5 x and z = 0.9 - 0.5 y on the unit cube, clipped to [0, 1]: at
    (x, y) the layers span the sorted list 0, both graphs, 1, bottom to top."""
    rng = np.random.default_rng(0)
    unit = rng.uniform(0, 1, (200, 3))
    x, y = unit[:, 0], unit[:, 1]
    walls = np.sort(np.stack([0 * x, 0.2 + 0.5 * x, 0.9 - 0.5 * y, 0 * x + 1], -1), -1)
    for layer in range(3):
        region = slab(["0.2 + 0.5*x", "0.9 - 0.5*y"], layer)
        bottom, top = walls[:, layer], walls[:, layer + 1]
        q = region.points(unit)
        assert q[:, :2] == pytest.approx(unit[:, :2])
        assert q[:, 2] == pytest.approx(bottom + unit[:, 2] * (top - bottom))
        assert region.thickness(unit) == pytest.approx(top - bottom)


def test_a_graph_outside_the_box_leaves_one_layer_of_no_thickness():
    """z = 2 + x lies above the cube: clipped to z = 1, the layer under it is the whole box
    and the one over it is empty."""
    unit = np.random.default_rng(1).uniform(0, 1, (50, 3))
    assert slab(["2 + x"], 0).thickness(unit) == pytest.approx(np.ones(50))
    assert slab(["2 + x"], 1).thickness(unit) == pytest.approx(np.zeros(50))


def test_an_arccos_graph_is_continued_past_its_edge():
    """z = acos(2 x - 1/2) / pi has no value for x > 3/4; there the wall stays at its edge
    value acos(1) / pi = 0, so the layer above it is the whole column."""
    unit = np.array([[0.25, 0.5, 1.0], [0.9, 0.5, 1.0]])
    top_of_lower = slab(["acos(2*x - 1/2)/pi"], 0).points(unit)[:, 2]
    assert top_of_lower == pytest.approx([np.arccos(0) / np.pi, 0.0])


def test_regions_without_folds_are_the_3_faces():
    """Four parameters: C(4, 3) 2 = 8 faces of three free parameters, each one region, the
    fourth parameter at its bound in ``base``; with three, one region, the whole box."""
    from swept.mesh.regions import regions

    sweep = load(BOX4)
    cover = regions(sweep, ())
    assert len(cover.regions) == 8 and cover.uncut == ()
    fixed = sorted((i, r.base[i]) for r in cover.regions for i in range(4) if i not in r.axes)
    assert fixed == [(0, 0), (0, 1), (1, -1), (1, 1), (2, 0), (2, 2), (3, 0), (3, 3)]
    for r in cover.regions:
        assert r.lower == tuple(sweep.lower[list(r.axes)])
        assert r.upper == tuple(sweep.upper[list(r.axes)])
    (whole,) = regions(load(SLAB), ()).regions
    assert (whole.lower, whole.upper) == ((0.3, -np.pi / 2, 0), (1.3, np.pi / 2, 1))


def test_constant_folds_cut_the_box_where_they_lie_inside_it():
    """q = 0 and t = 0.25, 0.75 inside; d = 5 outside and t = 1 on a bound: 2 x 3 boxes."""
    from swept.mesh.regions import regions

    sweep = load(SLAB)
    d, q, t = sweep.symbols
    (face,) = faces(sweep.parameters, 3)
    values = [(q, 0), (t, sp.Rational(1, 4)), (t, sp.Rational(3, 4)), (d, 5), (t, 1)]
    cover = regions(sweep, tuple(Fold(face, p, sp.sympify(v)) for p, v in values))
    boxes = sorted((r.lower[1:], r.upper[1:]) for r in cover.regions)
    edges = [(-np.pi / 2, 0), (0, np.pi / 2)]
    expected = sorted(
        ((q0, t0), (q1, t1)) for q0, q1 in edges for t0, t1 in [(0, 0.25), (0.25, 0.75), (0.75, 1)]
    )
    assert len(boxes) == 6
    assert np.allclose(np.array(boxes, dtype=float), np.array(expected, dtype=float))
    assert all(r.lower[0] == 0.3 and r.upper[0] == 1.3 for r in cover.regions)


def test_regions_say_what_they_could_not_cut_along():
    """A face whose det has no closed form and changes along all three of its parameters
    (3 t^2 + 2 d q t), and folds that curve along two parameters of one face (the graphs
    are then dropped: the face is left whole). Where det is a function of two of them
    (the plain slab's: 1), the face is cut by numbers instead and nothing is said."""
    from swept.mesh.regions import regions

    sweep = load(SLAB.replace('"t"]', '"t**3 + d*q*t**2"]'))
    d, q, t = sweep.symbols
    (face,) = faces(sweep.parameters, 3)
    two = (Fold(face, d, sp.Rational(4, 5) + t / 10), Fold(face, t, sp.Rational(1, 2) + q / 10))
    cover = regions(sweep, two, unfolded=(face,))
    assert cover.uncut == (
        "det x_q = 0 has no closed form on the interior of Q",
        "the folds on the interior of Q curve along several parameters",
    )
    (whole,) = cover.regions
    assert whole.graphs == () and not whole.slab
    box4 = load(BOX4.replace('"c + w"]', '"c**3 + a*b*c**2 + w"]'))
    (on_face,) = faces(box4.parameters, 3)[:1]
    assert regions(box4, (), unfolded=(on_face,)).uncut == (
        "det x_q = 0 has no closed form on the face w = 0",
    )
    plain = regions(load(SLAB), (), unfolded=faces(load(SLAB).parameters, 3))
    assert plain.uncut == () and len(plain.regions) == 1


def test_a_graph_that_never_enters_the_box_is_no_cut():
    """d = 2 + t stays above d's range [0.3, 1.3]: one region, no graph; d = 0.8 + t / 10
    enters it and makes two layers."""
    from swept.mesh.regions import regions

    sweep = load(SLAB)
    d, _, t = sweep.symbols
    (face,) = faces(sweep.parameters, 3)
    (outside,) = regions(sweep, (Fold(face, d, 2 + t),)).regions
    assert outside.graphs == ()
    layers = regions(sweep, (Fold(face, d, sp.Rational(4, 5) + t / 10),)).regions
    assert sorted(r.layer for r in layers) == [0, 1] and layers[0].slab_axis == 0


def test_the_zeros_of_a_function_of_one_parameter():
    """(t - 1/4)(t - 3/4) on t in [0, 1]: both zeros; where t - 1/2 < 0, only the first;
    t - 1/2 (a zero on the scan's middle sample) once; none for two parameters or none."""
    from swept.mesh.regions import _roots

    sweep = load(SLAB)
    d, q, t = sweep.symbols
    roots = _roots(sweep, (t - sp.Rational(1, 4)) * (t - sp.Rational(3, 4)))
    assert [s for s, _ in roots] == [t, t]
    assert [r for _, r in roots] == pytest.approx([0.25, 0.75], abs=1e-12)
    below = _roots(sweep, (t - sp.Rational(1, 4)) * (t - sp.Rational(3, 4)), where=t - 0.5)
    assert [r for _, r in below] == pytest.approx([0.25])
    assert _roots(sweep, t - sp.Rational(1, 2)) == [(t, 0.5)]
    assert _roots(sweep, d - t) == []
    assert _roots(sweep, sp.Integer(3)) == []
    assert _roots(sweep, t + 5) == []


@pytest.mark.parametrize("counts", [(2, 2, 2), (3, 4, 5), (2, 6, 2)])
def test_a_box_surface_is_closed_and_outward(counts):
    """On the unit cube itself: every directed edge once (closed, consistently oriented),
    Euler characteristic 2, the lattice's surface points, and a signed volume of +1."""
    from swept.mesh.regions import Region, box_surface

    region = Region((0, 1, 2), (0.0, 0.0, 0.0), (1.0, 1.0, 1.0), (0.0, 0.0, 0.0))
    q, triangles = box_surface(region, counts)
    na, nb, nc = counts
    assert len(q) == na * nb * nc - (na - 2) * (nb - 2) * (nc - 2)
    assert np.all((q == 0) | (q == 1), axis=1).sum() == 8  # the corners, once each
    assert np.all(np.any((q == 0) | (q == 1), axis=1))  # every point on the surface
    edges = np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    directed = {tuple(e) for e in edges}
    assert len(directed) == len(edges)
    assert all((j, i) in directed for i, j in directed)
    assert len(q) - len(directed) // 2 + len(triangles) == 2
    a, b, c = (q[triangles[:, k]] for k in range(3))
    assert np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6 == pytest.approx(1.0)


def test_a_slab_surface_encloses_the_slab():
    """The layer under z = 0.25 + 0.5 x in the unit cube: the signed volume of its surface is
    the integral of its thickness, 1/2."""
    from swept.mesh.regions import box_surface

    q, triangles = box_surface(slab(["0.25 + 0.5*x"], 0), (9, 3, 3))
    a, b, c = (q[triangles[:, k]] for k in range(3))
    assert np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6 == pytest.approx(0.5)


def test_counts_for_a_spacing():
    """ceil(side / spacing) + 1 along each of the region's axes, at least 2."""
    from swept.mesh.regions import Region, counts_for

    region = Region((3, 0, 1), (0.0, 0.0, -1.0), (1.0, 2.0, 1.0), (0.0,) * 4)
    spacing = np.array([0.3, 0.5, 9.0, 0.25])  # per sweep axis: axes 3, 0, 1 read 0.25, 0.3, 0.5
    assert counts_for(region, spacing) == (5, 8, 5)
    assert counts_for(region, np.full(4, 100.0)) == (2, 2, 2)


def test_chordal_errors_of_a_parabola():
    """x = (a^2, b, c) on the unit cube with n points along a: the chord of a^2 over a step h
    misses its midpoint by h^2 / 4; the straight axes have none. A flat map needs no more
    than the starting grid."""
    from swept.mesh.regions import START_COUNT, Region, _box_chordal_errors, chordal_counts

    def parabola(q):
        return np.stack([q[:, 0] ** 2, q[:, 1], q[:, 2]], -1)

    box = Region((0, 1, 2), (0.0, 0.0, 0.0), (1.0, 1.0, 1.0), (0.0, 0.0, 0.0))
    errors = _box_chordal_errors(parabola, box, [5, 3, 3])
    assert errors == pytest.approx([(1 / 4) ** 2 / 4, 0, 0], abs=1e-15)
    assert chordal_counts(lambda q: q, box, 1e-6, (100, 100, 100)) == (START_COUNT,) * 3
    assert chordal_counts(lambda q: q, box, 1e-6, (3, 4, 100)) == (3, 4, START_COUNT)
    n, _, _ = chordal_counts(parabola, box, 1e-4, (1000, 1000, 1000))
    assert (1 / (n - 1)) ** 2 / 4 <= 1e-4


def test_parameter_spacing_is_the_finest_grid_step_over_the_strata():
    """Strata meshed on grids of 5 and 9 points along t in [0, 1] (steps 1/4, 1/8), one on
    6 x 3 along d in [0.3, 0.8] and q in [-1, 1] (steps 0.1, 1: its own domain, not q's
    range); a numeric stratum (samples) does not count."""
    from types import SimpleNamespace

    from swept.mesh.regions import parameter_spacing

    sweep = load(SLAB)
    d, q, t = sweep.symbols

    def stratum(free, domain, samples=None):
        return SimpleNamespace(free=free, domain=domain, samples=samples)

    def patch(columns: dict[int, np.ndarray]) -> SimpleNamespace:
        grid = np.stack(np.meshgrid(*columns.values(), indexing="ij"), -1)
        full = np.zeros((grid.size // len(columns), 3))
        full[:, list(columns)] = grid.reshape(-1, len(columns))
        return SimpleNamespace(parameters=full)

    strata = [
        stratum((d, q), [(0.3, 0.8), (-1, 1)]),
        stratum((t,), [(0, 1)]),
        stratum((t,), [(0, 1)]),
        stratum((t,), [(0, 1)], samples=np.zeros(3)),
    ]
    patches = [
        patch({0: np.linspace(0.3, 0.8, 6), 1: np.linspace(-1, 1, 3)}),
        patch({2: np.linspace(0, 1, 5)}),
        patch({2: np.linspace(0, 1, 9)}),
        patch({2: np.linspace(0, 1, 99)}),
    ]
    assert parameter_spacing(sweep, strata, patches) == pytest.approx([0.1, 1, 1 / 8])
    assert parameter_spacing(sweep, strata[3:], patches[3:]) == pytest.approx([1, np.pi, 1])


@settings(max_examples=10, deadline=None)
@given(st.lists(st.tuples(st.integers(-3, 3), st.integers(-3, 3), st.integers(0, 8)), max_size=3))
def test_the_layers_of_a_face_partition_each_column(planes):
    """Folds d = (k + i q + j t) / 8 + 0.3 (planes, some crossing, some outside d's range):
    over each box of the cut face, at every (q, t) the layers stack from d's lower bound to
    its upper one, each starting where the one below ends, and their thicknesses add up to
    the column's height. A fold constant in (q, t) cuts the box itself in two instead."""
    from swept.mesh.regions import regions

    sweep = load(SLAB)
    d, q, t = sweep.symbols
    (face,) = faces(sweep.parameters, 3)
    folds = tuple(
        Fold(face, d, sp.Rational(k, 8) + sp.Rational(3, 10) + sp.Rational(i, 8) * q + j * t / 8)
        for i, j, k in planes
    )
    cover = regions(sweep, folds)
    unit = np.random.default_rng(5).uniform(0, 1, (64, 3))
    boxes: dict[tuple, list] = {}
    for region in cover.regions:
        boxes.setdefault((region.lower, region.upper), []).append(region)
    assert sum(np.prod(np.subtract(u, lo)) for lo, u in boxes) == pytest.approx(np.pi)
    for (lower, upper), stack in boxes.items():
        stack.sort(key=lambda r: r.layer)
        bottoms = [r.points(np.column_stack([np.zeros(64), unit[:, 1:]])) for r in stack]
        tops = [r.points(np.column_stack([np.ones(64), unit[:, 1:]])) for r in stack]
        assert bottoms[0][:, 0] == pytest.approx(np.full(64, lower[0]))
        assert tops[-1][:, 0] == pytest.approx(np.full(64, upper[0]))
        for below, above in zip(tops, bottoms[1:]):
            assert above == pytest.approx(below)
        total = sum(r.thickness(unit) for r in stack)
        k = stack[0].slab_axis  # d where there are layers
        assert total == pytest.approx(np.full(64, upper[k] - lower[k]))
