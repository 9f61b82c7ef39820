"""The box decomposition of constrained domains: phi maps the box onto D, exactly."""

import math
from fractions import Fraction

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from swept.errors import DomainError
from swept.model import Constraint, Parameter, decompose

x, y, z, s = (sp.Symbol(n, real=True) for n in "xyzs")


def box(*bounds):
    names = "xyzs"
    return tuple(
        Parameter(names[i], sp.sympify(lo), sp.sympify(hi)) for i, (lo, hi) in enumerate(bounds)
    )


def image_volume(domain, n=24):
    """The integral of |det d phi| over the box (Gauss-Legendre): the volume of phi(box)."""
    symbols = [p.symbol for p in domain.parameters]
    originals = [p.symbol for p in domain.original]
    phi = sp.Matrix([domain.substitution.get(q, q) for q in originals])
    det = sp.lambdify(symbols, phi.jacobian(symbols).det(), "numpy")
    nodes, weights = np.polynomial.legendre.leggauss(n)
    grids, w = [], np.ones(())
    for p in domain.parameters:
        lo, hi = p.bounds
        grids.append((lo + hi) / 2 + (hi - lo) / 2 * nodes)
        w = np.multiply.outer(w, weights * (hi - lo) / 2)
    mesh = np.meshgrid(*grids, indexing="ij")
    return float(np.sum(np.abs(np.broadcast_to(det(*mesh), w.shape)) * w))


def test_a_ball_becomes_a_trigonometric_polynomial():
    domain = decompose(box((-1, 1), (-1, 1), (-1, 1)), (Constraint(x**2 + y**2 + z**2, None, 1),))
    a, b, c = (p.symbol for p in domain.parameters)
    assert [p.name for p in domain.parameters] == ["phi_x", "phi_y", "phi_z"]
    assert domain.substitution == {
        x: sp.sin(a),
        y: sp.cos(a) * sp.sin(b),
        z: sp.cos(a) * sp.cos(b) * sp.sin(c),
    }
    # each limit of phi_z lies on the sphere
    assert {str(limit) for limit in domain.limits[c][1]} == {"x**2 + y**2 + z**2 = 1"}


@settings(max_examples=25, deadline=None)
@given(
    axes=st.tuples(*[st.fractions(1, 3, max_denominator=8)] * 3),
    centre=st.tuples(*[st.fractions(-1, 1, max_denominator=8)] * 3),
    cut=st.fractions(0, Fraction(9, 10), max_denominator=10),
)
def test_an_ellipsoid_cap_maps_onto_itself(axes, centre, cut):
    """{((u - c)/a)^2 <= 1, z >= cz + h az}: phi(box) lies in D and has D's volume
    pi a b c (2/3 - h + h^3/3), so it covers D (the map is one-to-one inside)."""
    a = [sp.Rational(v.numerator, v.denominator) for v in axes]
    c = [sp.Rational(v.numerator, v.denominator) for v in centre]
    h = sp.Rational(cut.numerator, cut.denominator)
    ellipsoid = sum(((u - ci) / ai) ** 2 for u, ci, ai in zip((x, y, z), c, a))
    constraints = (Constraint(ellipsoid, None, 1), Constraint(z, c[2] + h * a[2], None))
    domain = decompose(box(*[(ci - ai - 1, ci + ai + 1) for ci, ai in zip(c, a)]), constraints)
    rng = np.random.default_rng(0)
    lower = [p.bounds[0] for p in domain.parameters]
    upper = [p.bounds[1] for p in domain.parameters]
    q = domain.original_values(rng.uniform(lower, upper, (5000, 3)))
    assert domain.violation(q).max() < 1e-9
    hf = float(h)
    exact = math.pi * math.prod(map(float, a)) * (2 / 3 - hf + hf**3 / 3)
    assert image_volume(domain) == pytest.approx(exact, rel=1e-6)


def test_a_triangle_and_a_constraint_on_a_motion_parameter():
    domain = decompose(box((0, 1), (0, 1), (0, 1)), (Constraint(x + y, None, 1),))
    assert domain.substitution == {y: sp.expand(domain.parameters[1].symbol * (1 - x))}
    assert image_volume(domain) == pytest.approx(0.5)
    moving = decompose(
        box((-2, 2), (-2, 2), (-2, 2), (0, 1)), (Constraint((x - s) ** 2 + y**2 + z**2, None, 1),)
    )
    assert moving.substitution[x] == s + sp.sin(moving.parameters[0].symbol)


