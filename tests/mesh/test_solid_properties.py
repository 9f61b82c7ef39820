"""Property tests: random revolved rectangles and translated boxes against closed forms."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import swept

REVOLVED = """
name = "revolved"
[constants]
R1 = {r1}
W = {w}
H = {h}
PHI = {phi}
[parameters]
u = ["R1", "R1 + W"]
w = [0, "H"]
v = [0, "PHI"]
[entity]
type = "parametric"
point = ["u", "0", "w"]
[[motions]]
type = "rotation"
axis = [{ax}, {ay}, {az}]
angle = "v"
"""


def rotation_to(axis):
    """A rotation matrix taking z to ``axis`` (unit)."""
    z = np.array([0.0, 0.0, 1.0])
    v = np.cross(z, axis)
    c = float(z @ axis)
    if np.linalg.norm(v) < 1e-12:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    k = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + k + k @ k / (1 + c)


@settings(max_examples=6, deadline=None)
@given(
    r1=st.floats(0.3, 2.0),
    w=st.floats(0.2, 1.0),
    h=st.floats(0.2, 1.0),
    phi=st.floats(0.5, 2 * np.pi),
)
def test_revolved_rectangle_is_pappus(r1, w, h, phi):
    """A rectangle revolved by phi about z: V = phi/2 ((R1 + W)^2 - R1^2) H."""
    text = REVOLVED.format(r1=r1, w=w, h=h, phi=phi, ax=0, ay=0, az=1)
    result = swept.solve(swept.load(text))
    exact = phi / 2 * ((r1 + w) ** 2 - r1**2) * h
    assert result.solid.volume == pytest.approx(exact, rel=1e-3)
    assert result.solid.watertight and result.solid.voids == 0


@settings(max_examples=4, deadline=None)
@given(axis=st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(0.2, 1)))
def test_volume_does_not_depend_on_the_axis_direction(axis):
    """The same revolution about a tilted axis (the rectangle tilted with it)."""
    n = np.array(axis) / np.linalg.norm(axis)
    r = rotation_to(n)
    # the rectangle's plane carried along: entity points r @ (u, 0, w)
    tilted = ", ".join(f'"{float(r[i, 0])!r}*u + {float(r[i, 2])!r}*w"' for i in range(3))
    text = REVOLVED.format(r1=1, w=0.5, h=0.5, phi=2, ax=n[0], ay=n[1], az=n[2]).replace(
        'point = ["u", "0", "w"]', f"point = [{tilted}]"
    )
    result = swept.solve(swept.load(text))
    assert result.solid.volume == pytest.approx(2 / 2 * (1.5**2 - 1) * 0.5, rel=1e-3)


TRANSLATED_CUBE = """
name = "translated-cube"
[parameters]
u1 = [0, 1]
u2 = [0, 1]
u3 = [0, 1]
s = [0, {length}]
[entity]
type = "parametric"
point = ["u1", "u2", "u3"]
[[motions]]
type = "translation"
offset = ["{dx}*s", "{dy}*s", "{dz}*s"]
"""


@settings(max_examples=5, deadline=None)
@given(
    direction=st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)).filter(
        lambda d: np.linalg.norm(d) > 0.3
    ),
    length=st.floats(0.2, 2.0),
)
def test_translated_cube_is_the_prism_of_its_shadow(direction, length):
    """A unit cube moved a length L along a unit d: V = 1 + L (|dx| + |dy| + |dz|)."""
    d = np.array(direction) / np.linalg.norm(direction)
    text = TRANSLATED_CUBE.format(length=length, dx=d[0], dy=d[1], dz=d[2])
    result = swept.solve(swept.load(text))
    exact = 1 + length * np.abs(d).sum()
    assert result.solid.volume == pytest.approx(exact, rel=1e-3)
    assert result.solid.watertight and result.solid.components == 1
