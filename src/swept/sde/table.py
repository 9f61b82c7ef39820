"""Reading the numeric CSV tables of ``swept motion --keyframes`` and ``--markers``."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from swept.errors import SpecError


def read_table(path: str | Path, widths: dict[int, str]) -> tuple[np.ndarray, str]:
    """(rows, layout): the numbers of a CSV file whose rows all have one of ``widths`` values.

    A first line that is not all numbers is a header and skipped; ``layout`` is the
    description ``widths`` gives for the width found. Every problem is one SpecError line.
    """
    label = str(path)
    try:
        with Path(path).open(newline="", encoding="utf-8") as f:
            lines = [row for row in csv.reader(f) if row and any(c.strip() for c in row)]
    except (OSError, UnicodeDecodeError) as exc:
        raise SpecError(f"{label}: cannot read ({getattr(exc, 'strerror', None) or exc})") from None
    except csv.Error as exc:
        raise SpecError(f"{label}: not a CSV file ({exc})") from None
    if lines and not _numeric(lines[0]):
        lines = lines[1:]
    if not lines:
        raise SpecError(f"{label}: no data rows")
    width = len(lines[0])
    if width not in widths:
        expected = "; ".join(f"{w} ({what})" for w, what in sorted(widths.items()))
        raise SpecError(f"{label}: rows have {width} values; expected {expected}")
    rows = []
    for number, row in enumerate(lines, start=1):
        if len(row) != width:
            raise SpecError(f"{label}: data row {number} has {len(row)} values, expected {width}")
        if not _numeric(row):
            raise SpecError(f"{label}: data row {number} is not all finite numbers: {row}")
        rows.append([float(c) for c in row])
    return np.array(rows), widths[width]


def _numeric(row: list[str]) -> bool:
    try:
        return all(math.isfinite(float(c)) for c in row)
    except ValueError:
        return False
