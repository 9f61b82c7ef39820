"""Mesh sweeps against volumes known in closed form, each derived by hand here, not by swept:
the unit cube about an edge and about a face-centre axis, translated, screwed about an edge,
an L-shaped block translated into its notch, and keyframed paths."""

from __future__ import annotations

from math import pi, tan

import manifold3d
import numpy as np
import pytest

import swept
from polyhedral.meshes import CUBE, l_block
from swept.polyhedral.job import MeshSweep
from swept.polyhedral.screw import ScrewSegment
from swept.polyhedral.solve import sweep_mesh


def solved(path, tolerance=1e-3):
    result = swept.solve(swept.load(path), tolerance=tolerance)
    assert result.certified, result.check.reason
    assert result.mesh.is_watertight
    return result


@pytest.mark.parametrize("phi", [0.7, pi / 2])
def test_the_cube_about_an_edge_is_one_plus_phi(spec_in, phi):
    """The section normal to the edge: the start square's half below its diagonal, the
    sector of radius sqrt(2) and angle phi swept by the diagonal, the end square's other
    half: 1/2 + phi + 1/2 (the pieces do not overlap for phi <= pi/2)."""
    path = spec_in(
        f'[parameters]\nt = [0, {phi!r}]\n[[motions]]\ntype = "rotation"\naxis = [0, 0, 1]\n'
        'angle = "t"\n'
    )
    result = solved(path, 1e-5)
    assert result.volume == pytest.approx(1 + phi, rel=1e-6)
    assert result.solid.volume_error < 1e-4 * result.volume


def test_the_cube_about_its_face_axis(spec_in):
    """Turned by phi about the axis through two face centres: per quarter, a corner's
    sector (angle phi, radius 1/sqrt 2) and two triangles cut where the first and last
    squares' edges cross, at half the angle: 1 + phi - tan(phi / 2)."""
    phi = pi / 3
    path = spec_in(
        f'[parameters]\nt = [0, {phi!r}]\n[[motions]]\ntype = "rotation"\naxis = [0, 0, 1]\n'
        'origin = [0.5, 0.5, 0]\nangle = "t"\n'
    )
    result = solved(path, 1e-5)
    assert result.volume == pytest.approx(1 + phi - tan(phi / 2), rel=1e-6)


@pytest.mark.parametrize("offset", [(0.3, -0.5, 0.7), (0.0, 0.0, -2.0), (1.5, 2.5, 0.0)])
def test_the_cube_translated_is_its_minkowski_sum_with_the_segment(spec_in, offset):
    """K + [0, d] for the unit cube: V(K) + |d| times the shadow of K on the plane normal
    to d, which is |d_x| + |d_y| + |d_z| over |d|: 1 + |d_x| + |d_y| + |d_z|. Exact: the
    pieces are prisms, with no time grid."""
    dx, dy, dz = offset
    path = spec_in(
        f'[parameters]\ns = [0, 1]\n[[motions]]\ntype = "translation"\n'
        f'offset = ["{dx}*s", "{dy}*s", "{dz}*s"]\n'
    )
    result = solved(path)
    assert result.exact and result.steps == 1
    assert result.volume == pytest.approx(1 + abs(dx) + abs(dy) + abs(dz), rel=1e-12)
    assert result.solid.volume_error == 0


def test_the_cube_screwed_about_an_edge(spec_in):
    """Turned by phi <= pi/2 about its vertical edge while rising h: the slice at height z
    holds the squares of the times t with z - h t in [0, 1], an interval of length L(z),
    so its area is 1 + phi L(z); z runs over [0, 1 + h] and the integral of L is 1 (each
    time's cube is 1 high): V = 1 + h + phi."""
    phi, rise = 1.2, 0.8
    path = spec_in(
        f'[parameters]\nt = [0, {phi!r}]\n[[motions]]\ntype = "screw"\naxis = [0, 0, 1]\n'
        f'angle = "t"\npitch = {rise / phi!r}\n'
    )
    result = solved(path, 1e-5)
    assert result.job.motion == "screw"
    assert result.volume == pytest.approx(1 + rise + phi, rel=1e-6)


def test_an_l_block_translated_into_its_notch(spec_in):
    """The L (the union of A = [0, 2] x [0, 1] and B = [0, 1] x [0, 2], 1 high) moved by
    d = (a, -b, 0), a = 0.5, b = 0.75, |d| = D. Along each line parallel to d the sweep
    adds D beyond the L plus every gap up to D: the shadow of the L across d is
    max(2b + a, 2a + b) / D wide, so D times it is 2; the gaps are the lines that leave B
    through x = 1 at height 1 + s (s <= 1) and meet A's top after (s / b) D, so they add
    a * integral of min(s / b, 1) over [0, 1] = 0.5 (0.375 + 0.25) = 0.3125. V = 3 + 2 +
    0.3125 (the area, times the height 1)."""
    path = spec_in(
        '[parameters]\ns = [0, 1]\n[[motions]]\ntype = "translation"\n'
        'offset = ["0.5*s", "-0.75*s", 0]\n',
        l_block(),
    )
    result = solved(path)
    assert result.volume == pytest.approx(5.3125, rel=1e-12)


