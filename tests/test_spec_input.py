"""Hostile and odd spec input: one SpecError line naming file, key and problem, quickly;
warnings for what is accepted but changes the input."""

import time
import warnings
from pathlib import Path

import pytest

import swept
import swept.spec
from swept.errors import SpecError

REPRO = Path(__file__).parent / "fuzz_repro"

SPEC = """
name = "t"
[parameters]
u1 = [0, 1]
u2 = [0, 1]
v = [0, 1]
[entity]
type = "parametric"
point = [POINT]
[[motions]]
type = "translation"
offset = [0, 0, "v"]
"""


def point(*coordinates: str) -> str:
    return SPEC.replace("POINT", ", ".join(f'"{c}"' for c in coordinates))


def refused(source, *parts: str) -> str:
    started = time.perf_counter()
    with pytest.raises(SpecError) as info:
        swept.load(source)
    message = str(info.value)
    assert time.perf_counter() - started < 10
    assert "\n" not in message
    for part in parts:
        assert part in message
    return message


@pytest.mark.parametrize(
    "text, parts",
    [
        (point("u1", "u2", "log(u1) + v"), ["entity.point[2]", "the point is infinite at u1 = 0"]),
        (point("u1", "u2", "sqrt(u1 - 0.5)"), ["entity.point[2]", "is not a real number at"]),
        (point("u1", "u2", "1/u1"), ["entity.point[2]", "infinite"]),
        (point("u1", "u2", "exp(exp(exp(exp(exp(v)))))"), ["entity.point[2]", "infinite"]),
        (point("u1", "u2", "exp(300*u1)"), ["entity.point[2]", "beyond 1e+100"]),
        (point("u1", "u2", "1e99 * v * 20"), ["entity.point[2]", "beyond 1e+100"]),
    ],
)
def test_maps_undefined_or_unbounded_on_the_box(text, parts):
    refused(text, "<spec>: ", *parts)


def test_a_motion_that_fails_is_named():
    text = point("u1", "u2", "0").replace('offset = [0, 0, "v"]', 'offset = [0, 0, "log(v)"]')
    refused(text, "<spec>: motions[0]: the motion is infinite at")


@pytest.mark.parametrize(
    "name, problem",
    [
        ("__debug__", "'__debug__' is reserved"),
        ("__class__", "is reserved"),
        ("\uff45", "is not a valid name (ASCII"),
        ("x\u200b", "is not a valid name"),
        ("lambda", "reserved word"),
        ("9a", "is not a valid name"),
    ],
)
def test_names_are_plain_ascii_identifiers(name, problem):
    text = point("u1", "u2", "0").replace("v = [0, 1]", f'"{name}" = [0, 1]')
    refused(text, f"parameters.{name[0]}", problem)


def test_a_numpy_function_name_is_a_usable_parameter():
    text = SPEC.replace("u1", "arctan2").replace("POINT", '"arctan2", "u2", "atan2(1, arctan2)"')
    sweep = swept.load(text)
    assert abs(sweep.evaluate([[1.0, 0.0, 0.0]])[0, 2] - 0.7853981633974483) < 1e-15


def test_homoglyph_constant_is_refused():
    """tests/fuzz_repro/homoglyph-constant.toml: fullwidth e was read as Euler's e."""
    refused(REPRO / "homoglyph-constant.toml", "constants.\uff45", "not a valid name")


def test_invalid_utf8_and_bom(tmp_path):
    refused(REPRO / "invalid-utf8.toml", "invalid-utf8.toml: not UTF-8 text (byte 0xff")
    bom = tmp_path / "bom.toml"
    bom.write_bytes(b"\xef\xbb\xbf" + point("u1", "u2", "0").encode())
    assert swept.load(bom).name == "t"


def test_a_4300_digit_toml_integer():
    text = point("u1", "u2", "0").replace("v = [0, 1]", "v = [0, 1" + "0" * 5000 + "]")
    refused(text, "<spec>: not valid TOML (Exceeds the limit (4300 digits)")


def test_a_newline_in_a_value_stays_on_one_line():
    message = refused(REPRO / "multiline-type.toml", "motions[0]", "'rotation\\nsecond line'")
    assert "\n" not in message


def test_a_slow_load_is_one_line(monkeypatch):
    monkeypatch.setattr(swept.spec, "LOAD_SECONDS", 0.3)
    refused(REPRO / "many-dh-rows.toml", "many-dh-rows.toml: reading the spec took more than 0.3 s")


def test_a_huge_map_is_refused(monkeypatch):
    monkeypatch.setattr(swept.spec, "MAX_TERMS", 100)
    refused(REPRO / "many-dh-rows.toml", "robot.dh: the composed map has 557 terms (at most 100)")


CLIPPED = """
name = "k"
[parameters]
s = [0, 1]
[entity]
type = "implicit"
variables = { x = X, y = [-1, 1], z = [-2, 2] }
constraints = ["x**2 + y**2 + z**2 <= 1"]
[[motions]]
type = "translation"
offset = ["s", 0, 0]
"""


@pytest.mark.parametrize(
    "box, clipped",
    [
        ("[-1, 1]", []),  # the ball touches the faces x = +-1 and y = +-1 at one point each
        ("[0, 1]", ["entity.variables.x: its lower bound 0 cuts K"]),
        (
            "[-0.5, 0.5]",
            ["x: its lower bound -1/2 cuts K", "x: its upper bound 1/2 cuts K"],
        ),
    ],
)
def test_a_variable_box_that_cuts_K_is_a_warning(box, clipped):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        swept.load(CLIPPED.replace("X", box))
    messages = [str(w.message) for w in caught]
    assert len(messages) == len(clipped)
    for message, part in zip(messages, clipped):
        assert message.startswith("<spec>: ") and part in message
        assert "clipped to the variables' box" in message


def test_a_box_that_closes_an_open_K_is_no_warning():
    """A cylinder along z, a cone's upper nappe: the bound is what ends K there."""
    for constraints, z in (('"x**2 + y**2 <= 1"', "[0, 2]"), ('"x**2 + y**2 <= z**2"', "[0, 1]")):
        text = CLIPPED.replace("X", "[-1, 1]").replace('"x**2 + y**2 + z**2 <= 1"', constraints)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            swept.load(text.replace("z = [-2, 2]", f"z = {z}"))


def test_cut_ball_shifted_names_its_clipping_bound():
    with pytest.warns(UserWarning, match="entity.variables.x: its lower bound 1/2 cuts K"):
        swept.load(REPRO / "cut-ball-shifted-x.toml")


@pytest.mark.parametrize(
    "entry",
    [
        "atan2(1, sqrt(u1 - 2))",  # found by the fuzz run: Python's complex power, a TypeError
        "sqrt(u1 - 2)",  # NaN everywhere: it passed the old |R^T R - I| > 1e-9 test
    ],
)
def test_a_matrix_undefined_on_the_box_is_not_a_rotation(entry):
    text = point("u1", "u2", "v").replace(
        'type = "translation"\noffset = [0, 0, "v"]',
        f'type = "matrix"\nrotation = [["{entry}", 0, 0], [0, 1, 0], [0, 0, 1]]',
    )
    refused(text, "<spec>: motions[0].rotation: not a rotation (|R^T R - I| = nan", "at u1 = ")
