"""Spec files: every form of docs/report.md, and every bad input, one clear line each."""

import textwrap

import numpy as np
import pytest
import sympy as sp

import swept
from swept import examples
from swept.errors import SpecError
from swept.model import DHJoint, MatrixMotion, Rotation, Screw, Translation

HEAD = """
name = "t"
[parameters]
u = [0, 1]
v = [0, 1]
w = [0, "2*pi"]
"""


def spec(body: str, head: str = HEAD) -> str:
    return textwrap.dedent(head) + textwrap.dedent(body)


ENTITY = """
[entity]
type = "parametric"
point = ["u", "v", "0"]
"""


def test_design_torus_example_parses():
    sweep = swept.load(examples.path("torus"))
    assert [p.name for p in sweep.parameters] == ["r", "t", "v"]
    assert sweep.parameters[0].upper == 1
    assert sweep.parameters[1].upper == 2 * sp.pi
    q = np.array([[0.5, 0.3, 1.1]])
    r, t, v = q[0]
    expected = [(3 + r * np.cos(t)) * np.cos(v), (3 + r * np.cos(t)) * np.sin(v), r * np.sin(t)]
    assert np.allclose(sweep.evaluate(q)[0], expected)


@pytest.mark.parametrize("name", examples.names("sweep"))
def test_every_builtin_example_loads(name):
    sweep = swept.load(examples.path(name))
    assert len(sweep.parameters) >= 3
    assert np.isfinite(sweep.evaluate(sweep.sample(50))).all()


def test_all_motion_forms():
    sweep = swept.load(
        spec(
            ENTITY
            + """
            [[motions]]
            type = "rotation"
            axis = [1, 1, 0]
            angle = "w"
            origin = [1, 0, 0]
            [[motions]]
            type = "translation"
            offset = ["u", 0, 0]
            [[motions]]
            type = "screw"
            axis = [0, 0, 2]
            angle = "w"
            pitch = "3/(2*pi)"
            [[motions]]
            type = "matrix"
            rotation = [["cos(w)", "-sin(w)", 0], ["sin(w)", "cos(w)", 0], [0, 0, 1]]
            translation = [0, 0, "v"]
            """
        )
    )
    kinds = [type(m) for m in sweep.motions]
    assert kinds == [Rotation, Translation, Screw, MatrixMotion]
    # composition order, motion 1 first: check against NumPy at a sample point
    u, v, w = 0.3, 0.6, 1.2
    n = np.array([1, 1, 0]) / np.sqrt(2)
    k = np.array([[0, -n[2], n[1]], [n[2], 0, -n[0]], [-n[1], n[0], 0]])
    r1 = np.eye(3) + np.sin(w) * k + (1 - np.cos(w)) * k @ k
    rz = np.array([[np.cos(w), -np.sin(w), 0], [np.sin(w), np.cos(w), 0], [0, 0, 1]])
    p = np.array([1.0, 0, 0])
    x = np.array([u, v, 0.0])
    x = r1 @ (x - p) + p
    x = x + [u, 0, 0]
    x = rz @ x + [0, 0, 3 / (2 * np.pi) * w]
    x = rz @ x + [0, 0, v]
    assert np.allclose(sweep.evaluate(np.array([u, v, w])), x)


def test_robot_dh_chain():
    sweep = swept.load(examples.path("arm-3r"))
    assert all(isinstance(m, DHJoint) for m in sweep.motions)
    q1, q2, q3 = 0.3, -0.4, 0.9
    reach = np.cos(q2) + 0.8 * np.cos(q2 + q3)
    expected = [reach * np.cos(q1), reach * np.sin(q1), 0.5 + np.sin(q2) + 0.8 * np.sin(q2 + q3)]
    assert np.allclose(sweep.evaluate(np.array([q1, q2, q3])), expected)


def test_prismatic_joint_and_constants():
    sweep = swept.load(
        spec(
            """
            [constants]
            L = 2
            [parameters]
            a = [0, 1]
            b = [0, 1]
            d = [0, "L"]
            [robot]
            dh = [
              { theta = "a", alpha = "pi/2" },
              { theta = "b", a = 1 },
              { d = "d" },
            ]
            tool = [0, 0, 1]
            """,
            head='name = "r"\n',
        )
    )
    assert sweep.parameters[2].upper == 2


def test_equal_bounds_make_a_constant_with_a_warning():
    text = spec(
        """
        [parameters]
        u = [0, 1]
        v = [0, 1]
        w = [0, 1]
        k = [2, 2]
        [entity]
        type = "parametric"
        point = ["u", "v", "w*k"]
        """,
        head='name = "t"\n',
    )
    with pytest.warns(UserWarning, match="equal bounds"):
        sweep = swept.load(text)
    assert [p.name for p in sweep.parameters] == ["u", "v", "w"]
    assert sweep.point[2] == 2 * sp.Symbol("w", real=True)


