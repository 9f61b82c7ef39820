"""The ``swept`` command: a thin layer over the Python API (docs/report.md, the command line).

Exit status 0 on success, 2 on a bad spec, bad arguments, an output folder swept will not
write or a solid it cannot build (one line on stderr, no traceback), 3 with ``--strict``
when the solid is not certified, 130 when interrupted (Ctrl-C), 1 on an internal failure.
"""

from __future__ import annotations

import functools
import math
import os
import sys
import time
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from swept import examples
from swept.errors import (
    ArgumentError,
    BuildError,
    OutputError,
    SpecError,
    SweptError,
    TimeLimitError,
)

if TYPE_CHECKING:
    from rich.console import Console
    from rich.progress import TaskID

    from swept.machining.job import Machining
    from swept.machining.removal import Removal
    from swept.model import Sweep
    from swept.pipeline import Result
    from swept.polyhedral.job import MeshSweep
    from swept.polyhedral.solve import MeshResult

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    # typer's rich help imports rich's Markdown and Traceback (Pygments, markdown-it):
    # about 0.2 s before the first line of ``swept --help``; click's plain help costs none
    rich_markup_mode=None,
    help="Exact swept volumes: closed-form boundary strata, meshes, report and views.",
)
MAX_RESOLUTION = 1000
MAX_BUDGET = 3600.0  # seconds per face
TIME_LIMIT = 600.0  # seconds per command, by default
MAX_TIME = 7 * 86400.0
MAX_WORKERS = 256
MAX_COORDINATE = 1e100  # as swept.expr.MAX_MAGNITUDE: beyond it squares overflow


@functools.cache
def console(stderr: bool = False) -> Console:
    """The rich console of stdout (or stderr), made on first use: ``swept --help`` does
    not import rich."""
    from rich.console import Console

    return Console(stderr=stderr, soft_wrap=True)


def escape(text: str) -> str:
    """``text`` to print as it is inside rich markup: rich reads "[s = 0 (limits)]" as a
    style tag and drops it. Printed without markup, text needs no escaping."""
    from rich.markup import escape as escaped

    return escaped(text)


def command(name: str | None = None) -> Callable[[Callable[..., None]], Callable[..., None]]:
    """``app.command``, with the whole docstring in the command list of ``swept --help``
    (click's plain help would cut it to its first words)."""

    def register(function: Callable[..., None]) -> Callable[..., None]:
        return app.command(name, short_help=function.__doc__)(function)

    return register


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


