"""report.json: plain, finite JSON (no sympy or numpy objects), and its terminal summary."""

from __future__ import annotations

import json
import math
import os
from collections import Counter, defaultdict
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import sympy as sp

from swept.mesh.patch import Patch
from swept.output.atomic import write_text_atomic
from swept.output.colours import KIND_COLOURS
from swept.singular.stratum import Stratum

JSON = None | bool | int | float | str | list["JSON"] | dict[str, "JSON"]


def _finite(number: float, where: str) -> float:
    if not math.isfinite(number):
        raise ValueError(f"{where} is {number}: report.json numbers must be finite")
    return number


def to_json(value: Any, where: str = "report") -> JSON:
    """``value`` as plain JSON data; ``where`` names it in errors (e.g. ``report.timings``).

    Sympy numbers become ints or floats, other sympy objects (symbols, expressions,
    relations) their text; numpy scalars and arrays become Python numbers and lists;
    mapping keys become strings. A non-finite number is a ``ValueError``.
    """
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, (np.bool_, sp.logic.boolalg.BooleanAtom)):
        return bool(value)
    if isinstance(value, (int, np.integer, sp.Integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return _finite(float(value), where)
    if isinstance(value, sp.Basic):
        if isinstance(value, sp.Expr) and value.is_number:
            try:
                return _finite(float(value), where)
            except TypeError:
                raise ValueError(f"{where} is {value}: not a real number") from None
        return str(value)
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "biuf":
            if value.dtype.kind == "f" and not np.isfinite(value).all():
                raise ValueError(f"{where} holds non-finite numbers: report.json needs finite")
            return value.tolist()
        value = value.tolist()
    if isinstance(value, Mapping):
        return {str(k): to_json(v, f"{where}.{k}") for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_json(v, f"{where}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    kind = type(value).__name__
    raise TypeError(f"{where}: cannot write a value of type {kind} to report.json")


def write_report(path: str | os.PathLike[str], report: Mapping[str, Any]) -> Path:
    """Write ``report`` as indented UTF-8 JSON, atomically, after :func:`to_json`."""
    text = json.dumps(to_json(report), indent=2, ensure_ascii=False, allow_nan=False)
    return write_text_atomic(path, text + "\n")


def stratum_entries(
    strata: Sequence[Stratum],
    patches: Sequence[Patch],
    on_boundary: Mapping[str, str] | None = None,
) -> list[dict[str, Any]]:
    """The ``strata`` list of report.json: each ``describe()`` plus its patch area.

    ``on_boundary`` (stratum id -> all | part | none) is null without a solid.
    """
    area: defaultdict[str, float] = defaultdict(float)
    for patch in patches:
        area[patch.stratum_id] += patch.area
    entries = []
    for stratum in strata:
        entry = {**stratum.describe(), "area": float(area[stratum.id])}
        entry["on_boundary"] = (on_boundary or {}).get(stratum.id)
        entries.append(entry)
    return entries


def agreement(check: dict) -> str:
    """Where a passed check's membership test agreed with the mesh, in words.

    >>> agreement({"points": 8000, "surface_points": 2000})
    'at 8000 points, and just outside the surface at 2000'
    """
    surface = check.get("surface_points")
    return f"at {check['points']} points" + (
        f", and just outside the surface at {surface}" if surface else ""
    )


def counted(n: int, one: str, many: str) -> str:
    """``n`` and the noun for it: "1 void", "2 voids" (the summaries are read, not parsed)."""
    return f"{n} {one if n == 1 else many}"


def _tally(counter: Counter[str], order: Sequence[str]) -> str:
    keys = [k for k in order if counter[k]] + sorted(set(counter) - set(order))
    return ", ".join(f"{counter[k]} {k}" for k in keys)


def _boundary_words(labels: Counter[str]) -> str:
    """ "5 strata bound the solid, 3 partly, 15 lie inside": which strata are its boundary."""
    whole, part, inside = labels["all"], labels["part"], labels["none"]
    words = [f"{counted(whole, 'stratum bounds', 'strata bound')} the solid"]
    if part:
        words.append(f"{part} partly")
    if inside:
        words.append(f"{inside} {'lies' if inside == 1 else 'lie'} inside")
    return ", ".join(words)


def format_summary(report: Mapping[str, Any]) -> str:
    """A few plain-text lines for the terminal: strata by kind, closed form vs numeric,
    boundary figures when present, and the time of each stage."""
    strata = report.get("strata", [])
    kinds = Counter(str(s.get("kind")) for s in strata)
    closed = sum(1 for s in strata if s.get("closed_form", True))
    head = f"{report.get('name', 'sweep')}: {counted(len(strata), 'stratum', 'strata')}"
    lines = [f"{head} ({_tally(kinds, list(KIND_COLOURS))})" if strata else head]
    if strata:
        lines.append(f"closed form: {closed}, numeric: {len(strata) - closed}")
    labels = Counter(str(s["on_boundary"]) for s in strata if s.get("on_boundary"))
    if labels:
        lines.append(_boundary_words(labels))
    boundary = report.get("boundary")
    if boundary:
        parts = [
            f"{k} {boundary[k]:.6g}"
            + (f" ± {boundary[f'{k}_error']:.2g}" if boundary.get(f"{k}_error") is not None else "")
            for k in ("volume", "area")
            if k in boundary
        ]
        if "watertight" in boundary:
            parts.append("watertight" if boundary["watertight"] else "not watertight")
        if "components" in boundary:
            parts.append(counted(boundary["components"], "component", "components"))
        if "voids" in boundary:
            parts.append(counted(boundary["voids"], "void", "voids"))
        lines.append("boundary: " + ", ".join(parts))
        check = boundary.get("check")
        if check and boundary.get("certified"):
            lines.append(f"certified: the membership test agrees {agreement(check)}")
        elif check:
            lines.append(f"NOT CERTIFIED: {check['reason'] or 'the mesh is not watertight'}")
    timings = report.get("timings")
    if timings:
        stages = ", ".join(f"{stage} {seconds:.2f} s" for stage, seconds in timings.items())
        lines.append(f"timings: {stages} (total {sum(timings.values()):.2f} s)")
    return "\n".join(lines)
