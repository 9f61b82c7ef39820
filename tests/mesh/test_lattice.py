"""Graded lattices of the regions' box surfaces (swept.mesh.lattice)."""

import numpy as np
import pytest

from swept.mesh.lattice import (
    every_other,
    graded,
    interval_errors,
    lattice_triangles,
    uniform,
)
from swept.mesh.regions import Region, box_surface

UNIT = Region((0, 1, 2), (0.0, 0.0, 0.0), (1.0, 1.0, 1.0), (0.0, 0.0, 0.0))


def step(q: np.ndarray) -> np.ndarray:
    """x = (a, b, c + tanh(40 (a - 0.7)) / 4): flat but for a steep step in a near 0.7."""
    a, b, c = q[:, 0], q[:, 1], q[:, 2]
    return np.stack([a, b, c + np.tanh(40 * (a - 0.7)) / 4], -1)


def test_interval_errors_of_a_parabola_are_a_quarter_of_the_step_squared():
    """x = (a^2, b, c) on a lattice of unequal steps along a: the chord of a^2 over [s, t]
    misses its midpoint by (t - s)^2 / 4; along b and c nothing bends."""

    def parabola(q):
        return np.stack([q[:, 0] ** 2, q[:, 1], q[:, 2]], -1)

    lattice = (np.array([0.0, 0.1, 0.5, 1.0]), np.linspace(0, 1, 3), np.linspace(0, 1, 4))
    assert interval_errors(parabola, UNIT, lattice, 0) == pytest.approx(
        np.diff(lattice[0]) ** 2 / 4, abs=1e-15
    )
    assert interval_errors(parabola, UNIT, lattice, 1) == pytest.approx(0, abs=1e-15)


def test_a_graded_lattice_is_fine_at_the_step_coarse_elsewhere_and_meets_the_chord():
    """A uniform grid of 257 points along a meets the chord everywhere, at the step's
    spacing all along a; the graded one meets it on every interval with far fewer points,
    most of them near a = 0.7, never finer than that grid, and the flat axes coarsen."""
    chord = 1e-3
    first = uniform((257, 5, 5))
    assert interval_errors(step, UNIT, first, 0).max() <= chord
    (lattice,) = graded(step, [UNIT], chord, [(257, 5, 5)])
    a = lattice[0]
    # never finer than that grid, but for the rounding up to whole coarse steps (~40)
    assert a[0] == 0 and a[-1] == 1 and np.all(np.diff(a) >= 0.95 / 256)
    assert interval_errors(step, UNIT, lattice, 0).max() <= chord
    assert len(a) < 257 / 3
    near = np.abs(a - 0.7) < 0.15
    assert near.sum() > (~near).sum()
    assert len(lattice[1]) < 5 and len(lattice[2]) < 5


def test_the_coarse_lattice_is_every_other_line_of_the_fine_one():
    """The Richardson pair: each coarse step is exactly two fine steps, ends kept."""
    (fine,) = graded(step, [UNIT], 1e-3, [(129, 5, 9)])
    for f, c in zip(fine, every_other(fine)):
        assert (len(f) - 1) % 2 == 0
        assert np.array_equal(c, f[::2])
        assert c[0] == 0 and c[-1] == 1


def test_boxes_of_one_range_share_the_lattice_of_their_common_wall():
    """Two boxes side by side along c, both spanning a and b in full: their common wall
    c = 0.5 is meshed on the same points from either side (no sliver between them)."""
    lower = Region((0, 1, 2), (0.0, 0.0, 0.0), (1.0, 1.0, 0.5), (0.0, 0.0, 0.0))
    upper = Region((0, 1, 2), (0.0, 0.0, 0.5), (1.0, 1.0, 1.0), (0.0, 0.0, 0.0))
    first, second = graded(step, [lower, upper], 1e-3, [(129, 5, 5), (129, 5, 5)])
    assert np.array_equal(first[0], second[0]) and np.array_equal(first[1], second[1])


def test_boxes_either_side_of_a_mirror_get_mirrored_points():
    """x = (|a|, b, c + tanh(40 (|a| - 0.7)) / 4) on a in [-1, 0] and [0, 1]: the two
    images coincide, so the two grids along a are mirror images (a grid marched from
    -1 crossed its mirror everywhere, and the union meshed one surface twice over)."""

    def mirrored(q):
        return step(np.column_stack([np.abs(q[:, 0]), q[:, 1:]]))

    left = Region((0, 1, 2), (-1.0, 0.0, 0.0), (0.0, 1.0, 1.0), (0.0, 0.0, 0.0))
    right = Region((0, 1, 2), (0.0, 0.0, 0.0), (1.0, 1.0, 1.0), (0.0, 0.0, 0.0))
    first, second = graded(mirrored, [left, right], 1e-3, [(257, 5, 5), (257, 5, 5)])
    a_left, a_right = first[0] - 1, second[0]  # the parameter a itself
    assert len(a_right) < 257 / 3
    assert a_left == pytest.approx(-a_right[::-1], abs=1e-12)
    assert interval_errors(mirrored, right, second, 0).max() <= 1e-3


def test_a_box_surface_on_a_graded_lattice_is_closed_outward_and_counted():
    """Every directed edge once, a signed volume of +1 on the unit cube, and as many
    triangles as lattice_triangles says."""
    lattice = (np.array([0.0, 0.2, 0.25, 1.0]), np.array([0.0, 0.9, 1.0]), np.linspace(0, 1, 4))
    q, triangles = box_surface(UNIT, lattice)
    edges = np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    directed = {tuple(e) for e in edges}
    assert len(directed) == len(edges) and all((j, i) in directed for i, j in directed)
    a, b, c = (q[triangles[:, k]] for k in range(3))
    assert np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6 == pytest.approx(1.0)
    assert len(triangles) == lattice_triangles(lattice) == lattice_triangles(uniform((4, 3, 4)))
