"""The symbolic time limit (swept.singular.budget): it stops its block even where Python
drops the first signal's exception."""

import contextlib
import time

import pytest

from swept.singular.budget import OutOfTime, time_limit


def _spin(seconds: float) -> None:
    start = time.process_time()
    while time.process_time() - start < seconds:
        pass


def test_a_dropped_signal_is_repeated_until_the_block_ends():
    """An OutOfTime raised inside a garbage-collector callback is printed and dropped; the
    limit must still end the block (a one-shot signal let it run unbounded)."""
    start = time.process_time()
    with pytest.raises(OutOfTime), time_limit(0.05):
        with contextlib.suppress(OutOfTime):  # dropped, as Python drops it in a gc callback
            _spin(0.5)
        _spin(2.0)
    assert time.process_time() - start < 1.0


def test_nothing_fires_after_the_block():
    """Leaving the block puts the timer and handler back: no repeat lands outside it,
    and an outer limit runs on with what it has left."""
    with time_limit(5.0):
        with pytest.raises(OutOfTime), time_limit(0.05):
            _spin(1.0)
        _spin(0.3)  # the outer limit still has seconds: no stray OutOfTime
    _spin(0.3)
