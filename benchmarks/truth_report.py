"""swept against every truth of tests/cases/truths: one table row per spec.

    python benchmarks/truth_report.py [--out truth-report.txt] [--timeout 600] [--jobs 2]
                                      [names ...]

Each spec is solved in a child process with a time limit (tests/cases/truths/runner.py),
so a crash or a hang is a row, not the end of the run. Verdicts: right (within
Truth.tolerance: 0.1 % of a closed form, 0.3 % of a Monte Carlo value, at least 4 standard
errors), WRONG, refused (one of swept's errors), no solid, crashed, timeout.
"""

from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from cases.truths import TRUTHS  # noqa: E402
from cases.truths.runner import solve_in_child  # noqa: E402


def verdict(truth, got) -> str:
    if got["status"] == "refused" and truth.volume == 0:
        return "right (refused)"
    if got["status"] != "solid":
        return got["status"]
    return "right" if abs(got["volume"] - truth.volume) <= truth.tolerance else "WRONG"


def shape(truth, got) -> str:
    """bbox and voids against the truth's, where it knows them and a solid was built."""
    if got["status"] != "solid":
        return ""
    parts = []
    if truth.bbox is not None and got.get("bbox") is not None:
        lo, hi = np.array(truth.bbox)
        off = np.abs(np.array(got["bbox"]) - [lo, hi]).max() / np.linalg.norm(hi - lo)
        parts.append("bbox ok" if off <= 2e-3 else f"bbox off {off:.1%} of diag")
    if truth.voids is not None:
        ok = got.get("voids") == truth.voids
        parts.append(f"voids {got.get('voids')}" + ("" if ok else f" (truth {truth.voids})"))
    return ", ".join(parts)


def row(truth, got) -> str:
    volume = f"{got['volume']:.6g}" if got.get("volume") is not None else "-"
    if got.get("volume") is not None and truth.volume:
        relative = f"{(got['volume'] - truth.volume) / truth.volume:+.3%}"
    elif got.get("volume") is not None:
        relative = f"{got['volume']:+.2g} abs"
    else:
        relative = "-"
    certified = got.get("certified")
    flag = "" if certified is None else f" certified={certified}"
    truth_text = f"{truth.volume:.6g}" + (f" +- {truth.stderr:.1g}" if truth.stderr else "")
    extra = shape(truth, got)
    return (
        f"{truth.name:30s} {volume:>12s} {truth_text:>20s} {relative:>10s} "
        f"{got['seconds']:7.1f} s  {verdict(truth, got):16s}{flag}"
        + (f"  {extra}" if extra else "")
    )


def detail(got) -> str:
    text = got.get("error") or "; ".join(got.get("notes") or [])
    return " ".join(text.split())[:300]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*")
    parser.add_argument("--out", type=Path)
    parser.add_argument("--timeout", type=float, default=600.0)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--json", type=Path, help="also write the raw results here")
    parser.add_argument("--load", type=Path, help="render results saved by --json")
    args = parser.parse_args(argv)
    names = args.names or sorted(TRUTHS)
    if args.load:
        results = json.loads(args.load.read_text())
        names = [n for n in names if n in results]
    else:
        with ThreadPoolExecutor(args.jobs) as pool:
            solved = pool.map(lambda n: solve_in_child(TRUTHS[n].spec, args.timeout), names)
            results = dict(zip(names, solved))
    if args.json:
        args.json.write_text(json.dumps(results, indent=1) + "\n")
    header = f"{'spec':30s} {'swept':>12s} {'truth':>20s} {'rel err':>10s} {'time':>9s}  verdict"
    lines = [header, "-" * len(header)]
    lines += [row(TRUTHS[n], results[n]) for n in names]
    counts: dict[str, int] = {}
    for n in names:
        v = verdict(TRUTHS[n], results[n]).replace(" (refused)", "")
        counts[v] = counts.get(v, 0) + 1
    lines += ["", "counts: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())), ""]
    lines += ["methods and notes:"]
    for n in names:
        lines.append(f"  {n}: truth by {TRUTHS[n].method}")
        if detail(results[n]):
            lines.append(f"    swept: {detail(results[n])}")
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        args.out.write_text(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
