"""A cheap ``import swept`` and ``swept --help`` (no SymPy, SciPy, trimesh or manifold3d
until a name needs them), a library ``swept.sde`` (no spec parser, the user's matplotlib
backend untouched), and the public names at the top."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

import swept
import swept.sde

HEAVY = ("sympy", "numpy", "scipy", "trimesh", "manifold3d", "skimage", "plotly", "matplotlib")


def imported_after(code: str) -> set[str]:
    """Top-level modules loaded by ``code`` in a fresh interpreter."""
    probe = f"{code}\nimport sys\nprint(' '.join(sorted({{m.split('.')[0] for m in sys.modules}})))"
    run = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    return set(run.stdout.split())


@pytest.mark.parametrize("code", ["import swept", "import swept.cli"])
def test_the_package_and_the_command_load_nothing_heavy(code):
    assert imported_after(code).isdisjoint(HEAVY)


@pytest.mark.parametrize("args", [["--help"], ["examples"]])
def test_help_and_examples_start_without_validators_or_rich(args):
    """Nor pydantic (typer's validation of options), nor rich (with Pygments and markdown-it
    for typer's rich help): each would add 0.05 to 0.3 s before the first line."""
    code = "import contextlib, io\nfrom swept.cli import main\n"
    code += f"with contextlib.redirect_stdout(io.StringIO()):\n    assert main({args!r}) == 0"
    assert imported_after(code).isdisjoint({*HEAVY, "pydantic", "rich", "pygments", "markdown_it"})


def test_the_motion_library_is_not_a_command():
    code = "import matplotlib\nmatplotlib.use('svg')\nimport swept.sde\n"
    code += "assert matplotlib.get_backend() == 'svg'\n"
    code += "import sys\nassert 'swept.spec' not in sys.modules"
    # the envelope solid is a solid builder (swept.mesh.envelope): no mesh kernel here
    code += "\nassert not {'swept.mesh', 'manifold3d', 'trimesh'} & set(sys.modules)"
    subprocess.run([sys.executable, "-c", code], check=True)
    assert not {"envelope_solid", "sweep_envelope"} & set(swept.sde.__all__)


def test_no_motion_module_imports_the_output_or_the_spec_parser():
    """swept.sde is a library beneath both, even inside a function: a lazy import there
    was an upward arrow (MotionAnalysis.report imported swept.output)."""
    upward = ("swept.output", "swept.spec", "swept.cli")
    for path in Path(swept.sde.__file__).parent.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else []
            if isinstance(node, ast.ImportFrom):
                names = [node.module or ""]
            assert not [n for n in names if n.startswith(upward)], (path.name, names)


def test_the_public_names_resolve():
    for name in swept.__all__:
        assert getattr(swept, name) is not None
    assert callable(swept.solve) and callable(swept.load) and callable(swept.loads)
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        swept.nothing  # noqa: B018


def test_load_takes_an_example_name_and_loads_takes_text():
    by_name = swept.load("capsule")
    text = (swept.examples.path("capsule")).read_text(encoding="utf-8")
    assert swept.loads(text) == by_name
    with pytest.raises(swept.SpecError, match="<text>: the spec is empty"):
        swept.loads("  ", label="<text>")


def test_a_result_prints_in_one_short_line():
    result = swept.solve(swept.load("capsule"), solid=False)
    assert repr(result) == "<Result capsule: 9 strata, no solid>"
