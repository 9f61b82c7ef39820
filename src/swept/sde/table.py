"""Reading the numeric CSV tables of ``swept motion --keyframes`` and ``--markers``.

Files are UTF-8 (a leading byte-order mark is dropped, as spreadsheets write one); every
problem is one SpecError line naming the file.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np

from swept.errors import MotionError


def read_table(path: str | Path, widths: dict[int, str]) -> tuple[np.ndarray, str]:
    """(rows, layout): the numbers of a CSV file whose rows all have one of ``widths`` values.

    A first line that is not all numbers is a header and skipped; ``layout`` is the
    description ``widths`` gives for the width found.
    """
    label = str(path)
    lines = _lines(path)
    if lines and not _numeric(lines[0]):
        lines = lines[1:]
    if not lines:
        raise MotionError(f"{label}: no data rows")
    width = len(lines[0])
    if width not in widths:
        expected = "; ".join(f"{w} ({what})" for w, what in sorted(widths.items()))
        raise MotionError(f"{label}: rows have {width} values; expected {expected}")
    return _numbers(lines, width, label), widths[width]


def read_named_table(
    path: str | Path, accepted: str, check: Callable[[list[str]], object] | None = None
) -> dict[str, np.ndarray]:
    """The columns of a CSV file by the names in its header row (lower case, trimmed), in
    the file's order. ``accepted`` (the headers the caller reads) is named in the error
    for a file without a header; ``check`` judges the names before any number is read."""
    label = str(path)
    lines = _lines(path)
    if not lines or _numeric(lines[0]):
        raise MotionError(
            f"{label}: no header row naming the columns; accepted headers: {accepted}"
        )
    names = [c.strip().lower() for c in lines[0]]
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated or "" in names:
        problem = f"column {repeated[0]!r} twice" if repeated else "an empty column name"
        raise MotionError(f"{label}: the header has {problem}")
    if check is not None:
        check(names)
    if len(lines) < 2:
        raise MotionError(f"{label}: no data rows")
    data = _numbers(lines[1:], len(names), label)
    return {name: data[:, k] for k, name in enumerate(names)}


def _lines(path: str | Path) -> list[list[str]]:
    label = str(path)
    try:
        with Path(path).open(newline="", encoding="utf-8-sig") as f:
            return [row for row in csv.reader(f) if row and any(c.strip() for c in row)]
    except UnicodeDecodeError as exc:
        raise MotionError(f"{label}: not UTF-8 text (byte at offset {exc.start})") from None
    except (OSError, ValueError) as exc:
        raise MotionError(
            f"{label}: cannot read ({getattr(exc, 'strerror', None) or exc})"
        ) from None
    except csv.Error as exc:
        raise MotionError(f"{label}: not a CSV file ({exc})") from None


def _numbers(lines: list[list[str]], width: int, label: str) -> np.ndarray:
    rows = []
    for number, row in enumerate(lines, start=1):
        if len(row) != width:
            raise MotionError(f"{label}: data row {number} has {len(row)} values, expected {width}")
        if not _numeric(row):
            raise MotionError(f"{label}: data row {number} is not all finite numbers: {row}")
        rows.append([float(c) for c in row])
    return np.array(rows)


def _numeric(row: list[str]) -> bool:
    try:
        return all(math.isfinite(float(c)) for c in row)
    except ValueError:
        return False
