"""The report of ``swept motion`` (docs/report.md §5): per motion, and for the composed motion,
``autonomous``, ``B``, ``b``, ``kind`` and, for kind != general, ``omega``, ``axis_point``,
``axis_direction``, ``pitch``.

B and b are the constant ones of an autonomous sweep and null otherwise (``B(t)``, ``b(t)``
then give them as formulas where known, and ``instantaneous`` the screw axis over t). A
translation's pitch is infinite and written null, as is every quantity of the identity.
"""

from __future__ import annotations

import math

import numpy as np

from swept.sde.analysis import MotionAnalysis, MotionEntry
from swept.sde.normal_form import ScrewForm


def _number(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def _array(a: np.ndarray | None) -> list | None:
    return None if a is None else np.asarray(a, dtype=float).tolist()


def screw_report(screw: ScrewForm) -> dict:
    """omega, axis_point, axis_direction, pitch of a normal form."""
    return {
        "omega": _number(screw.omega),
        "axis_point": _array(screw.axis_point),
        "axis_direction": _array(screw.axis_direction),
        "pitch": _number(screw.pitch),
    }


def entry_report(entry: MotionEntry) -> dict:
    """The keys of one motion docs/report.md lists, then the extras."""
    autonomy, screw = entry.autonomy, entry.screw
    out = {
        "label": entry.motion.label,
        "dimension": entry.motion.dim,
        "autonomous": autonomy.autonomous,
        "B": _array(autonomy.B),
        "b": _array(autonomy.b),
        "kind": entry.kind,
    }
    if screw is not None:
        out.update(screw_report(screw))
        out["normal_form"] = {"R": _array(screw.R), "c": _array(screw.c)}
    out["autonomy"] = {
        "method": autonomy.method,
        "deviation": autonomy.deviation,
        "tolerance": entry.motion.tolerance,
        "reason": autonomy.reason,
    }
    if entry.field.symbolic is not None:
        big_b, b, _ = entry.field.symbolic
        out["B(t)"] = [[str(e) for e in row] for row in big_b.tolist()]
        out["b(t)"] = [str(e) for e in b]
    out["sde"] = entry.field.equation
    if entry.instantaneous:
        out["instantaneous"] = [
            {"t": t, "kind": s.kind, **screw_report(s)} for t, s in entry.instantaneous
        ]
    if entry.time_change is not None:
        change = entry.time_change
        out["time_change"] = {
            "rate": change.rate,
            "intervals": [list(i) for i in change.intervals],
            "tau_1": change.total,
        }
    if entry.sweep_type is not None:
        verdict = entry.sweep_type
        out["sweep_type"] = {
            "type": verdict.type,
            "condition": verdict.condition,
            "reason": verdict.reason,
            "t": verdict.t,
            "t_other": verdict.t_other,
            "point": _array(verdict.point),
        }
    out["notes"] = list(entry.motion.notes)
    return out


def analysis_report(analysis: MotionAnalysis, extra: dict | None = None) -> dict:
    """report.json of ``swept motion``; ``extra``: its keys beyond the motions (where a
    keyframe or marker file came from, the marker fit)."""
    out = {
        "name": analysis.name,
        "motions": [entry_report(e) for e in analysis.entries],
        "composed": None if analysis.composed is None else entry_report(analysis.composed),
    }
    out.update(extra or {})
    return out
