"""Mesh work spread over threads: results in order, errors raised, limits still felt."""

import threading
import time

import pytest

from swept.deadline import TimeLimit, deadline
from swept.mesh.threads import each


def test_results_come_in_the_order_of_the_items_whatever_order_the_calls_end_in():
    ended = []

    def slow_first(x):
        time.sleep(0.2 if x == 0 else 0.0)
        return x * x

    assert each(slow_first, [0, 1, 2, 3], done=ended.append) == [0, 1, 4, 9]
    assert ended == [1, 2, 3, 4]


def test_the_first_error_is_raised_and_no_call_starts_after_it():
    started = []

    def failing(x):
        started.append(x)
        if x == 1:
            raise ValueError("one")
        time.sleep(0.05)
        return x

    with pytest.raises(ValueError, match="one"):
        each(failing, list(range(50)))
    time.sleep(0.2)
    assert len(started) < 50


def test_a_time_limit_interrupts_the_caller_while_a_call_runs_on():
    release = threading.Event()
    start = time.perf_counter()
    with pytest.raises(TimeLimit), deadline(0.3):
        each(lambda x: release.wait(30), [0, 1])
    assert time.perf_counter() - start < 5
    release.set()


def test_items_are_drawn_in_the_calling_thread_while_the_calls_on_earlier_ones_run():
    """The last stage's analyses (main thread only) feed its unions as they end."""
    called = threading.Event()
    drawers = set()

    def drawn():
        for x in range(3):
            drawers.add(threading.current_thread())
            if x == 2:  # the call on an earlier item runs while this one is made
                assert called.wait(5)
            yield x

    def call(x):
        called.set()
        return -x

    assert each(call, drawn()) == [0, -1, -2]
    assert drawers == {threading.current_thread()}


def test_an_error_while_drawing_stops_the_calls():
    def drawn():
        yield 1
        raise KeyError("drawn")

    with pytest.raises(KeyError, match="drawn"):
        each(lambda x: time.sleep(0.05), drawn())
