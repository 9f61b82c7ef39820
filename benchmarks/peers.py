"""Public swept-volume codes (docs/peers.md) on the capsule and the ball torus.

Each peer gets what it is designed for: a fine icosphere (2562 vertices, whose own volume is
0.22 % short of the ball's) and poses sampled along the motion, or for sweep3d the exact
space-time implicit function. Printed per run: wall-clock seconds and the relative error of
the output mesh's volume (divergence theorem, trimesh) against the closed form.

    python benchmarks/peers.py                      # default settings, a few minutes
    python benchmarks/peers.py --full               # adds the slow settings
    python benchmarks/peers.py --ours MODULE:NAME   # also ours, with time and error ratios

``--ours`` names a callable ``f(spec: Path) -> (seconds, volume)`` that computes the exact
solid of the spec (tests/cases/capsule.toml, tests/cases/ball_torus.toml); it is the hook
for swept's own solver, and :func:`compare` takes the same callable from Python.
"""

from __future__ import annotations

import argparse
import importlib
import math
import os
import sys
import time
import warnings
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh

CASES = Path(__file__).resolve().parents[1] / "tests" / "cases"
RADIUS = 0.2  # the ball's
LENGTH = 0.8  # the capsule's translation
CIRCLE = 0.55  # the radius of the circle the torus's ball centre runs on
ICOSPHERE = 4  # subdivisions: 2562 vertices

Measure = Callable[[Path], tuple[float, float]]


@dataclass(frozen=True)
class Motion:
    """The ball's centre c(t), t in [0, 1], with the closed-form volume of its sweep."""

    name: str
    volume: float
    closed: bool  # c(1) = c(0)

    @property
    def spec(self) -> Path:
        return CASES / f"{'capsule' if self.name == 'capsule' else 'ball_torus'}.toml"

    def centre(self, t: np.ndarray) -> np.ndarray:
        if self.name == "capsule":
            return np.stack([LENGTH * t, 0 * t, 0 * t], -1)
        angle = 2 * np.pi * t
        return CIRCLE * np.stack([np.cos(angle), np.sin(angle), 0 * t], -1)

    def velocity(self, t: float) -> np.ndarray:
        if self.name == "capsule":
            return np.array([LENGTH, 0.0, 0.0])
        angle = 2 * np.pi * t
        return 2 * np.pi * CIRCLE * np.array([-np.sin(angle), np.cos(angle), 0.0])

    def angle(self, t: np.ndarray) -> np.ndarray:
        """The rigid motion's turn about z (the torus is a revolution, the capsule is not)."""
        return 0 * t if self.name == "capsule" else 2 * np.pi * t

    def transforms(self, count: int) -> np.ndarray:
        """``count`` 4x4 poses x -> R(t) x + c(t) along the motion, ends included."""
        t = np.linspace(0, 1, count)
        c, s = np.cos(self.angle(t)), np.sin(self.angle(t))
        poses = np.tile(np.eye(4), (count, 1, 1))
        poses[:, 0, 0], poses[:, 0, 1], poses[:, 1, 0], poses[:, 1, 1] = c, -s, s, c
        poses[:, :3, 3] = self.centre(t)
        return poses

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        points = self.centre(np.linspace(0, 1, 721))
        return points.min(0) - RADIUS, points.max(0) + RADIUS


MOTIONS = (
    Motion("capsule", math.pi * RADIUS**2 * LENGTH + 4 / 3 * math.pi * RADIUS**3, closed=False),
    Motion("torus", 2 * math.pi**2 * CIRCLE * RADIUS**2, closed=True),
)


def icosphere() -> tuple[np.ndarray, np.ndarray]:
    ball = trimesh.creation.icosphere(subdivisions=ICOSPHERE, radius=RADIUS)
    return np.asarray(ball.vertices, dtype=float), np.asarray(ball.faces, dtype=np.int64)


def volume(vertices: np.ndarray, faces: np.ndarray) -> float:
    return abs(float(trimesh.Trimesh(vertices, faces, process=False).volume))


def libigl(motion: Motion, grid: int, poses: int) -> float:
    """Stamping: min signed distance over the poses on a grid, then marching cubes."""
    return igl_volume(*icosphere(), motion.transforms(poses), grid)