@contextmanager
def reported_warnings() -> Iterator[None]:
    """Python warnings raised inside as one ``warning: ...`` line each on stderr (not the
    two-line default with its source line), once the block has succeeded."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        warnings.simplefilter("ignore", RuntimeWarning)
        yield  # on an error only its one line is printed
    for w in caught:
        text = " ".join(str(w.message).split())
        console(stderr=True).print(f"[yellow]warning:[/yellow] {escape(text)}", highlight=False)


def load_spec(spec: str) -> Sweep | Machining | MeshSweep:
    from swept.spec import load

    with reported_warnings():
        return load(resolve_spec(spec))


def output_folder(out_dir: Path | None, name: str) -> Path:
    """``--out`` or swept-out/NAME, checked before any long work (see check_target)."""
    from swept.output.atomic import check_target

    target = out_dir if out_dir is not None else Path("swept-out") / name
    check_target(target)
    return target


def positive(value: float, option: str, most: float) -> float:
    """``value`` if it is a number in (0, most], else the one-line error for ``option``."""
    if not (math.isfinite(value) and 0 < value <= most):
        raise BadArguments(f"{option}: must be a number above 0 and at most {most:g}, got {value}")
    return value


@contextmanager
def time_limited(seconds: float, label: object) -> Iterator[None]:
    """The block under ``--time-limit`` (wall clock, loading included): past it, one line
    that names ``label`` (the spec or file being worked on)."""
    from swept.deadline import GRACE, deadline

    positive(seconds, "--time-limit", MAX_TIME)
    message = (
        f"{label}: stopped at the time limit of {seconds:g} s (--time-limit); nothing was written"
    )

    def stuck() -> None:  # the main thread is in a C++ call: end the process from here
        line = f"{message} (a geometry kernel call had not returned {GRACE:g} s later)"
        os.write(2, f"\nswept: error: {line}\n".encode())  # no lock a stuck thread may hold
        os._exit(2)

    with deadline(seconds, error=lambda: TimeLimitError(message), stuck=stuck):
        yield


def parse_formats(text: str) -> list[str]:
    from swept.output.export import check_format

    try:
        return [check_format(f.strip()) for f in text.split(",") if f.strip()]
    except ArgumentError as exc:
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
    time_limit: float = TIME_LIMIT,
    strict: bool = False,
    workers: int | None = None,
    scheduler: str | None = None,
    under: Path | None = None,
    claimed: set[str] | None = None,
) -> Result | Removal | MeshResult:
    """Check the options, then load, solve and save within ``time_limit`` seconds; the
    result. With ``under``, the folder is ``under``/NAME (the spec's name), which must not
    be in ``claimed`` (the names an earlier run of the same command took; it is added)."""
    if workers is not None and not 1 <= workers <= MAX_WORKERS:
        raise BadArguments(f"--workers: must be between 1 and {MAX_WORKERS}, got {workers}")
    if resolution is not None and not 2 <= resolution <= MAX_RESOLUTION:
        raise BadArguments(
            f"--resolution: must be between 2 and {MAX_RESOLUTION}, got {resolution}"
        )
    from swept.pipeline import BUILDERS

    if method not in BUILDERS:
        raise BadArguments(f"--method: one of {', '.join(map(repr, BUILDERS))}, not {method!r}")
    if not 0 < tolerance < 1:
        raise BadArguments(f"--tolerance: must be between 0 and 1, got {tolerance}")
    positive(budget, "--budget", MAX_BUDGET)
    names = parse_formats(formats)
    with time_limited(time_limit, spec):
        result, target = solve_and_save(
            spec,
            out_dir,
            names,
            resolution,
            tolerance,
            budget,
            view,
            method,
            workers,
            scheduler,
            under,
            claimed,
        )
    if strict and not result.certified:
        reason = (result.check.reason if result.check else "") or "no certified solid was built"
        raise NotCertified(f"{target}: not certified: {reason}")
    return result


def solve_and_save(
    spec: str,
    out_dir: Path | None,
    names: list[str],
    resolution: int | None,
    tolerance: float,
    budget: float,
    view: bool,
    method: str,
    workers: int | None = None,
    scheduler: str | None = None,
    under: Path | None = None,
    claimed: set[str] | None = None,
) -> tuple[Result | Removal | MeshResult, Path]:
    """Load, solve and write; (the result, its folder)."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from swept.pipeline import solve

    sweep = load_spec(spec)
    if under is not None:
        out_dir = under / sweep.name
        if claimed is not None and sweep.name in claimed:
            raise BadArguments(
                f"{spec}: named {sweep.name!r} as an earlier spec of this command: both "
                f"would write {out_dir}; rename one"
            )
    target = output_folder(out_dir, sweep.name)
    if claimed is not None:
        claimed.add(sweep.name)
    stderr = console(stderr=True)
    with Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        TimeElapsedColumn(),
        console=stderr,
        transient=True,
        disable=not stderr.is_terminal,  # off a terminal it would only leave a blank line
    ) as bar:
        tasks: dict[str, TaskID] = {}

        def progress(stage: str, index: int, total: int) -> None:
            # index -1: begun, nothing done; the bar pulses (no total) until a step ends
            if stage not in tasks:
                tasks[stage] = bar.add_task(stage, total=None if index < 0 else total)
            if index >= 0:
                bar.update(tasks[stage], total=total, completed=index + 1)

        result = solve(
            sweep,
            tolerance=tolerance,
            resolution=resolution,
            budget=budget,
            progress=progress,
            method=method,
            workers=workers,
            scheduler=scheduler,
        )
        bar.add_task("writing output", total=None)
        paths = result.save(target, names, view)
    console().print(str(result), highlight=False, markup=False)
    for note in result.notes:
        console().print(f"note: {note}", highlight=False, markup=False)
    wrote = f"wrote {', '.join(p.name for p in paths)} to {target}"
    console().print(wrote, highlight=False, markup=False)
    return result, target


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
TimeLimitOption = Annotated[
    float, typer.Option("--time-limit", help="Seconds for the whole command, then it stops.")
]


