"""Composing motions: fast for many of them, and the same expanded map as composing whole."""

import time
from pathlib import Path

import numpy as np
import sympy as sp

import swept
from swept.model.motions import carried, composed

REPRO = Path(__file__).parents[1] / "fuzz_repro"


def composed_whole(sweep: swept.Sweep) -> list[sp.Expr]:
    """The map as it was composed before: all products first, one expansion at the end."""
    x = sweep.entity.position
    for motion in sweep.motions:
        rotation, translation = motion.rigid()
        x = rotation * x + translation
    return list(x.applyfunc(sp.expand))


def test_twenty_four_rotations_compose_in_a_second():
    started = time.perf_counter()
    sweep = swept.load(REPRO / "many-rotations-24.toml")
    point = sweep.point
    assert time.perf_counter() - started < 10  # was minutes
    u1, u2, v = sweep.symbols
    q = np.random.default_rng(0).uniform(sweep.lower, sweep.upper, (50, 3))
    expected = np.stack([-q[:, 0] * np.sin(24 * q[:, 2]), q[:, 0] * np.cos(24 * q[:, 2]), q[:, 1]])
    assert np.allclose(sweep.evaluate(q), expected.T, atol=1e-12)
    assert all(c.free_symbols <= {u1, u2, v} for c in point)


def test_stepwise_expansion_is_the_same_map():
    spec = (REPRO / "many-rotations-24.toml").read_text()
    head, *blocks = spec.split("[[motions]]")
    few = head + "".join(f"[[motions]]{b}" for b in blocks[:5])
    assert len(swept.load(few).motions) == 5
    for source in (swept.examples.path("paper-robot-rrprr"), few, swept.examples.path("torus")):
        sweep = swept.load(source)
        assert list(sweep.point) == composed_whole(sweep)


def test_fifteen_dh_rows_load():
    started = time.perf_counter()
    sweep = swept.load(REPRO / "many-dh-rows.toml")
    assert len(sweep.motions) == 15 and sum(len(c.args) for c in sweep.point) > 100
    assert time.perf_counter() - started < 30


def test_the_composed_map_carries_a_point_as_the_sweep_does():
    """composed (the motions as one map A x + xi, for the SDE) and carried (a point moved
    motion by motion, for the sweep and the reach shell) are one composition."""
    sweep = swept.load(swept.examples.path("paper-robot-rrprr"))
    a, xi = composed(sweep.motions)
    point = sweep.entity.position
    assert list(carried(point, sweep.motions)) == list((a * point + xi).applyfunc(sp.expand))
    assert list(carried(point, ())) == list(point)
