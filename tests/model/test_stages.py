"""Serial stages: which sweeps are built one parameter at a time, and that staging keeps x."""

import numpy as np
import sympy as sp

import swept
from swept.model.stages import serial_stages

BALL = """
name = "b"
[parameters]
rho = [0, 1]
theta = [0, "pi"]
phi = [0, "2*pi"]
s = [0, 1]
t = [0, 2]
[entity]
type = "parametric"
point = ["rho*sin(theta)*cos(phi)", "rho*sin(theta)*sin(phi)", "rho*cos(theta)"]
[[motions]]
type = "translation"
offset = ["OFFSET_X", "t", "1 + s/2"]
"""

IMPLICIT = """
name = "i"
CONSTRAINTS
[parameters]
s = [0, 1]
t = [0, 1]
[entity]
type = "implicit"
variables = { x = [-1, 1], y = [-1, 1], z = [-1, 1] }
constraints = ["x**2 + y**2 + z**2 <= 1"]
[[motions]]
type = "translation"
offset = ["s + t/2", "t", "s/2"]
"""


def staged_point(stages) -> sp.Matrix:
    return stages.sweep_after(len(stages.outer)).point


def test_a_translation_by_a_sum_of_one_parameter_terms_is_one_stage_per_parameter():
    sweep = swept.load(BALL.replace("OFFSET_X", "2*s - t + 3"))
    stages = serial_stages(sweep)
    assert [p.name for p in stages.inner.parameters] == ["rho", "theta", "phi"]
    assert [stage.parameter.name for stage in stages.outer] == ["s", "t"]
    assert (staged_point(stages) - sweep.point).applyfunc(sp.expand) == sp.zeros(3, 1)


def test_a_translation_with_a_product_of_parameters_is_not_staged():
    assert serial_stages(swept.load(BALL.replace("OFFSET_X", "s*t"))) is None


def test_an_implicit_entity_stages_over_its_own_box_and_keeps_the_map():
    sweep = swept.load(IMPLICIT.replace("CONSTRAINTS", ""))
    stages = serial_stages(sweep)
    assert len(stages.inner.parameters) == 3
    assert {p.symbol for p in stages.inner.domain.parameters} == set(stages.inner.symbols)
    q = sweep.sample(200, seed=3)
    assert np.allclose(stages.sweep_after(2).evaluate(q), sweep.evaluate(q))


def test_a_domain_that_couples_motion_parameters_is_not_staged():
    sweep = swept.load(IMPLICIT.replace("CONSTRAINTS", 'constraints = ["s + t <= 1"]'))
    assert serial_stages(sweep) is None
