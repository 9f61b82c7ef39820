"""The membership test: seconds for 10^5 points, on the solid and in its bounding box,
for three ground-truth solids and two robots (the built-in 3R arm and the 5-joint RRPRR).

Two baselines, each printed as the ratio of its time to the test's: the same test without
its reach shell (every point solved, as before the shell; its answers must be the same,
and the count that differ is printed), and scipy.optimize.least_squares(bounds=...) one
point at a time on a subsample, extrapolated to the same count.
Run: ``python benchmarks/bench_contains.py``.
"""

from __future__ import annotations

import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import swept  # noqa: E402
from cases import CASES  # noqa: E402
from swept.mesh.contains import membership  # noqa: E402

COUNT = 100_000
BASELINE = 200
TRUTHS = ("capsule", "ball_torus", "hollow_ball")
ROBOTS = ("arm-3r", "paper-robot-rrprr")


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


def timed(test, points: np.ndarray) -> tuple[np.ndarray, float]:
    start = time.perf_counter()
    inside = test.contains(points)
    return inside, time.perf_counter() - start


def main() -> None:
    print(
        f"{'case':18} {'points':>9} {'seconds':>8} {'inside':>6} {'shell out':>9} "
        f"{'no shell':>9} {'differ':>6} {'per-point x':>11}"
    )
    rng = np.random.default_rng(0)
    cases = [(name, CASES[name].sweep(), np.array(CASES[name].bbox)) for name in TRUTHS]
    cases += [(name, swept.load(name), None) for name in ROBOTS]
    for name, sweep, box in cases:
        test = membership(sweep)  # the cached seed grid and shell, built once
        unshelled = replace(test, shell=None)
        lo, hi = sweep.bounds if box is None else box
        for label, points in (
            ("on solid", sweep.evaluate(sweep.sample(COUNT, seed=1))),
            ("in bbox", rng.uniform(lo, hi, (COUNT, 3))),
        ):
            inside, seconds = timed(test, points)
            before, unshelled_seconds = timed(unshelled, points)
            rejected = (
                0.0
                if test.shell is None
                else test.shell.outside(points, test.default_tolerance).mean()
            )
            ratio = per_point(sweep, points[:BASELINE]) * COUNT / seconds
            print(
                f"{name:18} {label:>9} {seconds:8.2f} {inside.mean():6.3f} {rejected:9.3f} "
                f"{unshelled_seconds / seconds:8.1f}x {int((inside != before).sum()):6d} "
                f"{ratio:10.0f}x"
            )


if __name__ == "__main__":
    main()
