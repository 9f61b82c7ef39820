"""A zig-zag pocket of about 10^4 moves, flat and ball end mills: swept's exact removal
(1 and 2 dask workers) against the pocket's closed form, beside a voxel simulation of
the same program (what CAMotics-like simulators do) at a few resolutions.

The pocket: layers of 0.05 mm under a stock top at z = 0; each layer a zig-zag of rows
0.5 mm apart over the tool-centre rectangle [-17, 17] x [-12, 12], closed by a contour
pass around it, so a flat mill of radius 3 removes exactly the rectangle grown by 3 (a
40 x 30 rounded rectangle, corner radius 3) times the depth. The program is turned by
20 degrees about z and the stock's floor is at an odd height, so that the voxel grid
meets the pocket's walls and floor nowhere special (an axis-aligned box of whole cells
is a voxel grid's best case, not a user's). The ball mill's reference is
its own certified estimate (the membership check's), stated as such.

Run: ``python benchmarks/bench_machining.py [--layers 98] [--voxels 0.4,0.2,0.1]
[--shapes flat,ball]``; ``--moves 10000,100000`` runs pockets of about those many moves
instead (the layers to match; the stock's floor below the deepest) and prints one table
of moves, workers, seconds, ms per move, peak memory (MB: this process's and its dask
workers' high-water marks, ru_maxrss) and the error against the closed form, without the
voxels (``--workers 1,2`` says which runs).
"""

from __future__ import annotations

import argparse
import math
import resource
import time

import numpy as np

from swept.machining.cutter import Cutter
from swept.machining.gcode import parse_gcode
from swept.machining.job import Machining, Stock
from swept.machining.removal import inside_move, machine, move_bounds

STEP = 0.05  # mm per layer
ROWS = np.arange(-12.0, 12.0 + 1e-9, 0.5)
STOCK = Stock((-30.0, -26.0, -10.013), (30.0, 26.0, 0.0))
MOVES_PER_LAYER = 103  # a layer's plunge, zig-zag (2 x 49 - 1 moves) and contour (5)
TURN = math.radians(20.0)


def pocket(layers: int) -> str:
    """The program: every point (x, y) of the axis-aligned zig-zag turned by TURN."""
    c, s = math.cos(TURN), math.sin(TURN)

    def at(x: float, y: float) -> str:
        return f"X{c * x - s * y:.6f} Y{s * x + c * y:.6f}"

    lines = ["G21 G90 G17", f"G0 {at(-17, -12)} Z5", "G1 Z0"]
    for k in range(1, layers + 1):
        lines.append(f"G1 Z{-k * STEP:.4f}")
        x = -17
        for i, y in enumerate(ROWS):
            if i:
                lines.append(f"G1 {at(x, y)}")
            x = -x
            lines.append(f"G1 {at(x, y)}")
        for corner in ((-17, 12), (-17, -12), (17, -12), (17, 12), (-17, -12)):
            lines.append(f"G1 {at(*corner)}")
    lines.append("G0 Z5")
    return "\n".join(lines) + "\n"


def closed_form(layers: int, radius: float = 3.0) -> float:
    area = 34 * 24 + 2 * radius * (34 + 24) + math.pi * radius**2
    return area * layers * STEP


def voxel_volume(
    cutter: Cutter, moves, stock: Stock, h: float, shift: np.ndarray
) -> tuple[float, float]:
    """(volume, seconds) of the stock voxels (cells of side h, the grid shifted by
    ``shift`` cells) whose centres a move's region holds, rasterised move by move as a
    voxel simulator does."""
    start = time.perf_counter()
    lo, hi = stock.bounds
    axes = [np.arange(a + h * f, b, h) for a, b, f in zip(lo, hi, shift)]
    shape = tuple(len(a) for a in axes)
    cut = np.zeros(shape, dtype=bool)
    for move in moves:
        blo, bhi = move_bounds(cutter, move)
        index = [
            slice(np.searchsorted(a, b0), np.searchsorted(a, b1, side="right"))
            for a, b0, b1 in zip(axes, blo, bhi)
        ]
        sub = [a[i] for a, i in zip(axes, index)]
        if not all(len(s) for s in sub):
            continue
        grid = np.stack(np.meshgrid(*sub, indexing="ij"), -1).reshape(-1, 3)
        block = cut[tuple(index)]
        todo = ~block.reshape(-1)
        if todo.any():
            hit = np.zeros(len(grid), dtype=bool)
            hit[todo] = inside_move(grid[todo], cutter, move)
            cut[tuple(index)] = block | hit.reshape(block.shape)
    return float(cut.sum()) * h**3, time.perf_counter() - start


def peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def workers_peak_mb() -> float:
    """The largest high-water mark of a finished child process (the dask workers)."""
    return resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024


def stock_for(layers: int) -> Stock:
    """STOCK, its floor 5.013 mm below the pocket's when the pocket is deeper than 5 mm."""
    floor = min(STOCK.lower[2], -layers * STEP - 5.013)
    return Stock(STOCK.lower[:2] + (floor,), STOCK.upper)


