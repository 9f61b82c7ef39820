"""Screw normal form (eq. 4) and the planar classification (eq. 3), with property tests."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from swept.sde import analyze_time_motion, instantaneous_screws, screw_form, sweep_field
from swept.sde.rotations import hat

component = st.floats(-3, 3, allow_nan=False, allow_infinity=False)
vector = st.tuples(component, component, component).map(np.array)


@settings(max_examples=60, deadline=None)
@given(vector, vector)
def test_random_skew_b_classified(w, b):
    big_b = hat(w)
    form = screw_form(big_b, b)
    omega = np.linalg.norm(w)
    if omega < 1e-6:
        return
    u = w / omega
    delta = np.array([[0, -omega, 0], [omega, 0, 0], [0, 0, 0]])
    assert np.allclose(form.R.T @ form.R, np.eye(3)) and np.isclose(np.linalg.det(form.R), 1)
    assert np.allclose(form.R.T @ big_b @ form.R, delta, atol=1e-9)
    assert np.allclose(form.c, form.R.T @ b)
    assert np.isclose(form.omega, omega)
    assert np.allclose(form.axis_direction, u)
    pitch = (u @ b) / omega
    # on the axis the field is along the axis, with speed pitch * omega
    assert np.allclose(big_b @ form.axis_point + b, pitch * omega * u, atol=1e-9)
    assert abs(form.axis_point @ u) < 1e-9
    zero = 1e-9 * (1 + np.abs(big_b).max() + np.abs(b).max())
    assert form.kind == ("twist" if abs(form.c[2]) > zero else "rotation")
    assert np.isclose(form.pitch, pitch if form.kind == "twist" else 0.0, atol=1e-12)


@settings(max_examples=25, deadline=None)
@given(vector, vector, st.just(0.0) | st.floats(0.01, 2) | st.floats(-2, -0.01))
def test_axis_and_pitch_recovered_from_the_motion(make_screw, w, point, advance):
    """sigma_t = p + exp(t[w]x)(x - p) + t h u: the analysis finds u, L through p, h / omega."""
    omega = np.linalg.norm(w)
    if omega < 0.1:
        return
    u = w / omega
    entry = analyze_time_motion(make_screw(w, point, advance))
    assert entry.autonomy.autonomous
    screw = entry.screw
    assert np.allclose(screw.axis_direction, u, atol=1e-7)
    off_axis = (screw.axis_point - point) - ((screw.axis_point - point) @ u) * u
    assert np.linalg.norm(off_axis) < 1e-6
    if advance:
        assert screw.kind == "twist" and np.isclose(screw.pitch, advance / omega, atol=1e-8)
    else:
        assert screw.kind == "rotation"


def test_translation_and_identity():
    form = screw_form(np.zeros((3, 3)), np.array([0.0, 3.0, 4.0]))
    assert form.kind == "translation" and form.pitch == math.inf
    assert np.allclose(form.axis_direction, [0, 0.6, 0.8])
    assert screw_form(np.zeros((3, 3)), np.zeros(3)).kind == "identity"


@pytest.mark.parametrize("beta, b", [(2.0, (1.0, -3.0)), (-0.5, (0.2, 0.0))])
def test_planar_rotation_about_stationary_point(beta, b):
    big_b = np.array([[0, -beta], [beta, 0]])
    form = screw_form(big_b, np.array(b))
    assert form.kind == "rotation" and np.isclose(form.omega, abs(beta))
    assert np.allclose(big_b @ form.axis_point + b, 0)
    assert np.allclose(form.axis_point, np.array([-b[1], b[0]]) / beta)
    assert form.axis_direction[2] == np.sign(beta)


def test_planar_translation():
    form = screw_form(np.zeros((2, 2)), np.array([0.0, -2.0]))
    assert form.kind == "translation" and np.allclose(form.axis_direction, [0, -1])


def test_instantaneous_screw_of_the_paper_example(paper_example):
    """X(., t) = J x + (1, -t): a rotation about x*(t) = (t, 1) at every t."""
    for t, form in instantaneous_screws(sweep_field(paper_example), np.linspace(0, 1, 5)):
        assert form.kind == "rotation"
        assert np.allclose(form.axis_point, [t, 1])


def test_general_motion_reports_instantaneous_axes(general):
    entry = analyze_time_motion(general)
    assert entry.kind == "general" and len(entry.instantaneous) == 11
    t, form = entry.instantaneous[3]
    big_b, d = entry.field.B(np.array([t]))[0], entry.field.d(np.array([t]))[0]
    assert np.allclose(big_b @ form.axis_point + d, form.pitch * form.omega * form.axis_direction)
