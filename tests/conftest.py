"""Shared fixtures: built-in examples, solved once per session (they are immutable)."""

import functools

import pytest

import swept
from swept import examples


@functools.cache
def solved(name: str) -> swept.Result:
    return swept.solve(swept.load(examples.path(name)), solid=False)


@pytest.fixture(scope="session")
def solve_example():
    return solved
