"""Precompute the Monte Carlo truths into stored.json (run once; minutes, not hours).

    python tests/cases/truths/compute.py                 # every estimated truth
    python tests/cases/truths/compute.py puma560_arm     # some of them
    python tests/cases/truths/compute.py --points 2000000

Each value is the model's own estimator (models.py), with its standard error, the number
of points, the seed and the model it was computed for (so that a changed model is seen as
stale). Nothing of swept is imported.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import zlib
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

import numpy as np  # noqa: E402

from cases.truths import STORED, stored  # noqa: E402
from cases.truths.catalog import ENTRIES  # noqa: E402

POINTS = 50_000_000


def seed_for(name: str) -> int:
    return zlib.crc32(name.encode()) % 2**31


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", help="truths to compute (default: all estimated)")
    parser.add_argument("--points", type=int, help=f"default {POINTS} or the entry's own")
    args = parser.parse_args(argv)
    entries = [
        e for e in ENTRIES if e.kind == "estimate" and (not args.names or e.name in args.names)
    ]
    records = stored()
    for entry in entries:
        seed = seed_for(entry.name)
        start = time.perf_counter()
        points = args.points or entry.points or POINTS
        volume, error = entry.model.estimate(points, np.random.default_rng(seed))
        seconds = time.perf_counter() - start
        records[entry.name] = {
            "volume": volume,
            "stderr": error,
            "points": points,
            "seed": seed,
            "seconds": round(seconds, 1),
            "model": repr(entry.model),
        }
        print(
            f"{entry.name:32s} {volume:.6f} +- {error:.2e} ({error / volume:.1e}) {seconds:.0f} s",
            flush=True,
        )
        STORED.write_text(json.dumps(records, indent=1, sort_keys=True) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
