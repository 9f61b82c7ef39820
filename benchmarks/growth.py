"""The table of cost against N that bench_arms and bench_scaling print: one family of
sweeps, a parameter added at a time, each solved in this process."""

from __future__ import annotations

import resource
import time
from collections.abc import Callable

import swept


def peak_gb() -> float:
    """The peak resident memory of this process so far, in GiB."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20


def growth_table(counts: range, spec: Callable[[int], str], truth: Callable[[int], float | None]):
    """Print, per N in ``counts``: seconds of ``swept.solve(spec(N))`` (solid classified and
    certified), the ratio to the previous N (issue 10: it must not double per parameter),
    the peak memory so far, the volume and its offset from ``truth(N)`` (None: no closed
    form), and whether it is certified."""
    columns = f"{'seconds':>8} {'x prev':>7} {'peak GB':>7} {'volume':>10} {'off':>9}"
    print(f"{'N':>2} {columns} certified")
    previous = None
    for n in counts:
        start = time.perf_counter()
        result = swept.solve(swept.load(spec(n)))
        seconds = time.perf_counter() - start
        ratio = f"{seconds / previous:7.1f}" if previous else f"{'':7}"
        head = f"{n:2d} {seconds:8.1f} {ratio} {peak_gb():7.2f}"
        if result.volume is None:
            print(f"{head} no solid: {result.notes[-1]}", flush=True)
        else:
            exact = truth(n)
            off = f"{(result.volume - exact) / exact:+9.3%}" if exact else f"{'':9}"
            print(f"{head} {result.volume:10.6g} {off} {result.certified}", flush=True)
        previous = seconds