def gpytoolbox(motion: Motion, eps: float, keyframes: int) -> float:
    """Spacetime numerical continuation; keyframes joined by Catmull-Rom and slerp."""
    return gpytoolbox_volume(*icosphere(), motion.transforms(keyframes), eps)


def warp(motion: Motion, grid: int, poses: int) -> float:
    """Brute-force stamping on the CPU (winding-number sign), then marching cubes."""
    return warp_volume(*icosphere(), motion.transforms(poses), grid)


# Any closed mesh (v, f) and (k, 4, 4) poses x -> R x + c along its motion, ends included:
# the peers' own calls, shared by this file's ball and benchmarks/bench_mesh_peers.py.


def igl_volume(v: np.ndarray, f: np.ndarray, poses: np.ndarray, grid: int) -> float:
    import igl

    return volume(*igl.swept_volume(v, f, list(poses), grid_res=grid))


def gpytoolbox_volume(v: np.ndarray, f: np.ndarray, poses: np.ndarray, eps: float) -> float:
    import gpytoolbox

    u, g = gpytoolbox.swept_volume(v, f, transformations=list(poses), eps=eps)
    return volume(u, g)


def warp_volume(v: np.ndarray, f: np.ndarray, poses: np.ndarray, grid: int) -> float:
    import warp as wp
    import warp.geometry
    from scipy.spatial.transform import Rotation

    with wp.ScopedDevice("cpu"):
        mesh = wp.Mesh(
            wp.array(np.asarray(v, dtype=np.float32), dtype=wp.vec3),
            wp.array(np.asarray(f).ravel().astype(np.int32), dtype=wp.int32),
            support_winding_number=True,
        )
        pose = np.zeros((1, len(poses), 7), dtype=np.float32)
        pose[0, :, :3] = poses[:, :3, 3]
        pose[0, :, 3:] = Rotation.from_matrix(poses[:, :3, :3]).as_quat()  # x y z w
        points, indices = warp.geometry.swept_volume_mesh([mesh], pose, resolution=(grid,) * 3)
        return volume(points.numpy(), indices.numpy().reshape(-1, 3))


def sweep3d(motion: Motion, grid: int, epsilon: float) -> float:
    """Envelope of the exact space-time function f(x, t) = |x - c(t)| - r (SIGGRAPH Asia 2025)."""
    import lagrange  # noqa: F401  (sweep3d needs lagrange's mesh type loaded first)
    import sweep3d as s3

    def field(point: np.ndarray) -> tuple[float, np.ndarray]:
        offset = point[:3] - motion.centre(np.array(point[3]))
        distance = max(float(np.linalg.norm(offset)), 1e-12)
        normal = offset / distance
        return distance - RADIUS, np.append(normal, -normal @ motion.velocity(point[3]))

    lo, hi = motion.bounds
    spec = s3.GridSpec()
    spec.bbox_min, spec.bbox_max = list(lo - 0.1), list(hi + 0.1)
    spec.resolution = [grid] * 3
    options = s3.SweepOptions()
    options.epsilon_env = epsilon
    options.cyclic = motion.closed
    surface = s3.generalized_sweep(field, spec, options).sweep_surface
    return volume(np.asarray(surface.vertices), np.asarray(surface.facets, dtype=np.int64))


@dataclass(frozen=True)
class Setting:
    peer: str
    label: str
    run: Callable[[Motion], float]
    slow: bool = False  # only with --full


SETTINGS = (
    Setting("libigl", "grid 50, 50 poses", lambda m: libigl(m, 50, 50)),
    Setting("libigl", "grid 100, 100 poses", lambda m: libigl(m, 100, 100)),
    Setting("libigl", "grid 200, 200 poses", lambda m: libigl(m, 200, 200), slow=True),
    Setting("gpytoolbox", "eps 0.05, 20 keyframes", lambda m: gpytoolbox(m, 0.05, 20)),
    Setting("gpytoolbox", "eps 0.025, 20 keyframes", lambda m: gpytoolbox(m, 0.025, 20)),
    Setting("gpytoolbox", "eps 0.0125, 40 keyframes", lambda m: gpytoolbox(m, 0.0125, 40), True),
    Setting("warp-cpu", "grid 32, 25 poses", lambda m: warp(m, 32, 25)),
    Setting("warp-cpu", "grid 48, 50 poses", lambda m: warp(m, 48, 50)),
    Setting("warp-cpu", "grid 64, 100 poses", lambda m: warp(m, 64, 100), slow=True),
    Setting("sweep3d", "grid 8", lambda m: sweep3d(m, 8, 5e-4)),
    Setting("sweep3d", "grid 8, epsilon_env 1e-4", lambda m: sweep3d(m, 8, 1e-4), slow=True),
)


