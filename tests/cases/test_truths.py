"""swept against the truths of tests/cases/truths (marker ``truths``).

Each spec is solved once, in a child process with a time limit (SWEPT_TRUTH_TIMEOUT
seconds, default 600), so that a crash or a hang is one failure, not the end of the run.
Every spec must meet the trust test: a certified volume holds the truth within its own
stated error, an uncertified one says NOT CERTIFIED. Beyond that the volume must be
certified and within 0.1 % of a closed form, 0.3 % of a Monte Carlo truth, and never
tighter than 4 of its standard errors (Truth.tolerance); the sweeps in GAPS have no solid
yet, those in UNFINISHED no answer within the time limit (a strict xfail each), and for
both the membership test must still measure the truth. A truth of volume 0 (a planar arm,
a 2-joint arm) is met by a zero volume or by a refusal (one of swept's own errors). Where
the truth knows the bbox or the number of voids exactly, a built solid must have them too
(the bbox to the chordal tolerance: 2e-3 of its diagonal).
"""

from __future__ import annotations

import functools
import os

import numpy as np
import pytest

import swept
from cases.truths import TRUTHS
from cases.truths.catalog import CATALOG
from cases.truths.runner import solve_in_child
from swept.mesh.certify import jittered
from swept.mesh.contains import contains

pytestmark = pytest.mark.truths

TIMEOUT = float(os.environ.get("SWEPT_TRUTH_TIMEOUT", "600"))
UNFINISHED_TIMEOUT = min(TIMEOUT, 30.0)
NAMES = sorted(CATALOG)
MEMBERSHIP_POINTS = 20_000


@functools.cache
def outcome(name: str) -> dict:
    """swept's answer; a sweep known not to finish gets a shorter limit (it would spend the
    whole of it, in every run of the suite, only to fail as expected)."""
    return solve_in_child(CATALOG[name].spec, UNFINISHED_TIMEOUT if name in UNFINISHED else TIMEOUT)


def describe(got: dict) -> str:
    detail = got.get("error") or "; ".join(got.get("notes") or []) or ""
    return f"{got['status']} after {got['seconds']:.1f} s: {detail}"[:600]


# Sweeps swept cannot build a solid for yet, and says so ("no solid" and a note): the
# accuracy test fails for them until it can (strict: it then says to drop the entry).
GAPS: dict[str, str] = {}
# Sweeps swept does not finish within the time limit: no answer at all, which the trust
# test counts as a failure too (strict: either test passing says to drop the entry).
UNFINISHED: dict[str, str] = {
    "iiwa7_arm": "7 joints (6 after dropping q7): stage by stage, its third stage (q2, "
    "36 sweeps, some analysed again with ten times the budget) ends after 156 s, the "
    "fourth (q1, 80 sweeps, numeric folds cut by numbers) had 9 of 80 after 471 s",
}


def known(names, *gaps):
    """``names`` with a strict xfail on each that a gap dict lists, each in the xdist group
    of its name: the tests of one spec run on one worker, which solves it once
    (:func:`outcome` is cached per process; spread over two workers, the 32 truths were
    solved about twice each)."""
    reasons = {name: reason for gap in gaps for name, reason in gap.items()}
    return [
        pytest.param(
            n,
            marks=[pytest.mark.xdist_group(n)]
            + ([pytest.mark.xfail(strict=True, reason=reasons[n])] if n in reasons else []),
        )
        for n in names
    ]


@pytest.mark.parametrize("name", known(NAMES, UNFINISHED))
def test_never_a_silent_wrong_volume(name):
    """Whatever swept returns, a certified solid holds the truth within its own stated
    error (volume_error), and one off by more than the truth's tolerance is not certified:
    a wrong volume always says so. Refusals and 'no solid' are honest answers here."""
    truth, got = TRUTHS[name], outcome(name)
    assert got["status"] in ("solid", "no solid", "refused"), describe(got)
    if got["status"] != "solid":
        return
    error = abs(got["volume"] - truth.volume)
    if got["certified"]:
        assert error <= got["volume_error"] + 4 * truth.stderr + 1e-9, (
            f"certified {got['volume']:.6g} +- {got['volume_error']:.2g}, "
            f"truth {truth.volume:.6g} +- {truth.stderr:.2g}"
        )
    else:
        assert any("NOT CERTIFIED" in n for n in got["notes"]), describe(got)


@pytest.mark.parametrize("name", known(NAMES, GAPS, UNFINISHED))
def test_the_volume_is_the_truth(name):
    truth, got = TRUTHS[name], outcome(name)
    if truth.volume == 0 and got["status"] == "refused":
        return  # no solid to build, and swept says so
    assert got["status"] == "solid", describe(got)
    assert got["certified"], describe(got)
    error = got["volume"] - truth.volume
    assert abs(error) <= truth.tolerance, (
        f"swept {got['volume']:.6g}, truth {truth.volume:.6g} +- {truth.stderr:.2g} "
        f"({truth.method}): off by {error / max(truth.volume, 1e-300):+.3%}"
    )


@pytest.mark.parametrize("name", sorted({**GAPS, **UNFINISHED}))
def test_where_no_solid_is_built_the_membership_measures_the_truth(name):
    """The membership test (the certification's engine) on 20 000 stratified points of
    the model's box: its share inside times the box holds the truth within 4 combined
    standard errors (the binomial one, which a stratified sample only lowers)."""
    truth, model = TRUTHS[name], CATALOG[name].model
    lo, hi = (np.array(b, dtype=float) for b in model.box)
    points = lo + (hi - lo) * jittered(MEMBERSHIP_POINTS, seed=1)
    share = float(contains(swept.load(truth.spec), points).mean())
    box = float(np.prod(hi - lo))
    error = box * np.sqrt(share * (1 - share) / len(points))
    assert abs(box * share - truth.volume) <= 4 * np.hypot(error, truth.stderr), (
        f"membership {box * share:.6g} +- {error:.2g}, truth {truth.volume:.6g}"
    )


@pytest.mark.parametrize("name", known(n for n in NAMES if CATALOG[n].bbox is not None))
def test_the_bbox_is_the_truth(name):
    truth, got = TRUTHS[name], outcome(name)
    if got["status"] != "solid":
        pytest.skip(f"no solid to compare ({describe(got)}); the volume test fails for it")
    lo, hi = np.array(truth.bbox)
    diagonal = float(np.linalg.norm(hi - lo))
    np.testing.assert_allclose(np.array(got["bbox"]), [lo, hi], atol=2e-3 * diagonal)


@pytest.mark.parametrize("name", known(n for n in NAMES if CATALOG[n].voids is not None))
def test_the_voids_are_the_truth(name):
    truth, got = TRUTHS[name], outcome(name)
    if got["status"] != "solid":
        pytest.skip(f"no solid to compare ({describe(got)}); the volume test fails for it")
    assert got["voids"] == truth.voids
