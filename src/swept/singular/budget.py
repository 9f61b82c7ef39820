"""Time limits for symbolic work, which SymPy cannot bound by itself.

The budget counts this process's CPU time (``ITIMER_PROF``), not the wall clock: on a
machine busy with other work a face's factoring gets the same seconds of its own as on an
idle one, so the same spec gets the same closed forms (with wall-clock seconds a loaded
2-core machine ran out mid-way through the stages of the 5-joint arm and refused a solid
an idle one builds). The wall clock is bounded by :mod:`swept.deadline`.
"""

from __future__ import annotations

import signal
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager

TIMER = getattr(signal, "ITIMER_PROF", None)  # user and system time of all threads
SIGNAL = getattr(signal, "SIGPROF", None)
AGAIN = 0.05  # CPU seconds between repeats of the signal once the budget is spent


class OutOfTime(Exception):
    """The symbolic budget ran out; the caller falls back to numbers."""


@contextmanager
def time_limit(seconds: float) -> Iterator[None]:
    """Raise :class:`OutOfTime` inside the block after ``seconds`` of the process's CPU
    time (main thread, POSIX).

    Limits nest: an inner one never outlasts the outer, and on leaving it the outer's
    timer runs on with what is left of it (an inner limit that switched the timer off on
    exit left the rest of a face's analysis unbounded: factoring ran for minutes).
    Once spent, the signal repeats every ``AGAIN`` seconds until the block is left: an
    exception raised while Python runs a garbage-collector callback or a ``__del__`` is
    printed and dropped, and a single signal landing there left the block unbounded.
    Elsewhere (other threads, no SIGPROF) the block runs unbounded: the limit is a
    guard against hangs, not part of the result.
    """
    usable = (
        seconds > 0
        and TIMER is not None
        and hasattr(signal, "setitimer")
        and threading.current_thread() is threading.main_thread()
    )
    if not usable:
        yield
        return
    # usable, so TIMER is set: SIGPROF comes with ITIMER_PROF on every POSIX system
    assert TIMER is not None and SIGNAL is not None

    def expire(signum, frame):
        raise OutOfTime(f"symbolic budget of {seconds:g} s spent")

    outer, _ = signal.getitimer(TIMER)
    started = time.process_time()
    previous = signal.signal(SIGNAL, expire)
    signal.setitimer(TIMER, min(seconds, outer) if outer > 0 else seconds, AGAIN)
    try:
        yield
    finally:
        for _ in range(1000):  # a repeat landing in here is dropped and the timers reset
            try:
                signal.setitimer(TIMER, 0)
                signal.signal(SIGNAL, previous)
                if outer > 0:  # the outer limit's rest; at once if it ran out meanwhile
                    left = outer - (time.process_time() - started)
                    signal.setitimer(TIMER, max(left, 1e-6), AGAIN)
                break
            except OutOfTime:
                continue