@dataclass(frozen=True)
class Run:
    peer: str
    label: str
    motion: str
    seconds: float
    error: float  # relative volume error, signed


@contextmanager
def quiet() -> Iterator[None]:
    """Silence the peers' own logging (sweep3d's C++ log, Warp's kernel loader) at the file
    descriptors, so that only the table is printed; errors still raise."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    with open(os.devnull, "w") as null:
        os.dup2(null.fileno(), 1)
        os.dup2(null.fileno(), 2)
        try:
            yield
        finally:
            for fd, copy in zip((1, 2), saved, strict=True):
                os.dup2(copy, fd)
                os.close(copy)


def measure(setting: Setting, motion: Motion) -> Run:
    with quiet(), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        start = time.perf_counter()
        result = setting.run(motion)
        seconds = time.perf_counter() - start
    return Run(setting.peer, setting.label, motion.name, seconds, result / motion.volume - 1)


def warm_up(peers: set[str]) -> None:
    """Warp compiles (or loads) its kernels on first use; keep that out of the timings."""
    if "warp-cpu" in peers:
        with quiet():
            warp(MOTIONS[0], 8, 2)


def available(peer: str) -> bool:
    module = {"libigl": "igl", "warp-cpu": "warp"}.get(peer, peer)
    try:
        if peer == "sweep3d":
            importlib.import_module("lagrange")
        importlib.import_module(module)
    except ImportError:
        return False
    return True


def compare(
    ours: Measure | None = None, full: bool = False, peers: Sequence[str] | None = None
) -> list[Run]:
    """Run the peers on both motions, print each, and (given ``ours``) the ratios to ours."""
    chosen = [s for s in SETTINGS if (full or not s.slow) and (peers is None or s.peer in peers)]
    missing = sorted({s.peer for s in chosen if not available(s.peer)})
    for peer in missing:
        print(f"# {peer}: not installed, skipped (pip install -e '.[bench]')")
    chosen = [s for s in chosen if s.peer not in missing]
    warm_up({s.peer for s in chosen})
    reference = {}
    if ours is not None:
        for motion in MOTIONS:
            seconds, solid = ours(motion.spec)
            reference[motion.name] = Run(
                "swept", "exact", motion.name, seconds, solid / motion.volume - 1
            )
    header = f"{'peer':12} {'setting':28} {'motion':8} {'seconds':>9} {'vol. error':>11}"
    print(header + ("  time/ours  error/ours" if reference else ""))
    runs = list(reference.values())
    for run in runs:
        print(f"{run.peer:12} {run.label:28} {run.motion:8} {run.seconds:9.3f} {run.error:+11.3%}")
    for setting in chosen:
        for motion in MOTIONS:
            run = measure(setting, motion)
            runs.append(run)
            line = (
                f"{run.peer:12} {run.label:28} {run.motion:8} {run.seconds:9.3f} {run.error:+11.3%}"
            )
            if reference:
                base = reference[motion.name]
                ratio = abs(run.error) / abs(base.error) if base.error else math.inf
                line += f"  {run.seconds / base.seconds:9.1f}x {ratio:10.1f}x"
            print(line, flush=True)
    return runs


def load_callable(path: str) -> Measure:
    module, _, name = path.partition(":")
    return getattr(importlib.import_module(module), name)


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--full", action="store_true", help="also the slow settings (~20 min more)")
    parser.add_argument("--peers", nargs="+", help="only these peers")
    parser.add_argument("--ours", help="MODULE:NAME of a callable spec -> (seconds, volume)")
    args = parser.parse_args(argv)
    print(f"# exact volumes: capsule {MOTIONS[0].volume:.6f}, torus {MOTIONS[1].volume:.6f};")
    v, f = icosphere()
    sphere = volume(v, f) / (4 / 3 * math.pi * RADIUS**3) - 1
    print(f"# icosphere input: {len(v)} vertices, volume {sphere:+.3%} of the ball's")
    compare(load_callable(args.ours) if args.ours else None, args.full, args.peers)


if __name__ == "__main__":
    sys.exit(main())