@command()
def run(
    specs: Annotated[
        list[str] | None,
        typer.Argument(help="Spec files (TOML) or built-in example names.", show_default=False),
    ] = None,
    every: Annotated[bool, typer.Option("--all", help="Run every built-in example.")] = False,
    out_dir: OutOption = None,
    formats: FormatOption = "stl",
    resolution: ResolutionOption = None,
    tolerance: ToleranceOption = 1e-3,
    budget: BudgetOption = 3.0,
    no_view: Annotated[
        bool, typer.Option("--no-view", help="Skip view.html, plotly.min.js, view.png.")
    ] = False,
    method: Annotated[
        str, typer.Option("--method", help="Solid from 'jacobian' regions or the 'envelope'.")
    ] = "jacobian",
    time_limit: TimeLimitOption = TIME_LIMIT,
    strict: Annotated[
        bool, typer.Option("--strict", help="Exit 3 unless the solid is certified.")
    ] = False,
    workers: Annotated[
        int | None,
        typer.Option("--workers", help="Machining: unite the moves on a LocalCluster of N."),
    ] = None,
    scheduler: Annotated[
        str | None,
        typer.Option(
            "--scheduler", help="Machining: a dask scheduler address (or SWEPT_SCHEDULER)."
        ),
    ] = None,
) -> None:
    """Compute the strata of a sweep (or what a G-code program removes) and write report,
    meshes and views. Several specs (or --all) go each into its own folder under --out
    (default swept-out) named by the spec's name, each within --time-limit, and a table of
    their outcomes ends the output."""
    names = examples.names() if every else list(specs or [])
    if every and specs:
        raise BadArguments("give spec files or --all, not both")
    if not names:
        raise BadArguments(
            "Missing argument SPEC: give a spec file or built-in example name, or --all"
        )

    def one(
        spec: str, strict: bool, under: Path | None = None, claimed: set[str] | None = None
    ) -> Result | Removal | MeshResult:
        return run_sweep(
            spec,
            out_dir if under is None else None,
            formats,
            resolution,
            tolerance,
            budget,
            not no_view,
            method,
            time_limit,
            strict,
            workers,
            scheduler or os.environ.get("SWEPT_SCHEDULER"),
            under,
            claimed,
        )

    if len(names) == 1 and not every:
        one(names[0], strict)
    else:
        run_several(names, out_dir or Path("swept-out"), one, strict)


def volume_text(report: dict) -> str:
    """The volume and its error for the table: the solid's, a machining job's removed
    volume (or, without stock, its swept one); ``-`` where none was built."""
    boundary = report.get("boundary") or {}
    stock = report.get("stock") or {}
    swept = report.get("swept")
    if not isinstance(swept, dict):
        swept = {}
    for value, error in (
        (boundary.get("volume"), boundary.get("volume_error")),
        (stock.get("removed_volume"), stock.get("removed_volume_error")),
        (swept.get("volume"), None),
    ):
        if value is not None:
            return f"{value:.6g}" + ("" if error is None else f" ± {error:.2g}")
    return "-"


SEVERAL_STATUSES = (2, 1, 3)  # the exit status of several runs: the first any of them had


