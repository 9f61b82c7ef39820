"""The progress a solve reports: every stage of a sweep from empty (-1) to full (n - 1),
so a bar runs while the solid is built and checked instead of standing full at the start."""

from __future__ import annotations

import swept


def test_each_stage_begins_empty_and_ends_full():
    calls: list[tuple[str, int, int]] = []
    swept.solve(swept.load("capsule"), progress=lambda *a: calls.append(a))
    assert list(dict.fromkeys(stage for stage, _, _ in calls)) == [
        "singular",
        "mesh",
        "solid",
        "check",
    ]
    for stage in ("solid", "check"):
        assert [(i, n) for name, i, n in calls if name == stage] == [(-1, 1), (0, 1)]
