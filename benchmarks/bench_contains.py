"""The membership test: seconds for 10^5 points, on the solid and in its bounding box.

Baseline: scipy.optimize.least_squares(bounds=...) one point at a time on a subsample,
extrapolated to the same count, printed as a ratio. Run: ``python benchmarks/bench_contains.py``.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from cases import CASES  # noqa: E402
from swept.mesh.contains import contains, membership  # noqa: E402

COUNT = 100_000
BASELINE = 200


def per_point(sweep, points: np.ndarray) -> float:
    """Seconds per point for a plain bounded least-squares solve from the box centre."""
    start = time.perf_counter()
    for y in points:
        least_squares(
            lambda q, y=y: sweep.evaluate(q) - y,
            (sweep.lower + sweep.upper) / 2,
            jac=lambda q: sweep.evaluate_jacobian(q),
            bounds=(sweep.lower, sweep.upper),
        )
    return (time.perf_counter() - start) / len(points)


def main() -> None:
    print(f"{'case':12} {'points':>10} {'seconds':>9} {'inside':>7} {'per-point x':>12}")
    rng = np.random.default_rng(0)
    for name in ("capsule", "ball_torus", "hollow_ball"):
        sweep = CASES[name].sweep()
        membership(sweep)  # the cached seed grid, built once
        lo, hi = np.array(CASES[name].bbox)
        for label, points in (
            ("on solid", sweep.evaluate(sweep.sample(COUNT, seed=1))),
            ("in bbox", rng.uniform(lo, hi, (COUNT, 3))),
        ):
            start = time.perf_counter()
            inside = contains(sweep, points)
            seconds = time.perf_counter() - start
            ratio = per_point(sweep, points[:BASELINE]) * COUNT / seconds
            print(f"{name:12} {label:>10} {seconds:9.2f} {inside.mean():7.3f} {ratio:11.0f}x")


if __name__ == "__main__":
    main()
