"""Wall-clock limits: they fire, nest, survive ``except Exception`` and SIGALRM budgets."""

import sys
import time

import pytest

from swept.deadline import TimeLimit, deadline
from swept.singular.budget import OutOfTime, time_limit


def spin() -> None:
    while True:
        sum(range(50))


def test_fires_through_handlers_of_ordinary_errors():
    started = time.monotonic()
    with pytest.raises(TimeLimit), deadline(0.3):
        try:
            spin()
        except Exception:  # what SymPy code does in places
            pytest.fail("a time limit must not be swallowed")
    assert time.monotonic() - started < 2


def test_a_limit_that_a_library_wraps_in_its_own_error_is_still_the_limit():
    def wrapping() -> None:  # as pydantic does while it builds a validator
        try:
            spin()
        except BaseException as exc:
            raise RuntimeError(f"SchemaError: {type(exc).__name__}: {exc}") from None

    with pytest.raises(ValueError, match="stopped"), deadline(0.2, lambda: ValueError("stopped")):
        wrapping()
    with pytest.raises(TimeLimit), deadline(0.2):
        wrapping()
    with (  # the outer limit's, wrapped inside an inner block that has not fired
        pytest.raises(ValueError, match="outer"),
        deadline(0.3, lambda: ValueError("outer")),
        deadline(30, lambda: ValueError("inner")),
    ):
        wrapping()
    with pytest.raises(RuntimeError, match="not a limit"), deadline(30):
        raise RuntimeError("not a limit")


def test_nested_limits_each_raise_their_own_error():
    with (
        pytest.raises(ValueError, match="outer"),
        deadline(0.4, lambda: ValueError("outer")),
        deadline(30, lambda: ValueError("inner")),
    ):
        spin()
    with (
        pytest.raises(ValueError, match="inner"),
        deadline(30, lambda: ValueError("outer")),
        deadline(0.3, lambda: ValueError("inner")),
    ):
        spin()


def test_symbolic_budgets_inside_do_not_cancel_it():
    started = time.monotonic()

    def faces():
        while True:
            try:
                with time_limit(0.1):
                    spin()
            except OutOfTime:
                pass

    with pytest.raises(ValueError, match="whole"), deadline(0.5, lambda: ValueError("whole")):
        faces()
    assert time.monotonic() - started < 2


def test_a_block_stuck_in_a_call_that_frees_the_gil_is_reported(monkeypatch):
    """The interrupt reaches Python only between bytecodes; a C++ call that frees the GIL
    (manifold3d's booleans) can hold the main thread for minutes. ``stuck`` is called
    from the watchdog GRACE seconds after the limit, while the call still runs."""
    monkeypatch.setattr("swept.deadline.GRACE", 0.3)
    called = []
    start = time.monotonic()
    with pytest.raises(TimeLimit), deadline(0.2, stuck=lambda: called.append(time.monotonic())):
        time.sleep(1.5)  # a simulated interrupt does not wake a sleep: a stuck call
    assert len(called) == 1 and 0.45 <= called[0] - start < 1.4


def test_a_finished_block_is_never_interrupted_later():
    with deadline(0.1):
        pass
    time.sleep(0.3)  # a late TimeLimit would raise here


def test_an_inner_symbolic_budget_leaves_the_outer_one_running():
    """A face's budget around a minor's own: leaving the inner one must not switch the
    outer off (factoring after it ran for minutes in a tilted-axis property test)."""
    started = time.monotonic()
    with pytest.raises(OutOfTime), time_limit(0.3):
        with time_limit(5):
            pass
        spin()
    assert time.monotonic() - started < 2
    with pytest.raises(OutOfTime), time_limit(0.2), time_limit(30):  # inner within outer
        spin()
    assert time.monotonic() - started < 3


def test_a_limit_swallowed_by_a_finalizer_fires_again(monkeypatch):
    """The interrupt that lands in a ``__del__`` is printed and dropped by Python; the
    watchdog interrupts again (a slow spec load went on past its limit in CI). Dropped
    ones go to a plain hook: a repeat landing inside pytest's own hook made it fail with
    'Failed to process unraisable exception' (a CI flake)."""
    monkeypatch.setattr(sys, "unraisablehook", lambda unraisable: None)

    class Slow:
        def __del__(self):
            spin_for(0.04)

    def spin_for(seconds: float) -> None:
        ends = time.monotonic() + seconds
        while time.monotonic() < ends:
            sum(range(50))

    started = time.monotonic()
    with pytest.raises(TimeLimit), deadline(0.02):  # the first interrupt lands in __del__
        while time.monotonic() - started < 3:
            Slow()  # collected at once
            spin_for(0.03)
    assert time.monotonic() - started < 2


def test_the_symbolic_budget_counts_cpu_time_not_waiting():
    """Time the process spends waiting (another program has the cores) is not spent from
    a face's budget: the same spec gets the same closed forms on a busy machine."""
    with time_limit(0.2):
        time.sleep(0.5)  # no CPU: the budget is untouched
    with pytest.raises(OutOfTime), time_limit(0.2):
        spin()


def test_a_budget_below_the_clock_s_resolution_is_spent_before_the_block():
    """A face solved in a millisecond outran a 1e-6 s budget's signal, or not, by chance
    (a CI flake); below the watcher's resolution the block never starts."""
    ran = []
    for _ in range(20):
        with pytest.raises(OutOfTime), time_limit(1e-6):
            ran.append(1)
    assert not ran
    with time_limit(0.5):  # the outer budget is unharmed by an inner one spent on entry
        with pytest.raises(OutOfTime), time_limit(1e-6):
            ran.append(1)
        ran.append(2)
    assert ran == [2]
