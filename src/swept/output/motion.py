"""``swept motion SPEC | --keyframes FILE | --markers FILE [--out DIR]`` as a plain function."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

from swept.errors import SpecError
from swept.machining.job import Machining
from swept.output.atomic import atomic_directory, write_bytes_atomic
from swept.output.motion_picture import motion_png
from swept.output.motion_report import analysis_report
from swept.output.report import write_report
from swept.polyhedral.job import MeshSweep
from swept.sde.analysis import MotionAnalysis, analyze_motion
from swept.sde.inverse import load_markers
from swept.sde.keyframes import read_keyframes
from swept.spec import load


def motion_analysis(
    spec: str | None, keyframes: str | None, markers: str | None
) -> tuple[MotionAnalysis, dict[str, Any]]:
    """The analysis of exactly one of: a spec, a keyframe CSV, a marker CSV; and what
    report.json says of a CSV besides (its source, a marker fit)."""
    given = [x for x in (spec, keyframes, markers) if x is not None]
    if len(given) != 1:
        raise SpecError("swept motion: give exactly one of SPEC, --keyframes FILE, --markers FILE")
    if spec is not None:
        sweep = load(spec)
        if isinstance(sweep, Machining):
            raise SpecError(
                f"{spec}: a machining job: swept motion analyses a sweep's motions, not G-code "
                "(swept run gives its removal)"
            )
        if isinstance(sweep, MeshSweep):
            raise SpecError(
                f"{spec}: a mesh sweep: its motion is screws of constant twist, reported by "
                "swept run (a keyframe file is analysed with swept motion --keyframes FILE)"
            )
        return analyze_motion(sweep), {}
    extra: dict[str, Any]
    if keyframes is not None:
        table = read_keyframes(keyframes)
        analysis = analyze_motion(table.motion())
        extra = {"source": {"keyframes": str(keyframes), "columns": list(table.columns)}}
    else:
        assert markers is not None  # exactly one of the three: checked above
        fit = load_markers(markers)
        analysis = analyze_motion(fit.motion)
        extra = {
            "source": {"markers": str(markers)},
            "inverse": {
                "samples": fit.samples,
                "arm_lengths": fit.lengths.tolist(),
                "angle_deg": fit.angle_deg,
                "procrustes_residual_rms": fit.residual_rms,
            },
        }
    return replace(analysis, name=Path(given[0]).stem), extra


def run_motion_command(
    spec: str | None, keyframes: str | None, markers: str | None, out: Path
) -> tuple[str, list[Path]]:
    """Analyse, then write the folder ``out`` with report.json and motion.png as one atomic
    folder (both new or both old, as ``swept run``'s); (summary, paths)."""
    analysis, extra = motion_analysis(spec, keyframes, markers)
    entry = analysis.whole or analysis.entries[0]
    title = f"{analysis.name}: {entry.kind}"
    if entry.sweep_type is not None:
        title += f", type {entry.sweep_type.type}"
    picture = motion_png(entry, analysis.points, title, analysis.shape)
    out = Path(out)
    with atomic_directory(out, kind="motion") as work:
        write_bytes_atomic(work / "motion.png", picture)
        write_report(work / "report.json", analysis_report(analysis, extra))
    return str(analysis), [out / "report.json", out / "motion.png"]
