"""The ``swept`` command: a thin layer over the Python API (DESIGN.md, the command line).

Exit status 0 on success, 2 on a bad spec or bad arguments (one line on stderr, no
traceback), 3 with ``--strict`` when the solid is not certified, 1 on an internal failure.
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

from swept import examples
from swept.errors import SpecError, SweptError

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    help="Exact swept volumes: closed-form boundary strata, meshes, report and views.",
)
out = Console(soft_wrap=True)
err = Console(stderr=True, soft_wrap=True)


class BadArguments(SweptError):
    """A command-line value that cannot be used (exit status 2)."""


class NotCertified(SweptError):
    """``--strict``: the solid failed the membership test's check (exit status 3)."""


def resolve_spec(spec: str) -> Path | str:
    """A built-in example name, or a path to a spec file."""
    builtin = examples.path(spec)
    if builtin is not None and not Path(spec).exists():
        return builtin
    path = Path(spec)
    if not path.is_file():
        raise BadArguments(f"{spec}: no such spec file or built-in example (see `swept examples`)")
    return path


def load_spec(spec: str):
    from swept.spec import load

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sweep = load(resolve_spec(spec))
    for w in caught:
        err.print(f"[yellow]warning:[/yellow] {w.message}", highlight=False)
    return sweep


def parse_formats(text: str) -> list[str]:
    from swept.output.export import check_format

    try:
        return [check_format(f.strip()) for f in text.split(",") if f.strip()]
    except ValueError as exc:
        raise BadArguments(f"--format: {exc}") from None


def run_sweep(
    spec: str,
    out_dir: Path | None,
    formats: str,
    resolution: int | None,
    tolerance: float,
    budget: float,
    view: bool,
    method: str = "jacobian",
    strict: bool = False,
) -> None:
    from swept.solve import solve

    if resolution is not None and resolution < 2:
        raise BadArguments(f"--resolution: must be at least 2, got {resolution}")
    if method not in ("jacobian", "envelope"):
        raise BadArguments(f"--method: 'jacobian' or 'envelope', not {method!r}")
    if not 0 < tolerance < 1:
        raise BadArguments(f"--tolerance: must be between 0 and 1, got {tolerance}")
    names = parse_formats(formats)
    sweep = load_spec(spec)
    with Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        TimeElapsedColumn(),
        console=err,
        transient=True,
    ) as bar:
        tasks: dict[str, int] = {}

        def progress(stage: str, index: int, total: int) -> None:
            if stage not in tasks:
                tasks[stage] = bar.add_task(stage, total=total)
            bar.update(tasks[stage], completed=index + 1)

        result = solve(
            sweep,
            tolerance=tolerance,
            resolution=resolution,
            budget=budget,
            progress=progress,
            method=method,
        )
        target = out_dir or Path("swept-out") / sweep.name
        bar.add_task("writing output", total=None)
        paths = result.save(target, names, view)
    out.print(str(result), highlight=False)
    for note in result.notes:
        out.print(f"note: {note}", highlight=False)
    out.print(f"wrote {', '.join(p.name for p in paths)} to {target}", highlight=False)
    if strict and not result.certified:
        check = result.solid.check if result.solid is not None else None
        reason = (check.reason if check else "") or "no certified solid was built"
        raise NotCertified(f"{target}: not certified: {reason}")


FormatOption = Annotated[str, typer.Option("--format", help="Mesh formats: stl,ply,obj,glb.")]
OutOption = Annotated[Path | None, typer.Option("--out", help="Output folder.")]
ResolutionOption = Annotated[
    int | None, typer.Option("--resolution", help="Fixed N x N grid per stratum.")
]
ToleranceOption = Annotated[
    float, typer.Option("--tolerance", help="Chordal error / bounding-box diagonal.")
]
BudgetOption = Annotated[
    float, typer.Option("--budget", help="Symbolic seconds per face before numbers.")
]


@app.command()
def run(
    spec: Annotated[str, typer.Argument(help="Spec file (TOML) or built-in example name.")],
    out_dir: OutOption = None,
    formats: FormatOption = "stl",
    resolution: ResolutionOption = None,
    tolerance: ToleranceOption = 1e-3,
    budget: BudgetOption = 3.0,
    no_view: Annotated[bool, typer.Option("--no-view", help="Skip view.html/view.png.")] = False,
    method: Annotated[
        str, typer.Option("--method", help="Solid from 'jacobian' regions or the 'envelope'.")
    ] = "jacobian",
    strict: Annotated[
        bool, typer.Option("--strict", help="Exit 3 unless the solid is certified.")
    ] = False,
) -> None:
    """Compute the strata of a sweep and write report, meshes and views."""
    run_sweep(spec, out_dir, formats, resolution, tolerance, budget, not no_view, method, strict)


