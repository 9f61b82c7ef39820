"""One error hierarchy: every error swept raises on purpose is a SweptError, bad input a
SpecError (a ValueError), a solid it cannot build a BuildError that solve turns into a note."""

from __future__ import annotations

import numpy as np
import pytest

import swept
from swept import errors
from swept.sde import keyframe_motion


def test_the_hierarchy():
    for name in (
        "SpecError",
        "MotionError",
        "DomainError",
        "ArgumentError",
        "BuildError",
        "EnvelopeError",
        "OutputError",
        "TimeLimitError",
    ):
        assert issubclass(getattr(errors, name), errors.SweptError), name
    assert issubclass(errors.MotionError, errors.SpecError)
    assert issubclass(errors.EnvelopeError, errors.BuildError)
    for name in ("SpecError", "DomainError", "ArgumentError"):
        assert issubclass(getattr(errors, name), ValueError), name


def test_bad_values_at_the_public_edge_are_argument_errors():
    sweep = swept.load("capsule")
    with pytest.raises(errors.ArgumentError, match="method must be"):
        swept.solve(sweep, method="nonsense")
    with pytest.raises(errors.ArgumentError, match=r"\(M, 3\) array"):
        swept.contains(sweep, np.zeros((4, 2)))


def test_a_motion_that_is_no_motion_is_a_motion_error():
    with pytest.raises(errors.MotionError, match="at least two"):
        keyframe_motion([0.0], positions=[[0.0, 0.0, 0.0]], quaternions=[[0, 0, 0, 1]])


def test_a_solid_the_envelope_cannot_build_is_a_note():
    result = swept.solve(swept.load("torus"), method="envelope")
    assert result.solid is None
    assert any(note.startswith("envelope method:") for note in result.notes)
