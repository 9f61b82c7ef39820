"""Time limits for symbolic work, which SymPy cannot bound by itself.

The budget counts the main thread's CPU time, not the wall clock nor the process's: on a
machine busy with other work a face's factoring gets the same seconds of its own as on an
idle one, so the same spec gets the same closed forms (with wall-clock seconds a loaded
2-core machine ran out mid-way through the stages of the 5-joint arm and refused a solid
an idle one builds), and mesh threads running beside it (:mod:`swept.mesh.threads`) do
not spend it. A watcher thread reads the main thread's CPU clock and signals it once the
budget is spent. The wall clock is bounded by :mod:`swept.deadline`.
"""

from __future__ import annotations

import contextlib
import queue
import signal
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager

SIGNAL = getattr(signal, "SIGPROF", None)
AGAIN = 0.05  # seconds between repeats of the signal once the budget is spent
LEAST = 0.002  # seconds the watcher sleeps at least between looks at the clock


class OutOfTime(Exception):
    """The symbolic budget ran out; the caller falls back to numbers."""


class _Watcher:
    """The deadlines of the open limits (main-thread CPU seconds, innermost last) and the
    thread that signals the main thread when the innermost is passed.

    The main thread takes no lock here: a signal can land between any two bytecodes, and
    one that landed inside ``Condition.__enter__`` once the lock was taken left it held
    for good (the watcher then waited on it for ever, and the limit never came: under a
    loaded machine, 12 of 15 nested limits ran unbounded). The list is changed in single
    operations, the watcher is woken through a C queue, and the watcher thread, started
    before any signal can come, runs for the life of the process.
    """

    def __init__(self) -> None:
        self.deadlines: list[float] = []
        self.wake: queue.SimpleQueue[None] = queue.SimpleQueue()
        self.thread: threading.Thread | None = None

    def depth(self) -> int:
        """How many limits are open: where the next opened is closed (:meth:`close`)."""
        return len(self.deadlines)

    def open(self, seconds: float) -> None:
        """Open a limit of ``seconds`` from now (an inner limit never outlasts the outer)."""
        deadline = time.thread_time() + seconds
        outer = self.deadlines[-1:]
        self.deadlines.append(min([deadline, *outer]))
        if self.thread is None:
            self.thread = threading.Thread(target=self.watch, name="swept budget", daemon=True)
            self.thread.start()
        self.wake.put(None)

    def close(self, depth: int) -> None:
        """Close the limit opened at ``depth`` and any inside it (twice is once)."""
        del self.deadlines[depth:]
        self.wake.put(None)

    def watch(self) -> None:
        main = threading.main_thread()
        assert main.ident is not None and SIGNAL is not None  # time_limit checked both
        clock = time.pthread_getcpuclockid(main.ident)
        wait: float | None = None
        while True:
            with contextlib.suppress(queue.Empty):
                self.wake.get(timeout=wait)
            innermost = self.deadlines[-1:]
            if not innermost:
                wait = None
                continue
            left = innermost[0] - time.clock_gettime(clock)
            if left <= 0:
                signal.pthread_kill(main.ident, SIGNAL)
                left = AGAIN
            # the main thread's CPU time grows no faster than the wall clock
            wait = max(left, LEAST)


_WATCHER = _Watcher()


@contextmanager
def time_limit(seconds: float) -> Iterator[None]:
    """Raise :class:`OutOfTime` inside the block after ``seconds`` of the main thread's CPU
    time (POSIX).

    Limits nest: an inner one never outlasts the outer, and on leaving it the outer runs on
    with what is left of it (an inner limit that switched the timer off on exit left the
    rest of a face's analysis unbounded: factoring ran for minutes).
    Once spent, the signal repeats every ``AGAIN`` seconds until the block is left: an
    exception raised while Python runs a garbage-collector callback or a ``__del__`` is
    printed and dropped, and a single signal landing there left the block unbounded.
    A limit shorter than the watcher's resolution (``LEAST``) is spent on entry: the
    block would otherwise run to its end or not by chance, as a face solved in a
    millisecond outran the signal (``--budget 0.001`` asks for no symbols, and gets none).
    Elsewhere (other threads, no per-thread CPU clock) the block runs unbounded: the
    limit is a guard against hangs, not part of the result.
    """
    usable = (
        seconds > 0
        and SIGNAL is not None
        and hasattr(time, "pthread_getcpuclockid")
        and hasattr(signal, "pthread_kill")
        and threading.current_thread() is threading.main_thread()
    )
    if not usable:
        yield
        return
    assert SIGNAL is not None
    if seconds < LEAST:
        raise OutOfTime(f"symbolic budget of {seconds:g} s is below the clock's {LEAST:g} s")

    def expire(signum, frame):
        raise OutOfTime(f"symbolic budget of {seconds:g} s spent")

    # a repeat of an outer limit's signal can land anywhere: in here, the state set so
    # far is undone by the finally (a deadline left open would signal for ever)
    previous = signal.getsignal(SIGNAL)
    depth = _WATCHER.depth()
    try:
        signal.signal(SIGNAL, expire)
        _WATCHER.open(seconds)
        yield
    finally:
        for _ in range(1000):  # a repeat landing in here is dropped and the state reset
            try:
                _WATCHER.close(depth)
                break
            except OutOfTime:
                continue
        for _ in range(1000):
            try:
                signal.signal(SIGNAL, previous)
                break
            except OutOfTime:
                continue
