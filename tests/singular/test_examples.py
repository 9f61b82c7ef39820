"""Each built-in example finds the strata the papers and the geometry say it must."""

import numpy as np
import pytest
import sympy as sp

from swept import examples
from swept.singular.verify import rank_check

pi = sp.pi


def find(result, kind, **fixed):
    """The strata of ``kind`` whose fixed values (or merged alternatives) include ``fixed``."""
    want = {sp.Symbol(k, real=True): sp.sympify(v) for k, v in fixed.items()}

    def matches(values):
        return all(k in values and sp.simplify(values[k] - v) == 0 for k, v in want.items())

    return [
        s
        for s in result.strata
        if s.kind == kind and (matches(s.fixed) or any(matches(a) for a in s.also))
    ]


def free_names(stratum):
    return [str(s) for s in stratum.free]


def test_paper_rotated_surface(solve_example):
    r = solve_example("paper-rotated-surface")
    (interior,) = find(r, "interior", q2=0)
    assert free_names(interior) == ["q1", "q4"]
    assert [s.kind for s in r.strata].count("interior") == 1
    # the limit sets p1..p7: q1, q2 and q4 at their limits (q4 = 0 and q4 = 2 coincide)
    for fixed in ({"q1": 0}, {"q1": sp.Rational(9, 2)}, {"q2": -2}, {"q2": 2}, {"q4": 0}):
        assert len(find(r, "face", **fixed)) == 1, fixed
    (rotation_ends,) = find(r, "face", q4=0)
    assert find(r, "face", q4=2) == [rotation_ends]


def test_paper_robot_rrprr(solve_example):
    r = solve_example("paper-robot-rrprr")
    (interior,) = find(r, "interior", q2=0, q4=pi / 2, q5=0)
    assert free_names(interior) == ["q1", "d"]
    assert find(r, "interior", q2=0, q4=-pi / 2, q5=0) == [interior]
    for q5 in (pi / 2, -pi / 2):
        (mixed,) = find(r, "mixed", q2=0, q4=0, q5=q5)
        assert free_names(mixed) == ["q1", "d"]


def test_torus(solve_example):
    r = solve_example("torus")
    assert len(find(r, "face", r=1)) == 1
    assert find(r, "face", v=0) == find(r, "face", v=2 * pi) != []
    assert find(r, "face", t=0) == find(r, "face", t=2 * pi) != []
    assert find(r, "face", r=0) == []  # the core circle: a curve, dropped
    assert len(r.strata) == 3


def test_capsule(solve_example):
    r = solve_example("capsule")
    rho = sp.Rational(1, 5)
    for phi in (pi / 2, 3 * pi / 2):  # the cylinder: the envelope of the sphere
        (side,) = find(r, "mixed", rho=rho, phi=phi)
        assert free_names(side) == ["theta", "s"]
    for s in (0, sp.Rational(4, 5)):  # the sphere at both ends
        assert len(find(r, "face", rho=rho, s=s)) == 1


def test_cube_edge_rotation(solve_example):
    r = solve_example("cube-edge-rotation")
    assert all(s.kind == "face" for s in r.strata)
    # the cube at both ends, and each edge not on the axis swept
    assert len(find(r, "face", u1=1, phi=0)) == len(find(r, "face", u1=1, phi=pi / 2)) == 1
    assert len(find(r, "face", u1=1, u2=1)) == 1
    assert find(r, "face", u1=0, u2=0) == []  # the edge on the axis stays a segment


def test_screw_disk(solve_example):
    r = solve_example("screw-disk")
    assert len(find(r, "face", r=1)) == 1  # the screw tube
    assert len(find(r, "face", v=0)) == len(find(r, "face", v=2 * pi)) == 1  # the two end disks


def test_arm_3r(solve_example):
    r = solve_example("arm-3r")
    (elbow,) = find(r, "interior", q3=0)  # the elbow straight: the outer sphere
    assert free_names(elbow) == ["q1", "q2"]


@pytest.mark.parametrize("name", examples.names("sweep"))
def test_rank_cross_check(solve_example, name):
    """On every claimed singular set the numeric Jacobian drops rank; just off it, not."""
    for stratum in solve_example(name).strata:
        if stratum.kind == "face":
            continue
        check = rank_check(stratum)
        assert check.points > 0, stratum
        assert check.on < 1e-8, stratum
        if stratum.solved and "further stratified" not in stratum.condition:
            assert check.off > 1e-6, stratum


@pytest.mark.parametrize("name", examples.names("sweep"))
def test_samples_of_the_solid_lie_in_the_strata_bounding_box(solve_example, name):
    r = solve_example(name)
    vertices = np.concatenate([p.vertices for p in r.patches])
    lo, hi = vertices.min(0), vertices.max(0)
    points = r.sweep.evaluate(r.sweep.sample(20_000, seed=3))
    slack = r.tolerance  # the mesh's chords may cut inside the exact surface by this much
    assert (points >= lo - slack).all() and (points <= hi + slack).all()


@pytest.mark.parametrize("name", examples.names("sweep"))
def test_strata_are_surfaces(solve_example, name):
    for patch in solve_example(name).patches:
        assert len(patch.faces) > 0 and patch.area > 0
