"""Mesh sweeps against the public peers, one run, one machine (issue 11, item 5).

Three cases: (a) the unit cube about an edge by 1 rad (exact V = 2); (b) the built-in
bracket (a box with an upright, two holes: mesh-bracket.stl) along a keyframed screw of
1.5 turns rising 60 mm; (c) a ball-ended bar (a capsule mesh) along a C2 spline of 20
keyframes (positions by cubic spline, turns by scipy's RotationSpline). swept builds (a)
from one exact rotation, (b) from the screws between its keyframes, (c) by sampling the
spline into screws within a quarter of the tolerance (swept.polyhedral.sampled); (b) and
(c) have no closed form, so the truth is swept's certified value at a fine tolerance,
checked at many more random points than the timed runs (the bound of its membership
check shrinks as their square root: 8000 points left (b)'s truth +- 0.38 %), its bound
printed. swept runs at two tolerances (the finer first). The peers (libigl,
gpytoolbox, Warp on the CPU: ``pip install -e ".[bench]"``) get the same mesh and the true
poses at their own counts. Printed per run: seconds, relative volume error, and for the
peers their time and error over swept's at each of its tolerances, "fine / coarse" (for
(b) and (c), the error over the larger of swept's error and the truth's own bound).

    python benchmarks/bench_mesh_peers.py
    python benchmarks/bench_mesh_peers.py --fastest   # each peer's fastest setting only
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation, RotationSpline

sys.path.insert(0, str(Path(__file__).resolve().parent))

import peers  # noqa: E402

from swept.mesh.certify import POINTS  # noqa: E402
from swept.polyhedral.job import MeshSweep  # noqa: E402
from swept.polyhedral.sampled import sweep_motion  # noqa: E402
from swept.polyhedral.screw import ScrewSegment, screw_between  # noqa: E402
from swept.polyhedral.solve import sweep_mesh  # noqa: E402

BRACKET = Path(__file__).resolve().parents[1] / "src" / "swept" / "examples" / "mesh-bracket.stl"
Poses = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]  # u -> (R, x)


@dataclass(frozen=True)
class Case:
    name: str
    mesh: trimesh.Trimesh
    motion: Poses
    swept: Callable[[float, int], tuple[float, float]]  # tolerance, points -> volume, bound
    exact: float | None = None
    tolerances: tuple[float, ...] = (1e-3, 1e-2)  # swept's, timed
    truth_tolerance: float = 2e-4  # swept's finer run, the truth where there is no exact one
    truth_points: int = 512_000  # that run's check points

    def transforms(self, count: int) -> np.ndarray:
        rotation, shift = self.motion(np.linspace(0.0, 1.0, count))
        poses = np.tile(np.eye(4), (count, 1, 1))
        poses[:, :3, :3], poses[:, :3, 3] = rotation, shift
        return poses

    @property
    def diagonal(self) -> float:
        corners = self.transforms(64)[:, :3, :3] @ self.mesh.vertices.T
        points = np.swapaxes(corners, 1, 2) + self.transforms(64)[:, None, :3, 3]
        return float(np.linalg.norm(np.ptp(points.reshape(-1, 3), axis=0)))


def screw_poses(axis_point, angle: float, rise: float) -> Poses:
    """Turns by ``angle u`` about the vertical line through ``axis_point``, rising ``rise u``."""
    point = np.asarray(axis_point, dtype=float)

    def motion(u: np.ndarray):
        rotation = Rotation.from_rotvec(np.outer(angle * u, [0, 0, 1])).as_matrix()
        shift = point - rotation @ point + np.outer(u, [0, 0, rise])
        return rotation, shift

    return motion


def cube_case() -> Case:
    cube = trimesh.creation.box(bounds=[[0, 0, 0], [1, 1, 1]])
    turn = ScrewSegment(np.eye(3), np.zeros(3), np.array([0.0, 0.0, 1.0]), np.zeros(3))

    def ours(tolerance: float, points: int = POINTS) -> tuple[float, float]:
        job = MeshSweep.of_mesh("cube-edge", cube, "<bench>", [turn], "rotation")
        result = sweep_mesh(job, tolerance, points=points)
        return result.volume, float(result.solid.volume_bound)

    return Case("cube about an edge, 1 rad", cube, screw_poses([0, 0, 0], 1.0, 0.0), ours, 2.0)


def bracket_case() -> Case:
    bracket = trimesh.load(BRACKET, force="mesh")
    motion = screw_poses([-10.0, 15.0, 0.0], 3 * math.pi, 60.0)
    rotation, shift = motion(np.linspace(0.0, 1.0, 13))  # every 45 degrees: keyframes

    def ours(tolerance: float, points: int = POINTS) -> tuple[float, float]:
        screws = [
            screw_between(rotation[k], shift[k], rotation[k + 1], shift[k + 1])
            for k in range(len(shift) - 1)
        ]
        job = MeshSweep.of_mesh("bracket", bracket, BRACKET.name, screws, "keyframes")
        result = sweep_mesh(job, tolerance, points=points)
        return result.volume, float(result.solid.volume_bound)

    return Case("bracket, keyframed screw 1.5 turns", bracket, motion, ours, None, (1e-3, 3e-3))


def bar_case() -> Case:
    bar = trimesh.creation.capsule(height=1.0, radius=0.15, count=[10, 10])
    rng = np.random.default_rng(3)
    times = np.linspace(0.0, 1.0, 20)
    positions = np.cumsum(rng.normal(0, 0.35, (20, 3)), axis=0)
    turns = Rotation.from_rotvec(np.cumsum(rng.normal(0, 0.15, (20, 3)), axis=0))
    path, spin = CubicSpline(times, positions), RotationSpline(times, turns)

    def motion(u: np.ndarray):
        u = np.clip(np.asarray(u, dtype=float), 0.0, 1.0)
        return spin(u).as_matrix(), path(u)

    def ours(tolerance: float, points: int = POINTS) -> tuple[float, float]:
        result = sweep_motion(bar, motion, tolerance, points=points)
        return result.volume, float(result.solid.volume_bound)

    return Case(
        "ball-ended bar, 20-keyframe spline", bar, motion, ours, None, (3e-3, 1e-2), 5e-4, 256_000
    )


SETTINGS = (
    ("libigl", "grid 64, 64 poses", lambda c: peers.igl_volume(*_arrays(c), c.transforms(64), 64)),
    (
        "libigl",
        "grid 128, 128 poses",
        lambda c: peers.igl_volume(*_arrays(c), c.transforms(128), 128),
    ),
    (
        "gpytoolbox",
        "eps diag/50, 20 keyframes",
        lambda c: peers.gpytoolbox_volume(*_arrays(c), c.transforms(20), c.diagonal / 50),
    ),
    (
        "gpytoolbox",
        "eps diag/100, 40 keyframes",
        lambda c: peers.gpytoolbox_volume(*_arrays(c), c.transforms(40), c.diagonal / 100),
    ),
    (
        "warp-cpu",
        "grid 48, 50 poses",
        lambda c: peers.warp_volume(*_arrays(c), c.transforms(50), 48),
    ),
    (
        "warp-cpu",
        "grid 96, 100 poses",
        lambda c: peers.warp_volume(*_arrays(c), c.transforms(100), 96),
    ),
)


def _arrays(case: Case) -> tuple[np.ndarray, np.ndarray]:
    return np.asarray(case.mesh.vertices, dtype=float), np.asarray(case.mesh.faces, np.int64)


def main() -> None:
    fastest = "--fastest" in sys.argv[1:]
    installed = {peer for peer, _, _ in SETTINGS if peers.available(peer)}
    for peer in sorted({p for p, _, _ in SETTINGS} - installed):
        print(f"# {peer}: not installed, skipped (pip install -e '.[bench]')")
    peers.warm_up(installed)
    print(
        f"{'case':36} {'method':12} {'setting':28} {'seconds':>8} {'vol. error':>11}"
        "  time/ours (fine / coarse)  error/ours"
    )
    for case in (cube_case(), bracket_case(), bar_case()):
        truth, bound = case.exact, 0.0
        if truth is None:
            start = time.perf_counter()
            truth, bound = case.swept(case.truth_tolerance, case.truth_points)
            print(
                f"# {case.name}: truth swept at tolerance {case.truth_tolerance:g}, checked at "
                f"{case.truth_points} points, {truth:.6g} +- {bound:.2g} "
                f"({bound / truth:.3%}; {time.perf_counter() - start:.0f} s)"
            )
        ours = []  # (seconds, error) per tolerance
        for tolerance in case.tolerances:
            start = time.perf_counter()
            volume, own = case.swept(tolerance)
            ours.append((time.perf_counter() - start, volume / truth - 1))
            print(
                f"{case.name:36} {'swept':12} {f'tolerance {tolerance:g}':28} "
                f"{ours[-1][0]:8.2f} {ours[-1][1]:+11.4%}  (own bound {own / truth:.2%})",
                flush=True,
            )
        done: set[str] = set()
        for peer, label, run in SETTINGS:
            if peer not in installed or (fastest and peer in done):
                continue
            done.add(peer)
            with peers.quiet():
                start = time.perf_counter()
                result = run(case)
                seconds = time.perf_counter() - start
            error = result / truth - 1
            times = " / ".join(f"{seconds / t:.3g}" for t, _ in ours)
            errors = " / ".join(
                f"{abs(error) / max(abs(e), bound / truth, 1e-12):.3g}" for _, e in ours
            )
            print(
                f"{case.name:36} {peer:12} {label:28} {seconds:8.2f} {error:+11.4%}"
                f"  {times:>12}x {errors:>12}x",
                flush=True,
            )


if __name__ == "__main__":
    main()
