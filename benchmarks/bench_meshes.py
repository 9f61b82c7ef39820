"""Mesh sweeps (swept.polyhedral): closed forms at three tolerances, then random motions.

Part 1 sweeps the unit cube about an edge (1 + phi), about its face-centre axis
(1 + phi - tan(phi / 2)) and screwed about an edge (1 + rise + phi), and translates it
(1 + |dx| + |dy| + |dz|), printing the relative error of the extrapolated volume, the
grids' error estimate, steps, pieces, seconds and whether the check certified it. Part 2
moves a sphere, a box, a torus and the built-in bracket by random screws, pure rotations
past half a turn and four random keyframes (screws between them), printing the volume
beside the membership check's paired estimate, the points that disagree beyond the
chordal band, and the time. Run: ``python benchmarks/bench_meshes.py``.
"""

from __future__ import annotations

import math
import time

import numpy as np
import trimesh
from scipy.spatial.transform import Rotation

import swept
from swept.polyhedral.job import MeshSweep
from swept.polyhedral.screw import ScrewSegment, screw_between
from swept.polyhedral.solve import sweep_mesh

CUBE = trimesh.creation.box(bounds=[[0, 0, 0], [1, 1, 1]])
STILL = (np.eye(3), np.zeros(3))


def screw(axis, angle: float, point, advance: float) -> ScrewSegment:
    """The screw about the line through ``point`` along ``axis``, from the identity."""
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    omega = angle * axis
    return ScrewSegment(*STILL, omega, np.cross(point, omega) + advance * axis)


def closed_forms() -> None:
    phi, turn, rise = math.pi / 2, 1.2, 0.8
    cases = [
        ("cube about an edge, pi/2", screw([0, 0, 1], phi, [0, 0, 0], 0.0), 1 + phi),
        (
            "cube about its face axis, pi/3",
            screw([0, 0, 1], math.pi / 3, [0.5, 0.5, 0], 0.0),
            1 + math.pi / 3 - math.tan(math.pi / 6),
        ),
        ("cube screwed about an edge", screw([0, 0, 1], turn, [0, 0, 0], rise), 1 + rise + turn),
        (
            "cube translated (0.3, -0.5, 0.7)",
            ScrewSegment(*STILL, np.zeros(3), np.array([0.3, -0.5, 0.7])),
            2.5,
        ),
    ]
    print(f"{'sweep':36s} {'tol':>6s} {'rel. error':>11s} {'estimate':>9s} steps pieces seconds")
    for name, segment, exact in cases:
        for tolerance in (1e-3, 1e-4, 1e-5):
            job = MeshSweep.of_mesh(name, CUBE, "cube", (segment,), "screw")
            start = time.perf_counter()
            result = sweep_mesh(job, tolerance)
            seconds = time.perf_counter() - start
            error = (result.volume - exact) / exact
            print(
                f"{name:36s} {tolerance:6.0e} {error:+11.1e} "
                f"{result.solid.volume_error / exact:9.1e} {result.steps:5d} "
                f"{result.pieces:6d} {seconds:7.2f}"
                + ("" if result.certified else "  NOT CERTIFIED")
            )
            if result.exact:
                break


def random_motions(trials: int = 12, seed: int = 5) -> None:
    rng = np.random.default_rng(seed)
    bracket = swept.load("mesh-bracket").mesh.copy()
    bracket.apply_scale(0.05)
    meshes = {
        "sphere": trimesh.creation.icosphere(2),
        "box": trimesh.creation.box((2, 1, 0.5)),
        "bracket": bracket,
        "torus": trimesh.creation.torus(1.0, 0.3, 24, 12),
    }
    print(f"\n{'mesh':8s} {'motion':9s} {'volume':>9s} {'check':>17s} far band pieces seconds")
    for trial in range(trials):
        name = list(meshes)[trial % len(meshes)]
        kind = ("screw", "rotation", "keyframes")[trial % 3]
        axis = rng.normal(size=3)
        if kind == "screw":
            segments = (screw(axis, rng.uniform(0.5, 5.0), rng.normal(size=3), rng.uniform(-2, 2)),)
        elif kind == "rotation":
            segments = (screw(axis, rng.uniform(3.5, 6.0), rng.normal(size=3) / 2, 0.0),)
        else:
            turns = Rotation.random(4, random_state=trial).as_matrix()
            places = rng.normal(size=(4, 3))
            segments = tuple(
                screw_between(turns[i], places[i], turns[i + 1], places[i + 1]) for i in range(3)
            )
        job = MeshSweep.of_mesh(name, meshes[name], name, segments, kind)
        start = time.perf_counter()
        result = sweep_mesh(job, 1e-3)
        check = result.check
        print(
            f"{name:8s} {kind:9s} {result.volume:9.5g} {check.estimate:9.5g} ± "
            f"{check.estimate_stderr:5.2g} {check.disagree:3d} {check.band:4d} "
            f"{result.pieces:6d} {time.perf_counter() - start:7.1f}"
            + ("" if result.certified else f"  NOT CERTIFIED: {check.reason}")
        )


if __name__ == "__main__":
    closed_forms()
    random_motions()
