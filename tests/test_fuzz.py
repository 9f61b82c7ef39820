"""Fuzz targets (tests/fuzzing.py): random specs of the spec grammar with hostile pieces,
random bytes, and the command line on both. Every case is loaded or refused in one line,
within its time budget, and nothing is written outside --out (nor anywhere by a load).

benchmarks/fuzz_specs.py runs the same cases by the ten thousand and prints the counts.
"""

import os
from pathlib import Path
from unittest import mock

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import swept.spec
from fuzzing import bytes_case, cli_case, load_case, sane_spec_texts, spec_bytes, spec_texts
from swept.cli import main

BUDGET = 10.0  # seconds per in-process case; the load's own limit is lowered under it
CHECKS = [HealthCheck.too_slow, HealthCheck.function_scoped_fixture]


def cases(count: int) -> settings:
    return settings(max_examples=count, deadline=None, suppress_health_check=CHECKS)


@pytest.fixture(scope="module")
def folder(tmp_path_factory) -> Path:
    """An empty working folder for the module's cases; a case that wrote here would show."""
    path = tmp_path_factory.mktemp("fuzz")
    before = Path.cwd()
    os.chdir(path)
    with mock.patch.object(swept.spec, "LOAD_SECONDS", BUDGET / 2):
        yield path
    os.chdir(before)
    assert list(path.iterdir()) == []


@cases(250)
@given(text=spec_texts)
def test_random_specs_load_or_are_refused_in_one_line(folder, text):
    outcome = load_case(text, BUDGET)
    assert outcome.kind in ("ok", "refused"), outcome
    assert list(folder.iterdir()) == []


@cases(60)
@given(text=sane_spec_texts)
def test_mostly_valid_specs_load_or_are_refused_in_one_line(folder, text):
    outcome = load_case(text, BUDGET)
    assert outcome.kind in ("ok", "refused"), outcome


@cases(100)
@given(data=spec_bytes)
def test_random_bytes_load_or_are_refused_in_one_line(folder, data):
    outcome = bytes_case(data, folder, BUDGET)
    assert outcome.kind in ("ok", "refused"), outcome
    assert list(folder.iterdir()) == []


@cases(10)
@given(text=st.one_of(sane_spec_texts, sane_spec_texts, spec_texts))
def test_the_command_line_exits_0_or_2_and_writes_only_out(tmp_path_factory, text):
    case = tmp_path_factory.mktemp("cli")
    with mock.patch.dict(os.environ, {"HOME": str(case)}):
        outcome = cli_case(text, case, 40.0, main)
    assert outcome.kind in ("ok", "refused"), outcome
