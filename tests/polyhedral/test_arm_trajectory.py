"""An arm's link meshes swept along a joint trajectory, against truths derived here: a
cube about an edge (1 + phi), a cube slid by a prismatic joint (Minkowski), a planar 2R
arm against a Monte Carlo over densely sampled true poses, the sampling's bound against
forward kinematics written out here, and bad input refused in one line."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import trimesh

import swept
from polyhedral.meshes import CUBE
from polyhedral.test_mesh_spec import refused
from swept import examples
from swept.cli import main
from swept.examples.make_arm_links import links as example_links
from swept.output.schema import validate_report
from swept.polyhedral.trajectory import FRACTION
from test_cli import run


def box(lower, upper) -> trimesh.Trimesh:
    return trimesh.creation.box(bounds=[lower, upper])


def arm_spec(
    folder: Path, dh: str, meshes: list[trimesh.Trimesh], csv: str, extra: str = ""
) -> Path:
    """link<i>.stl, joints.csv and spec.toml in ``folder``."""
    for i, mesh in enumerate(meshes):
        mesh.export(folder / f"link{i + 1}.stl")
    (folder / "joints.csv").write_text(csv, encoding="utf-8")
    names = ", ".join(f'"link{i + 1}.stl"' for i in range(len(meshes)))
    path = folder / "spec.toml"
    path.write_text(
        f'name = "arm"\n{extra}[robot]\ndh = [{dh}]\nlinks = [{names}]\n'
        'trajectory = "joints.csv"\n',
        encoding="utf-8",
    )
    return path


REVOLUTE = '{ theta = "q1", d = 0, a = 0, alpha = 0 }'
TWO_R = '{ theta = "q1", d = 0, a = 1, alpha = 0 }, { theta = "q2", d = 0, a = 0.8, alpha = 0 }'
THICK = 0.1  # the planar links' half thickness in z
TWO_R_LINKS = [
    box((-1, -0.1, -THICK), (0, 0.1, THICK)),
    box((-0.8, -0.08, -THICK), (0, 0.08, THICK)),
]
TWO_R_CSV = "t,q1,q2\n0,0,0\n1,0.8,-1.2\n2,1.1,-0.4\n"


def test_a_cube_turned_about_an_edge_by_one_joint_is_one_plus_phi(tmp_path):
    """One revolute row (frame 1 = Rot_z(q1)), the unit cube on the axis: 1 + phi
    (tests/polyhedral/test_closed_forms.py), whatever the rates of the rows. One joint at a
    constant rate is a screw: one segment per row interval, within the bound."""
    phi = math.pi / 2
    path = arm_spec(tmp_path, REVOLUTE, [CUBE], f"t,q1\n0,0\n0.5,0.3\n2,{phi!r}\n")
    result = swept.solve(swept.load(path), tolerance=1e-4)
    assert result.certified, result.check.reason
    assert result.volume == pytest.approx(1 + phi, rel=1e-5)
    (link,) = result.report["entity"]["links"]
    assert link["segments"] == 2 and link["interpolation_bound"] <= FRACTION * result.tolerance
    assert link["swept_volume"] == pytest.approx(1 + phi, rel=1e-5)


@pytest.mark.parametrize("alpha", [0.0, 0.6])
def test_a_prismatic_joint_slides_the_cube_into_its_minkowski_sum(tmp_path, alpha):
    """d = q1 moves frame 1 along the world z, which in frame 1 is the third row of R1,
    (0, sin alpha, cos alpha): the cube there sweeps 1 + L (|sin alpha| + |cos alpha|),
    L the farthest the joint goes (up 0.7, then back to 0.3: the same solid). Exact: the
    segments are translations, their pieces prisms."""
    dh = f'{{ theta = 0.4, d = "q1", a = 0, alpha = {alpha} }}'
    path = arm_spec(tmp_path, dh, [CUBE], "t,q1\n0,0\n1,0.7\n3,0.3\n")
    result = swept.solve(swept.load(path))
    assert result.exact and result.certified
    expected = 1 + 0.7 * (abs(math.sin(alpha)) + abs(math.cos(alpha)))
    assert result.volume == pytest.approx(expected, rel=1e-9)


def planar_inside(points: np.ndarray, times: np.ndarray) -> np.ndarray:
    """Which (n, 2) points lie in a link of the 2R arm at one of ``times`` (its forward
    kinematics written out: link 1 from the origin to (cos q1, sin q1), link 2 on)."""
    q = np.column_stack(
        [np.interp(times, [0, 1, 2], column) for column in ([0, 0.8, 1.1], [0, -1.2, -0.4])]
    )
    inside = np.zeros(len(points), dtype=bool)
    for q1, q2 in q:
        for angle, origin, link in (
            (q1, np.array([math.cos(q1), math.sin(q1)]), TWO_R_LINKS[0]),
            (
                q1 + q2,
                np.array([math.cos(q1), math.sin(q1)])
                + 0.8 * np.array([math.cos(q1 + q2), math.sin(q1 + q2)]),
                TWO_R_LINKS[1],
            ),
        ):
            c, s = math.cos(angle), math.sin(angle)
            rel = points - origin
            local = np.column_stack([c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]])
            lower, upper = link.bounds[0][:2], link.bounds[1][:2]
            inside |= ((local >= lower) & (local <= upper)).all(axis=1)
    return inside


def test_two_joints_at_once_against_a_monte_carlo_of_the_true_motion(tmp_path):
    """Two joints turning at once (no screw): each link is sub-sampled, and the volume
    agrees with a Monte Carlo whose membership is "in a link at one of 1500 times" (the
    motion is planar and the links 2 THICK thick: area times thickness), within 4 of its
    standard errors, plus the reported bound times the solid's area, plus the solid's
    own error."""
    path = arm_spec(tmp_path, TWO_R, TWO_R_LINKS, TWO_R_CSV)
    result = swept.solve(swept.load(path), tolerance=1e-3)
    assert result.certified, result.check.reason
    bound = result.report["motion"]["trajectory"]["interpolation_bound"]
    assert 0 < bound <= FRACTION * result.tolerance
    _, upper = result.report["entity"]["links"]
    assert upper["segments"] > 2  # the non-screw motion was sub-sampled

    lower_box, upper_box = result.mesh.bounds[0][:2] - 0.01, result.mesh.bounds[1][:2] + 0.01
    rng = np.random.default_rng(5)
    count = 60_000
    points = rng.uniform(lower_box, upper_box, size=(count, 2))
    inside = planar_inside(points, np.linspace(0, 2, 1501))
    area = float(np.prod(upper_box - lower_box))
    fraction = inside.mean()
    estimate = 2 * THICK * area * fraction
    stderr = 2 * THICK * area * math.sqrt(fraction * (1 - fraction) / count)
    allowed = 4 * stderr + bound * result.solid.area + result.solid.volume_error
    assert abs(result.volume - estimate) <= allowed, (result.volume, estimate, stderr)


def test_the_screws_stay_within_the_bound_of_the_true_poses(tmp_path):
    """At 3000 random times the link's vertices on its screw are within FRACTION of the
    tolerance of the same vertices placed by the 2R arm's forward kinematics (the
    difference of two rigid maps is affine, so its largest norm over a box is at a
    vertex)."""
    job = swept.load(arm_spec(tmp_path, TWO_R, TWO_R_LINKS, TWO_R_CSV))
    tolerance = 2e-3
    sampled = job.sampled(tolerance)
    rng = np.random.default_rng(2)
    times = np.sort(rng.uniform(0, 2, 3000))
    q = np.column_stack([np.interp(times, [0, 1, 2], c) for c in ([0, 0.8, 1.1], [0, -1.2, -0.4])])
    for index, body in enumerate(sampled.bodies):
        joints = sampled.sampling.times[index]
        segment = np.searchsorted(joints, times, side="right") - 1
        worst = 0.0
        for t, (q1, q2), k in zip(times, q, np.minimum(segment, len(body.segments) - 1)):
            s = (t - joints[k]) / (joints[k + 1] - joints[k])
            angle = q1 if index == 0 else q1 + q2
            origin = np.array([math.cos(q1), math.sin(q1), 0.0])
            if index == 1:
                origin += 0.8 * np.array([math.cos(q1 + q2), math.sin(q1 + q2), 0.0])
            c, si = math.cos(angle), math.sin(angle)
            rotation = np.array([[c, -si, 0], [si, c, 0], [0, 0, 1]])
            true = body.mesh.vertices @ rotation.T + origin
            screwed = body.segments[k].place(body.mesh.vertices, float(s))
            worst = max(worst, float(np.linalg.norm(true - screwed, axis=1).max()))
        assert worst <= FRACTION * tolerance
        assert worst <= sampled.sampling.bounds[index] + 1e-12


def test_contains_answers_for_the_arm(tmp_path, capsys):
    path = arm_spec(tmp_path, TWO_R, TWO_R_LINKS, TWO_R_CSV)
    tip_start = "1.7 0 0"  # on the forearm at t = 0
    assert main(["contains", str(path), *tip_start.split()]) == 0
    assert main(["contains", str(path), "--", "-1", "-1", "0"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines == ["1.7 0 0 inside", "-1 -1 0 outside"]


@pytest.mark.parametrize(
    ("csv", "parts"),
    [
        ("t,q1\n0,0\n1,0.5\n", ["robot.trajectory: ", "joints.csv", "missing column 'q2'"]),
        ("0,0,0\n1,0.5,0.2\n", ["robot.trajectory: ", "joints.csv", "no header row"]),
        ("t,q1,q2\n0,0,0\n0,0.5,0.2\n", ["joints.csv", "times not increasing", "row 2"]),
        ("t,q1,q2\n0,0,0\n1,nan,0.2\n", ["joints.csv", "data row 2", "not all finite"]),
        ("t,q1,q2,q3\n0,0,0,0\n1,1,1,1\n", ["joints.csv", "unknown column 'q3'"]),
    ],
)
def test_a_bad_trajectory_is_one_line(tmp_path, capsys, csv, parts):
    refused(arm_spec(tmp_path, TWO_R, TWO_R_LINKS, csv), capsys, *parts)


def test_links_must_match_the_dh_rows(tmp_path, capsys):
    path = arm_spec(tmp_path, TWO_R, TWO_R_LINKS[:1], TWO_R_CSV)
    refused(path, capsys, "robot.links: ", "1 link meshes for 2 dh rows")


def test_parameters_beside_a_trajectory_are_refused(tmp_path, capsys):
    path = arm_spec(tmp_path, TWO_R, TWO_R_LINKS, TWO_R_CSV, extra="[parameters]\nq1 = [0, 1]\n")
    refused(path, capsys, "parameters: ", "the file is the motion")


def test_links_without_a_trajectory_are_refused(tmp_path, capsys):
    path = arm_spec(tmp_path, TWO_R, TWO_R_LINKS, TWO_R_CSV)
    path.write_text(path.read_text().replace('trajectory = "joints.csv"\n', ""))
    refused(path, capsys, "robot.links: ", "robot.trajectory")


def test_the_committed_links_are_what_their_script_makes():
    folder = examples.path("arm-links-trajectory").parent
    for name, made in example_links().items():
        committed = trimesh.load(folder / f"{name}.stl")
        assert committed.volume == pytest.approx(made.volume, rel=1e-9)
        assert np.allclose(committed.bounds, made.bounds)


def test_the_arm_example_runs_and_reports_its_links(tmp_path):
    done = run(["run", "arm-links-trajectory", "--strict"], tmp_path)
    assert done.returncode == 0, done.stderr
    folder = tmp_path / "swept-out" / "arm-links-trajectory"
    assert {"boundary.stl", "view.html", "view.png", "report.json"} <= {
        p.name for p in folder.iterdir()
    }
    report = json.loads((folder / "report.json").read_text())
    validate_report(report)
    entity, boundary = report["entity"], report["boundary"]
    assert entity["type"] == "arm" and [link["frame"] for link in entity["links"]] == [0, 1, 2, 3]
    assert boundary["certified"] and boundary["watertight"] and boundary["components"] == 1
    own = [link["swept_volume"] for link in entity["links"]]
    assert max(own) < boundary["volume"] <= sum(own) + boundary["volume_error"]
    path = report["motion"]["trajectory"]
    assert path["rows"] == 6 and path["interpolation_bound"] <= 0.25 * report["tolerance"]
    assert f"within {path['interpolation_bound']:.3g} of its true pose" in done.stdout
    assert "certified" in done.stdout and "6 rows of q1, q2, q3" in done.stdout
