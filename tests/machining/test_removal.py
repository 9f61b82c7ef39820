"""What a program removes, against closed forms: a slot, an arc, a helix, a careless rapid;
the same union on a LocalCluster of two dask workers."""

from __future__ import annotations

import math

import manifold3d
import numpy as np
import pytest

from swept.machining.cutter import Cutter
from swept.machining.gcode import parse_gcode
from swept.machining.job import Machining, Stock
from swept.machining.removal import _runs, inside_program, level_run_solid, machine, move_solid
from swept.machining.segment_sweep import planar_arc_sweep_volume

FLAT = Cutter("flat", 6.0, 20.0)
BALL = Cutter("ball", 6.0, 20.0)
SLOT = "G0 X0 Y0 Z5\nG1 Z-2\nG1 X30\nG0 Z5\n"  # plunge, cut, retract
SLOT_VOLUME = (30 * 6 + math.pi * 9) * 2  # the stadium's area times the depth


def job(text: str, cutter: Cutter = FLAT, stock: Stock | None = None) -> Machining:
    return Machining("test", cutter, parse_gcode(text, start=(0.0, 0.0, 5.0)), stock)


STOCK = Stock((-10.0, -10.0, -5.0), (40.0, 10.0, 0.0))


def test_a_flat_slot_removes_its_stadium():
    removal = machine(job(SLOT, stock=STOCK), tolerance=1e-5)
    assert removal.certified
    assert abs(removal.volume - SLOT_VOLUME) <= 1e-5 * SLOT_VOLUME  # inscribed: -4e-6
    assert removal.volume <= SLOT_VOLUME  # every mesh is inscribed in its exact region
    assert abs(removal.volume - SLOT_VOLUME) <= removal.volume_error
    assert removal.part.is_watertight and removal.removed.is_watertight
    assert removal.part.volume + removal.volume == pytest.approx(STOCK.mesh.volume, rel=1e-9)
    (plunge, cut, retract) = removal.by_segment
    assert [plunge[0], cut[0], retract[0]] == [2, 3, 4]
    assert plunge[1] == pytest.approx(math.pi * 9 * 2, rel=1e-4)  # the disc, 2 deep
    assert cut[1] == pytest.approx(30 * 6 * 2, rel=1e-4)  # the rest of the stadium
    assert retract[1] == pytest.approx(0, abs=1e-6)
    assert removal.collisions == ()


def test_a_ball_mill_along_a_quarter_arc_sweeps_its_closed_form():
    text = "G0 X10 Y0 Z0\nG3 X0 Y10 I-10 J0\n"  # about the origin, radius 10, counter-clockwise
    program = parse_gcode(text, start=(10.0, 0.0, 0.0))
    removal = machine(Machining("arc", BALL, program), tolerance=1e-4)
    exact = planar_arc_sweep_volume(BALL, (0, 0, 0), (10, 0, 0), math.pi / 2)
    assert removal.certified
    assert removal.volume == pytest.approx(exact, rel=3e-4)
    assert removal.volume <= exact
    assert abs(removal.volume - exact) <= removal.volume_error


def test_a_helix_is_certified_against_the_membership_of_its_move():
    text = "G2 X8 Y0 Z-3 I-8 J0\n"  # one full clockwise turn about (0, 0), 3 mm down
    program = parse_gcode(text, start=(8.0, 0.0, 0.0))
    (move,) = program.segments
    assert move.angle == pytest.approx(2 * math.pi) and move.advance == pytest.approx(3.0)
    removal = machine(Machining("helix", BALL, program), tolerance=3e-3)
    assert removal.certified and removal.swept.is_watertight
    assert abs(removal.volume - removal.check.estimate) <= removal.volume_error


