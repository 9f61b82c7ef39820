"""The solid against closed forms: volume, area, bbox, components, voids, watertightness."""

import numpy as np
import pytest

import swept
from cases import CASES, DIRECTORY
from swept import examples

# each case's tests on one worker (pytest-xdist's loadgroup), which solves it once
EXACT = [
    pytest.param(name, marks=pytest.mark.xdist_group(f"case-{name}")) for name in sorted(CASES)
]


@pytest.fixture(scope="module")
def solved():
    cache = {}

    def get(name):
        if name not in cache:
            cache[name] = swept.solve(CASES[name].sweep())
        return cache[name]

    return get


@pytest.mark.parametrize("name", EXACT)
def test_volume_and_area_within_a_tenth_of_a_percent(solved, name):
    case, solid = CASES[name], solved(name).solid
    assert solid.volume == pytest.approx(case.volume, rel=1e-3)
    if case.area is not None:
        assert solid.area == pytest.approx(case.area, rel=1e-3)
        assert abs(solid.area - case.area) <= solid.area_bound
    # the watertight mesh's own volume is within its stated error estimate (times 2)
    assert abs(solid.mesh_volume - case.volume) <= 2 * solid.volume_error + 1e-12
    # certified by the membership test, and the reported bound holds
    assert solid.certified, solid.check
    assert abs(solid.volume - case.volume) <= solid.volume_bound


@pytest.mark.parametrize("name", EXACT)
def test_topology_and_bbox(solved, name):
    case, solid = CASES[name], solved(name).solid
    assert solid.watertight
    assert solid.mesh.is_winding_consistent
    assert (solid.components, solid.voids) == (case.components, case.voids)
    tolerance = solved(name).tolerance
    assert np.allclose(solid.bbox, case.bbox, atol=2 * tolerance)


def test_volume_converges_as_h_squared():
    """Halving the parameter spacing quarters the mesh volume error (order 2)."""
    case = CASES["capsule"]
    result = swept.solve(case.sweep(), solid=False)
    from swept.mesh.solid import assemble
    from swept.singular import analyze

    analysis = analyze(result.sweep)
    errors = [
        abs(
            assemble(result.sweep, analysis, result.patches, result.tolerance, r).mesh_volume
            - case.volume
        )
        for r in (1, 2, 4)
    ]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert (orders > 1.8).all(), orders


def test_internal_strata_are_classified(solved):
    """Torus: the disk at v = 0 = 2 pi and the annulus at t = 0 = 2 pi are internal."""
    result = solved("torus")
    labels = {s.condition.split(" (")[0]: result.on_boundary[s.id] for s in result.strata}
    assert labels == {"v = 0": "none", "t = 0": "none", "r = 1": "all"}


def test_capsule_ends_are_half_on_the_boundary(solved):
    result = solved("capsule")
    shares = {s.condition.split(" (")[0]: result.shares[s.id] for s in result.strata}
    assert shares["rho = 1/5, s = 0"] == pytest.approx(0.5, abs=0.1)
    labels = {s.id: result.on_boundary[s.id] for s in result.strata if s.kind == "mixed"}
    assert set(labels.values()) == {"all"}  # the cylinder


def test_report_has_the_boundary_section(solved):
    report = solved("hollow_ball").report
    boundary = report["boundary"]
    assert set(boundary) >= {"volume", "area", "bbox", "watertight", "components", "voids"}
    assert boundary["voids"] == 1
    assert {s["on_boundary"] for s in report["strata"]} <= {"all", "part", "none"}


def test_degenerate_sweep_has_zero_volume():
    """All motion along one line: the image of a segment swept along itself has no interior."""
    sweep = swept.load(DIRECTORY / "segment.toml")
    result = swept.solve(sweep)
    assert result.solid.volume == 0
    assert any("no interior" in note for note in result.notes)


def planar_two_link_area_moment(a1, a2, q1, q2, power, n=4000):
    """Integral of |rho|^power over the planar workspace of a two-link arm with joint
    limits, by exact inverse kinematics on a fine raster (both elbow branches; a point
    counts once however many configurations reach it)."""
    reach = a1 + a2
    axis = np.linspace(-reach, reach, n)
    x, y = np.meshgrid(axis, axis, indexing="ij")
    c2 = (x**2 + y**2 - a1**2 - a2**2) / (2 * a1 * a2)
    ok = np.abs(c2) <= 1
    inside = np.zeros_like(ok)
    for sign in (1, -1):
        t2 = sign * np.arccos(np.clip(c2, -1, 1))
        t1 = np.arctan2(y, x) - np.arctan2(a2 * np.sin(t2), a1 + a2 * np.cos(t2))
        t1 = (t1 - q1[0]) % (2 * np.pi) + q1[0]
        inside |= ok & (t2 >= q2[0]) & (t2 <= q2[1]) & (t1 <= q1[1])
    cell = (axis[1] - axis[0]) ** 2
    return float((np.abs(x) ** power)[inside].sum() * cell)