def run_several(
    names: list[str],
    parent: Path,
    one: Callable[[str, bool, Path, set[str]], Result | Removal | MeshResult],
    strict: bool,
) -> None:
    """Run each spec into ``parent``/NAME (the spec's name), on after a failure (an internal
    one too); the table of outcomes at the end (name, seconds, volume ± error, certified or
    the error). The exit status is 2 if any run had bad input (or met the time limit),
    else 1 if one failed inside swept, else 3 if one was not certified under ``--strict``
    (:data:`SEVERAL_STATUSES`), else 0. A spec given twice is refused before any work; of
    two specs of the same name, the second fails when it is loaded (exit status 2).

    ``one(spec, strict, parent, claimed)`` runs one spec and returns its result."""
    seen: dict[Path | str, str] = {}  # a spec file, or an example's name
    for spec in names:
        key = Path(spec).resolve() if Path(spec).is_file() else spec  # a missing one: its row
        if key in seen:
            raise BadArguments(
                f"{spec}: given twice ({seen[key]} and {spec}): both would write one folder"
            )
        seen[key] = spec
    rows: list[tuple[str, float, str, str]] = []
    statuses: set[int] = set()
    claimed: set[str] = set()
    for spec in names:
        start = time.perf_counter()
        console().print(f"[bold]== {escape(spec)}[/bold]", highlight=False)
        name, volume = spec, "-"
        try:
            result = one(spec, False, parent, claimed)
            name, volume = result.report.get("name", spec), volume_text(result.report)
            if result.certified:
                status, outcome = 0, "certified"
            else:
                reason = (result.check.reason if result.check else "") or "no solid was built"
                status, outcome = (3 if strict else 0), f"not certified: {reason}"
        except (SpecError, BadArguments, OutputError, TimeLimitError, BuildError) as exc:
            status, outcome = 2, f"error: {' '.join(str(exc).split())}"
            console(stderr=True).print(f"swept: {outcome}", highlight=False, markup=False)
        except Exception as exc:  # a bug met by one spec: the others still run
            text = " ".join(f"internal error: {type(exc).__name__}: {exc}".split())
            status, outcome = 1, f"error: {text}"
            console(stderr=True).print(f"swept: {outcome}", highlight=False, markup=False)
        statuses.add(status)
        rows.append((name, time.perf_counter() - start, volume, outcome))
    header = ("name", "seconds", "volume", "outcome")
    name_width = max(len(header[0]), *(len(row[0]) for row in rows))
    volume_width = max(len(header[2]), *(len(row[2]) for row in rows))
    console().print(
        "\n"
        + f"{header[0]:<{name_width}}  {header[1]:>8}  {header[2]:<{volume_width}}  {header[3]}",
        highlight=False,
    )
    for name, seconds, volume, outcome in rows:
        console().print(
            f"{name:<{name_width}}  {seconds:8.1f}  {volume:<{volume_width}}  {outcome}",
            highlight=False,
            markup=False,
        )
    status = next((s for s in SEVERAL_STATUSES if s in statuses), 0)
    if status:
        raise typer.Exit(status)


@command()
def demo(
    out_dir: OutOption = None,
    formats: FormatOption = "stl",
    time_limit: TimeLimitOption = TIME_LIMIT,
) -> None:
    """Run the built-in default example (Abdel-Malek and Yang's rotated surface)."""
    run_sweep(examples.DEFAULT, out_dir, formats, None, 1e-3, 3.0, True, time_limit=time_limit)


@command()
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
    time_limit: TimeLimitOption = TIME_LIMIT,
) -> None:
    """Sweep-differential-equation analysis: kind, screw axis, pitch, type 1/2."""
    with time_limited(time_limit, spec or keyframes or markers):
        analyse_motion(spec, keyframes, markers, out_dir)


