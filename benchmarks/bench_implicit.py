"""Implicit entities and constrained domains: the symbolic stage of each, and the whole solve
against the same solid given parametrically (the baseline, in the same process).

Symbolic = load (the box decomposition of the domain, swept.model.cylindrical) + the
singular-set analysis (with the eq. 9 systems written out). Issue 4 asks for under 1 s each.
Run: ``python benchmarks/bench_implicit.py``.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import swept
from swept import examples

CASES = Path(__file__).resolve().parent.parent / "tests" / "cases"
# implicit example -> the same solid given parametrically (None: no parametric twin here)
PAIRS = {
    "implicit-paper-surface": examples.path("paper-rotated-surface"),
    "implicit-capsule": None,
    "implicit-cylinder-rotated": None,
    "implicit-half-ball-screw": None,
    "triangle-revolved": None,
    "implicit-hollow-ball": CASES / "hollow_ball.toml",
    "implicit-cone-slide": None,
    "implicit-cut-ball": None,
    "implicit_capsule": CASES / "capsule.toml",
}


def timed(spec: Path) -> dict[str, float]:
    start = time.perf_counter()
    sweep = swept.load(spec)
    load = time.perf_counter() - start
    start = time.perf_counter()
    result = swept.solve(sweep)
    total = time.perf_counter() - start
    return {
        "load": load,
        "singular": result.timings["singular"],
        "symbolic": load + result.timings["singular"],
        "solve": total,
        "volume": result.volume or float("nan"),
    }


def main(names: list[str]) -> None:
    columns = ["load", "singular", "symbolic", "solve"]
    print(f"{'example':28s}" + "".join(f"{c:>10s}" for c in columns) + "  < 1 s   vs parametric")
    for name in names or PAIRS:
        spec = examples.path(name) or CASES / f"{name}.toml"
        times = timed(spec)
        row = "".join(f"{times[c]:10.3f}" for c in columns)
        verdict = "yes" if times["symbolic"] < 1 else "NO"
        twin = PAIRS.get(name)
        versus = ""
        if twin is not None:
            base = timed(twin)
            versus = (
                f"  solve {times['solve'] / base['solve']:.2f}x its time, "
                f"volumes differ {abs(times['volume'] / base['volume'] - 1):.1e}"
            )
        print(f"{name:28s}{row}  {verdict:5s}{versus}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
