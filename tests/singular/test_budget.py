"""The symbolic time limit (swept.singular.budget): it stops its block even where Python
drops the first signal's exception."""

import contextlib
import threading
import time

import numpy as np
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


def test_other_threads_do_not_spend_it():
    """The budget is the main thread's CPU time: mesh threads beside the analysis (NumPy
    and manifold3d release the GIL) must not run it out."""
    stop = threading.Event()

    def burn() -> None:
        values = np.random.default_rng(0).uniform(size=2_000_000)
        while not stop.is_set():
            np.sort(values)

    helper = threading.Thread(target=burn, daemon=True)
    helper.start()
    try:
        with time_limit(0.6):
            start = time.thread_time()
            while time.thread_time() - start < 0.4:
                pass
    finally:
        stop.set()
        helper.join()


def test_limits_opened_while_an_outer_one_is_spent_leave_nothing_open():
    """The outer limit's repeated signal can land while an inner one is being opened
    (its first exception dropped): no deadline may stay open after, or its signal would
    come for ever."""
    from swept.singular import budget

    with pytest.raises(OutOfTime), time_limit(0.05):
        with contextlib.suppress(OutOfTime):
            _spin(0.2)
        for _ in range(300):
            with contextlib.suppress(OutOfTime), time_limit(5.0):
                _spin(0.002)
        _spin(1.0)
    assert budget._WATCHER.depth() == 0
    _spin(0.3)  # no stray OutOfTime


def test_nested_limits_beside_a_python_thread_still_end():
    """A Python thread beside the main one hands the GIL back and forth at the points
    where signals are handled: a signal that landed inside a lock's ``__enter__`` (the
    watcher's condition) left that lock held, the watcher waited on it for ever, and the
    outer limit never came (1 of 5 runs of this on the code before, 12 of 15 under a
    loaded machine). Every run must end in OutOfTime."""
    stop = threading.Event()

    def busy() -> None:
        while not stop.is_set():
            sum(range(1000))

    helper = threading.Thread(target=busy, daemon=True)
    helper.start()
    try:
        for _ in range(5):
            with pytest.raises(OutOfTime), time_limit(0.05):
                for _ in range(100):
                    with contextlib.suppress(OutOfTime), time_limit(5.0):
                        _spin(0.002)
                _spin(0.5)
    finally:
        stop.set()
        helper.join()
