"""How long ``swept --help`` and ``swept examples`` take to start, beside the floor of a bare
interpreter and of ``import typer`` (the command cannot start faster than its framework).

Each command runs ``--runs`` times in a fresh interpreter, as the ``swept`` script runs
it (``swept.cli.main``); printed: the best and the median wall time and the median CPU
time (user + system, less disturbed by other processes on a shared machine), in
milliseconds.

    PYTHONPATH=src python benchmarks/bench_startup.py [--runs 15]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time

MAIN = "import sys; from swept.cli import main; sys.exit(main(sys.argv[1:]))"
CASES = {
    "python -c pass": ["-c", "pass"],
    "import typer": ["-c", "import typer"],
    "import swept.cli": ["-c", "import swept.cli"],
    "swept --help": ["-c", MAIN, "--help"],
    "swept examples": ["-c", MAIN, "examples"],
    "swept run --help": ["-c", MAIN, "run", "--help"],
}


def timed(arguments: list[str]) -> tuple[float, float]:
    """(wall, CPU) seconds of one run of the interpreter with ``arguments``."""
    before = os.times()
    start = time.perf_counter()
    subprocess.run([sys.executable, *arguments], check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - start
    after = os.times()
    cpu = (after.children_user - before.children_user) + (
        after.children_system - before.children_system
    )
    return wall, cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=15)
    runs = parser.parse_args().runs
    print(f"{'':<18} {'best':>7} {'median':>7} {'cpu':>7}  (ms, {runs} runs)")
    for label, arguments in CASES.items():
        timed(arguments)  # a first run fills the file cache
        walls, cpus = zip(*(timed(arguments) for _ in range(runs)))
        best, median = min(walls), statistics.median(walls)
        cpu = statistics.median(cpus)
        print(f"{label:<18} {best * 1e3:7.0f} {median * 1e3:7.0f} {cpu * 1e3:7.0f}")


if __name__ == "__main__":
    main()
