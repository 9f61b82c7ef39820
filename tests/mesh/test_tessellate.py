"""Tessellation: vertices on the exact surface, chordal error under the tolerance."""

import numpy as np
import pytest
import sympy as sp

from swept import examples
from swept.mesh.tessellate import chordal_errors, grid_patch, tessellate


@pytest.mark.parametrize("name", examples.names("sweep"))
def test_vertices_satisfy_the_closed_form(solve_example, name):
    """Each vertex equals the stratum's closed-form point at its parameters, to 1e-9."""
    r = solve_example(name)
    for stratum, patch in zip(r.strata, r.patches, strict=True):
        if not stratum.closed_form:
            continue
        closed = sp.lambdify(stratum.free, list(stratum.point), modules="numpy")
        columns = [r.sweep.symbols.index(s) for s in stratum.free]
        uv = patch.parameters[:, columns]
        exact = np.stack(np.broadcast_arrays(*closed(*uv.T)), -1)
        scale = max(1.0, np.abs(patch.vertices).max())
        assert np.abs(exact - patch.vertices).max() <= 1e-9 * scale, stratum


def test_refinement_meets_the_tolerance(solve_example):
    r = solve_example("torus")
    for stratum in r.strata:
        patch = tessellate(stratum, 1e-3)
        nu = len(np.unique(patch.parameters[:, r.sweep.symbols.index(stratum.free[0])]))
        nv = len(np.unique(patch.parameters[:, r.sweep.symbols.index(stratum.free[1])]))
        assert max(chordal_errors(stratum, nu, nv)) <= 1e-3


def test_torus_surface_area_converges(solve_example):
    """The r = a stratum is the torus surface, area 4 pi^2 R a; error falls as h^2."""
    r = solve_example("torus")
    (surface,) = [s for s in r.strata if s.fixed == {sp.Symbol("r", real=True): 1}]
    exact = 4 * np.pi**2 * 3 * 1
    errors = [abs(grid_patch(surface, n, n).area - exact) / exact for n in (17, 33, 65, 129)]
    assert errors[-1] < 5e-4
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert (orders > 1.8).all()


def test_fixed_resolution(solve_example):
    stratum = solve_example("torus").strata[0]
    patch = tessellate(stratum, 1.0, resolution=5)
    assert len(patch.faces) == 2 * 4 * 4