def test_a_rapid_into_the_stock_is_a_collision_and_a_retract_is_not():
    text = SLOT + "G0 X-5 Y-5\nG0 Z-1\nG0 Z5\n"
    removal = machine(job(text, stock=STOCK), tolerance=1e-4)
    (collision,) = removal.collisions
    assert collision.line == 6  # the plunge to Z-1; the retracts of lines 4 and 7 cut nothing
    assert collision.volume == pytest.approx(math.pi * 9 * 1, rel=2e-2)  # from 4096 points
    assert removal.volume == pytest.approx(SLOT_VOLUME + math.pi * 9, rel=2e-4)


def test_a_program_above_the_stock_removes_nothing():
    removal = machine(job("G0 X0 Y0 Z5\nG1 X30\n", stock=STOCK), tolerance=1e-3)
    assert removal.volume == 0 and removal.certified
    assert any("nothing is removed" in note for note in removal.notes)


def test_the_membership_of_a_program_is_the_union_of_its_moves():
    program = parse_gcode(SLOT, start=(0.0, 0.0, 5.0))
    points = np.array(
        [[15, 2.9, -1.9], [15, 3.1, -1.9], [-2.9, 0, 0], [32.9, 0, 10], [15, 0, -2.1]]
    )
    assert inside_program(points, FLAT, program.segments).tolist() == [
        True,
        False,
        True,
        True,
        False,
    ]


def test_the_unions_on_two_dask_workers_are_the_local_ones():
    pytest.importorskip("dask.distributed")
    text = "".join(f"G1 X{30 * (i % 2)} Y{i * 2}\nG1 Y{i * 2 + 2}\n" for i in range(70))
    local = machine(job("G1 Z-2\n" + text, stock=STOCK), tolerance=1e-3)
    spread = machine(job("G1 Z-2\n" + text, stock=STOCK), tolerance=1e-3, workers=2)
    assert len(local.job.program.segments) > 128  # more than two chunks, so a tree
    assert spread.volume == pytest.approx(local.volume, rel=1e-9)
    assert spread.certified and local.certified


def test_a_flat_slot_cut_in_level_pieces_is_one_extrusion_and_still_its_stadium():
    text = "G0 X0 Y0 Z5\nG1 Z-2\nG1 X10\nG1 X20\nG1 X30\nG0 Z5\n"
    program = parse_gcode(text, start=(0.0, 0.0, 5.0))
    assert [len(run) for run in _runs(FLAT, program.segments)] == [1, 3, 1]
    assert [len(run) for run in _runs(BALL, program.segments)] == [1, 1, 1, 1, 1]
    removal = machine(Machining("slot", FLAT, program, STOCK), tolerance=1e-5)
    assert removal.certified
    assert abs(removal.volume - SLOT_VOLUME) <= 1e-5 * SLOT_VOLUME
    assert removal.volume <= SLOT_VOLUME


def test_a_level_run_sweeps_what_its_hulls_sweep():
    program = parse_gcode("G1 X10 Y3\nG1 X2 Y8\nG1 X12 Y12\nG1 X0 Y0\n", start=(0.0, 0.0, 0.0))
    moves = program.segments
    extruded = level_run_solid(FLAT, moves, 1e-3).volume()
    hulls = [move_solid(FLAT, m, 1e-3) for m in moves]
    united = manifold3d.Manifold.batch_boolean(hulls, manifold3d.OpType.Add).volume()
    assert extruded == pytest.approx(united, rel=1e-6)


def _zigzag(rows: int, z: float = -2.0) -> str:
    return f"G1 Z{z}\n" + "".join(
        f"G1 X{30 * (i % 2)} Y{i * 0.7:.3f}\nG1 Y{i * 0.7 + 0.7:.3f}\n" for i in range(rows)
    )


