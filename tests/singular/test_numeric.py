"""The numeric fallback: no closed form in the budget still gives every piece, marked so."""

import numpy as np

import swept
from swept import examples
from swept.singular import analyze
from swept.singular.numeric import determinant_zero_set


def test_zero_set_of_the_determinant_is_the_closed_form_set():
    """On seed 000's example, det x_q = 0 inside Q is q2 = 0 (and q1 = 0, a face)."""
    sweep = swept.load(examples.path("paper-rotated-surface"))
    params, triangles = determinant_zero_set(sweep, {}, sweep.symbols)
    assert len(triangles) > 100
    q1, q2 = params[:, 0], params[:, 1]
    assert np.minimum(np.abs(q2), np.abs(q1)).max() < 1e-9


def test_budget_exhausted_falls_back_to_numbers():
    sweep = swept.load(examples.path("paper-rotated-surface"))
    analysis = analyze(sweep, budget=1e-6)
    numeric = [s for s in analysis.strata if not s.closed_form]
    assert numeric and all(s.samples is not None for s in numeric)
    assert any("numeric zero set" in note for note in analysis.notes)
    result = swept.solve(sweep, budget=1e-6)
    assert "numeric" in str(result)
    patch = next(p for s, p in zip(result.strata, result.patches) if not s.closed_form)
    assert len(patch.faces) > 100