BAD = [
    ("", "the spec is empty"),
    ("name = ", "not valid TOML"),
    ('name = "x"', "give exactly one of [entity] or [robot]"),
    (spec(ENTITY, head="name = 3\n[parameters]\nu=[0,1]\nv=[0,1]\nw=[0,1]\n"), "name"),
    (spec(ENTITY.replace('"u", "v", "0"', '"u", "v", "z"')), "unknown name 'z'"),
    (spec(ENTITY.replace('"u", "v", "0"', '"__import__(\'os\')", "v", "0"')), "__import__"),
    (spec(ENTITY.replace('"u", "v", "0"', '"u.real", "v", "0"')), "attribute"),
    (spec(ENTITY.replace('"u", "v", "0"', '"u", "v"')), "entity.point"),
    (spec(ENTITY + "\n[[motions]]\ntype = 'warp'\n"), "motions[0]"),
    (spec(ENTITY + "\n[[motions]]\ntype = 'rotation'\naxis=[0,0,1]\n"), "angle"),
    (spec(ENTITY + "\n[extra]\nx = 1\n"), "extra"),
    (spec(ENTITY, head='name="t"\n[parameters]\nu=[1,0]\nv=[0,1]\nw=[0,1]\n'), "above upper"),
    (spec(ENTITY, head='name="t"\n[parameters]\nu=["a",1]\nv=[0,1]\nw=[0,1]\n'), "unknown name"),
    (spec(ENTITY, head='name="t"\n[parameters]\nu=["v",1]\nv=[0,1]\nw=[0,1]\n'), "unknown name"),
    (spec(ENTITY, head='name="t"\n[parameters]\nu=[0,1]\nv=[0,1]\n'), "at least 3"),
    (
        spec(ENTITY, head='name="t"\n[parameters]\nu=[0,1]\nv=[0,1]\nw=[0,1]\nu=[0,2]\n'),
        "not valid TOML",
    ),
    (
        spec(ENTITY, head='name="t"\n[constants]\nu=1\n[parameters]\nu=[0,1]\nv=[0,1]\nw=[0,1]\n'),
        "duplicate name 'u'",
    ),
    (spec(ENTITY, head='name="t"\n[parameters]\npi=[0,1]\nv=[0,1]\nw=[0,1]\n'), "built-in"),
    (spec(ENTITY), "parameters.w: does not appear"),
    (
        spec(ENTITY + "\n[[motions]]\ntype='matrix'\nrotation=[[1,0,0],[0,1,0],[0,0,'w']]\n"),
        "motions[0].rotation: not a rotation",
    ),
    (
        spec(
            ENTITY
            + "\n[[motions]]\ntype='matrix'\n"
            + "rotation=[[-1,0,0],[0,1,0],[0,0,'cos(w)**2+sin(w)**2']]\n"
        ),
        "not a rotation",
    ),
    (spec(ENTITY + "\n[[motions]]\ntype='rotation'\naxis=[0,0,0]\nangle='w'\n"), "zero vector"),
    (spec(ENTITY + "\n[[motions]]\ntype='rotation'\naxis=[0,0,'w']\nangle='w'\n"), "constant"),
    (
        spec("[robot]\ndh=[{theta='u', d='v'}, {theta='w'}]\n"),
        "robot.dh[0]: a DH row takes one joint variable",
    ),
    (spec(ENTITY + "[robot]\ndh=[{theta='w'}]\n"), "exactly one of"),
    (spec(ENTITY.replace('"0"', "true")), "entity.point"),
]


@pytest.mark.parametrize("text, problem", BAD)
def test_bad_input_is_one_clear_line(text, problem):
    with pytest.raises(SpecError) as info:
        swept.load(text)
    message = str(info.value)
    assert problem in message
    assert "\n" not in message
    assert message.startswith("<spec>")


