"""Mesh work on every core: NumPy's array loops release the GIL, so threads of one
process share the cores without copying any mesh.

manifold3d (3.5) does not: a boolean holds the GIL to its end (a Python thread spinning
beside a union ran at 2 % of its idle rate), but runs on every core itself (1.85 cores on
two). So a union overlaps NumPy work in other threads, never Python work; to run Python
beside the unions would take processes.

Only mesh work runs here, never symbolic work: the symbolic budget is the main thread's
CPU time (:mod:`swept.singular.budget`), which it keeps only there.
The threads are daemons, and the caller waits in short steps: a time limit
(:mod:`swept.deadline`) still interrupts the caller, and the process can still end while
a C++ call that cannot be stopped runs on in one of them.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable, Iterable, Sized
from typing import Generic, TypeVar, cast

T = TypeVar("T")
R = TypeVar("R")
A = TypeVar("A")
B = TypeVar("B")

STEP = 0.05  # seconds between the caller's looks at the calls
NAME = "swept mesh worker"


def running() -> int:
    """How many of :func:`each`'s threads are still alive: a caller interrupted or stopped
    by a time limit leaves them finishing their calls, which nothing can stop."""
    return sum(t.name == NAME and t.is_alive() for t in threading.enumerate())


def each(
    function: Callable[[T], R],
    items: Iterable[T],
    done: Callable[[int], None] | None = None,
) -> list[R]:
    """``[function(item) for item in items]``, the calls spread over the cores; ``done(k)``
    is told as each call ends (k calls ended so far). The first error raised in a call is
    raised here, and no call starts after it.

    ``items`` are drawn in the calling thread while the calls on those before run: an
    item that only the main thread can make (a symbolic analysis, whose budget it alone
    keeps, :mod:`swept.singular.budget`) is made beside the mesh work on the last one.

    Examples
    --------
    >>> each(lambda x: x * x, [1, 2, 3])
    [1, 4, 9]
    >>> each(lambda x: x + 1, (x * 10 for x in range(3)))
    [1, 11, 21]
    """
    cores = os.cpu_count() or 1
    workers = min(len(items), cores) if isinstance(items, Sized) else cores
    if workers <= 1:
        out = []
        for k, item in enumerate(items):
            out.append(function(item))
            if done:
                done(k + 1)
        return out
    calls = _Calls(function)
    for _ in range(workers):
        threading.Thread(target=calls.work, name=NAME, daemon=True).start()
    told = 0
    try:
        for item in items:
            calls.add(item)
            told = calls.tell(done, told, wait=False)
        calls.close()
        while told < len(calls.items):
            told = calls.tell(done, told, wait=True)
    finally:
        calls.halt()
    return calls.results


def both(first: Callable[[], A], second: Callable[[], B]) -> tuple[A, B]:
    """``(first(), second())``, the two calls side by side (:func:`each`).

    >>> both(lambda: 1, lambda: "two")
    (1, 'two')
    """
    one, two = each(lambda call: call(), [first, second])
    return cast(A, one), cast(B, two)


class _Calls(Generic[T, R]):
    """The shared state of :func:`each`'s threads: the items drawn so far, whether all are,
    the next to call, the results, the first error."""

    def __init__(self, function: Callable[[T], R]):
        self.function = function
        self.items: list[T] = []
        self.results: list = []
        self.next = self.ended = 0
        self.error: BaseException | None = None
        self.closed = self.stop = False
        self.changed = threading.Condition()

    def add(self, item: T) -> None:
        with self.changed:
            self.items.append(item)
            self.results.append(None)
            self.changed.notify_all()

    def close(self) -> None:
        """No more items come."""
        with self.changed:
            self.closed = True
            self.changed.notify_all()

    def halt(self) -> None:
        """No call starts after this."""
        with self.changed:
            self.stop = True
            self.changed.notify_all()

    def tell(self, done: Callable[[int], None] | None, told: int, wait: bool) -> int:
        """Raise the first error; tell ``done`` of the calls ended since ``told`` (after
        waiting a ``STEP`` for one if ``wait``); the count told."""
        with self.changed:
            if wait and self.ended == told and self.error is None:
                self.changed.wait(STEP)
            ended, error = self.ended, self.error
        if error is not None:
            raise error
        while done and told < ended:
            told += 1
            done(told)
        return ended

    def work(self) -> None:
        while True:
            with self.changed:
                while not (self.stop or self.error or self.closed or self.next < len(self.items)):
                    self.changed.wait()
                if self.stop or self.error is not None or self.next >= len(self.items):
                    return
                k, self.next = self.next, self.next + 1
                item = self.items[k]
            try:
                result = self.function(item)
            except BaseException as error:  # handed to the caller, which raises it
                with self.changed:
                    self.error = self.error or error
                    self.changed.notify_all()
                return
            with self.changed:
                self.results[k] = result
                self.ended += 1
                self.changed.notify_all()