def analyse_motion(
    spec: str | None, keyframes: Path | None, markers: Path | None, out_dir: Path | None
) -> None:
    from swept.output.motion import run_motion_command
    from swept.spec import is_name

    source = None
    if spec is not None:
        source = resolve_spec(spec)
        name = load_spec(spec).name
    else:
        stem = Path(keyframes or markers or "motion").stem
        name = stem if is_name(stem) else "motion"
    for path, flag in ((keyframes, "--keyframes"), (markers, "--markers")):
        if path is not None and not path.is_file():
            raise BadArguments(f"{flag}: {path}: no such file")
    target = output_folder(out_dir, name)
    with reported_warnings():
        summary, paths = run_motion_command(
            str(source) if source else None,
            str(keyframes) if keyframes else None,
            str(markers) if markers else None,
            target,
        )
    console().print(summary, highlight=False, markup=False)
    wrote = f"wrote {', '.join(p.name for p in paths)} to {target}"
    console().print(wrote, highlight=False, markup=False)


@command()
def contains(
    spec: Annotated[str, typer.Argument(help="Spec file (TOML) or built-in example name.")],
    coordinates: Annotated[list[float] | None, typer.Argument(help="X Y Z of one point.")] = None,
    points: Annotated[
        Path | None, typer.Option("--points", help="File of points: x y z per line.")
    ] = None,
    tolerance: Annotated[
        float | None, typer.Option("--tolerance", help="Absolute; default 1e-6 of the diagonal.")
    ] = None,
    time_limit: TimeLimitOption = TIME_LIMIT,
) -> None:
    """Whether points lie in the swept solid (for G-code, the region the tool passes
    through; for a mesh, exact by a search over the time): one line per point."""
    with time_limited(time_limit, spec):
        membership_lines(spec, coordinates, points, tolerance)


def membership_lines(
    spec: str, coordinates: list[float] | None, points: Path | None, tolerance: float | None
) -> None:
    import numpy as np

    from swept.machining.job import Machining
    from swept.machining.removal import inside_program
    from swept.mesh.contains import contains as membership
    from swept.polyhedral.job import MeshSweep

    if coordinates is not None and points is None:
        if len(coordinates) != 3:
            raise BadArguments(f"expected 3 coordinates X Y Z, got {len(coordinates)}")
        xyz = checked_points(np.array([coordinates], dtype=float), "X Y Z")
    elif points is not None and coordinates is None:
        xyz = read_points(points)
    else:
        raise BadArguments("give the three coordinates X Y Z, or --points FILE")
    sweep = load_spec(spec)
    if isinstance(sweep, Machining):  # exact: the union of the moves' regions
        if tolerance is not None:
            raise BadArguments("--tolerance: a machining job's membership is exact; leave it out")
        inside = inside_program(xyz, sweep.cutter, sweep.program.segments)
    elif isinstance(sweep, MeshSweep):  # a branch and bound over the time, per segment
        if tolerance is not None:
            positive(tolerance, "--tolerance", sweep.diagonal)
        inside = sweep.contains(xyz, tolerance)
    else:
        if tolerance is not None:
            positive(tolerance, "--tolerance", sweep.diagonal)
        inside = membership(sweep, xyz, tolerance)
    for point, flag in zip(xyz, inside):
        console().print(
            f"{point[0]:.9g} {point[1]:.9g} {point[2]:.9g} {'inside' if flag else 'outside'}",
            highlight=False,
        )


def read_points(path: Path):
    """The (M, 3) points of a file of ``x y z`` lines (``#`` comments), checked."""
    import numpy as np

    label = f"--points: {path}"
    try:
        lines = path.read_text(encoding="utf-8-sig").splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        problem = getattr(exc, "strerror", None) or exc
        raise BadArguments(f"{label}: cannot read ({problem})") from None
    rows = []
    for number, line in enumerate(lines, start=1):
        fields = line.split("#", 1)[0].replace(",", " ").split()
        if not fields:
            continue
        if len(fields) != 3:
            raise BadArguments(f"{label}: line {number} has {len(fields)} values, expected 3")
        try:
            rows.append([float(f) for f in fields])
        except ValueError:
            problem = f"line {number} is not three numbers: {line.strip()!r}"
            raise BadArguments(f"{label}: {problem}") from None
    if not rows:
        raise BadArguments(f"{label}: no points in the file")
    return checked_points(np.array(rows), label)


