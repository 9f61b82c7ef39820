"""Time limits for symbolic work, which SymPy cannot bound by itself."""

from __future__ import annotations

import signal
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager


class OutOfTime(Exception):
    """The symbolic budget ran out; the caller falls back to numbers."""


@contextmanager
def time_limit(seconds: float) -> Iterator[None]:
    """Raise :class:`OutOfTime` inside the block after ``seconds`` (main thread, POSIX).

    Limits nest: an inner one never outlasts the outer, and on leaving it the outer's
    timer runs on with what is left of it (an inner limit that switched the timer off on
    exit left the rest of a face's analysis unbounded: factoring ran for minutes).
    Elsewhere (other threads, no SIGALRM) the block runs unbounded: the limit is a
    guard against hangs, not part of the result.
    """
    usable = (
        seconds > 0
        and hasattr(signal, "setitimer")
        and threading.current_thread() is threading.main_thread()
    )
    if not usable:
        yield
        return

    def expire(signum, frame):
        raise OutOfTime(f"symbolic budget of {seconds:g} s spent")

    outer, _ = signal.getitimer(signal.ITIMER_REAL)
    started = time.monotonic()
    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, min(seconds, outer) if outer > 0 else seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
        if outer > 0:  # the outer limit's rest; at once if it ran out meanwhile
            left = outer - (time.monotonic() - started)
            signal.setitimer(signal.ITIMER_REAL, max(left, 1e-6))
