"""Truths no one tuned to: specs a user would write, each with a volume known by a method
that shares nothing with swept's code (closed forms, analytic inverse kinematics Monte
Carlo, meridian-section quadrature; see models.py for every formula and its range).

``TRUTHS[name]`` is a :class:`Truth`. Closed forms and 1-D quadratures are evaluated at
import from the models of catalog.py; the Monte Carlo values are precomputed by
``python tests/cases/truths/compute.py`` into stored.json together with the model they
were computed for. A stored value whose model has changed since is not used: its name is
in ``STALE`` (and a test fails until compute.py is run again).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from cases.truths.catalog import CATALOG, DIRECTORY, ENTRIES
from cases.truths.models import Box

STORED = DIRECTORY / "stored.json"


@dataclass(frozen=True)
class Truth:
    """What a spec's solid must come out as. ``stderr`` is 0 for a closed form (or a 1-D
    quadrature converged to 1e-10), the Monte Carlo standard error otherwise; ``bbox`` and
    ``voids`` are None where not known exactly."""

    name: str
    spec: Path
    volume: float
    stderr: float
    method: str
    bbox: Box | None = None
    voids: int | None = None

    @property
    def tolerance(self) -> float:
        """Allowed |swept - truth|: 0.1 % of a closed form, 0.3 % of a Monte Carlo value
        and never under 4 standard errors; a zero volume allows rounding (1e-9)."""
        relative = 1e-3 if self.stderr == 0 else 3e-3
        return max(relative * abs(self.volume), 4 * self.stderr, 1e-9)


def stored() -> dict:
    return json.loads(STORED.read_text()) if STORED.exists() else {}


def _build() -> tuple[dict[str, Truth], list[str]]:
    records = stored()
    truths, stale = {}, []
    for entry in ENTRIES:
        if entry.kind == "closed":
            volume, stderr, method = entry.model.closed_form(), 0.0, entry.method
        else:
            record = records.get(entry.name)
            if record is None or record["model"] != repr(entry.model):
                stale.append(entry.name)
                continue
            volume, stderr = record["volume"], record["stderr"]
            method = f"{entry.method}; {record['points']:.0e} points, seed {record['seed']}"
        truths[entry.name] = Truth(
            entry.name, entry.spec, float(volume), float(stderr), method, entry.bbox, entry.voids
        )
    return truths, stale


TRUTHS, STALE = _build()
MODELS = {name: entry.model for name, entry in CATALOG.items()}
