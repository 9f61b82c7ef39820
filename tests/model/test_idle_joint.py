"""A robot joint that only turns the tool about the tool point is said, dropped, and the
sweep goes on (a wrist roll); an unused parameter of any other spec stays an error."""

from __future__ import annotations

import pytest

import swept
from swept.errors import SpecError

ARM = """
name = "roll"
[parameters]
q1 = ["-pi/2", "pi/2"]
q2 = ["deg(-60)", "deg(60)"]
q3 = ["deg(-120)", "deg(120)"]
{extra}
[robot]
dh = [
  {{ theta = "q1", d = 0.5, a = 0, alpha = "pi/2" }},
  {{ theta = "q2", d = 0, a = 1, alpha = 0 }},
  {{ theta = "q3", d = 0, a = 0.8, alpha = "pi/2" }},
  {{ theta = "{roll}", d = 0.1, a = 0, alpha = 0 }},
]
tool = [0, 0, 0.05]
"""


def test_a_tool_roll_is_dropped_with_a_warning():
    with pytest.warns(UserWarning, match="parameters.q4: the tool point does not move"):
        rolled = swept.loads(ARM.format(extra='q4 = [0, "2*pi"]', roll="q4"))
    fixed = swept.loads(ARM.format(extra="", roll="0"))
    assert [p.name for p in rolled.parameters] == ["q1", "q2", "q3"]
    assert rolled.point == fixed.point


def test_too_few_joints_that_move_the_point_is_an_error():
    text = ARM.format(extra='q4 = [0, "2*pi"]', roll="q4").replace('theta = "q3"', "theta = 0")
    text = text.replace('q3 = ["deg(-120)", "deg(120)"]\n', "")
    with pytest.warns(UserWarning), pytest.raises(SpecError, match="2 joint.s. move the tool"):
        swept.loads(text)


def test_an_unused_parameter_of_a_parametric_spec_is_an_error():
    text = """
name = "typo"
[parameters]
u = [0, 1]
v = [0, 1]
w = [0, 1]
typo = [0, 1]
[entity]
type = "parametric"
point = ["u", "v", "w"]
"""
    with pytest.raises(SpecError, match="parameters.typo: does not appear"):
        swept.loads(text)