@pytest.mark.parametrize("cross", [0, 1])
def test_a_shell_with_a_hole_takes_radius_and_angles(cross):
    """lo <= f <= hi, f = m + (u - c)^T M (u - c) positive definite: the shell between two
    ellipsoids, volume 4 pi / 3 ((hi - m)^(3/2) - (lo - m)^(3/2)) / sqrt(det M)."""
    f = (x - 1) ** 2 + 2 * y**2 + 3 * z**2 + cross * x * y
    domain = decompose(box((-5, 5), (-5, 5), (-5, 5)), (Constraint(f, 1, 4),))
    assert [p.name for p in domain.parameters] == ["rho_xyz", "theta_xyz", "phi_xyz"]
    hessian = np.array(sp.hessian(f, (x, y, z)), dtype=float)
    centre = np.linalg.solve(hessian, [2, 0, 0])
    m = float(f.subs(dict(zip((x, y, z), centre))))
    exact = (
        4 * math.pi / 3 * ((4 - m) ** 1.5 - (1 - m) ** 1.5) / math.sqrt(np.linalg.det(hessian / 2))
    )
    assert image_volume(domain) == pytest.approx(exact, rel=1e-9)
    pipe = decompose(box((-2, 2), (-2, 2), (0, 1)), (Constraint(x**2 + y**2, 1, 4),))
    assert pipe.substitution == {
        x: pipe.parameters[0].symbol * sp.cos(pipe.parameters[1].symbol),
        y: pipe.parameters[0].symbol * sp.sin(pipe.parameters[1].symbol),
    }
    assert image_volume(pipe) == pytest.approx(3 * math.pi, rel=1e-9)


def test_roots_and_absolute_values_are_written_as_polynomials():
    ball = decompose(
        box((-1, 1), (-1, 1), (-1, 1)), (Constraint(sp.sqrt(x**2 + y**2 + z**2), None, 1),)
    )
    assert ball.constraints[0].f == x**2 + y**2 + z**2 and ball.constraints[0].upper == 1
    slab = decompose(box((-0.5, 0.5), (-2, 2), (-2, 2)), (Constraint(sp.Abs(x + y), None, 1),))
    assert image_volume(slab) == pytest.approx(8, rel=1e-9)


def test_a_box_that_cuts_the_solid_is_named():
    """A ball cut by its variable box: the box becomes a bound where it can (z in [-1/2, 1])
    and is named where it crosses a constraint's bound in every order."""
    cut = decompose(box((-1, 1), (-1, 1), (-0.5, 1)), (Constraint(x**2 + y**2 + z**2, None, 1),))
    exact = math.pi * (1 * (1 + 0.5) - (1 - (-0.5) ** 3) / 3)
    assert image_volume(cut) == pytest.approx(exact, rel=1e-9)
    with pytest.raises(DomainError, match="crosses parameters.z inside the domain: widen"):
        decompose(box(*[("-9/10", "9/10")] * 3), (Constraint(x**2 + y**2 + z**2, None, 1),))


@pytest.mark.parametrize("scale", [1e-5, 1e-2, 1.0, 1e3])
def test_decisions_are_relative_to_the_domain_size(scale):
    """A ball of radius r in a box of side 2r, and a ball of radius r/100 in the same box:
    nothing is dropped as redundant or declared empty because the numbers are small."""
    r = sp.Rational(scale).limit_denominator(10**8) if scale < 1 else sp.Integer(int(scale))
    ball = Constraint(x**2 + y**2 + z**2, None, r**2)
    fitted = decompose(box(*[(-r, r)] * 3), (ball,))
    assert image_volume(fitted) == pytest.approx(4 / 3 * math.pi * float(r) ** 3, rel=1e-9)
    small = Constraint(x**2 + y**2 + z**2, None, (r / 100) ** 2)
    loose = decompose(box(*[(-r, r)] * 3), (small,))
    assert image_volume(loose) == pytest.approx(4 / 3 * math.pi * float(r / 100) ** 3, rel=1e-9)


def test_a_paraboloid_takes_the_root_of_its_height():
    domain = decompose(box((-1, 1), (-1, 1), (0, 1)), (Constraint(x**2 + y**2 - z, None, 0),))
    tau = domain.parameters[2].symbol
    assert domain.substitution[z] == tau**2
    assert image_volume(domain) == pytest.approx(math.pi / 2, rel=1e-9)


