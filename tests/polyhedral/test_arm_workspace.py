"""An arm's link meshes over joint ranges (its workspace), against truths derived here: a
cube about an edge (1 + phi), a cube on a prismatic joint carrying one on a revolute (a
closed form), the membership test against that closed form, a stage too large refused at
once, the built-in example, and bad input refused in one line."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import trimesh

import swept
from polyhedral.test_mesh_spec import refused
from swept.output.schema import validate_report
from test_cli import run


def box(lower, upper) -> trimesh.Trimesh:
    return trimesh.creation.box(bounds=[lower, upper])


CUBE = box((0, 0, 0), (1, 1, 1))
UPPER_CUBE = box((0, 0, 1), (1, 1, 2))


def workspace_spec(folder: Path, dh: str, meshes, parameters: str, extra: str = "") -> Path:
    """link<i>.stl and spec.toml in ``folder``: the links over the ``parameters``."""
    for i, mesh in enumerate(meshes):
        mesh.export(folder / f"link{i + 1}.stl")
    names = ", ".join(f'"link{i + 1}.stl"' for i in range(len(meshes)))
    path = folder / "spec.toml"
    path.write_text(
        f'name = "arm"\n{extra}[parameters]\n{parameters}\n[robot]\ndh = [{dh}]\n'
        f"links = [{names}]\n",
        encoding="utf-8",
    )
    return path


def solved(path: Path, tolerance: float):
    result = swept.solve(swept.load(path), tolerance=tolerance)
    assert result.certified, result.check.reason
    validate_report(result.report)
    return result


def test_a_cube_turned_about_an_edge_over_a_range_is_one_plus_phi(tmp_path):
    """One revolute row over [0, pi/2]: the unit cube on its axis sweeps 1 + phi."""
    dh = '{ theta = "q1", d = 0, a = 0, alpha = 0 }'
    path = workspace_spec(tmp_path, dh, [CUBE], 'q1 = [0, "pi/2"]')
    result = solved(path, 1e-3)
    assert result.volume == pytest.approx(1 + math.pi / 2, rel=1e-5)
    (stage,) = result.report["motion"]["workspace"]["stages"]
    assert stage["joint"] == "q1" and stage["pieces"] > 0


def test_a_prismatic_joint_carries_a_revolute_one(tmp_path):
    """d = q1 slides frame 1 up by up to L, theta = q2 turns link 2 (the cube above) by
    phi: link 1 fills the column [0, 1]² x [0, 1 + L], link 2 the sector prism of area
    1 + phi over z in [1, 2 + L], which holds the column's part above z = 1:
    1 + (1 + phi)(1 + L). The outer stage is a translation: exact prisms."""
    length, phi = 0.6, 0.9
    dh = '{ theta = 0, d = "q1", a = 0, alpha = 0 }, { theta = "q2", d = 0, a = 0, alpha = 0 }'
    path = workspace_spec(tmp_path, dh, [CUBE, UPPER_CUBE], f"q1 = [0, {length}]\nq2 = [0, {phi}]")
    result = solved(path, 1e-3)
    assert result.volume == pytest.approx(1 + (1 + phi) * (1 + length), rel=2e-5)


def test_the_membership_test_agrees_with_the_closed_form(tmp_path):
    """The prismatic-revolute arm: inside iff in the column or in the sector prism (polar
    angle in [0, phi] and |(x, y)| <= the square's reach in that direction, or in the
    square), points drawn away from the boundary by more than the tolerance."""
    length, phi = 0.6, 0.9
    dh = '{ theta = 0, d = "q1", a = 0, alpha = 0 }, { theta = "q2", d = 0, a = 0, alpha = 0 }'
    path = workspace_spec(tmp_path, dh, [CUBE, UPPER_CUBE], f"q1 = [0, {length}]\nq2 = [0, {phi}]")
    job = swept.load(path)
    rng = np.random.default_rng(3)
    points = rng.uniform((-1.5, -0.5, -0.2), (1.5, 1.6, 2.8), size=(3000, 3))
    x, y, z = points.T

    def in_square(px, py):
        return (px >= 0) & (px <= 1) & (py >= 0) & (py <= 1)

    # the sector prism: the square turned back by some angle in [0, phi] (dense, exact
    # enough away from the boundary)
    angles = np.linspace(0, phi, 4001)
    turned = np.zeros(len(points), dtype=bool)
    for a in angles:
        c, s = math.cos(a), math.sin(a)
        turned |= in_square(c * x + s * y, -s * x + c * y)
    truth = (in_square(x, y) & (z >= 0) & (z <= 1 + length)) | (
        turned & (z >= 1) & (z <= 2 + length)
    )
    inside = job.contains(points, 1e-6)
    # the boundary's neighbourhood (where the dense angles may miss) is left out
    margin = 2e-3
    shifted = []
    for dx in (-margin, margin):
        for axis in range(3):
            moved = points.copy()
            moved[:, axis] += dx
            mx, my, mz = moved.T
            t = np.zeros(len(points), dtype=bool)
            for a in angles[::8]:
                c, s = math.cos(a), math.sin(a)
                t |= in_square(c * mx + s * my, -s * mx + c * my)
            shifted.append(
                (in_square(mx, my) & (mz >= 0) & (mz <= 1 + length))
                | (t & (mz >= 1) & (mz <= 2 + length))
            )
    clear = np.all(np.array(shifted) == truth, axis=0)
    assert clear.sum() > 2500
    assert np.array_equal(inside[clear], truth[clear])


@pytest.mark.parametrize(
    ("dh", "parameters", "parts"),
    [
        (
            '{ theta = "q1", d = 0, a = 0, alpha = 0 }',
            "q1 = [0, 1]\nq9 = [0, 1]",
            ["parameters.q9: ", "no joint variable"],
        ),
        (
            '{ theta = "q1", d = 0, a = 0, alpha = 0 }, { theta = "q2", d = 0, a = 0, alpha = 0 }',
            "q1 = [0, 1]",
            ["parameters: ", "no range for the joint 'q2'"],
        ),
        (
            '{ theta = "q1**2", d = 0, a = 0, alpha = 0 }',
            "q1 = [0, 1]",
            ["robot.dh[0].theta: ", "not affine"],
        ),
        (
            '{ theta = 0, d = 0, a = "q1", alpha = 0 }',
            "q1 = [0, 1]",
            ["robot.dh[0].a: ", "moves a or alpha"],
        ),
    ],
)
def test_bad_joint_ranges_are_refused_in_one_line(tmp_path, capsys, dh, parameters, parts):
    meshes = [CUBE] * dh.count("theta")
    path = workspace_spec(tmp_path, dh, meshes, parameters)
    refused(path, capsys, *parts)


def test_a_stage_too_large_is_refused_before_its_union(tmp_path):
    """The 3-joint arm of the example with all three joints moving: its outer stage would
    unite thousands of pieces (the union of the inner stages has thousands of triangles);
    a BuildError says which stage and why, at once."""
    folder = Path(swept.examples.path("arm-links-workspace")).parent
    text = (folder / "arm-links-workspace.toml").read_text(encoding="utf-8")
    text = text.replace('q3 = "deg(-45)"\n', "").replace(
        "[parameters]\n", '[parameters]\nq3 = ["deg(-90)", "deg(0)"]\n'
    )
    for name in ("arm-shoulder", "arm-upper", "arm-forearm", "arm-base"):
        (tmp_path / f"{name}.stl").write_bytes((folder / f"{name}.stl").read_bytes())
    path = tmp_path / "spec.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(swept.errors.BuildError, match=r"robot.dh\[0\] \(q1 .* pieces"):
        swept.solve(swept.load(path))


def test_the_workspace_example_runs_and_reports_its_stages(tmp_path):
    done = run(["run", "arm-links-workspace", "--strict"], tmp_path)
    assert done.returncode == 0, done.stderr
    folder = tmp_path / "swept-out" / "arm-links-workspace"
    report = json.loads((folder / "report.json").read_text())
    validate_report(report)
    boundary, space = report["boundary"], report["motion"]["workspace"]
    assert boundary["certified"] and boundary["watertight"] and boundary["components"] == 1
    assert [s["joint"] for s in space["stages"]] == ["q1", "q2", None]
    assert space["stage_tolerance"] == pytest.approx(report["tolerance"] / 2)
    assert "stage by stage" in done.stdout and "certified" in done.stdout