def scaling(counts: list[int], shapes: list[str], workers: list[int], tolerance: float) -> None:
    """One row per (pocket size, cutter, workers): the memory and time of ``machine``."""
    print(
        f"{'moves':>7} {'cutter':>6} {'workers':>7} {'seconds':>8} {'ms/move':>8} "
        f"{'peak MB':>8} {'workers MB':>10} {'removed mm^3':>13} {'rel. error':>11} "
        f"{'bound':>9} certified"
    )
    for count in counts:
        layers = max(1, round(count / MOVES_PER_LAYER))
        start = time.perf_counter()
        program = parse_gcode(pocket(layers))
        parse = time.perf_counter() - start
        moves = len(program.segments)
        stock = stock_for(layers)
        for shape in shapes:
            job = Machining("pocket", Cutter(shape, 6.0, 20.0), program, stock)
            for n in workers:
                start = time.perf_counter()
                removal = machine(job, tolerance, workers=n)
                spent = time.perf_counter() - start
                truth = closed_form(layers) if shape == "flat" else removal.check.estimate
                error = (removal.volume - truth) / truth
                print(
                    f"{moves:7d} {shape:>6} {n:7d} {spent:8.1f} {1e3 * spent / moves:8.2f} "
                    f"{peak_mb():8.0f} {workers_peak_mb():10.0f} {removal.volume:13.6g} "
                    f"{error:11.2e} {removal.volume_error / truth:9.1e} {removal.certified}",
                    flush=True,
                )
        print(f"        (parsing the {moves}-move program took {parse:.1f} s)", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--layers", type=int, default=98)
    parser.add_argument("--voxels", default="0.4,0.2,0.1")
    parser.add_argument("--tolerance", type=float, default=1e-3)
    parser.add_argument("--shapes", default="flat,ball")
    parser.add_argument("--placements", type=int, default=3, help="voxel grid shifts per h")
    parser.add_argument("--moves", default="", help="e.g. 10000,100000: the scaling table")
    parser.add_argument("--workers", default="1,2", help="dask workers of each run")
    args = parser.parse_args()
    workers = [int(n) for n in args.workers.split(",")]
    if args.moves:
        counts = [int(float(n)) for n in args.moves.split(",")]
        scaling(counts, args.shapes.split(","), workers, args.tolerance)
        return
    program = parse_gcode(pocket(args.layers))
    moves = program.segments
    print(f"pocket: {len(moves)} moves, {args.layers} layers, tolerance {args.tolerance:g} x D")
    print(
        f"{'cutter':>6} {'workers':>7} {'seconds':>8} {'ms/move':>8} {'peak MB':>8} "
        f"{'removed mm^3':>13} {'rel. error':>11} {'bound':>9} certified"
    )
    for shape in args.shapes.split(","):
        cutter = Cutter(shape, 6.0, 20.0)
        job = Machining("pocket", cutter, program, STOCK)
        times = {}
        for n in workers:
            start = time.perf_counter()
            removal = machine(job, args.tolerance, workers=n)
            times[n] = time.perf_counter() - start
            truth = closed_form(args.layers) if shape == "flat" else removal.check.estimate
            error = (removal.volume - truth) / truth
            print(
                f"{shape:>6} {n:>7} {times[n]:8.1f} "
                f"{1e3 * times[n] / len(moves):8.2f} {peak_mb():8.0f} "
                f"{removal.volume:13.6g} {error:11.2e} {removal.volume_error / truth:9.1e} "
                f"{removal.certified}"
            )
        if 1 in times and 2 in times:
            print(f"{shape:>6} speed-up with 2 workers: {times[1] / times[2]:.2f}")
        if shape != "flat":
            continue
        truth = closed_form(args.layers)
        ours = abs(removal.volume - truth) / truth
        print(f"\nvoxel simulation of the flat pocket (reference: the closed form {truth:.6g})")
        print(f"(each h at {args.placements} random placements of the grid: the error of a")
        print(" voxel count depends on where the cells fall; mean and worst |error| are shown)")
        print(
            f"{'h mm':>6} {'seconds':>8} {'mean error':>11} {'worst':>9} {'time for our error':>19}"
        )
        rng = np.random.default_rng(0)
        for h in (float(v) for v in args.voxels.split(",")):
            errors, seconds = [], []
            for _ in range(args.placements):
                volume, spent = voxel_volume(cutter, moves, STOCK, h, rng.uniform(size=3))
                errors.append(abs(volume - truth) / truth)
                seconds.append(spent)
            mean, spent = float(np.mean(errors)), float(np.mean(seconds))
            # the error falls as h, the work grows as h^-3: the time to reach ours
            needed = spent * (mean / max(ours, 1e-16)) ** 3
            print(
                f"{h:6.3f} {spent:8.1f} {mean:11.2e} {max(errors):9.2e} {needed:17.3g} s "
                f"(ratio {needed / times[1]:.3g})"
            )


if __name__ == "__main__":
    main()
