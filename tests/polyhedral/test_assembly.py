"""How the solid is assembled: coplanar parts swept as one piece, pieces cut in time by the
lobe rule, the triangle budget, and random motions that must pass the check."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh
from scipy.spatial.transform import Rotation

from polyhedral.meshes import l_block
from swept.errors import BuildError
from swept.polyhedral.assembly import FULL_TURN, ONE_STEP, build, one_step, plan, sagitta
from swept.polyhedral.job import MeshSweep
from swept.polyhedral.screw import ScrewSegment, screw_between
from swept.polyhedral.solve import sweep_mesh

CUBE = trimesh.creation.box(bounds=[[0, 0, 0], [1, 1, 1]])
STILL = (np.eye(3), np.zeros(3))


def screw(axis, angle, point, advance) -> ScrewSegment:
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    return ScrewSegment(*STILL, angle * axis, np.cross(point, angle * axis) + advance * axis)


def spans(item) -> list[int]:
    single = [levels - 1 for (_, _, levels), (loops, _) in item.pieces.items() for _ in loops]
    return single + [levels - 1 for _, levels, _ in item.regions]


def test_coplanar_parts_are_one_piece():
    """A translated cube: three faces move out, each two triangles, three pieces, each a
    square swept as one polygon (its outline is convex). The L-block's top face is not
    convex: it stays a region of its triangles."""
    shift = ScrewSegment(*STILL, np.zeros(3), np.array([0.3, -0.5, 0.7]))
    item = plan(shift, CUBE, 1, 1e-3)
    assert item.parts.count == 6 and item.count == 3 and not item.regions
    assert [(k, len(loops)) for (k, _, _), (loops, _) in item.pieces.items()] == [(4, 3)]
    item = plan(shift, l_block(), 1, 1e-3)
    assert len(item.regions) == 1 and len(item.regions[0][2]) > 2


def test_a_pure_rotation_past_half_a_turn_is_one_piece_per_part():
    item = plan(screw([0, 0, 1], 5.0, [0.3, 0.2, 0], 0.0), CUBE, 40, 1e-3)
    assert set(spans(item)) == {40}


def test_a_full_turn_is_two_pieces_per_part():
    item = plan(screw([0, 0, 1], 2 * math.pi, [0.3, 0.2, 0], 0.0), CUBE, 40, 1e-3)
    first = int(FULL_TURN / (2 * math.pi) * 40) // 2 * 2
    assert sorted(set(spans(item))) == [40 - first, first]


def test_a_rising_screw_cuts_pieces_at_the_lobe():
    """The cube's top face moves out along a screw about z: A = advance, B = 0 (its normal
    is the axis), so its normal speed never turns: one piece. A tilted face of a turned
    cube has 0 < A < B away from the axis: pieces of at most 2 acos(A / B_min) / angle."""
    angle, advance, steps = 6.0, 1.0, 60
    item = plan(screw([0, 0, 1], angle, [3.0, 0, 0], advance), CUBE, steps, 1e-3)
    assert steps in spans(item)
    turned = CUBE.copy()
    turned.apply_transform(trimesh.transformations.rotation_matrix(0.6, [1, 0, 0]))
    item = plan(screw([0, 0, 1], angle, [4.0, 0, 0], advance), turned, steps, 1e-3)
    assert min(spans(item)) < steps  # some part's lobe is under the segment's turn
    assert all(s % 2 == 0 and s >= 2 for s in spans(item))


def test_parts_swept_past_their_lobe_are_counted():
    """The turned cube's tilted faces on a rising screw have lobes under the turn: on a
    grid of one step their pieces span the whole segment, past the lobe, and are counted
    (the note that the check judges them); on a fine grid none is."""
    turned = CUBE.copy()
    turned.apply_transform(trimesh.transformations.rotation_matrix(0.6, [1, 0, 0]))
    segment = screw([0, 0, 1], 6.0, [4.0, 0, 0], 1.0)
    assert plan(segment, turned, 1, 1e-3).clamped > 0
    assert plan(segment, turned, 60, 1e-3).clamped == 0


def test_one_step_takes_short_turns_only():
    """Short turns about the cube's edge have sagittas under ONE_STEP of the tolerance and
    lobes of a full turn (a pure rotation): one step each; a long one does not."""
    short = [screw([0, 0, 1], angle, [0, 0, 0], 0.0) for angle in (0.01, 0.02)]
    vertices = np.asarray(CUBE.vertices)
    tolerance = max(sagitta(s, vertices) for s in short) / ONE_STEP
    plans = one_step(CUBE, short, tolerance)
    assert plans is not None and [p.intervals for p in plans] == [1, 1]
    assert one_step(CUBE, [screw([0, 0, 1], 1.0, [0, 0, 0], 0.0)], tolerance) is None


def test_a_sweep_over_the_triangle_budget_is_refused():
    segment = screw([0, 0, 1], 1.0, [0, 0, 0], 0.0)
    with pytest.raises(BuildError, match="over the limit of 100"):
        build(CUBE, [segment], 1e-4, max_triangles=100)


def random_segments(seed: int) -> tuple[ScrewSegment, ...]:
    rng = np.random.default_rng(seed)
    if seed == 0:  # a screw about a tilted axis, rising
        return (screw(rng.normal(size=3), 3.0, rng.normal(size=3), 1.5),)
    if seed == 1:  # a pure rotation past half a turn
        return (screw(rng.normal(size=3), 4.5, rng.normal(size=3) / 2, 0.0),)
    turns, places = Rotation.random(3, random_state=seed).as_matrix(), rng.normal(size=(3, 3))
    return tuple(screw_between(turns[i], places[i], turns[i + 1], places[i + 1]) for i in (0, 1))


@pytest.mark.parametrize("seed", range(3))
def test_random_motions_of_a_sphere_pass_the_check(seed):
    job = MeshSweep.of_mesh(
        "ball", trimesh.creation.icosphere(1), "ball", random_segments(seed), "screw"
    )
    result = sweep_mesh(job, 2e-3)
    assert result.certified, result.check.reason
    assert result.check.disagree == 0 and result.mesh.is_watertight
    assert abs(result.volume - result.check.estimate) <= result.solid.volume_bound
