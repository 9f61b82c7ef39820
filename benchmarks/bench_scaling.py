"""Cost against the number of parameters N: a ball carried by N - 3 translations in turn.

The solid is the Minkowski sum of the ball (radius r) and the zonotope Z of the
translation vectors g_i, whose volume is Steiner's polynomial in closed form
(tests/cases ``steiner_zonotope``, which the N = 6 truth there uses too). From
N = 5 the solid is built in stages (issue 10: the cost should grow with N, not 2^N).
Printed per N (benchmarks/growth.py): seconds of ``swept.solve``, the ratio to the
previous N, peak memory, volume against the closed form, whether certified. Baseline:
the N = 4 run of the same process.

    python benchmarks/bench_scaling.py [--max-n 7]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from growth import growth_table

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from cases import steiner_zonotope  # noqa: E402

RADIUS = 0.3
GENERATORS = [(1.0, 0.0, 0.0), (0.3, 0.9, 0.0), (0.2, -0.3, 0.8), (-0.5, 0.4, 0.5)]


def spec(n: int) -> str:
    """The ball and its first n - 3 translations, one motion (and parameter) each."""
    lines = [
        f'name = "ball-zonotope-{n}"',
        "[parameters]",
        f"rho = [0, {RADIUS}]",
        'theta = [0, "pi"]',
        'phi = [0, "2*pi"]',
    ]
    lines += [f"t{i} = [0, 1]" for i in range(n - 3)]
    lines += [
        "[entity]",
        'type = "parametric"',
        'point = ["rho*sin(theta)*cos(phi)", "rho*sin(theta)*sin(phi)", "rho*cos(theta)"]',
    ]
    for i, g in enumerate(GENERATORS[: n - 3]):
        offset = ", ".join(f'"{c}*t{i}"' for c in g)
        lines += ["[[motions]]", 'type = "translation"', f"offset = [{offset}]"]
    return "\n".join(lines)


def truth(n: int) -> float:
    return steiner_zonotope(GENERATORS[: n - 3], RADIUS)[0]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-n", type=int, default=7)
    args = parser.parse_args()
    growth_table(range(4, args.max_n + 1), spec, truth)


if __name__ == "__main__":
    main()
