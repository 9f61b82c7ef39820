"""Shared motions for the sde tests: the paper's examples and closed-form screws."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from scipy.spatial.transform import Rotation

from swept.sde import callable_motion, symbolic_motion
from swept.sde.motion import T
from swept.sde.rotations import hat


@pytest.fixture
def paper_example():
    """sigma_t(x) = t (1, 0) + Rot(t) x, the paper's non-autonomous planar sweep."""
    return symbolic_motion(sp.rot_ccw_axis3(T)[:2, :2], [T, 0])


def screw_motion(w: np.ndarray, point: np.ndarray, advance: float):
    """sigma_t(x) = p + exp(t[w]x)(x - p) + t h u: the exact twist about p along u = w/|w|."""
    w, point = np.asarray(w, float), np.asarray(point, float)
    u = w / np.linalg.norm(w)
    big_b = hat(w)

    def a(t):
        return Rotation.from_rotvec(np.outer(np.atleast_1d(t), w)).as_matrix()

    def xi(t):
        t = np.atleast_1d(t)
        return point - a(t) @ point + np.outer(t, advance * u)

    def da(t):
        return big_b @ a(t)

    def dxi(t):
        return -(big_b @ a(t)) @ point + advance * u

    return callable_motion(a, xi, dxi, da, vectorized=True)


@pytest.fixture(scope="session")
def make_screw():
    """The factory of exact twists (session-scoped, so hypothesis tests may use it)."""
    return screw_motion


@pytest.fixture
def twist():
    """A symbolic twist: 2 pi rad about the z-parallel line through (1, 0, 0), pitch 3/10."""
    p = sp.Matrix([1, 0, 0])
    a = sp.rot_ccw_axis3(2 * sp.pi * T)
    return symbolic_motion(a, p - a * p + sp.Matrix([0, 0, sp.Rational(3, 10) * 2 * sp.pi * T]))


@pytest.fixture
def general():
    """A non-autonomous 3-D motion: Rot_z(t^2) Rot_x(2t), xi = (t, sin t, t^3)."""
    return symbolic_motion(sp.rot_ccw_axis3(T**2) * sp.rot_ccw_axis1(2 * T), [T, sp.sin(T), T**3])
