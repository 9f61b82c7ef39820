"""The examples in the docstrings run and say what they show (numpydoc's Examples)."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import swept

MODULES = sorted(m.name for m in pkgutil.walk_packages(swept.__path__, "swept."))


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name: str) -> None:
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {name}"
