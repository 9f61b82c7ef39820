"""Random short programs with random cutters: the removed volume swept certifies must lie
within its stated error of an independent Monte Carlo of the moves' exact membership
(fresh points, many more than the run-time check's)."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from swept.machining.cutter import Cutter
from swept.machining.gcode import parse_gcode
from swept.machining.job import Machining, Stock
from swept.machining.removal import inside_program, machine

STOCK = Stock((-12.0, -12.0, -4.0), (12.0, 12.0, 0.0))
CUTTERS = st.sampled_from(
    [
        Cutter("flat", 4.0, 10.0),
        Cutter("ball", 4.0, 10.0),
        Cutter("bull", 4.0, 10.0, corner_radius=0.5),
        Cutter("taper", 4.0, 10.0, angle=90.0),
    ]
)
COORD = st.floats(-8, 8, allow_nan=False).map(lambda v: round(v, 3))
DEPTH = st.floats(-3, 1, allow_nan=False).map(lambda v: round(v, 3))


@st.composite
def programs(draw) -> str:
    lines = [f"G0 X{draw(COORD)} Y{draw(COORD)} Z{draw(DEPTH)}"]
    for _ in range(draw(st.integers(1, 5))):
        kind = draw(st.sampled_from(["G1", "G1", "G2", "G3", "G0"]))
        x, y, z = draw(COORD), draw(COORD), draw(DEPTH)
        if kind in ("G2", "G3"):
            radius = draw(st.floats(3, 8).map(lambda v: round(v, 3)))
            lines.append(f"{kind} X{x} Y{y} Z{z} R{radius if draw(st.booleans()) else -radius}")
        else:
            lines.append(f"{kind} X{x} Y{y} Z{z}")
    return "\n".join(lines) + "\n"


def _parsed(text: str):
    try:
        return parse_gcode(text)
    except ValueError:  # an R arc whose chord is longer than 2R: not a program
        return None


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(text=programs(), cutter=CUTTERS)
def test_a_certified_removal_is_within_its_error_of_a_fresh_monte_carlo(text, cutter):
    program = _parsed(text)
    if program is None or not program.segments:
        return
    removal = machine(Machining("random", cutter, program, STOCK), tolerance=2e-3)
    rng = np.random.default_rng(7)
    lower, upper = STOCK.bounds
    n = 400_000
    points = lower + (upper - lower) * rng.uniform(size=(n, 3))
    inside = inside_program(points, cutter, program.segments)
    box = float(np.prod(upper - lower))
    share = inside.mean()
    truth, stderr = box * share, box * math.sqrt(share * (1 - share) / n)
    if removal.certified:
        assert abs(removal.volume - truth) <= removal.volume_error + 4 * stderr, (
            text,
            cutter,
            removal.volume,
            truth,
        )
