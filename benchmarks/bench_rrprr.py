"""The paper's RRPRR arm (seed 000, built-in paper-robot-rrprr): its solid, stage by stage.

Issue 10's target is under 30 s and 2 GB on the 2-core machine. Printed per tolerance:
seconds (with the share of the unions), peak resident memory, volume with its error, the
membership test's paired estimate and whether the solid is certified. There is no
baseline ratio: before the staged build, and with it switched off, the arm has no solid
(the union of all its 3-face regions would take over MAX_PIECES pieces).

    python benchmarks/bench_rrprr.py [--tolerances 1e-3 3e-3]
"""

from __future__ import annotations

import argparse
import resource
import time

import swept
from swept import examples
from swept.mesh import solid as solid_module
from swept.mesh import staged


def timed_unions():
    """Wrap the union calls so that their total time is counted (wall time summed over
    the threads, whose calls overlap: the share can pass 100 %)."""
    spent = {"unions": 0.0}

    def counted(function):
        def wrapper(*args, **kwargs):
            start = time.perf_counter()
            try:
                return function(*args, **kwargs)
            finally:
                spent["unions"] += time.perf_counter() - start

        return wrapper

    staged.union_meshes = counted(staged.union_meshes)
    staged.union_leaving_out = counted(staged.union_leaving_out)
    staged.union_with_regions = counted(staged.union_with_regions)
    solid_module.Plan.union = counted(solid_module.Plan.union)
    solid_module.Plan.coarse_leaving_out = counted(solid_module.Plan.coarse_leaving_out)
    return spent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tolerances", type=float, nargs="+", default=[1e-3])
    args = parser.parse_args()
    spent = timed_unions()
    print(
        f"{'tolerance':>9} {'seconds':>8} {'unions':>7} {'peak GB':>8} {'volume':>9} "
        f"{'+-':>7} {'estimate':>9} {'+-':>7} certified"
    )
    for tolerance in args.tolerances:
        sweep = swept.load(examples.path("paper-robot-rrprr"))
        spent["unions"] = 0.0
        start = time.perf_counter()
        result = swept.solve(sweep, tolerance=tolerance)
        seconds = time.perf_counter() - start
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20
        body = result.solid
        if body is None:
            note = result.notes[-1]
            print(f"{tolerance:9.0e} {seconds:8.1f} {'':7} {peak:8.2f} no solid: {note}")
            continue
        check = body.check
        print(
            f"{tolerance:9.0e} {seconds:8.1f} {spent['unions'] / seconds:7.0%} {peak:8.2f} "
            f"{body.volume:9.4f} {body.volume_error:7.4f} {check.estimate:9.4f} "
            f"{check.estimate_stderr:7.4f} {body.certified}"
        )
    print(f"(the union of all 3-face regions is refused past {solid_module.MAX_PIECES} pieces)")


if __name__ == "__main__":
    main()
