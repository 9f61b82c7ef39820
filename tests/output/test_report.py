"""report.json: plain finite JSON whatever the pipeline hands in; the terminal summary."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from swept.output.report import format_summary, stratum_entries, to_json, write_report


def test_round_trip_converts_sympy_and_numpy(tmp_path: Path) -> None:
    r, t = sp.symbols("r t", real=True)
    report = {
        "name": "torus",
        "parameters": {"r": (sp.Integer(0), sp.Symbol("a") * 0 + 1), "t": [0, 2 * sp.pi]},
        "fixed": {r: sp.Rational(1, 2), t: sp.sqrt(2)},
        "point": [3 + r * sp.cos(t), sp.Float(0.25)],
        "relation": sp.Eq(r, 1),
        "flag": sp.true,
        "numpy": {"count": np.int64(3), "volume": np.float32(1.5), "ok": np.bool_(True)},
        "bbox": np.array([[-4.0, -4, -1], [4, 4, 1]]),
        "path": tmp_path,
    }
    path = write_report(tmp_path / "report.json", report)
    loaded = json.loads(path.read_text(encoding="utf-8"))
    assert loaded == {
        "name": "torus",
        "parameters": {"r": [0, 1], "t": [0, pytest.approx(2 * np.pi)]},
        "fixed": {"r": 0.5, "t": pytest.approx(np.sqrt(2))},
        "point": ["r*cos(t) + 3", 0.25],
        "relation": "Eq(r, 1)",
        "flag": True,
        "numpy": {"count": 3, "volume": 1.5, "ok": True},
        "bbox": [[-4, -4, -1], [4, 4, 1]],
        "path": str(tmp_path),
    }
    assert isinstance(loaded["parameters"]["r"][0], int)


@pytest.mark.parametrize(
    "bad", [float("nan"), float("inf"), sp.oo, sp.nan, np.array([1.0, np.inf]), np.float64("nan")]
)
def test_non_finite_numbers_are_refused(tmp_path: Path, bad: object) -> None:
    with pytest.raises(ValueError, match=r"report\.boundary\.volume.*finite"):
        write_report(tmp_path / "report.json", {"boundary": {"volume": bad}})
    assert list(tmp_path.iterdir()) == []


def test_complex_and_unknown_values_are_refused() -> None:
    with pytest.raises(ValueError, match="not a real number"):
        to_json({"x": sp.I})
    with pytest.raises(TypeError, match=r"report\.x\[1\]: cannot write a value of type object"):
        to_json({"x": [1, object()]})


def test_stratum_entries(strata, patches) -> None:
    entries = stratum_entries(strata, patches, on_boundary={"S1": "all", "S3": "none"})
    assert [e["id"] for e in entries] == ["S1", "S2", "S3"]
    assert entries[1] == {
        **strata[1].describe(),
        "area": pytest.approx(4.0),
        "on_boundary": None,
    }
    assert entries[0]["fixed"] == {"r": "1"}
    assert [e.get("on_boundary") for e in entries] == ["all", None, "none"]
    # without a solid the key is still there (scripts read it), null: not known
    assert [e["on_boundary"] for e in stratum_entries(strata, patches)] == [None] * 3
    json.dumps(to_json(entries))


def test_entry_of_a_stratum_without_patch_has_zero_area(strata, patches) -> None:
    assert stratum_entries(strata, patches[:1])[2]["area"] == 0.0


def test_summary_mentions_counts_and_timings(strata, patches) -> None:
    report = {
        "name": "demo",
        "strata": stratum_entries(strata, patches, on_boundary={"S1": "all", "S2": "none"}),
        "boundary": {
            "volume": 59.21762640653615,
            "area": 118.4,
            "watertight": True,
            "components": 1,
            "voids": 0,
        },
        "timings": {"singular": 0.5, "mesh": 1.25, "output": 0.25},
    }
    summary = format_summary(report)
    assert summary.splitlines() == [
        "demo: 3 strata (1 face, 1 interior, 1 mixed)",
        "closed form: 2, numeric: 1",
        "1 stratum bounds the solid, 1 lies inside",
        "boundary: volume 59.2176, area 118.4, watertight, 1 component, 0 voids",
        "timings: singular 0.50 s, mesh 1.25 s, output 0.25 s (total 2.00 s)",
    ]


def test_summary_of_a_bare_report() -> None:
    assert format_summary({"name": "empty", "strata": []}) == "empty: 0 strata"
    one = {"name": "one", "strata": [{"id": "S1", "kind": "face", "closed_form": False}]}
    assert format_summary(one).splitlines()[:2] == [
        "one: 1 stratum (1 face)",
        "closed form: 0, numeric: 1",
    ]


def test_the_view_title_carries_the_volume_and_its_error() -> None:
    from swept.output import view_title

    assert view_title({"name": "bare"}) == "bare"
    solid = {"volume": 2.5, "volume_error": 0.0123, "certified": True}
    assert view_title({"name": "cube", "boundary": solid}) == "cube: V = 2.5 ± 0.012 units³"
    doubtful = {**solid, "certified": False}
    assert view_title({"name": "cube", "boundary": doubtful}).endswith("(not certified)")
