"""Wrong solids the correctness fuzzer found (benchmarks/fuzz_correctness.py), each kept
with its closed form until it comes out right. Each was caught by the certification
(NOT CERTIFIED), never reported as exact; a strict xfail says what is still wrong."""

from math import pi
from pathlib import Path

import pytest

import swept

FOUND = Path(__file__).parent / "found"


@pytest.mark.xfail(
    strict=True,
    reason="issue 10: an implicit ball turned past a full turn comes out 4.75333, 4.9 % "
    "short of the torus, NOT CERTIFIED (101 of 8000 check points outside the mesh)",
)
def test_an_implicit_ball_turned_past_a_full_turn_is_a_torus():
    result = swept.solve(swept.load(FOUND / "implicit_ball_past_full_turn.toml"))
    torus = 2 * pi**2 * (5 / 4) * (9 / 20) ** 2
    assert result.certified
    assert result.volume == pytest.approx(torus, rel=1e-3)
