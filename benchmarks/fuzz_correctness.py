"""Property-based correctness fuzzing: random specs with independent truths against swept.

    python benchmarks/fuzz_correctness.py [--cases 1000] [--seed 0] [--timeout 300]
                                          [--jobs 2] [--family elbow] [--show 17]
                                          [--save DIR]

Each case is drawn by tests/cases/truths/families.py (serial arms with analytic inverse
kinematics: elbow 3R, SCARA, RRP and 2-joint arms; rotations of boxes and balls, partial
and past a full turn; screws of balls and disks; ellipsoid and cylinder along segments,
a ball over a parallelogram or a triangle), solved by swept in a child process with a time
limit, and judged as test_truths does: right within 0.1 % of a closed form or 0.3 % of a
Monte Carlo truth (never under 4 standard errors; a zero-volume truth is met by 0 or a
refusal). Counted: cases, right, wrong, refused / no solid, crashed (timeouts too), and
how many were reported certified (report["boundary"]["certified"]) yet wrong, the number
that must be 0. ``--show K`` prints case K's spec and truth and exits; ``--save`` writes
the specs of the wrong, crashed and timed-out cases there.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections import Counter
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from cases.truths.families import FAMILIES, draw  # noqa: E402
from cases.truths.runner import solve_in_child  # noqa: E402

TRUTH_POINTS = 2_000_000  # an estimated truth's stderr is then ~1e-3 relative or less


def tolerance(volume: float, stderr: float) -> float:
    relative = 1e-3 if stderr == 0 else 3e-3
    return max(relative * abs(volume), 4 * stderr, 1e-9)


def judge(volume: float, stderr: float, got: dict) -> str:
    """right | wrong | refused | crashed."""
    if got["status"] in ("refused", "no solid"):
        return "right" if volume == 0 and got["status"] == "refused" else "refused"
    if got["status"] in ("crashed", "timeout"):
        return "crashed"
    return "right" if abs(got["volume"] - volume) <= tolerance(volume, stderr) else "wrong"


def run_case(seed: int, index: int, family: str | None, timeout: float) -> dict:
    start = time.perf_counter()
    try:
        case = draw(seed, index, family)
        volume, stderr = case.truth(TRUTH_POINTS, np.random.default_rng([seed, index, 1]))
    except Exception as exc:  # a bad draw is the fuzzer's fault: say so, do not count it
        return {"index": index, "family": family or "?", "skip": f"{type(exc).__name__}: {exc}"}
    got = solve_in_child(case.spec, timeout)
    return {
        "index": index,
        "family": case.family,
        "spec": case.spec,
        "truth": volume,
        "stderr": stderr,
        "got": got,
        "verdict": judge(volume, stderr, got),
        "seconds": time.perf_counter() - start,
    }


def line(r: dict) -> str:
    if "skip" in r:
        return f"{r['index']:5d} {r['family']:24s} skipped draw: {r['skip']}"
    got = r["got"]
    volume = got.get("volume")
    if volume is not None and r["truth"]:
        relative = f"{(volume - r['truth']) / r['truth']:+.3%}"
    else:
        relative = "-" if volume is None else f"{volume:+.2g} abs"
    swept = f"{volume:.6g}" if volume is not None else got["status"]
    certified = "" if got.get("certified") is None else f" certified={got['certified']}"
    why = ""
    if r["verdict"] != "right":
        why = " | " + " ".join((got.get("error") or "; ".join(got.get("notes") or [])).split())
    return (
        f"{r['index']:5d} {r['family']:24s} truth {r['truth']:.6g} swept {swept:>12s} "
        f"{relative:>9s} {got['seconds']:6.1f} s {r['verdict']}{certified}{why}"
    )[:400]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--timeout", type=float, default=300.0, help="seconds per case")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--family", choices=sorted(FAMILIES))
    parser.add_argument("--show", type=int, help="print one case's spec and truth")
    parser.add_argument("--save", type=Path, help="write failing cases' specs here")
    parser.add_argument("--json", type=Path, help="write every case's result here")
    args = parser.parse_args(argv)
    if args.show is not None:
        case = draw(args.seed, args.show, args.family)
        volume, stderr = case.truth(TRUTH_POINTS, np.random.default_rng([args.seed, args.show, 1]))
        print(case.spec)
        print(f"# {case.family}: truth {volume!r} +- {stderr:.2g}")
        return 0
    counts: Counter = Counter()
    by_family: dict[str, Counter] = {}
    certified_wrong = certified = 0
    results = []
    with ThreadPoolExecutor(args.jobs) as pool:
        futures = [
            pool.submit(run_case, args.seed, i, args.family, args.timeout)
            for i in range(args.cases)
        ]
        for future in futures:
            r = future.result()
            results.append(r)
            print(line(r), flush=True)
            if "skip" in r:
                counts["skipped draws"] += 1
                continue
            counts["cases"] += 1
            counts[r["verdict"]] += 1
            by_family.setdefault(r["family"], Counter())[r["verdict"]] += 1
            if r["got"]["status"] == "timeout":
                counts["timeouts (in crashed)"] += 1
            if r["got"].get("certified"):
                certified += 1
                certified_wrong += r["verdict"] == "wrong"
            if args.save and r["verdict"] in ("wrong", "crashed"):
                args.save.mkdir(parents=True, exist_ok=True)
                (args.save / f"case_{r['index']}.toml").write_text(
                    r["spec"] + f"\n# truth {r['truth']!r} +- {r['stderr']:.2g}\n"
                )
    if args.json:
        args.json.write_text(json.dumps(results, indent=1, default=float) + "\n")
    print()
    print(
        f"cases {counts['cases']}: right {counts['right']}, wrong {counts['wrong']}, "
        f"refused/no solid {counts['refused']}, crashed {counts['crashed']} "
        f"(timeouts {counts['timeouts (in crashed)']})"
    )
    print(f"certified {certified}, certified yet wrong {certified_wrong} (must be 0)")
    if counts["skipped draws"]:
        print(f"skipped draws (fuzzer errors, not counted): {counts['skipped draws']}")
    for family, tally in sorted(by_family.items()):
        print(f"  {family:24s} " + ", ".join(f"{k} {v}" for k, v in sorted(tally.items())))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
