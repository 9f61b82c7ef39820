"""Cutters: closed forms against independent estimates, meshes against the exact solid."""

import math

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from swept.errors import SpecError
from swept.machining.cutter import Cutter

CUTTERS = {
    "flat": Cutter("flat", 6.0, 20.0),
    "ball": Cutter("ball", 6.0, 20.0),
    "bull": Cutter("bull", 6.0, 20.0, corner_radius=1.0),
    "taper": Cutter("taper", 6.0, 20.0, angle=90.0),
    "v-bit": Cutter("taper", 6.0, 2.0, angle=60.0),  # the cone is cut before it reaches R
}
DIRECTIONS = [(0, 0, 1), (1, 0, 0), (1, 0, 1), (0.3, 0.2, -1), (-0.1, 1, 0.05)]


@pytest.mark.parametrize(
    "kwargs, key",
    [
        (dict(shape="drill", diameter=6, length=10), "cutter.shape"),
        (dict(shape="flat", diameter=-3, length=10), "cutter.diameter"),
        (dict(shape="flat", diameter=0, length=10), "cutter.diameter"),
        (dict(shape="flat", diameter=math.inf, length=10), "cutter.diameter"),
        (dict(shape="flat", diameter="6", length=10), "cutter.diameter"),
        (dict(shape="flat", diameter=6, length=math.nan), "cutter.length"),
        (dict(shape="ball", diameter=6, length=2), "cutter.length"),
        (dict(shape="bull", diameter=6, length=10), "cutter.corner_radius"),
        (dict(shape="bull", diameter=6, length=10, corner_radius=3), "cutter.corner_radius"),
        (dict(shape="bull", diameter=6, length=0.5, corner_radius=1), "cutter.length"),
        (dict(shape="flat", diameter=6, length=10, corner_radius=1), "cutter.corner_radius"),
        (dict(shape="taper", diameter=6, length=10), "cutter.angle"),
        (dict(shape="taper", diameter=6, length=10, angle=180), "cutter.angle"),
        (dict(shape="ball", diameter=6, length=10, angle=90), "cutter.angle"),
    ],
)
def test_bad_sizes_raise_spec_error_naming_the_key(kwargs, key):
    with pytest.raises(SpecError) as caught:
        Cutter(**kwargs)
    message = str(caught.value)
    assert message.startswith(key + ":") and "\n" not in message


def test_negative_diameter_message():
    with pytest.raises(SpecError, match=r"^cutter\.diameter: must be positive, got -3$"):
        Cutter("flat", -3, 10)


@pytest.mark.parametrize("name", CUTTERS)
def test_volume_and_meridian_area_against_monte_carlo(name):
    cutter = CUTTERS[name]
    rng = np.random.default_rng(11)
    R, L, n = cutter.R, cutter.length, 200_000
    points = rng.uniform([-R, -R, 0], [R, R, L], (n, 3))
    share = cutter.contains(points).mean()
    box = 4 * R * R * L
    error = math.sqrt(share * (1 - share) / n) * box
    assert abs(share * box - cutter.volume) <= 4 * error + 1e-9 * box
    plane = points * [1, 0, 1]  # (x, 0, h): the meridian plane
    share = cutter.contains(plane).mean()
    error = math.sqrt(share * (1 - share) / n) * 2 * R * L
    assert abs(share * 2 * R * L - cutter.meridian_area) <= 4 * error + 1e-9 * R * L


@pytest.mark.parametrize("name", CUTTERS)
def test_meridian_area_and_volume_against_quadrature_of_the_radius(name):
    cutter = CUTTERS[name]
    h = np.linspace(0, cutter.length, 400_001)
    r = cutter.radius(h)
    assert np.trapezoid(2 * r, h) == pytest.approx(cutter.meridian_area, rel=1e-6)
    assert np.trapezoid(np.pi * r * r, h) == pytest.approx(cutter.volume, rel=1e-6)


@pytest.mark.parametrize("name", CUTTERS)
def test_projected_area_against_the_hull_of_a_fine_mesh(name):
    """The projection of the inscribed mesh is inside K's and within the mesh's Hausdorff
    distance of it: 0 <= A - A_mesh <= perimeter * tolerance."""
    cutter = CUTTERS[name]
    tolerance = 1e-3
    vertices = cutter.mesh(tolerance).vertices
    for u in DIRECTIONS:
        u = np.array(u, float) / np.linalg.norm(u)
        e1 = np.cross(u, [0.123, 0.456, 0.789])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(u, e1)
        hull = ConvexHull(np.column_stack([vertices @ e1, vertices @ e2]))
        exact = cutter.projected_area(u)
        assert -1e-9 <= exact - hull.volume <= hull.area * tolerance, (u, exact, hull.volume)
        assert exact == pytest.approx(hull.volume, rel=5e-4)


