"""One move's sweep: closed forms against Monte Carlo of the exact membership and meshes."""

import math

import numpy as np
import pytest

from swept.machining import segment_sweep as ss
from swept.machining.cutter import Cutter, arc_segments

CUTTERS = {
    "flat": Cutter("flat", 6.0, 10.0),
    "ball": Cutter("ball", 6.0, 10.0),
    "bull": Cutter("bull", 6.0, 10.0, corner_radius=1.0),
    "taper": Cutter("taper", 6.0, 10.0, angle=90.0),
}
MOVES = {
    "horizontal": ([0, 0, 0], [15, 0, 0]),
    "plunge": ([0, 0, 0], [0, 0, -12]),
    "oblique": ([1, 2, 3], [9, -4, -5]),
}
CENTRE = np.array([1.0, 2.0, 3.0])
ARCS = {  # rho0, turn
    "quarter": (10.0, math.pi / 2),
    "half": (10.0, math.pi),
    "300 degrees": (10.0, math.radians(300)),
    "full circle": (10.0, 2 * math.pi),
    "small quarter": (2.0, math.pi / 2),  # rho0 < R: the inner hole closes
    "small 300": (2.0, math.radians(300)),
    "small circle": (2.0, 2 * math.pi),
    "tight 350": (4.0, math.radians(350)),  # the end copies overlap across the gap
}


def _start(rho0: float) -> np.ndarray:
    return CENTRE + rho0 * np.array([math.cos(0.3), math.sin(0.3), 0.0])


def monte_carlo(inside, bounds, n: int, seed: int) -> tuple[float, float]:
    """The volume of {inside} in a box around ``bounds`` and its standard error."""
    lo, hi = bounds[0] - 0.1, bounds[1] + 0.1
    points = np.random.default_rng(seed).uniform(lo, hi, (n, 3))
    share = inside(points).mean()
    box = float(np.prod(hi - lo))
    return share * box, math.sqrt(share * (1 - share) / n) * box


def _mesh_bound(mesh, tolerance: float) -> float:
    """The volume between a convex-ish mesh and a set within ``tolerance`` of it (Steiner:
    area t + O(t^2), generously)."""
    return mesh.area * tolerance * 1.05 + 50 * tolerance**2


@pytest.mark.parametrize("move", MOVES)
@pytest.mark.parametrize("name", CUTTERS)
def test_line_sweep_mesh_and_monte_carlo_against_the_closed_form(name, move):
    cutter, (start, end) = CUTTERS[name], MOVES[move]
    tolerance = 0.01
    mesh = ss.line_sweep(cutter, start, end, tolerance)
    assert mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0
    volume = ss.line_sweep_volume(cutter, start, end)
    # the hull of inscribed copies is inside the exact hull and within tolerance of it
    assert 0 <= volume - mesh.volume <= _mesh_bound(mesh, tolerance)
    assert abs(volume - mesh.volume) / volume < 3e-3  # 0.08 .. 0.24 % at 0.01 mm
    seed = 100 + 10 * list(CUTTERS).index(name) + list(MOVES).index(move)
    estimate, error = monte_carlo(
        lambda p: ss.in_line_sweep(p, cutter, start, end), mesh.bounds, 200_000, seed
    )
    assert abs(estimate - volume) < 4 * error


def test_horizontal_line_volume_is_the_meridian_prism():
    for cutter in CUTTERS.values():
        volume = ss.line_sweep_volume(cutter, [0, 0, 0], [3, 4, 0])
        assert volume == pytest.approx(cutter.volume + 5 * cutter.meridian_area, rel=1e-12)
        plunge = ss.line_sweep_volume(cutter, [0, 0, 0], [0, 0, 7])
        assert plunge == pytest.approx(cutter.volume + 7 * math.pi * 9, rel=1e-12)
        assert ss.line_sweep_volume(cutter, [1, 1, 1], [1, 1, 1]) == cutter.volume


@pytest.mark.parametrize("arc", ARCS)
@pytest.mark.parametrize("name", CUTTERS)
def test_planar_arc_closed_form_against_monte_carlo_and_mesh(name, arc):
    cutter, (rho0, phi) = CUTTERS[name], ARCS[arc]
    start = _start(rho0)
    tolerance = 0.01
    volume = ss.planar_arc_sweep_volume(cutter, CENTRE, start, phi)
    for normal in ([0, 0, 1], [0, 0, -1]):
        mesh, bound = ss.arc_sweep(cutter, CENTRE, normal, start, phi, 0.0, tolerance)
        assert bound == tolerance
        assert mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0
        assert abs(volume - mesh.volume) <= _mesh_bound(mesh, tolerance)
        assert abs(volume - mesh.volume) / volume < 3e-3  # 0.05 .. 0.23 % at 0.01 mm
    seed = 200 + 10 * list(CUTTERS).index(name) + list(ARCS).index(arc)
    estimate, error = monte_carlo(
        lambda p: ss.in_arc_sweep(p, cutter, CENTRE, [0, 0, -1], start, phi, 0.0),
        mesh.bounds,
        200_000,
        seed,
    )
    assert abs(estimate - volume) < 4 * error


