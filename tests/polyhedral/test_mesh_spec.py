"""A mesh spec loads into a MeshSweep; bad input is one line naming the file and the key,
exit status 2, nothing written."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from scipy.spatial.transform import Rotation

import swept
from polyhedral.meshes import CUBE
from swept.cli import main
from swept.errors import SpecError
from swept.model.solid_file import closure_problem, shape_problem
from swept.polyhedral.job import MeshSweep

TURN = '[parameters]\nt = [0, 1]\n[[motions]]\ntype = "rotation"\naxis = [0, 0, 1]\nangle = "t"\n'


def refused(path, capsys, *parts: str) -> str:
    """The one line ``swept run`` prints for ``path`` (exit 2, no folder), which names
    the spec file and holds every one of ``parts``; also what ``swept.load`` raises."""
    with pytest.raises(SpecError) as caught:
        swept.load(path)
    message = str(caught.value)
    assert message.startswith(str(path)) and "\n" not in message
    out = path.parent / "out"
    assert main(["run", str(path), "--out", str(out), "--no-view"]) == 2
    line = capsys.readouterr().err.strip()
    assert len(line.splitlines()) == 1 and line.startswith("swept: error: ")
    assert not out.exists()
    for part in parts:
        assert part in line, line
    return line


def test_a_mesh_spec_loads_into_a_mesh_sweep(spec_in):
    job = swept.load(spec_in(TURN, extra="scale = 2\n"))
    assert isinstance(job, MeshSweep) and job.motion == "rotation"
    assert job.mesh.volume == pytest.approx(8.0) and job.parameter == ("t", 0.0, 1.0)
    (segment,) = job.segments
    assert segment.angle == pytest.approx(1.0) and np.allclose(segment.axis, [0, 0, 1])


def test_constant_placements_before_and_after_the_moving_motion(spec_in):
    """A turn of t about z between a constant rotation and a constant translation: the
    segment's pose at t is the three maps composed, motion 1 first."""
    motions = (
        "[parameters]\nt = [0.2, 1.4]\n"
        '[[motions]]\ntype = "rotation"\naxis = [1, 0, 0]\nangle = 0.7\norigin = [0, 1, 0]\n'
        '[[motions]]\ntype = "screw"\naxis = [0, 1, 1]\nangle = "2*t"\npitch = 0.3\n'
        "origin = [1, 0, 0]\n"
        '[[motions]]\ntype = "translation"\noffset = [3, 0, -1]\n'
    )
    (segment,) = swept.load(spec_in(motions)).segments
    first = Rotation.from_rotvec([0.7, 0, 0]).as_matrix()
    axis = np.array([0, 1, 1]) / np.sqrt(2)
    point = np.random.default_rng(0).normal(size=(5, 3))
    for t in (0.2, 0.9, 1.4):
        x = (point - [0, 1, 0]) @ first.T + [0, 1, 0]
        turn = Rotation.from_rotvec(2 * t * axis).as_matrix()
        x = (x - [1, 0, 0]) @ turn.T + [1, 0, 0] + 0.3 * 2 * t * axis
        x = x + [3, 0, -1]
        assert np.allclose(segment.place(point, (t - 0.2) / 1.2), x, atol=1e-12)


def test_repair_mends_a_flipped_face(spec_in, tmp_path):
    faces = CUBE.faces.copy()
    faces[3] = faces[3][::-1]
    flipped = trimesh.Trimesh(CUBE.vertices, faces, process=False)
    job = swept.load(spec_in(TURN, flipped, extra="repair = true\n"))
    assert job.repaired and job.mesh.is_winding_consistent
    assert job.mesh.volume == pytest.approx(1.0)


def test_repair_fills_a_hole(spec_in):
    holed = trimesh.Trimesh(CUBE.vertices, CUBE.faces[:-2], process=False)
    job = swept.load(spec_in(TURN, holed, extra="repair = true\n"))
    assert job.mesh.is_watertight and job.mesh.volume == pytest.approx(1.0)


def test_a_missing_file(spec_in, capsys):
    path = spec_in(TURN)
    (path.parent / "part.stl").unlink()
    refused(path, capsys, "entity.file: ", "part.stl: no such file")


def test_an_open_mesh_says_how_many_edges(spec_in, capsys):
    open_mesh = trimesh.Trimesh(CUBE.vertices, CUBE.faces[:-2], process=False)
    refused(spec_in(TURN, open_mesh), capsys, "entity.file: ", "part.stl", "4 open edges", "repair")


