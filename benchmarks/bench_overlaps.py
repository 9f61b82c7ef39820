"""Sweeps whose regions overlap (a solid tumbled, a ball under overlapping screw turns):
swept's solid with the regions that add only slivers left out (``Plan.pair_leaving_out``)
against the same build uniting every region, one after the other in this process.

Printed per truth of tests/cases/truths: seconds of ``swept.solve`` both ways and their
ratio, the volume with its error against the independent truth, and whether the solid
is certified.

    python benchmarks/bench_overlaps.py [names ...]
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import swept  # noqa: E402
from cases.truths import TRUTHS  # noqa: E402
from swept.mesh.solid import Plan  # noqa: E402

NAMES = ["implicit_cylinder_tumbled", "screw_ball_overlap", "screw_disk_overlap"]


def solved(name: str, leaving_out: bool) -> tuple[float, swept.Result]:
    """(seconds, result) of ``swept.solve`` on the truth's spec, every region united
    where ``leaving_out`` is False."""
    chosen = Plan.pair_leaving_out
    if not leaving_out:
        Plan.pair_leaving_out = lambda plan, thin: (plan.pair(), 0.0)  # type: ignore[method-assign]
    try:
        sweep = swept.load(TRUTHS[name].spec)
        start = time.perf_counter()
        result = swept.solve(sweep)
        return time.perf_counter() - start, result
    finally:
        Plan.pair_leaving_out = chosen  # type: ignore[method-assign]


def main(names: list[str]) -> None:
    print(
        f"{'truth':27} {'way':9} {'seconds':>8} {'ratio':>6} {'volume':>10} {'+-':>8} "
        f"{'truth':>10} certified"
    )
    for name in names:
        truth = TRUTHS[name]
        united, whole = solved(name, leaving_out=False)
        seconds, left = solved(name, leaving_out=True)
        rows = [("unite all", united, whole, ""), ("leave out", seconds, left, united / seconds)]
        for way, time_taken, result, ratio in rows:
            error = result.solid.volume_error if result.solid is not None else float("nan")
            print(
                f"{name:27} {way:9} {time_taken:8.1f} {ratio:>6.3} "
                f"{result.volume or float('nan'):10.5f} {error:8.4f} {truth.volume:10.5f} "
                f"{result.certified}"
            )


if __name__ == "__main__":
    main(sys.argv[1:] or NAMES)