def test_scara_union_is_not_the_double_counted_integral():
    """Its elbow range crosses q2 = 0: the branches overlap; the solid counts them once."""
    result = swept.solve(swept.load(DIRECTORY / "scara.toml"))
    q1, q2 = (-np.pi / 3, np.pi / 2), (-np.pi / 2, 2 * np.pi / 3)
    exact = planar_two_link_area_moment(1, 0.75, q1, q2, 0) * 0.5
    assert result.solid.volume == pytest.approx(exact, rel=2e-3)
    # integrating |det x_q| = a1 a2 |sin q2| over Q counts the overlap of the branches twice
    naive = (q1[1] - q1[0]) * 0.5 * 1 * 0.75 * (1 + (1 - np.cos(q2[1])))
    assert naive > 1.05 * exact


def test_arm_3r_with_joint_limits():
    """Pappus over the planar workspace: V = pi * integral of |rho| over it (q1 spans pi)."""
    result = swept.solve(swept.load(examples.path("arm-3r")))
    # the planar arm: a shoulder at height 0.5, links 1 and 0.8; q2 in +-60, q3 in +-120 deg
    limits = (-np.pi / 3, np.pi / 3), (-2 * np.pi / 3, 2 * np.pi / 3)
    moment = planar_two_link_area_moment(1, 0.8, *limits, 1)
    assert result.solid.volume == pytest.approx(np.pi * moment, rel=2e-3)


def test_uncovered_five_parameter_sweep_is_the_hull_of_its_strata():
    """A ball over a triangle of translations (s + t <= 1): no 3-face reaches the slab's
    middle, so the union of their images would miss ~10 % of the volume; x(Q) is convex
    (a Minkowski sum of convex sets), so the solid is the hull of its strata instead, and
    it and membership both get the Steiner volume 2 r A + pi r^2 P / 2 + 4 pi r^3 / 3."""
    sweep = swept.load(DIRECTORY / "ball_over_triangle.toml")
    result = swept.solve(sweep)
    assert result.certified
    assert any("convex hull of its strata" in note for note in result.notes)
    envelope = [
        s for s in result.strata if "s + t = 1" in s.equations and "x - y = 0" in s.equations
    ]
    assert len(envelope) == 2 and all(s.closed_form for s in envelope)
    r, area, perimeter = 0.2, 0.5, 2 + np.sqrt(2)
    exact = 2 * r * area + np.pi * r**2 / 2 * perimeter + 4 / 3 * np.pi * r**3
    assert result.volume == pytest.approx(exact, rel=1e-4)
    lo, hi = np.array([-r, -r, -r]), np.array([1 + r, 1 + r, r])
    points = np.random.default_rng(3).uniform(lo, hi, (20_000, 3))
    p = result.contains(points).mean()
    box = np.prod(hi - lo)
    assert abs(p * box - exact) < 4 * box * np.sqrt(p * (1 - p) / len(points))


BALL_ALONG_A_RAIL = """
name = "sphere-along-a-rail"
[parameters]
theta = [0, "pi"]
phi = [0, "2*pi"]
s = [0, 100]
[entity]
type = "parametric"
point = ["sin(theta)*cos(phi)", "sin(theta)*sin(phi)", "cos(theta)"]
[[motions]]
type = "translation"
offset = ["s", 0, 0]
"""