@pytest.mark.parametrize("name", CUTTERS)
def test_arc_quadrature_matches_the_closed_forms_where_they_hold(name):
    """The general section-area quadrature against Pappus/Steiner (r <= reach) and the full
    annulus; elsewhere against itself with twice the nodes."""
    cutter = CUTTERS[name]
    for rho0, phi in ((10, 1.0), (10, 3.0), (10, 2 * math.pi), (4, 3.5)):
        exact = ss.planar_arc_sweep_volume(cutter, [0, 0, 0], [rho0, 0, 0], phi)
        assert ss._integrated_volume(cutter, rho0, phi) == pytest.approx(exact, rel=1e-8)
    for rho0, phi in ((2, 1.0), (2, 5.5), (4, 6.0), (1, 0.2)):
        once = ss._integrated_volume(cutter, rho0, phi)
        assert once == pytest.approx(ss._integrated_volume(cutter, rho0, phi, 96), rel=1e-8)
    # a short arc tends to the straight move of the same length
    short = ss.planar_arc_sweep_volume(cutter, [0, 0, 0], [2, 0, 0], 1e-4)
    assert short == pytest.approx(cutter.volume + 2e-4 * cutter.meridian_area, rel=1e-9)
    assert ss.planar_arc_sweep_volume(cutter, [0, 0, 0], [2, 0, 0], 0.0) == cutter.volume


def test_offset_area_against_a_grid():
    rho0 = 1.0
    n = 900
    for phi in np.radians([20, 90, 179, 200, 300, 350]):
        radii = np.array([0.1, 0.5, 0.95, 1.0, 1.2, 2.5])
        areas = ss._offset_area(radii, rho0, phi)
        ends = np.array([[rho0, 0.0], [rho0 * math.cos(phi), rho0 * math.sin(phi)]])
        for r, area in zip(radii, areas):
            half = rho0 + r
            x = (np.arange(n) + 0.5) / n * 2 * half - half
            X, Y = np.meshgrid(x, x)
            on = np.mod(np.arctan2(Y, X), 2 * np.pi) <= phi
            d_end = np.min([np.hypot(X - ex, Y - ey) for ex, ey in ends], axis=0)
            d = np.where(on, np.abs(np.hypot(X, Y) - rho0), d_end)
            grid = (d <= r).sum() * (2 * half / n) ** 2
            assert area == pytest.approx(grid, rel=3e-3)


@pytest.mark.parametrize("name", ["ball", "flat"])
def test_helix_mesh_against_monte_carlo_within_the_bound(name):
    cutter = CUTTERS[name]
    start = CENTRE + [8.0, 0, 0]
    mesh, bound = ss.arc_sweep(cutter, CENTRE, [0, 0, 1], start, 2 * math.pi, -3.0, 0.05)
    assert mesh.is_watertight and mesh.volume > 0 and bound <= 0.05
    estimate, error = monte_carlo(
        lambda p: ss.in_arc_sweep(p, cutter, CENTRE, [0, 0, 1], start, 2 * math.pi, -3.0),
        mesh.bounds,
        50_000,
        7,
    )
    assert abs(estimate - mesh.volume) < 4 * error + mesh.area * bound


def test_arc_in_another_plane_against_monte_carlo():
    """An arc in the plane y = const (normal y): chords of sagitta <= tolerance / 2 and
    copies meshed within tolerance / 2; the mesh against a Monte Carlo of the search."""
    cutter = CUTTERS["ball"]
    start = CENTRE + [8.0, 0, 0]
    mesh, bound = ss.arc_sweep(cutter, CENTRE, [0, 1, 0], start, math.pi / 2, 0.0, 0.05)
    assert mesh.is_watertight and mesh.volume > 0
    chords = arc_segments(8.0, math.pi / 2, 0.025)  # sagitta <= tolerance / 2
    assert bound == pytest.approx(0.025 + 8 * (1 - math.cos(math.pi / 4 / chords)), rel=1e-12)
    assert bound <= 0.05
    estimate, error = monte_carlo(
        lambda p: ss.in_arc_sweep(p, cutter, CENTRE, [0, 1, 0], start, math.pi / 2, 0.0),
        mesh.bounds,
        50_000,
        8,
    )
    assert abs(estimate - mesh.volume) < 4 * error + mesh.area * bound


def test_branch_and_bound_agrees_with_the_exact_planar_test():
    """The search used off the z axis, run on a z-axis arc, against the exact test: on
    random points and on points 1e-5 mm either side of the boundary."""
    cutter = CUTTERS["bull"]
    start = _start(4.0)
    arc = ss._Arc(CENTRE, [0, 0, 1], start, math.radians(250), 0.0)
    rng = np.random.default_rng(3)
    points = rng.uniform(CENTRE - [8, 8, 1], CENTRE + [8, 8, 12], (20_000, 3))
    assert np.array_equal(ss._search(points, cutter, arc), ss._in_planar(points, cutter, arc))
    # near the outer wall at mid-turn: rho = rho0 + R, heights on the cylinder
    angle = 0.3 + rng.uniform(0.2, math.radians(240), 500)
    h = rng.uniform(1.5, 9.5, 500)
    for offset, expected in ((1e-5, False), (-1e-5, True)):
        rho = 4.0 + 3.0 + offset
        near = CENTRE + np.column_stack([rho * np.cos(angle), rho * np.sin(angle), h])
        assert np.all(ss._search(near, cutter, arc) == expected)
        assert np.all(ss._in_planar(near, cutter, arc) == expected)