def test_the_streamed_tree_is_the_level_by_level_tree(monkeypatch):
    """united_locally reduces the tree as the chunks come; with tokens for solids it must
    build exactly the groups of GROUP consecutive solids, level by level, that the dask
    path builds, keeping fewer than GROUP solids waiting on each level."""
    import swept.machining.removal as removal

    alive, most = [0], [0]

    def fake_chunk(cutter, moves, tolerance):
        alive[0] += 1
        most[0] = max(most[0], alive[0])
        return tuple(m.line for m in moves)

    def fake_united(parts, tolerance):
        alive[0] -= len(parts) - 1
        return tuple(parts)

    def level_by_level(pieces, group):
        while len(pieces) > 1:
            pieces = [tuple(pieces[i : i + group]) for i in range(0, len(pieces), group)]
        return pieces[0]

    moves = parse_gcode(_zigzag(60), start=(0.0, 0.0, 5.0)).segments
    monkeypatch.setattr(removal, "chunk_solid", fake_chunk)
    monkeypatch.setattr(removal, "united", fake_united)
    for chunk, group in ((3, 2), (5, 3), (7, 8), (200, 8), (1, 4)):
        monkeypatch.setattr(removal, "CHUNK", chunk)
        monkeypatch.setattr(removal, "GROUP", group)
        alive[0] = most[0] = 0
        leaves = [tuple(m.line for m in part) for part in removal.chunks(moves)]
        tree = removal.united_locally(FLAT, moves, 1e-3, None)
        assert tree == level_by_level(leaves, group)
        depth = math.ceil(math.log(len(leaves), group)) if len(leaves) > 1 else 1
        assert most[0] <= (group - 1) * depth + 1


def test_the_compacted_tree_is_the_flat_union_of_the_moves(monkeypatch):
    """Small chunks and groups (a deep tree, every node compacted) against one batch union
    of every move's solid: the same region (their symmetric difference has no volume) in
    far fewer triangles."""
    import swept.machining.removal as removal

    text = _zigzag(12) + "G1 Z-3\n" + _zigzag(12, -3.0) + "G2 X40 Y8.4 I5 J0\nG0 Z5\n"
    program = parse_gcode(text, start=(0.0, 0.0, 5.0))
    moves = program.segments
    for cutter in (FLAT, BALL):
        flat = manifold3d.Manifold.batch_boolean(
            [move_solid(cutter, m, 6e-3) for m in moves], manifold3d.OpType.Add
        )
        monkeypatch.setattr(removal, "CHUNK", 4)
        monkeypatch.setattr(removal, "GROUP", 3)
        tree = removal._from_arrays(removal.united_locally(cutter, moves, 6e-3, None))
        assert tree.volume() == pytest.approx(flat.volume(), rel=1e-9)
        assert (tree ^ flat).volume() == pytest.approx(flat.volume(), rel=1e-9)
        assert (tree - flat).volume() <= 1e-9 * flat.volume()
        assert (flat - tree).volume() <= 1e-9 * flat.volume()
        if cutter is FLAT:
            assert tree.num_tri() < flat.num_tri() / 2


def test_the_grid_of_inside_program_finds_what_every_move_finds(monkeypatch):
    """inside_program's boxes (program_bounds, the lines' at once) and its grid of the
    points left, rebuilt every few moves, against the plain OR of every move's exact
    membership at every point."""
    import swept.machining.removal as removal

    text = _zigzag(6) + "G2 X40 Y4.2 I5 J0\nG3 X30 Y4.2 Z-1 I-5 J0\nG0 Z5\nG0 X-5\nG1 Z-1\n"
    moves = parse_gcode(text, start=(0.0, 0.0, 5.0)).segments
    for cutter in (FLAT, BALL):
        boxes = removal.program_bounds(cutter, moves)
        for box, move in zip(boxes, moves):
            assert np.allclose(box, removal.move_bounds(cutter, move), rtol=0, atol=1e-12)
        points = np.random.default_rng(3).uniform([-10, -5, -4], [45, 12, 6], (6000, 3))
        plain = np.zeros(len(points), dtype=bool)
        for move in moves:
            plain |= removal.inside_move(points, cutter, move)
        for rebuild in (1, 3, 256):
            monkeypatch.setattr(removal, "REBUILD", rebuild)
            assert np.array_equal(inside_program(points, cutter, moves), plain)
        assert 500 < plain.sum() < 5500
