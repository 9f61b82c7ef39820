"""Fuzz swept's input at scale: the cases of tests/fuzzing.py (random specs of the spec
grammar with hostile pieces, mostly valid specs, random bytes) through ``swept.load``, and
every ``--cli-every``-th one through the command line (``swept run`` in-process, in an empty
folder that is also HOME), then the counts of each outcome per channel.

The properties (tests/test_fuzz.py runs a few hundred of the same in the normal test run):
0 internal errors (anything but a one-line SpecError / exit status 2, or success), 0 hangs
past the budget, 0 files written outside --out. Exit status 1 if any is broken.

Run: ``python benchmarks/fuzz_specs.py [--cases 10000] [--cli-every 50] [--seed 0]``.
"""

from __future__ import annotations

import argparse
import collections
import os
import random
import shutil
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

import fuzzing  # noqa: E402
import swept.spec  # noqa: E402
from swept.cli import main as cli  # noqa: E402

CHANNELS = {  # name: (generator, share of the cases)
    "spec": (fuzzing.random_spec_text, 0.6),
    "sane": (fuzzing.random_sane_spec_text, 0.2),
    "bytes": (fuzzing.random_bytes, 0.2),
}
KINDS = ("ok", "refused", "internal", "hang", "outside")


def run(cases: int, cli_every: int, seed: int, budget: float) -> dict:
    counts: dict[str, collections.Counter] = collections.defaultdict(collections.Counter)
    failures: dict[str, tuple[int, str, str]] = {}
    work = Path(tempfile.mkdtemp(prefix="swept-fuzz-"))
    home = os.environ.get("HOME")
    swept.spec.LOAD_SECONDS = budget / 2
    names = list(CHANNELS)
    weights = [CHANNELS[n][1] for n in names]
    started = time.perf_counter()
    try:
        for case in range(cases):
            rng = random.Random(seed * 1_000_003 + case)
            on_cli = cli_every and case % cli_every == 0
            channel = rng.choice(["spec", "sane"]) if on_cli else rng.choices(names, weights)[0]
            data = CHANNELS[channel][0](rng)
            if on_cli:
                channel = f"cli-{channel}"
                folder = work / f"cli-{case}"
                folder.mkdir()
                os.environ["HOME"] = str(folder)
                outcome = fuzzing.cli_case(data, folder, 4 * budget, cli)
                shutil.rmtree(folder, ignore_errors=True)
            elif isinstance(data, bytes):
                outcome = fuzzing.bytes_case(data, work, budget)
            else:
                outcome = fuzzing.load_case(data, budget)
            left = [p.name for p in work.iterdir() if not p.name.startswith("cli-")]
            if left:
                outcome = fuzzing.Outcome("outside", f"{left} in the working folder")
                for name in left:
                    (work / name).unlink()
            counts[channel][outcome.kind] += 1
            if outcome.kind not in ("ok", "refused"):
                failures.setdefault(outcome.detail[:120], (case, channel, str(data)[:400]))
            if (case + 1) % 1000 == 0:
                print(f"{case + 1} cases, {time.perf_counter() - started:.0f} s", flush=True)
    finally:
        if home is not None:
            os.environ["HOME"] = home
        shutil.rmtree(work, ignore_errors=True)
    return {"counts": counts, "failures": failures, "seconds": time.perf_counter() - started}


def line(name: str, row: collections.Counter) -> str:
    return f"{name:<12}" + "".join(f"{row[k]:>10}" for k in KINDS) + f"{sum(row.values()):>10}"


def report(result: dict) -> bool:
    counts = result["counts"]
    total = collections.Counter()
    print(f"\n{'channel':<12}" + "".join(f"{k:>10}" for k in KINDS) + f"{'cases':>10}")
    for channel in sorted(counts):
        row = counts[channel]
        total.update(row)
        print(
            f"{channel:<12}" + "".join(f"{row[k]:>10}" for k in KINDS) + f"{sum(row.values()):>10}"
        )
    print(f"{'all':<12}" + "".join(f"{total[k]:>10}" for k in KINDS) + f"{sum(total.values()):>10}")
    print(f"\n{sum(total.values())} cases in {result['seconds']:.0f} s")
    print(
        f"internal errors: {total['internal']}, hangs past the budget: {total['hang']}, "
        f"files written outside --out: {total['outside']}"
    )
    for detail, (case, channel, data) in list(result["failures"].items())[:20]:
        print(f"\n[{channel} case {case}] {detail}\n{data}")
    return not (total["internal"] or total["hang"] or total["outside"])


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=10_000)
    parser.add_argument("--cli-every", type=int, default=50, help="0: no command-line cases")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--budget", type=float, default=20.0, help="seconds per load case")
    options = parser.parse_args()
    sys.exit(
        0 if report(run(options.cases, options.cli_every, options.seed, options.budget)) else 1
    )
