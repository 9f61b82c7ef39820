"""The envelope swept solid (swept.mesh.envelope) beside the Jacobian path (swept.solve).

Cases: tests/cases/capsule.toml, ball_torus.toml and helix.toml (a ball translated, revolved
on a circle, carried along a helix), each timed end to end from the loaded spec after one
warm-up run (lambdify caches, imports), best of ``--repeat``. Volume errors are relative to
the closed forms of tests/cases; ratios are envelope / Jacobian.

    python benchmarks/bench_envelope.py [--repeat N] [--resolution N]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parents[1] / "tests"))

import swept  # noqa: E402
from cases import CASES  # noqa: E402
from swept.mesh.envelope import sweep_envelope  # noqa: E402

NAMES = ("capsule", "ball_torus", "helix")


def timed(build, name: str, repeat: int) -> tuple[float, float, int]:
    """(best seconds, volume, triangles) of ``build(sweep)`` on a freshly loaded spec."""
    build(CASES[name].sweep())
    best, solid = float("inf"), None
    for _ in range(repeat):
        sweep = CASES[name].sweep()
        start = time.perf_counter()
        solid = build(sweep)
        best = min(best, time.perf_counter() - start)
    return best, solid.volume, len(solid.mesh.faces)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--resolution", type=int, default=48)
    args = parser.parse_args()
    paths = {
        "envelope": lambda sweep: sweep_envelope(sweep, args.resolution),
        "jacobian": lambda sweep: swept.solve(sweep).solid,
    }
    head = f"{'case':11} {'path':9} {'seconds':>8} {'rel. vol. error':>16} {'triangles':>10}"
    print(head + f" {'time ratio':>11} {'error ratio':>12}")
    for name in NAMES:
        exact = CASES[name].volume
        rows = {path: timed(build, name, args.repeat) for path, build in paths.items()}
        errors = {path: (volume - exact) / exact for path, (_, volume, _) in rows.items()}
        for path, (seconds, _, triangles) in rows.items():
            line = f"{name:11} {path:9} {seconds:8.2f} {errors[path]:16.2e} {triangles:10d}"
            if path == "envelope":
                time_ratio = seconds / rows["jacobian"][0]
                error_ratio = abs(errors[path]) / abs(errors["jacobian"])
                line += f" {time_ratio:11.2f} {error_ratio:12.3f}"
            print(line)


if __name__ == "__main__":
    main()