def test_an_oblique_plane_cut_is_turned_into_a_bound():
    """Ball cut by x + y + z <= 1/2: the bounds cross in every order of x, y, z, but in a
    frame whose last axis is the plane's normal it is a cap z' <= sqrt(3)/6: volume
    pi (2/3 + d - d^3/3); the limits are written back in x, y, z."""
    plane = Constraint(x + y + z, None, sp.Rational(1, 2))
    domain = decompose(box(*[(-1, 1)] * 3), (Constraint(x**2 + y**2 + z**2, None, 1), plane))
    d = 0.5 / math.sqrt(3)
    assert image_volume(domain) == pytest.approx(math.pi * (2 / 3 + d - d**3 / 3), rel=1e-9)
    top = domain.limits[domain.parameters[2].symbol][1]
    assert {str(limit) for limit in top} == {"x + y + z = 1/2"}


def test_a_cone_keeps_one_side_of_its_hole():
    """x^2 + y^2 <= z^2 with z >= 0 is z >= sqrt(x^2 + y^2): volume pi / 3."""
    domain = decompose(box((-1, 1), (-1, 1), (0, 1)), (Constraint(x**2 + y**2 - z**2, None, 0),))
    assert image_volume(domain, 40) == pytest.approx(math.pi / 3, rel=1e-4)


def test_an_equation_removes_its_variable_on_the_branch_inside_the_bounds():
    surface = Constraint(z**2 + (x**2 + 2 * y**2) / 2, 30, 30)
    domain = decompose(box((0, 4.5), (-2, 2), (0, 6), (0, 2)), (surface,))
    assert [p.name for p in domain.parameters] == ["x", "y", "s"]
    assert domain.substitution[z] == sp.sqrt(30 - x**2 / 2 - y**2)
    with pytest.raises(DomainError, match="two branches"):
        decompose(box((0, 4.5), (-2, 2), (-6, 6), (0, 2)), (surface,))


def test_redundant_and_touching_constraints_are_noted_not_used():
    ball = Constraint(x**2 + y**2 + z**2, None, 1, "c[0]")
    bigger = Constraint(x**2 + y**2 + z**2, None, 4, "c[1]")
    tangent = Constraint(z, None, 1, "c[2]")
    domain = decompose(box((-2, 2), (-2, 2), (-2, 2)), (ball, bigger, tangent))
    assert image_volume(domain) == pytest.approx(4 / 3 * math.pi)
    assert [note.split(":")[0] for note in domain.notes] == ["c[1]", "c[2]"]


@pytest.mark.parametrize(
    "constraints, message",
    [
        (
            (Constraint(x**2 + y**2 + z**2, None, 1, "c[0]"), Constraint(z, 3, None, "c[1]")),
            "the constraints leave the domain empty",
        ),
        (
            (
                Constraint((x - 1) ** 2 + y**2 + z**2, None, 1, "c[0]"),
                Constraint((x + 1) ** 2 + y**2 + z**2, None, 1, "c[1]"),
            ),
            "no interior: the constraints meet only near x = 0",
        ),
        (
            (Constraint(x**2 + y**2 + z**2, 1, 4, "c[0]"), Constraint(z, 0, None, "c[1]")),
            "outside an interval \\(a hole\\)",
        ),
        ((Constraint(sp.sqrt(x**2 + y**2 + z**4), None, 1, "c[0]"),), "degree 4 in z"),
        ((Constraint(sp.sin(x) + sp.sin(y) + z**3, None, 1, "c[0]"),), "degree 3 in z"),
        (
            (Constraint(z - x**2, -1, None, "c[0]"), Constraint(z + x**2, 1, None, "c[1]")),
            "the lower bounds that c\\[0\\] and c\\[1\\] put on z cross",
        ),
        ((Constraint(x, 2, 1, "c[0]"),), "lower limit 2 is above upper limit 1"),
        ((Constraint(x - y, 0, 0, "c[0]"),), "leave 2 free parameter"),
    ],
)
def test_bad_domains_are_one_clear_error(constraints, message):
    with pytest.raises(DomainError, match=message):
        decompose(box((-2, 2), (-2, 2), (-2, 2)), constraints)
