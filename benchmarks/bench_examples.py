"""Every built-in example, stage by stage: the seconds of each stage and of a whole run.

Baseline: the times seed 000 reports for its examples in Mathematica on a 300 MHz
Pentium II (10.987 s for the rotated surface, 12.812 s for the RRPRR robot), printed as
ratios beside ours. The check share is the certification's part of a run (load to output).
Run: ``python benchmarks/bench_examples.py [NAME ...]``.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import swept
from swept import examples
from swept.cli import main as cli

PAPER_SECONDS = {"paper-rotated-surface": 10.987, "paper-robot-rrprr": 12.812}


def stages(name: str) -> dict[str, float]:
    start = time.perf_counter()
    sweep = swept.load(examples.path(name))
    load = time.perf_counter() - start
    result = swept.solve(sweep)
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        result.save(Path(folder) / name)
        output = time.perf_counter() - start
        start = time.perf_counter()
        code = cli(["run", name, "--out", str(Path(folder) / "cli")])
        whole = time.perf_counter() - start
    assert code == 0, name
    return {"load": load, **result.timings, "output": output, "swept run": whole}


def main(names: list[str]) -> None:
    columns = ["load", "singular", "mesh", "solid", "classify", "check", "output", "swept run"]
    print(
        f"{'example':26s}"
        + "".join(f"{c:>11s}" for c in columns)
        + "   check share   paper/ours (symbolic)"
    )
    for name in names or examples.names():
        times = stages(name)
        row = "".join(f"{times.get(c, 0.0):11.3f}" for c in columns)
        share = times.get("check", 0.0) / sum(times.get(c, 0.0) for c in columns[:-1])
        paper = PAPER_SECONDS.get(name)
        ratio = f"   {paper / times['singular']:.1f}x" if paper else ""
        print(f"{name:26s}{row}   {share:10.0%}{ratio}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
