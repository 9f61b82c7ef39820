"""Mesh work on every core: manifold3d's booleans and NumPy's array loops release the GIL,
so threads of one process share the cores without copying any mesh.

Only mesh work runs here, never symbolic work: the symbolic budget counts the process's
CPU time (:mod:`swept.singular.budget`), which threads running beside it would spend.
The threads are daemons, and the caller waits in short steps: a time limit
(:mod:`swept.deadline`) still interrupts the caller, and the process can still end while
a C++ call that cannot be stopped runs on in one of them.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable, Sequence
from typing import Generic, TypeVar

T = TypeVar("T")
R = TypeVar("R")

STEP = 0.05  # seconds between the caller's looks at the calls
NAME = "swept mesh worker"


def running() -> int:
    """How many of :func:`each`'s threads are still alive: a caller interrupted or stopped
    by a time limit leaves them finishing their calls, which nothing can stop."""
    return sum(t.name == NAME and t.is_alive() for t in threading.enumerate())


def each(
    function: Callable[[T], R],
    items: Sequence[T],
    done: Callable[[int], None] | None = None,
) -> list[R]:
    """``[function(item) for item in items]``, the calls spread over the cores; ``done(k)``
    is told as each call ends (k calls ended so far). The first error raised in a call is
    raised here, and no call starts after it.

    Examples
    --------
    >>> each(lambda x: x * x, [1, 2, 3])
    [1, 4, 9]
    """
    workers = min(len(items), os.cpu_count() or 1)
    if workers <= 1:
        out = []
        for k, item in enumerate(items):
            out.append(function(item))
            if done:
                done(k + 1)
        return out
    calls = _Calls(function, items)
    for _ in range(workers):
        threading.Thread(target=calls.work, name=NAME, daemon=True).start()
    told = 0
    try:
        while told < len(items):
            with calls.changed:
                if calls.ended == told and calls.error is None:
                    calls.changed.wait(STEP)
                ended, error = calls.ended, calls.error
            if error is not None:
                raise error
            while done and told < ended:
                told += 1
                done(told)
            told = ended
    finally:
        calls.stop = True
    return calls.results


class _Calls(Generic[T, R]):
    """The shared state of :func:`each`'s threads: the next item, results, the first error."""

    def __init__(self, function: Callable[[T], R], items: Sequence[T]):
        self.function, self.items = function, items
        self.results: list = [None] * len(items)
        self.next = self.ended = 0
        self.error: BaseException | None = None
        self.stop = False
        self.changed = threading.Condition()

    def work(self) -> None:
        while True:
            with self.changed:
                if self.stop or self.error is not None or self.next >= len(self.items):
                    return
                k, self.next = self.next, self.next + 1
            try:
                result = self.function(self.items[k])
            except BaseException as error:  # handed to the caller, which raises it
                with self.changed:
                    self.error = self.error or error
                    self.changed.notify_all()
                return
            with self.changed:
                self.results[k] = result
                self.ended += 1
                self.changed.notify_all()
