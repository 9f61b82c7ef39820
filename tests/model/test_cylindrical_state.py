"""The decomposition's steps take a State and return a new one: the one passed in is left as
it was, also by a step that raises (nothing to restore)."""

from dataclasses import fields

import pytest
import sympy as sp

from swept.errors import DomainError
from swept.model import Constraint, Parameter
from swept.model.cylindrical.elimination import drop_redundant, eliminate_one
from swept.model.cylindrical.equations import solve_equation
from swept.model.cylindrical.state import State, start

x, y, z, s = (sp.Symbol(n, real=True) for n in "xyzs")


def snapshot(state: State) -> dict:
    """Each field copied (dicts too), to compare with after a step."""
    return {f.name: type(v)(v) for f in fields(state) for v in [getattr(state, f.name)]}


def test_each_step_leaves_the_state_it_was_given():
    parameters = tuple(Parameter(n, sp.Integer(-1), sp.Integer(1)) for n in "xyz")
    ball = Constraint(x**2 + y**2 + z**2, None, 1)
    context, state = start(parameters, (ball,), {})
    while state.remaining:
        for step in (drop_redundant, eliminate_one):
            before = snapshot(state)
            after = step(context.rng, state)
            assert snapshot(state) == before and after is not state
            state = after
    assert [p.name for p in state.box.values()] == ["phi_z", "phi_y", "phi_x"]


def test_a_step_that_raises_leaves_the_state_whole():
    ranges = {"x": (0, sp.Rational(9, 2)), "y": (-2, 2), "z": (-6, 6), "s": (0, 2)}
    parameters = tuple(Parameter(n, *map(sp.sympify, ends)) for n, ends in ranges.items())
    surface = Constraint(z**2 + (x**2 + 2 * y**2) / 2, 30, 30)
    context, state = start(parameters, (surface,), {})
    before = snapshot(state)
    with pytest.raises(DomainError, match="two branches"):
        solve_equation(context.rng, state, context.equations[0])
    assert snapshot(state) == before and state.remaining == (x, y, z, s)
