"""Cost against the number of joints N on one family of arms, a joint added at a time.

An elbow arm (waist, shoulder, elbow: links 1 and 0.6, full turns, the elbow over
[0, pi]) whose wrist centre fills the shell 0.4 <= |W| <= 1.6; then wrist joints through
W, the last carrying the tool 0.15 from W (N = 4: one joint, the tool on a circle about
its axis; N = 5, 6: the tool reaches every direction, the shell 0.25 <= |p| <= 1.75 in
closed form; N = 7: a last joint whose axis is 0.08 off the wrist centre, the tool 0.07
off that axis, so the tool is 0.01 to 0.15 from W and fills the same shell). Printed per
N: seconds of ``swept.solve`` (the solid, classified and certified), the ratio to the
previous N (issue 10: it must not double per joint), the peak resident memory of the
process so far, the volume against the closed form where there is one, and whether the
solid is certified.

    python benchmarks/bench_arms.py [--max-n 7]
"""

from __future__ import annotations

import argparse
import math

from growth import growth_table

ARM = [
    '{ theta = "q1", d = 0, a = 0, alpha = "pi/2" }',
    '{ theta = "q2", d = 0, a = 1, alpha = 0 }',
    '{ theta = "q3", d = 0, a = "3/5", alpha = 0 }',
]
RANGES = ['["-pi", "pi"]', '["-pi", "pi"]', '[0, "pi"]']
WRISTS = {
    3: ([], [], "[0, 0, 0]"),
    4: (['{ theta = "q4", d = 0, a = "3/20", alpha = "pi/2" }'], ['["-pi", "pi"]'], "[0, 0, 0]"),
    5: (
        [
            '{ theta = "q4", d = 0, a = 0, alpha = "pi/2" }',
            '{ theta = "q5", d = 0, a = "3/20", alpha = 0 }',
        ],
        ['["-pi", "pi"]', '["-pi/2", "pi/2"]'],
        "[0, 0, 0]",
    ),
    6: (
        [
            '{ theta = "q4", d = 0, a = 0, alpha = "pi/2" }',
            '{ theta = "q5", d = 0, a = 0, alpha = "-pi/2" }',
            '{ theta = "q6", d = "3/25", a = 0, alpha = 0 }',
        ],
        ['["-pi", "pi"]', '["-pi", "pi"]', '["-pi", "pi"]'],
        '["9/100", 0, 0]',
    ),
    7: (
        [
            '{ theta = "q4", d = 0, a = 0, alpha = "pi/2" }',
            '{ theta = "q5", d = 0, a = 0, alpha = "-pi/2" }',
            '{ theta = "q6", d = 0, a = "2/25", alpha = 0 }',
            '{ theta = "q7", d = 0, a = "7/100", alpha = 0 }',
        ],
        ['["-pi", "pi"]', '["-pi", "pi"]', '["-pi", "pi"]', '[0, "pi"]'],
        "[0, 0, 0]",
    ),
}
SHELL = 4 / 3 * math.pi * (1.75**3 - 0.25**3)
TRUTHS = {3: 4 / 3 * math.pi * (1.6**3 - 0.4**3), 5: SHELL, 6: SHELL, 7: SHELL}


def spec(n: int) -> str:
    rows, ranges, tool = WRISTS[n]
    lines = [f'name = "arm-{n}"', "[parameters]"]
    lines += [f"q{i + 1} = {r}" for i, r in enumerate(RANGES + ranges)]
    lines += ["[robot]", "dh = [", *(f"  {row}," for row in ARM + rows), "]", f"tool = {tool}"]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-n", type=int, default=7)
    args = parser.parse_args()
    growth_table(range(3, args.max_n + 1), spec, TRUTHS.get)


if __name__ == "__main__":
    main()
