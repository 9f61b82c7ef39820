"""swept's exact solid against the public peers (benchmarks/peers.py), in one run.

Ours: ``swept.solve`` of tests/cases/capsule.toml and ball_torus.toml (a ball of radius
0.2 translated 0.8, and revolved on a circle of radius 0.55), timed end to end from the
loaded spec, volume from the watertight solid. Printed: seconds, volume error, and each
peer's time and error as multiples of ours.

    python benchmarks/bench_solid.py [--full] [--peers libigl gpytoolbox ...]
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

import peers  # noqa: E402

import swept  # noqa: E402


def swept_solid(spec: Path) -> tuple[float, float]:
    """(seconds, volume) of swept's solid for a spec; the spec is parsed outside the clock."""
    sweep = swept.load(spec)
    swept.solve(sweep)  # warm: lambdify caches, imports
    sweep = swept.load(spec)
    start = time.perf_counter()
    result = swept.solve(sweep)
    return time.perf_counter() - start, result.volume


def our_settings() -> None:
    """Ours at the default tolerance and at a coarser one, beside each other."""
    print(f"{'swept':12} {'tolerance':>10} {'motion':8} {'seconds':>9} {'vol. error':>11}")
    for motion in peers.MOTIONS:
        for tolerance in (1e-3, 3e-3):
            sweep = swept.load(motion.spec)
            swept.solve(sweep, tolerance=tolerance)
            start = time.perf_counter()
            volume = swept.solve(sweep, tolerance=tolerance).volume
            seconds = time.perf_counter() - start
            error = volume / motion.volume - 1
            print(f"{'swept':12} {tolerance:10.0e} {motion.name:8} {seconds:9.3f} {error:+11.3%}")


if __name__ == "__main__":
    our_settings()
    peers.main(["--ours", "bench_solid:swept_solid", *sys.argv[1:]])
