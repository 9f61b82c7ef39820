"""swept against the truths of tests/cases/truths (marker ``truths``).

Each spec is solved once, in a child process with a time limit (SWEPT_TRUTH_TIMEOUT
seconds, default 600), so that a crash or a hang is one failure, not the end of the run.
Every spec must meet the trust test: a certified volume holds the truth within its own
stated error, an uncertified one says NOT CERTIFIED. Beyond that the volume must be
certified and within 0.1 % of a closed form, 0.3 % of a Monte Carlo truth, and never
tighter than 4 of its standard errors (Truth.tolerance); the sweeps in GAPS have no solid
yet (a strict xfail each). A truth of volume 0 (a planar arm,
a 2-joint arm) is met by a zero volume or by a refusal (one of swept's own errors). Where
the truth knows the bbox or the number of voids exactly, a built solid must have them too
(the bbox to the chordal tolerance: 2e-3 of its diagonal).
"""

from __future__ import annotations

import functools
import os

import numpy as np
import pytest

from cases.truths import TRUTHS
from cases.truths.catalog import CATALOG
from cases.truths.runner import solve_in_child

pytestmark = pytest.mark.truths

TIMEOUT = float(os.environ.get("SWEPT_TRUTH_TIMEOUT", "600"))
NAMES = sorted(CATALOG)


@functools.cache
def outcome(name: str) -> dict:
    return solve_in_child(CATALOG[name].spec, TIMEOUT)


def describe(got: dict) -> str:
    detail = got.get("error") or "; ".join(got.get("notes") or []) or ""
    return f"{got['status']} after {got['seconds']:.1f} s: {detail}"[:600]


# Sweeps swept cannot build a solid for yet, and says so ("no solid" and a note): the
# accuracy test fails for them until it can (strict: it then says to drop the entry).
GAPS: dict[str, str] = {}


@pytest.mark.parametrize("name", NAMES)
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


@pytest.mark.parametrize(
    "name",
    [
        pytest.param(n, marks=pytest.mark.xfail(strict=True, reason=GAPS[n])) if n in GAPS else n
        for n in NAMES
    ],
)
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


@pytest.mark.parametrize("name", [n for n in NAMES if CATALOG[n].bbox is not None])
def test_the_bbox_is_the_truth(name):
    truth, got = TRUTHS[name], outcome(name)
    if got["status"] != "solid":
        pytest.skip(f"no solid to compare ({describe(got)}); the volume test fails for it")
    lo, hi = np.array(truth.bbox)
    diagonal = float(np.linalg.norm(hi - lo))
    np.testing.assert_allclose(np.array(got["bbox"]), [lo, hi], atol=2e-3 * diagonal)


@pytest.mark.parametrize("name", [n for n in NAMES if CATALOG[n].voids is not None])
def test_the_voids_are_the_truth(name):
    truth, got = TRUTHS[name], outcome(name)
    if got["status"] != "solid":
        pytest.skip(f"no solid to compare ({describe(got)}); the volume test fails for it")
    assert got["voids"] == truth.voids
