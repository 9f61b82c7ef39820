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


def test_numeric_branch_of_a_larger_face_keeps_only_rank_drops():
    """On a 4-face, the zero set of one minor is filtered to where the whole face's
    Jacobian drops rank, so what is kept is singular and what is dropped is not."""
    import sympy as sp

    from swept.singular.analysis import RANK_DROP, Face, _Analyzer

    sweep = swept.load(examples.path("paper-robot-rrprr"))
    q1, q2, d, q4, q5 = sweep.symbols
    face = Face({q4: -17 * sp.pi / 18}, (q1, q2, d, q5))
    analyzer = _Analyzer(sweep, 3.0)
    stratum = analyzer.numeric_stratum(face, "mixed", None, {q5: sp.pi / 2}, (q1, q2, d))
    params, triangles = stratum.samples
    assert len(triangles) > 50
    used = np.unique(triangles)
    jac = sweep.evaluate_jacobian(params[used])[..., [0, 1, 2, 4]]
    s = np.linalg.svd(jac, compute_uv=False)
    assert (s[:, 2] <= RANK_DROP * s[:, 0]).all()
    assert not stratum.closed_form and "numeric" in stratum.condition
