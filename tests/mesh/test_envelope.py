"""The envelope (grazing-curve) swept solid against the closed forms and the Jacobian path."""

from __future__ import annotations

from math import pi

import numpy as np
import pytest
import sympy as sp
import trimesh

import swept
from cases import CASES
from swept.mesh.envelope import (
    ParametricSurface,
    envelope_solid,
    mesh_surfaces,
    motion_of_sweep,
    section,
    surfaces_of_sweep,
    sweep_envelope,
)
from swept.sde import sweep_field, symbolic_motion
from swept.sde.motion import T

# achieved: capsule 7e-6, ball torus 7e-6, helix 8e-5 (relative, Richardson volume)
EXACT = {"capsule": 5e-5, "ball_torus": 5e-5, "helix": 3e-4}


@pytest.mark.parametrize("name", sorted(EXACT))
def test_closed_forms_and_jacobian_path(name):
    case = CASES[name]
    solid = sweep_envelope(case.sweep())
    assert solid.watertight and solid.components == 1 and solid.voids == 0
    assert abs(solid.volume - case.volume) <= EXACT[name] * case.volume
    assert abs(solid.area - case.area) <= 2e-3 * case.area
    assert abs(solid.mesh_volume - case.volume) <= 1.5 * solid.volume_error + 1e-12
    assert np.allclose(solid.bbox, case.bbox, atol=1e-2 * np.ptp(np.array(case.bbox)))
    jacobian = swept.solve(case.sweep()).solid
    assert abs(solid.volume - jacobian.volume) <= 5e-3 * case.volume
    assert set(solid.describe()) == set(jacobian.describe())


def test_ball_boundary_is_the_upper_face():
    sweep = CASES["capsule"].sweep()
    (face,) = surfaces_of_sweep(sweep)
    boundary = mesh_surfaces([face], 24)
    r = float(sweep.constants["r"])
    assert np.allclose(np.linalg.norm(boundary.vertices, axis=1), r)
    assert np.allclose(boundary.normals, boundary.vertices / r)  # unit, outward


def test_grazing_loop_of_a_translation_is_the_great_circle():
    sweep = CASES["capsule"].sweep()
    boundary = mesh_surfaces(surfaces_of_sweep(sweep), 32)
    cut = section(sweep_field(motion_of_sweep(sweep)), boundary, 0.5, 0.0)
    (loop,) = cut.loops
    assert np.abs(cut.points[loop, 0]).max() < 1e-3 * 0.2
    front = np.unique(cut.front)
    assert np.all(boundary.vertices[front[front < len(boundary.vertices)], 0] > 0)


def test_callable_surface_matches_expressions():
    theta, phi = sp.symbols("theta phi", real=True)
    r = 0.2
    exact = ParametricSurface(
        (r * sp.sin(theta) * sp.cos(phi), r * sp.sin(theta) * sp.sin(phi), r * sp.cos(theta)),
        ((0.0, pi), (0.0, 2 * pi)),
        (theta, phi),
    )

    def ball(u1, u2):
        return r * np.stack([np.sin(u1) * np.cos(u2), np.sin(u1) * np.sin(u2), np.cos(u1)], -1)

    numeric = ParametricSurface(ball, ((0.0, pi), (0.0, 2 * pi)))
    motion = symbolic_motion(sp.eye(3), [sp.Rational(4, 5) * T, 0, 0])
    a, b = envelope_solid(exact, motion, 32), envelope_solid(numeric, motion, 32)
    assert abs(a.volume - b.volume) <= 1e-6 * a.volume
    assert abs(a.volume - CASES["capsule"].volume) <= 1e-4 * a.volume


def test_non_autonomous_motion_is_the_tube_of_the_centre():
    """Rot_z(t^2) Rot_x(2t), xi = (t, sin t, t^3) on a ball: its grazing circle moves over the
    ball, and S(M) is the tube of radius r about the centre's path, pi r^2 L + 4/3 pi r^3
    (Steiner, as r kappa < 1). Achieved: 1.7e-4."""
    motion = symbolic_motion(sp.rot_ccw_axis3(T**2) * sp.rot_ccw_axis1(2 * T), [T, sp.sin(T), T**3])
    centre, r = np.array([0.2, 0.1, 0.0]), 0.15
    theta, phi = sp.symbols("theta phi", real=True)
    sphere = (sp.sin(theta) * sp.cos(phi), sp.sin(theta) * sp.sin(phi), sp.cos(theta))
    ball = ParametricSurface(
        tuple(c + r * e for c, e in zip(centre, sphere, strict=True)),
        ((0.0, pi), (0.0, 2 * pi)),
        (theta, phi),
    )
    times = np.linspace(0.0, 1.0, 4001)
    a, xi = motion.frame(times)
    path = xi + a @ centre
    d1 = np.gradient(path, times, axis=0)
    d2 = np.gradient(d1, times, axis=0)
    speed = np.linalg.norm(d1, axis=1)
    assert r * (np.linalg.norm(np.cross(d1, d2), axis=1) / speed**3).max() < 0.5
    length = np.sum((speed[1:] + speed[:-1]) / 2 * np.diff(times))
    exact = pi * r**2 * length + 4 / 3 * pi * r**3
    solid = envelope_solid(ball, motion)
    assert solid.watertight and solid.components == 1
    assert abs(solid.volume - exact) <= 5e-4 * exact
    boundary = mesh_surfaces([ball], 32)
    field = sweep_field(motion)
    start, end = (section(field, boundary, t, 0.0) for t in (0.0, 1.0))
    planes = [np.linalg.svd(cut.points - centre)[2][-1] for cut in (start, end)]
    assert abs(planes[0] @ planes[1]) < 0.99  # the grazing great circle has turned on M


def test_back_and_forth_and_start_at_rest():
    """x = sin(2 pi t)/2 reverses at t = 1/4, 3/4; x = t^2 starts at rest: both a capsule."""
    ball = trimesh.creation.icosphere(4, radius=0.3)
    exact = pi * 0.3**2 + 4 / 3 * pi * 0.3**3
    for xi in ([sp.sin(2 * sp.pi * T) / 2, 0, 0], [T**2, 0, 0]):
        solid = envelope_solid(ball, symbolic_motion(sp.eye(3), xi))
        assert solid.watertight and solid.components == 1
        assert abs(solid.volume - exact) <= 5e-3 * exact