def test_an_inconsistent_orientation_says_how_many_faces(spec_in, capsys):
    faces = CUBE.faces.copy()
    faces[[0, 5]] = faces[[0, 5]][:, ::-1]
    flipped = trimesh.Trimesh(CUBE.vertices, faces, process=False)
    refused(spec_in(TURN, flipped), capsys, "entity.file: ", "part.stl", "2 of 12 faces")


def test_a_self_intersecting_mesh_is_refused(spec_in, capsys):
    """Two overlapping cubes in one file: closed and consistently oriented, yet no solid's
    boundary (the overlap is wrapped twice); repair cannot mend it, so it is not offered."""
    overlapping = trimesh.util.concatenate([CUBE, CUBE.copy().apply_translation([0.5, 0, 0])])
    line = refused(spec_in(TURN, overlapping), capsys, "part.stl: self-intersecting", "2 times")
    assert "repair" not in line


def test_degenerate_faces_are_counted() -> None:
    """A face of zero area (three points on a line) closing a mesh has no normal to cut a
    sweep along. The cube's face (a, b, c) is split at the midpoint m of ab, and the
    needle (a, b, m) closes the gap to the unsplit face across ab."""
    vertices = np.vstack([CUBE.vertices, CUBE.vertices[CUBE.faces[0][:2]].mean(axis=0)])
    a, b, c = CUBE.faces[0]
    m = len(vertices) - 1
    faces = np.vstack([CUBE.faces[1:], [[a, m, c], [m, b, c], [a, b, m]]])
    assert closure_problem(faces) == ""  # closed and consistently oriented
    mesh = trimesh.Trimesh(vertices, faces, process=False)
    assert shape_problem(mesh) == "1 degenerate face (of zero area)"
    assert shape_problem(CUBE) == ""


def test_keyframes_without_a_header_list_the_accepted_ones(spec_in, capsys):
    path = spec_in('[[motions]]\ntype = "keyframes"\nfile = "path.csv"\n')
    (path.parent / "path.csv").write_text("0,0,0,0,0,0,0\n1,1,0,0,0,0,0\n", encoding="utf-8")
    refused(path, capsys, "motions[0].file: ", "no header row", "t,x,y,z,rx,ry,rz")


@pytest.mark.parametrize(
    "motions, parts",
    [
        (
            '[parameters]\nt = [0, 1]\ns = [0, 1]\n[[motions]]\ntype = "translation"\n'
            'offset = ["t", "s", 0]\n',
            ["parameters: 2 motion parameters (t, s)", "a mesh sweep takes one"],
        ),
        (
            TURN + '[[motions]]\ntype = "translation"\noffset = [0, 0, "t"]\n',
            ["motions: motions[0] and motions[1] both depend on t"],
        ),
        (TURN.replace('"t"', '"t**2"'), ["motions[0].angle: not affine in t"]),
        (
            '[parameters]\nt = [0, 1]\n[[motions]]\ntype = "matrix"\n'
            'rotation = [["cos(t)", "-sin(t)", 0], ["sin(t)", "cos(t)", 0], [0, 0, 1]]\n',
            ["motions[0]: a matrix motion of t"],
        ),
        (
            '[[motions]]\ntype = "matrix"\nrotation = [[2, 0, 0], [0, 1, 0], [0, 0, 1]]\n' + TURN,
            ["motions[0].rotation: not a rotation"],
        ),
        ("", ["motions: no [[motions]]"]),
        (
            TURN.replace(
                "[[motions]]", '[[motions]]\ntype = "keyframes"\nfile = "a.csv"\n[[motions]]'
            ),
            ['type = "keyframes" must be the only motion'],
        ),
    ],
)
def test_a_motion_that_is_not_one_screw_says_what_is_supported(spec_in, capsys, motions, parts):
    line = refused(spec_in(motions), capsys, *parts)
    if "not a rotation" not in line:
        assert "a mesh moves by one rotation or screw" in line


def test_keyframes_need_a_mesh(tmp_path, capsys):
    path = tmp_path / "spec.toml"
    path.write_text(
        'name = "x"\n[parameters]\nu = [0, 1]\nv = [0, 1]\nw = [0, 1]\n[entity]\n'
        'type = "parametric"\npoint = ["u", "v", "w"]\n[[motions]]\ntype = "keyframes"\n'
        'file = "a.csv"\n',
        encoding="utf-8",
    )
    refused(path, capsys, 'motions[0]: keyframes move an [entity] type = "mesh"')