def test_an_l_block_translated_obliquely_is_the_union_of_its_boxes_hulls(spec_in):
    """A tilted d too: the sweep of A ∪ B is the union of the convex hulls of each box and
    its copy moved by d (manifold3d's hull and union, not swept's pieces)."""
    d = (0.5, -0.75, 0.4)
    path = spec_in(
        '[parameters]\ns = [0, 1]\n[[motions]]\ntype = "translation"\n'
        f'offset = ["{d[0]}*s", "{d[1]}*s", "{d[2]}*s"]\n',
        l_block(),
    )
    boxes = [manifold3d.Manifold.cube((2.0, 1.0, 1.0)), manifold3d.Manifold.cube((1.0, 2.0, 1.0))]
    hulls = [manifold3d.Manifold.batch_hull([b, b.translate(d)]) for b in boxes]
    expected = (hulls[0] + hulls[1]).volume()
    assert solved(path).volume == pytest.approx(expected, rel=1e-9)


def keyframes(folder, rows: list[tuple[float, ...]]) -> None:
    lines = ["t,x,y,z,rx,ry,rz"] + [",".join(repr(float(v)) for v in row) for row in rows]
    (folder / "path.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")


KEYFRAMES = '[[motions]]\ntype = "keyframes"\nfile = "path.csv"\n'


def test_two_translations_at_right_angles(spec_in, tmp_path):
    """Keyframes at 0, (dx, 0, 0), (dx, dy, 0): the union of the boxes [0, 1 + dx] x [0, 1]
    x [0, 1] and [dx, 1 + dx] x [0, 1 + dy] x [0, 1], which meet in the middle cube:
    (1 + dx) + (1 + dy) - 1."""
    dx, dy = 0.6, 0.45
    keyframes(tmp_path, [(0, 0, 0, 0, 0, 0, 0), (1, dx, 0, 0, 0, 0, 0), (2, dx, dy, 0, 0, 0, 0)])
    result = solved(spec_in(KEYFRAMES))
    assert len(result.job.segments) == 2 and result.exact
    assert result.volume == pytest.approx(1 + dx + dy, rel=1e-12)


def test_a_rise_then_a_turn_about_an_edge(spec_in, tmp_path):
    """Keyframes: up by dz, then turned by phi about the vertical edge through (1, 1) (the
    pose R_z(phi), x = (0, 0, dz) + (I - R)(1, 1, 0)). The screw between the last two is that
    rotation (Chasles, no advance): its sweep is the edge case's section (area 1 + phi)
    times [dz, dz + 1], which meets the rise's box [0, 1]^2 x [0, 1 + dz] in the raised
    cube: (1 + dz) + (1 + phi) - 1."""
    dz, phi = 0.5, 1.1
    c, s = np.cos(phi), np.sin(phi)
    turn = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    x = np.array([0.0, 0.0, dz]) + (np.eye(3) - turn) @ [1.0, 1.0, 0.0]
    keyframes(tmp_path, [(0, 0, 0, 0, 0, 0, 0), (1, 0, 0, dz, 0, 0, 0), (2, *x, 0, 0, phi)])
    result = solved(spec_in(KEYFRAMES), 1e-5)
    second = result.job.segments[1]
    assert second.angle == pytest.approx(phi) and abs(second.advance) < 1e-12
    assert result.volume == pytest.approx(1 + dz + phi, rel=1e-6)


def test_keyframes_of_one_rotation_are_one_segment(spec_in, tmp_path):
    """Four keyframes a quarter of phi apart about the cube's edge continue one screw: they
    are joined into the rotation by phi, swept on the same grid as the spec's rotation,
    and come out as it does, 1 + phi."""
    phi = 1.0
    keyframes(tmp_path, [(k, 0, 0, 0, 0, 0, k * phi / 4) for k in range(5)])
    result = solved(spec_in(KEYFRAMES), 1e-5)
    rotation = spec_in(
        f'[parameters]\nt = [0, {phi!r}]\n[[motions]]\ntype = "rotation"\naxis = [0, 0, 1]\n'
        'angle = "t"\n'
    )
    assert len(result.job.segments) == 4
    assert result.steps == solved(rotation, 1e-5).steps
    assert result.volume == pytest.approx(1 + phi, rel=1e-6)


def test_many_uneven_turns_about_an_edge_in_one_step_each():
    """48 turns of uneven angles (no two one screw) about the cube's edge, 1 rad in all:
    each short enough for one step, so there is one grid and no extrapolation. Every
    vertex is on the exact arcs and the sector is convex, so the volume is under 1 + 1 by
    at most what one chord per turn loses, r^2 (theta - sin theta) / 2 each, which the
    stated error (the solid's area times the largest sagitta) must hold."""
    angles = np.linspace(1.0, 2.0, 48)
    angles /= angles.sum()
    starts = np.concatenate([[0.0], np.cumsum(angles)[:-1]])
    segments = []
    for start, angle in zip(starts, angles):
        c, s = np.cos(start), np.sin(start)
        turn = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
        segments.append(ScrewSegment(turn, np.zeros(3), np.array([0, 0, angle]), np.zeros(3)))
    result = sweep_mesh(MeshSweep.of_mesh("edge", CUBE, "cube", segments, "sampled"), 2e-3)
    assert result.certified, result.check.reason
    assert result.steps == 48 and any("in one step each" in note for note in result.notes)
    lost = float(np.sum(angles - np.sin(angles)))  # r^2 = 2
    assert 2.0 - lost <= result.volume < 2.0
    assert lost <= result.solid.volume_error <= result.solid.volume_bound