def test_regions_that_add_a_sliver_of_their_volume_are_left_out_within_the_budget():
    """A unit sphere along 100 of x: its folds phi = pi/2, 3 pi/2 cut three regions, the
    back half (its image the sheared cylinder x + sqrt(1 - r^2) in [0, 100], of volume
    100 pi) and the two quarters of the front, each of which adds only a quarter of the
    front cap and of its dent (2 pi / 3, under 2 % of the half cylinder it sweeps), in a
    part 0.38 thick. They are left out while the budget holds them and ``thin`` is above
    that thickness, never below it; the fine union of the region kept is the back half's
    image."""
    from swept.mesh.solid import union_plan
    from swept.mesh.tessellate import tessellate
    from swept.singular.analysis import analyze

    sweep = swept.loads(BALL_ALONG_A_RAIL)
    analysis = analyze(sweep, 3.0)
    tolerance = 0.01
    patches = [tessellate(s, tolerance, None) for s in analysis.strata]
    plan = union_plan(sweep, analysis, patches, tolerance)
    assert len(plan.boxes) == 3
    quarter = 2 * np.pi / 3
    whole, kept, left = plan.coarse_leaving_out(budget=0.0, thin=1.0)
    assert kept == [0, 1, 2] and left == 0.0
    _, kept, one = plan.coarse_leaving_out(budget=1.5 * quarter, thin=1.0)
    assert len(kept) == 2 and 1 in kept and one == pytest.approx(quarter, rel=0.05)
    _, kept, none = plan.coarse_leaving_out(budget=3 * quarter, thin=0.1)  # lumps 0.38 thick
    assert kept == [0, 1, 2] and none == 0.0
    back, kept, both = plan.coarse_leaving_out(budget=3 * quarter, thin=1.0)
    assert kept == [1] and both == pytest.approx(2 * quarter, rel=0.05)
    assert whole.volume - back.volume == pytest.approx(both, rel=1e-6)
    assert plan.union(False, kept).volume == pytest.approx(100 * np.pi, rel=5e-3)
    assert plan.union(False).volume == pytest.approx(100 * np.pi + 2 * quarter, rel=5e-3)


def test_regions_of_a_sweep_that_overlap_are_left_out_only_where_they_add_slivers():
    """The rail's regions overlap, but not heavily (their volumes add up to 1.5 times
    what their box holds, under OVERLAP): all are united, nothing is left out. A solid
    cylinder tumbled 1.5 turns across its axis has 17 regions, 8
    on one image: those that add only slivers are left out, and the volume keeps its
    closed form (a solid of revolution about x, pi (4 a^3 / 3 + a h^2 / 2)) within its
    error, certified."""
    from swept.mesh.solid import union_plan
    from swept.mesh.tessellate import tessellate
    from swept.singular.analysis import analyze

    sweep = swept.loads(BALL_ALONG_A_RAIL)
    analysis = analyze(sweep, 3.0)
    patches = [tessellate(s, 0.01, None) for s in analysis.strata]
    pair, left = union_plan(sweep, analysis, patches, 0.01).pair_leaving_out(thin=1.0)
    assert left == 0.0
    assert pair.fine.volume == pytest.approx(100 * np.pi + 4 * np.pi / 3, rel=5e-3)
    tumbled = swept.load(DIRECTORY / "truths" / "implicit_cylinder_tumbled.toml")
    result = swept.solve(tumbled, tolerance=1e-2)
    assert any("which overlap, left out" in note for note in result.notes)
    a, h = 0.5, 2.0
    exact = np.pi * (4 * a**3 / 3 + a * h**2 / 2)
    assert abs(result.volume - exact) <= result.solid.volume_error
    assert result.certified


SPHERE_SCREWED_TWICE = """
name = "sphere-screwed-twice"
[parameters]
theta = [0, "pi"]
phi = [0, "2*pi"]
v = [0, "4*pi"]
[entity]
type = "parametric"
point = ["3/2 + sin(theta)*cos(phi)/2", "sin(theta)*sin(phi)/2", "cos(theta)/2"]
[[motions]]
type = "screw"
axis = [0, 0, 1]
angle = "v"
pitch = "1/10"
"""


def test_every_region_covers_its_image_once_even_near_the_ends_of_its_range():
    """A sphere of radius 1/2 under a screw rising 0.63 a turn: a turn's end overlaps its
    start, covering points twice only near the ends of the turn's range. Probed from a
    fifth of the way in, such a region passed as one-to-one, and united without the
    others that cover those points its mesh overlapped itself (winding number 2). Each
    region's boundary must wrap the images of a dense lattice of it at most once."""
    from swept.mesh.solid import box_surface, union_plan
    from swept.mesh.tessellate import tessellate
    from swept.mesh.winding import winding_numbers
    from swept.singular.analysis import analyze

    sweep = swept.loads(SPHERE_SCREWED_TWICE)
    analysis = analyze(sweep, 3.0)
    patches = [tessellate(s, 0.01, None) for s in analysis.strata]
    plan = union_plan(sweep, analysis, patches, 0.01)
    t = np.linspace(0.01, 0.99, 12)
    unit = np.stack(np.meshgrid(t, t, t, indexing="ij"), -1).reshape(-1, 3)
    for box in plan.boxes:
        q, triangles = box_surface(box, (33, 33, 33))
        points = sweep.evaluate(box.points(unit))
        winding = winding_numbers(sweep.evaluate(q), triangles, points)
        assert np.abs(winding).max() < 1.5, box
