"""Shared fixtures: built-in examples, solved once per session (they are immutable)."""

import functools
import os
from pathlib import Path

import pytest

import swept
from swept import examples

# Subprocesses (the command line, killed writers) run the swept under test, not whichever
# copy is installed.
os.environ["PYTHONPATH"] = os.pathsep.join(
    [str(Path(swept.__file__).resolve().parents[1]), *filter(None, [os.environ.get("PYTHONPATH")])]
)


@functools.cache
def solved(name: str) -> swept.Result:
    return swept.solve(swept.load(examples.path(name)), solid=False)


@pytest.fixture(scope="session")
def solve_example():
    return solved