@app.command()
def demo(out_dir: OutOption = None, formats: FormatOption = "stl") -> None:
    """Run the built-in default example (seed 000's rotated surface)."""
    run_sweep(examples.DEFAULT, out_dir, formats, None, 1e-3, 3.0, True)


@app.command()
def motion(
    spec: Annotated[
        str | None, typer.Argument(help="Spec file (TOML) or built-in example name.")
    ] = None,
    keyframes: Annotated[
        Path | None, typer.Option("--keyframes", help="CSV of times, positions, rotations.")
    ] = None,
    markers: Annotated[
        Path | None, typer.Option("--markers", help="CSV of tracked marker positions.")
    ] = None,
    out_dir: OutOption = None,
) -> None:
    """Sweep-differential-equation analysis: kind, screw axis, pitch, type 1/2."""
    from swept.sde.command import run_motion_command

    source = resolve_spec(spec) if spec is not None else None
    if source is not None:
        name = load_spec(spec).name
    else:
        name = Path(keyframes or markers or "motion").stem
    for path, flag in ((keyframes, "--keyframes"), (markers, "--markers")):
        if path is not None and not path.is_file():
            raise BadArguments(f"{flag}: {path}: no such file")
    target = out_dir or Path("swept-out") / name
    summary, paths = run_motion_command(
        str(source) if source else None,
        str(keyframes) if keyframes else None,
        str(markers) if markers else None,
        target,
    )
    out.print(summary, highlight=False)
    out.print(f"wrote {', '.join(p.name for p in paths)} to {target}", highlight=False)


@app.command()
def contains(
    spec: Annotated[str, typer.Argument(help="Spec file (TOML) or built-in example name.")],
    coordinates: Annotated[list[float] | None, typer.Argument(help="X Y Z of one point.")] = None,
    points: Annotated[
        Path | None, typer.Option("--points", help="File of points: x y z per line.")
    ] = None,
    tolerance: Annotated[
        float | None, typer.Option("--tolerance", help="Absolute; default 1e-6 of the diagonal.")
    ] = None,
) -> None:
    """Whether points lie in the swept solid: one line per point, inside or outside."""
    import numpy as np

    from swept.mesh.contains import contains as membership

    if (coordinates is None) == (points is None):
        raise BadArguments("give the three coordinates X Y Z, or --points FILE")
    if coordinates is not None:
        if len(coordinates) != 3:
            raise BadArguments(f"expected 3 coordinates X Y Z, got {len(coordinates)}")
        xyz = np.array([coordinates], dtype=float)
    else:
        if not points.is_file():
            raise BadArguments(f"--points: {points}: no such file")
        try:
            xyz = np.loadtxt(points, delimiter=None, ndmin=2, comments="#")
        except ValueError as exc:
            raise BadArguments(f"--points: {points}: {exc}") from None
        if xyz.shape[1] != 3:
            raise BadArguments(f"--points: {points}: expected 3 columns, got {xyz.shape[1]}")
    inside = membership(load_spec(spec), xyz, tolerance)
    for point, flag in zip(xyz, inside):
        out.print(
            f"{point[0]:.9g} {point[1]:.9g} {point[2]:.9g} {'inside' if flag else 'outside'}",
            highlight=False,
        )


@app.command("examples")
def list_examples() -> None:
    """List the built-in examples (`swept run NAME` runs one)."""
    for name in examples.names():
        out.print(
            f"[bold]{name}[/bold]  {examples.description(name).splitlines()[0]}", highlight=False
        )


def main(argv: list[str] | None = None) -> int:
    """Entry point: runs the app and maps errors to exit statuses and one-line messages.

    NumPy's floating-point warnings (a NaN probed outside a closed form's domain) are not
    messages for the user: the numbers they flag are filtered where they are used.
    """
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            app(args=argv, standalone_mode=False)
    except (SpecError, BadArguments) as exc:
        return fail(str(exc), 2)
    except NotCertified as exc:
        return fail(str(exc), 3)
    except typer.Exit as exc:
        return exc.exit_code
    except typer.Abort:
        return fail("aborted", 1)
    except typer.TyperException as exc:  # click's usage errors, as typer re-exports them
        message = exc.format_message() if hasattr(exc, "format_message") else str(exc)
        return fail(message, 2)
    except Exception as exc:  # an internal failure: one line, status 1
        return fail(f"internal error: {type(exc).__name__}: {exc}", 1)
    return 0


def fail(message: str, status: int) -> int:
    err.print(f"swept: error: {message}", highlight=False, markup=False, soft_wrap=True)
    return status


if __name__ == "__main__":
    sys.exit(main())
