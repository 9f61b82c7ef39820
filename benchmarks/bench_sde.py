"""Moving 10^6 points along a motion at 100 time samples: isometric path vs per-point ODEs.

The motion is non-autonomous (Rot_z(t^2) Rot_x(2t), xi = (t, sin t, t^3)), integrated with
DOP853 at rtol 1e-10, atol 1e-12. Three ways:

* isometric: integrate the frame (the n + 1 points 0, e_i) once, move every point rigidly;
* vectorised: every point in the SDE system (all 10^6, in chunks of 10^5 points);
* one solve_ivp per point: timed on a subsample and extrapolated to 10^6 (said in the output).

Run: python benchmarks/bench_sde.py [--points N]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import sympy as sp

from swept.sde import integrate_frame, integrate_points, sweep_field, symbolic_motion
from swept.sde.flow import flow_error
from swept.sde.motion import T, move

TOL = {"rtol": 1e-10, "atol": 1e-12}
CHUNK = 100_000
SUBSAMPLE = 200


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=1_000_000)
    parser.add_argument("--times", type=int, default=100)
    args = parser.parse_args()
    motion = symbolic_motion(sp.rot_ccw_axis3(T**2) * sp.rot_ccw_axis1(2 * T), [T, sp.sin(T), T**3])
    field = sweep_field(motion)
    times = np.linspace(0.0, 1.0, args.times)
    points = np.random.default_rng(0).uniform(-1, 1, size=(args.points, 3))

    start = time.perf_counter()
    a, xi, _ = integrate_frame(field, times, "DOP853", **TOL)
    moved = move(a, xi, points)
    isometric = time.perf_counter() - start
    error_iso = flow_error(field, points, times, moved)
    del moved

    start = time.perf_counter()
    error_vec = 0.0
    for lo in range(0, args.points, CHUNK):
        chunk = points[lo : lo + CHUNK]
        positions, _ = integrate_points(field, chunk, times, "DOP853", **TOL)
        error_vec = max(error_vec, flow_error(field, chunk, times, positions))
    vectorised = time.perf_counter() - start

    sample = points[:SUBSAMPLE]
    start = time.perf_counter()
    for x in sample:
        integrate_points(field, x[None, :], times, "DOP853", **TOL)
    one_by_one = (time.perf_counter() - start) * args.points / SUBSAMPLE

    print(f"{args.points} points, {args.times} time samples, DOP853 rtol 1e-10 atol 1e-12")
    print(f"isometric path (frame + rigid move):    {isometric:9.2f} s   max error {error_iso:.2e}")
    print(f"all points in one vectorised system:   {vectorised:9.2f} s   max error {error_vec:.2e}")
    print(f"one solve_ivp per point (extrapolated from {SUBSAMPLE} points): {one_by_one:9.1f} s")
    print(f"ratio vectorised / isometric:           {vectorised / isometric:9.1f}")
    print(f"ratio per-point / isometric:            {one_by_one / isometric:9.0f}")


if __name__ == "__main__":
    main()