def _points_in(cutter: Cutter, n: int, rng) -> np.ndarray:
    R, L = cutter.R, cutter.length
    points = rng.uniform([-R, -R, 0], [R, R, L], (3 * n, 3))
    return points[cutter.contains(points)][:n]


@pytest.mark.parametrize("name", CUTTERS)
def test_every_point_of_a_copy_on_the_path_is_inside(name):
    cutter = CUTTERS[name]
    rng = np.random.default_rng(21)
    local = _points_in(cutter, 2000, rng)
    s, e = np.array(MOVES["oblique"][0], float), np.array(MOVES["oblique"][1], float)
    t = rng.uniform(0, 1, (len(local), 1))
    assert ss.in_line_sweep(local + s + t * (e - s), cutter, s, e).all()
    for normal, advance in (
        ([0, 0, 1], 0.0),
        ([0, 0, -1], 0.0),
        ([0, 0, 1], 4.0),
        ([1, 2, 2], 0.0),
    ):
        arc = ss._Arc(CENTRE, normal, _start(5.0), 4.0, advance)
        theta = rng.uniform(0, 4.0, len(local))
        moved = local + arc.at(theta)
        assert ss.in_arc_sweep(moved, cutter, CENTRE, normal, _start(5.0), 4.0, advance).all()


def test_the_stadium_slot_boundary_to_a_micron():
    """A flat mill along x sweeps the slot {0 <= z <= L, dist_xy(p, [s, e]) <= R}: points
    1e-6 mm outside its walls, floor and roof are out, 1e-6 mm inside are in."""
    cutter = CUTTERS["flat"]
    s, e = np.array([0.0, 0, 0]), np.array([20.0, 0, 0])
    rng = np.random.default_rng(4)
    n = 4000
    # walls: the two straight sides and the two half-cylinder ends
    x = rng.uniform(0, 20, n)
    side = rng.choice([-1.0, 1.0], n)
    z = rng.uniform(0, 10, n)
    psi = rng.uniform(-math.pi / 2, math.pi / 2, n)
    for offset, expected in ((1e-6, False), (-1e-6, True)):
        r = 3.0 + offset
        straight = np.column_stack([x, side * r, z])
        ends = np.column_stack(
            [np.where(side > 0, 20 + r * np.cos(psi), -r * np.cos(psi)), r * np.sin(psi), z]
        )
        for points in (straight, ends):
            assert np.all(ss.in_line_sweep(points, cutter, s, e) == expected)
    inner = np.column_stack([x, rng.uniform(-2.9, 2.9, n), z])
    for dz, expected in ((-1e-6, False), (1e-6, True)):
        floor = inner * [1, 1, 0] + [0, 0, dz]
        assert np.all(ss.in_line_sweep(floor, cutter, s, e) == expected)
        roof = inner * [1, 1, 0] + [0, 0, 10 - dz]
        assert np.all(ss.in_line_sweep(roof, cutter, s, e) == expected)


def test_the_planar_arc_boundary_to_a_micron():
    """The same for an arc about z: the annular walls at rho0 +- R and the end caps."""
    cutter = CUTTERS["flat"]
    rho0, phi = 10.0, math.radians(120)
    start = _start(rho0)
    rng = np.random.default_rng(6)
    n = 4000
    angle = 0.3 + rng.uniform(0, phi, n)
    z = CENTRE[2] + rng.uniform(0, 10, n)
    for offset, expected in ((1e-6, False), (-1e-6, True)):
        for rho in (rho0 + 3 + offset, rho0 - 3 - offset):
            points = np.column_stack(
                [CENTRE[0] + rho * np.cos(angle), CENTRE[1] + rho * np.sin(angle), z]
            )
            inside = ss.in_arc_sweep(points, cutter, CENTRE, [0, 0, 1], start, phi, 0.0)
            assert np.all(inside == expected)


@pytest.mark.parametrize("name", CUTTERS)
@pytest.mark.parametrize(
    "start, end",
    [
        ((0, 0, 0), (15, 0, 0)),
        ((1, 2, 3), (9, -4, 3)),
        ((0, 0, 0), (0, 0, -12)),
        ((1, 1, 1), (1, 1, 5)),
    ],
)
def test_level_moves_and_plunges_in_closed_form_are_the_union_of_their_copies(name, start, end):
    """The closed forms of level moves and plunges against K at 2001 points of the move."""
    cutter = CUTTERS[name]
    p = np.random.default_rng(1).uniform(-6, 20, (20_000, 3))
    copies = np.zeros(len(p), dtype=bool)
    for t in np.linspace(0, 1, 2001):
        copies |= cutter.contains(p - np.add(start, t * np.subtract(end, start)))
    assert (ss.in_line_sweep(p, cutter, start, end) == copies).all()
