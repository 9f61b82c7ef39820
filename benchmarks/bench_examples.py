"""Every built-in example as a user runs it: ``swept run NAME`` in a fresh process.

Prints the seconds of each stage (from the run's own report.json), the whole command's wall
time (interpreter start and imports included: what the user waits for), and the check's
share of it, both of the whole command and of the stages alone (load to output). Baseline:
the times seed 000 reports for its examples in Mathematica on a 300 MHz Pentium II
(10.987 s for the rotated surface, 12.812 s for the RRPRR robot), printed as ratios beside
ours. Run: ``python benchmarks/bench_examples.py [NAME ...]``.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from swept import examples

PAPER_SECONDS = {"paper-rotated-surface": 10.987, "paper-robot-rrprr": 12.812}
STAGES = ["singular", "mesh", "solid", "classify", "check", "output"]
RUN = "import sys; from swept.cli import main; sys.exit(main())"


def run(name: str) -> dict[str, float]:
    """The stage seconds of one ``swept run`` and its wall time, as ``"swept run"``."""
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / name
        start = time.perf_counter()
        subprocess.run(
            [sys.executable, "-c", RUN, "run", name, "--out", str(out)],
            check=True,
            capture_output=True,
        )
        wall = time.perf_counter() - start
        report = json.loads((out / "report.json").read_text())
    return {**report["timings"], "swept run": wall}


def main(names: list[str]) -> None:
    columns = [*STAGES, "swept run"]
    print(
        f"{'example':26s}"
        + "".join(f"{c:>10s}" for c in columns)
        + "   check/run  check/stages   paper/ours (symbolic)"
    )
    for name in names or examples.names("sweep"):
        times = run(name)
        row = "".join(f"{times.get(c, 0.0):10.3f}" for c in columns)
        check = times.get("check", 0.0)
        of_run = check / times["swept run"]
        of_stages = check / sum(times.get(c, 0.0) for c in STAGES)
        paper, symbolic = PAPER_SECONDS.get(name), times.get("singular")
        # a staged build (the RRPRR) has no symbolic stage of its own to compare with
        ratio = f"   {paper / symbolic:.1f}x" if paper and symbolic else ""
        print(f"{name:26s}{row}   {of_run:9.0%}  {of_stages:12.0%}{ratio}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
