"""Motions of time: spec motions mapped onto t, composition, re-basing, callables, rigidity."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import swept
from swept.errors import SpecError
from swept.sde import callable_motion, composed_motion, spec_motions, symbolic_motion
from swept.sde.motion import T

SCREW_SPEC = """
name = "screw-pair"
[parameters]
u1 = [0, 1]
u2 = [0, 1]
v = [0, "pi"]
[entity]
type = "parametric"
point = ["2 + u1", "0", "u2"]
[[motions]]
type = "rotation"
axis = [0, 0, 1]
angle = "v"
[[motions]]
type = "translation"
offset = [0, 0, "v/pi"]
"""

EXAMPLES = Path(swept.__file__).parent / "examples"


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("sde-*.toml")), ids=lambda p: p.stem)
def test_built_in_examples_load(path):
    sweep = swept.load(path)
    assert len(sweep.parameters) == 3
    assert len(spec_motions(sweep)) == 1


def test_parameter_mapped_onto_t_and_motions_composed():
    sweep = swept.load(SCREW_SPEC)
    rotation, translation = spec_motions(sweep)
    a, xi = rotation.frame(0.5)
    assert np.allclose(a, [[0, -1, 0], [1, 0, 0], [0, 0, 1]])
    assert np.allclose(translation.frame(0.25)[1], [0, 0, 0.25])
    composed = composed_motion(sweep)
    t = np.linspace(0, 1, 7)
    x = np.array([[2.0, 0.0, 0.0], [3.0, 0.0, 1.0]])
    expected = sweep.evaluate(
        np.column_stack([np.repeat([[0, 0], [1, 1]], 7, 0), np.tile(np.pi * t, 2)])
    ).reshape(2, 7, 3)
    assert np.allclose(composed.apply(x, t).swapaxes(0, 1), expected)
    assert composed.symbolic is not None and composed.notes == ()


def test_no_composition_for_independent_parameters():
    sweep = swept.load(EXAMPLES / "arm-3r.toml")
    assert composed_motion(sweep) is None
    assert len(spec_motions(sweep)) == 3


def test_rebased_to_identity_and_said():
    motion = symbolic_motion(sp.rot_ccw_axis3(sp.pi / 4 + T)[:2, :2], [1 + T, 2])
    a0, xi0 = motion.frame(0.0)
    assert np.allclose(a0, np.eye(2)) and np.allclose(xi0, 0)
    assert any("re-based" in n for n in motion.notes)
    start_a, start_xi = motion.start
    x = np.array([[0.3, -0.2]])
    # sigma_t of the original motion on M equals the re-based one on sigma_0(M)
    original = (sp.rot_ccw_axis3(sp.pi / 4 + sp.Rational(1, 2))[:2, :2]).evalf()
    direct = np.array(original, dtype=float) @ x[0] + [1.5, 2]
    assert np.allclose(motion.apply(motion.placed(x), 0.5)[0], direct)
    assert np.allclose(start_xi, [1, 2]) and np.allclose(
        start_a, np.array(sp.rot_ccw_axis3(sp.pi / 4)[:2, :2].evalf(), float)
    )


def test_spec_motion_rebased_when_parameter_starts_off_zero():
    sweep = swept.load(SCREW_SPEC.replace('v = [0, "pi"]', 'v = ["pi/2", "pi"]'))
    motion = spec_motions(sweep)[0]
    assert any("re-based" in n for n in motion.notes)
    assert np.allclose(motion.frame(1.0)[0], np.array(sp.rot_ccw_axis3(sp.pi / 2).evalf(), float))


def test_callable_motion_numeric_derivatives():
    motion = callable_motion(
        lambda t: np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]]),
        lambda t: np.array([t, t**2]),
    )
    t = np.array([0.0, 0.4, 1.0])
    assert np.allclose(motion.velocity(t), np.column_stack([np.ones(3), 2 * t]), atol=1e-9)
    assert motion.tolerance == pytest.approx(1e-7)


def test_not_rigid_motion_is_an_error():
    with pytest.raises(SpecError, match="not a rigid motion"):
        symbolic_motion(sp.Matrix([[1, T], [0, 1]]), [0, 0])
    with pytest.raises(SpecError, match="not a rigid motion"):
        callable_motion(lambda t: (1 + t) * np.eye(3), lambda t: np.zeros(3))
    with pytest.raises(SpecError, match="not a rigid motion"):
        callable_motion(lambda t: np.diag([1.0, 1.0, -1.0]), lambda t: np.zeros(3))


def test_motion_with_extra_symbols_is_an_error():
    with pytest.raises(SpecError, match="besides t"):
        symbolic_motion(sp.rot_ccw_axis3(T)[:2, :2], [sp.Symbol("w"), 0], T)


def test_parameter_shared_with_entity_is_an_error():
    spec = SCREW_SPEC.replace('"2 + u1"', '"2 + u1 + v"')
    with pytest.raises(SpecError, match="drives the entity too"):
        spec_motions(swept.load(spec))
