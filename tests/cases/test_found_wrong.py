"""Wrong solids the correctness fuzzer found (benchmarks/fuzz_correctness.py), kept with
their closed forms. Each was caught by the certification (NOT CERTIFIED), never reported
as exact."""

from math import pi
from pathlib import Path

import pytest

import swept

FOUND = Path(__file__).parent / "found"


def test_an_implicit_ball_turned_past_a_full_turn_is_a_torus():
    """Fuzz seed 10 case 104 came out 4.75333, 4.9 % short: the range of a motion angle
    past its period was cut to one period only without a domain; an implicit entity always
    has one, and the overlapping turn's union lost volume."""
    result = swept.solve(swept.load(FOUND / "implicit_ball_past_full_turn.toml"))
    torus = 2 * pi**2 * (5 / 4) * (9 / 20) ** 2
    assert result.certified
    assert result.volume == pytest.approx(torus, rel=1e-3)
