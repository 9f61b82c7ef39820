"""Wall-clock limits that nest and that no ``except Exception`` can swallow.

SymPy cannot bound its own work, so swept stops it from outside: when the time is up a
watchdog thread interrupts the main thread (``_thread.interrupt_main`` with :data:`SIGNAL`,
simulated, never sent), whose handler raises :class:`TimeLimit` there at the next Python
step. TimeLimit is a BaseException, like KeyboardInterrupt, so handlers of ordinary errors
on the way let it pass. Python still swallows it where the step was a finalizer or a
``__del__`` (it prints "Exception ignored"), so the watchdog interrupts again, at random
intervals of about :data:`REPEAT` seconds (fixed ones can keep step with a loop's
finalizers), until the block has ended. No process timer is used, so the symbolic
budget's CPU-time limits (:mod:`swept.singular.budget`, SIGPROF) run independently
inside; limits nest. Off the main thread (or without the signal) the block runs
unbounded, as the budget's does.
"""

from __future__ import annotations

import _thread
import random
import signal
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager

SIGNAL = getattr(signal, "SIGUSR2", None)
REPEAT = 0.05
GRACE = 10.0  # seconds past a limit after which a block still running is stuck


class TimeLimit(BaseException):
    """A :func:`deadline` expired; ``limit`` says which."""

    def __init__(self, limit: _Limit):
        super().__init__(f"time limit of {limit.seconds:g} s reached")
        self.limit = limit


class _Limit:
    def __init__(self, seconds: float, stuck: Callable[[], None] | None = None):
        self.seconds = seconds
        self.end = time.monotonic() + seconds
        self.ended = threading.Event()
        self.stuck = stuck
        self.fired = False  # a TimeLimit of this limit has been raised

    def watch(self) -> None:
        """Interrupt the main thread from the end of the limit until the block has left;
        past :data:`GRACE` more seconds, call ``stuck`` (the main thread is in a C++ call,
        which no interrupt reaches until it returns)."""
        assert SIGNAL is not None  # deadline() starts no watchdog without it
        if self.ended.wait(self.seconds):
            return
        while not self.ended.is_set():
            _thread.interrupt_main(SIGNAL)
            self.ended.wait(REPEAT * random.uniform(0.5, 1.5))
            if self.stuck is not None and time.monotonic() > self.end + GRACE:
                if not self.ended.is_set():
                    self.stuck()
                return


_active: list[_Limit] = []
_previous: list = []


def _expire(signum, frame) -> None:
    now = time.monotonic()
    for limit in _active:
        if now >= limit.end - 1e-3 and not limit.ended.is_set():
            limit.fired = True
            raise TimeLimit(limit)


@contextmanager
def deadline(
    seconds: float,
    error: Callable[[], BaseException] | None = None,
    stuck: Callable[[], None] | None = None,
) -> Iterator[None]:
    """Raise :class:`TimeLimit` inside the block after ``seconds`` of wall-clock time; with
    ``error``, this limit's expiry leaves the block as ``error()`` instead. ``stuck`` is
    called from the watchdog thread where the block has not left :data:`GRACE` seconds
    after that (a command ends the process there: a kernel call can run for minutes).

    An ordinary exception that leaves the block once this limit has fired is taken for the
    limit too: a library that catches everything and raises its own error (pydantic
    building a validator: ``SchemaError: ... TimeLimit: ...``) has wrapped it."""
    usable = SIGNAL is not None and threading.current_thread() is threading.main_thread()
    if not usable:
        yield
        return
    assert SIGNAL is not None  # usable says so
    limit = _Limit(seconds, stuck)
    if not _active:
        _previous[:] = [signal.signal(SIGNAL, _expire)]
    _active.append(limit)
    threading.Thread(target=limit.watch, daemon=True).start()
    try:
        yield
    except TimeLimit as exc:
        limit.ended.set()
        if exc.limit is limit and error is not None:
            raise error() from None
        raise
    except Exception as exc:
        limit.ended.set()
        if not limit.fired:
            raise
        if error is not None:
            raise error() from None
        raise TimeLimit(limit) from exc
    finally:
        limit.ended.set()
        _active.remove(limit)
        if not _active:
            signal.signal(SIGNAL, _previous.pop())