def test_bad_file_names_the_file(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text(spec(ENTITY.replace('"u", "v", "0"', '"u", "v", "q"')))
    with pytest.raises(SpecError, match=r"broken.toml: entity.point\[2\]: unknown name 'q'"):
        swept.load(path)
    with pytest.raises(SpecError, match="missing.toml: cannot read"):
        swept.load(tmp_path / "missing.toml")


def test_objects_print_and_show_in_jupyter(solve_example):
    result = solve_example("torus")
    sweep = result.sweep
    assert "torus" in str(sweep) and "r in [0, 1]" in str(sweep)
    assert "<table>" in sweep._repr_html_()
    assert "strata" in str(result) and "<table>" in result._repr_html_()
    assert "S1 [face]" in str(result.strata[0])


IMPLICIT = """
name = "k"
[parameters]
s = [0, 1]
[entity]
type = "implicit"
variables = { x = [-1, 1], y = [-1, 1], z = [-1, 1] }
constraints = CONSTRAINTS
[[motions]]
type = "translation"
offset = ["s", 0, 0]
"""


def implicit(constraints: str, variables: str = "x = [-1, 1], y = [-1, 1], z = [-1, 1]") -> str:
    text = IMPLICIT.replace("CONSTRAINTS", constraints)
    return text.replace("x = [-1, 1], y = [-1, 1], z = [-1, 1]", variables)


def test_implicit_entity_every_constraint_form():
    """'f <= c', 'c <= f <= d', 'f >= c', 'f == c', 'g <= h', [f, lo, hi], any number."""
    forms = [
        '["x**2 + y**2 + z**2 <= 1", "z >= 0"]',
        '["0 <= z <= 1", "x**2 + y**2 + z**2 <= 1"]',
        '[["x**2 + y**2 + z**2", 0, 1], "z >= 0", "z <= 2", "x**2 <= 1 + y**2 + 4"]',
        '["x**2 + y**2 <= 1 - z**2", "1 >= z", "-z <= 0"]',
    ]
    for constraints in forms:
        sweep = swept.load(implicit(constraints))
        assert sweep.domain.implicit
        q = sweep.domain.original_values(sweep.sample(2000))
        assert sweep.domain.violation(q).max() < 1e-9
        assert (q[:, 2] >= -1e-12).all() and (np.linalg.norm(q[:, :3], axis=1) <= 1 + 1e-12).all()
        # the half ball's box map: the point x(q) is the entity point carried by the motion
        x = sweep.evaluate(sweep.sample(5))
        assert np.isfinite(x).all()


def test_constraints_on_a_parametric_entity_and_on_motion_parameters():
    text = spec(
        """
        [entity]
        type = "parametric"
        point = ["u", "v", "0"]
        constraints = ["u + v <= 1"]
        [[motions]]
        type = "rotation"
        axis = [0, 0, 1]
        angle = "w"
        """,
        head='constraints = ["w <= 2*pi*(1 - u)"]\n' + HEAD,
    )
    sweep = swept.load(text)
    assert [c.key for c in sweep.domain.constraints] == ["entity.constraints[0]", "constraints[0]"]
    q = sweep.domain.original_values(sweep.sample(4000))
    u, v, w = q.T
    assert (u + v <= 1 + 1e-12).all() and (w <= 2 * np.pi * (1 - u) + 1e-9).all()


IMPLICIT_BAD = [
    (implicit('["x**2 + y**2 + z**2"]'), "entity.constraints[0]: 'x**2 + y**2 + z**2' is not an"),
    (implicit('["x**2 + q <= 1"]'), "entity.constraints[0]: unknown name 'q'"),
    (implicit('["x**2 + y**2 + z**2 <= 1", "z >= 2"]'), "leave the domain empty"),
    (implicit('[["x", 2, 1]]'), "entity.constraints[0]: lower limit 2 is above upper limit 1"),
    (implicit('["x**2 <= y <= 1"]'), "limits of a chained constraint must be constant"),
    (implicit('["x != 1"]'), "only <=, >=, <, > and == compare"),
    (implicit('["1 <= x**2 + y**2 + z**2 <= 2"]'), "outside an interval (a hole)"),
    (implicit('["x + y <= 1"]', "x = [-1, 1], y = [-1, 1]"), "3 free variables"),
    (implicit("[]"), "entity.constraints: List should have at least 1 item"),
    (
        implicit(
            '["(x-1)**2 + y**2 + z**2 <= 1", "(x+1)**2 + y**2 + z**2 <= 1"]',
            "x = [-2, 2], y = [-1, 1], z = [-1, 1]",
        ),
        "no interior",
    ),
    (implicit('[["x", "y", 1]]'), "entity.constraints[0][1]: must not depend on a parameter"),
    (implicit("[3]"), "entity.constraints[0]"),
    (implicit('["x**2 <= 1e400"]'), "entity.constraints[0]: inf is not a finite number"),
    (implicit('["x**2 <= log(0)"]'), "entity.constraints[0]: log(0) is undefined"),
    (implicit('["x <= 1"]', "lambda = [-1, 1], y = [-1, 1], z = [-1, 1]"), "reserved word"),
]


@pytest.mark.parametrize("text, problem", IMPLICIT_BAD)
def test_bad_constraints_are_one_clear_line(text, problem):
    with pytest.raises(SpecError) as info:
        swept.load(text)
    message = str(info.value)
    assert problem in message, message
    assert "\n" not in message
    assert message.startswith("<spec>: ")