def checked_points(xyz, label: str):
    """``xyz`` if every coordinate is finite and within :data:`MAX_COORDINATE`."""
    import numpy as np

    bad = ~(np.abs(xyz) <= MAX_COORDINATE).all(axis=1)
    if bad.any():
        k = int(np.argmax(bad))
        raise BadArguments(
            f"{label}: point {k + 1} ({' '.join(f'{c:g}' for c in xyz[k])}) is not finite or "
            f"beyond {MAX_COORDINATE:g}"
        )
    return xyz


@command("schema")
def schema() -> None:
    """Print the JSON Schema of report.json (sweeps, machining jobs and mesh sweeps)."""
    import json

    from swept.output.schema import json_schema

    console().print_json(json.dumps(json_schema()))


@command("examples")
def list_examples() -> None:
    """List the built-in examples (`swept run NAME` runs one)."""
    for name in examples.names():  # typer's echo: rich would add its import (0.05 s) to the list
        first = examples.description(name).splitlines()[0]
        typer.echo(f"{typer.style(name, bold=True)}  {first}")


def main(argv: list[str] | None = None) -> int:
    """Entry point: runs the app and maps errors to exit statuses and one-line messages.

    NumPy's floating-point warnings (a NaN probed outside a closed form's domain) are not
    messages for the user: the numbers they flag are filtered where they are used.

    A bare ``swept examples`` is run without typer's parsing, which would first import
    pydantic to validate the unset ``--help`` flags (0.15 to 0.3 s; the command takes no
    options).
    """
    args = sys.argv[1:] if argv is None else argv
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            if args == ["examples"]:
                list_examples()
                return 0
            status = app(args=args, standalone_mode=False)
    except (SpecError, BadArguments, OutputError, TimeLimitError, BuildError) as exc:
        return fail(str(exc), 2)
    except NotCertified as exc:
        return fail(str(exc), 3)
    except KeyboardInterrupt:
        status = INTERRUPTED
    except typer.Exit as exc:
        status = exc.exit_code
    except typer.Abort:
        return fail("aborted", 1)
    except typer.TyperException as exc:  # click's usage errors, as typer re-exports them
        message = exc.format_message() if hasattr(exc, "format_message") else str(exc)
        if not args:  # no command: the message is the help, which goes to stdout as --help's
            typer.echo(message)
            message = "Missing command."
        return fail(message, 2)
    except Exception as exc:  # an internal failure: one line, status 1
        return fail(f"internal error: {type(exc).__name__}: {exc}", 1)
    if status == INTERRUPTED:  # typer's app returns this status for Ctrl-C
        console(stderr=True).print("swept: interrupted", highlight=False, markup=False)
        return INTERRUPTED
    return status if isinstance(status, int) else 0


INTERRUPTED = 130


def fail(message: str, status: int) -> int:
    """Print the one line ``swept: error: MESSAGE`` (newlines in it folded) and return."""
    line = " ".join(str(message).split())
    console(stderr=True).print(
        f"swept: error: {line}", highlight=False, markup=False, soft_wrap=True
    )
    return status


def entry_point() -> None:
    """The ``swept`` command: :func:`main`'s status as the process's.

    Where the run was interrupted or stopped at its time limit while mesh threads were in
    geometry kernel calls (:mod:`swept.mesh.threads`), the process ends at once, with its
    output flushed: finalising the interpreter under them printed nanobind's list of
    leaked objects after "swept: interrupted" and could crash.
    """
    status = main()
    threads = sys.modules.get("swept.mesh.threads")  # not imported: no thread was started
    if threads is not None and threads.running():
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)
    sys.exit(status)


if __name__ == "__main__":
    entry_point()