@pytest.mark.parametrize("name", CUTTERS)
def test_projected_area_along_and_across_the_axis(name):
    cutter = CUTTERS[name]
    top = math.pi * cutter.R**2 if name != "v-bit" else math.pi * cutter.top_radius**2
    assert cutter.projected_area([0, 0, -2]) == pytest.approx(top, rel=1e-12)
    assert cutter.projected_area([0, 1, 0]) == pytest.approx(cutter.meridian_area, rel=1e-12)


def test_projected_area_of_a_bull_tends_to_its_limits():
    """A bull of tiny corner is nearly a flat end mill, of corner near R nearly a ball."""
    for u in DIRECTIONS:
        flat = Cutter("flat", 6, 20).projected_area(u)
        ball = Cutter("ball", 6, 20).projected_area(u)
        assert Cutter("bull", 6, 20, corner_radius=1e-7).projected_area(u) == pytest.approx(
            flat, abs=1e-5
        )
        assert Cutter("bull", 6, 20, corner_radius=3 - 1e-7).projected_area(u) == pytest.approx(
            ball, abs=1e-5
        )


@pytest.mark.parametrize("name", CUTTERS)
def test_mesh_is_closed_inscribed_and_its_volume_converges(name):
    cutter = CUTTERS[name]
    errors = []
    for tolerance in (0.1, 0.03, 0.01):
        mesh = cutter.mesh(tolerance)
        assert mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0
        distance = cutter.signed_distance(mesh.vertices)
        assert np.abs(distance).max() < 1e-9  # every vertex on the exact surface
        error = cutter.volume - mesh.volume
        assert 0 <= error <= cutter.area * tolerance  # inscribed, within tolerance
        errors.append(error)
        # the facets' centres are inside K by at most the tolerance
        centres = mesh.triangles_center
        assert cutter.signed_distance(centres).min() >= -tolerance
    assert errors[0] > errors[1] > errors[2]


@pytest.mark.parametrize("name", CUTTERS)
def test_profile_is_on_the_outline_within_its_chord_error(name):
    cutter = CUTTERS[name]
    for tolerance in (0.2, 0.01):
        profile = cutter.profile(tolerance)
        assert tuple(profile[0]) == (0.0, 0.0) and tuple(profile[-1]) == (0.0, cutter.length)
        assert np.all(profile[:, 0] >= 0)
        on = np.column_stack([profile[:, 0], 0 * profile[:, 0], profile[:, 1]])
        assert np.abs(cutter.signed_distance(on)).max() < 1e-12
        fine = np.linspace(0, 1, 21)[1:-1, None, None]
        chords = (profile[:-1] + fine * (profile[1:] - profile[:-1])).reshape(-1, 2)
        local = np.column_stack([chords[:, 0], 0 * chords[:, 0], chords[:, 1]])
        assert cutter.signed_distance(local).min() >= -tolerance - 1e-12


@pytest.mark.parametrize("name", CUTTERS)
def test_signed_distance_against_a_fine_mesh(name):
    cutter = CUTTERS[name]
    rng = np.random.default_rng(5)
    R, L = cutter.R, cutter.length
    points = rng.uniform([-2 * R, -2 * R, -3], [2 * R, 2 * R, L + 3], (300, 3))
    mesh = cutter.mesh(1e-3)
    distance = cutter.signed_distance(points)
    import trimesh

    _, unsigned, _ = trimesh.proximity.closest_point(mesh, points)
    assert np.abs(np.abs(distance) - unsigned).max() <= 1e-3
    assert np.array_equal(distance <= 0, cutter.contains(points))


def test_radius_is_zero_outside_the_body():
    for cutter in CUTTERS.values():
        r = cutter.radius(np.array([-1e-9, 0.0, cutter.length, cutter.length + 1e-9]))
        assert r[0] == 0 and r[-1] == 0 and r[2] > 0
    assert CUTTERS["flat"].radius(np.array([0.0]))[0] == 3
    assert CUTTERS["ball"].radius(np.array([0.0]))[0] == 0
    assert CUTTERS["bull"].radius(np.array([0.0]))[0] == 2
