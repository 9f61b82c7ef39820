"""A mesh sweep's motion as constant-twist segments (:class:`ScrewSegment`).

Two sources: the spec's ``[[motions]]`` with one parameter, where exactly one motion
depends on it (a rotation or screw whose angle, or a translation whose offset, is affine
in it, so its poses are a one-parameter subgroup) and the others are constant placements
before or after it; or a keyframe CSV (:func:`swept.sde.keyframes.read_keyframes`), each
pair of consecutive poses joined by Chasles' screw. A placement B before the moving motion
S(v) conjugates its twist: ``A S(v) B = (A S(lo) B) (B^-1 E(t) B)``, whose twist is
``(R_B^T omega, R_B^T (omega × t_B + v0))``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
import sympy as sp

from swept.errors import SpecError
from swept.model import Parameter, Rotation, Screw, Translation
from swept.model.motions import Motion, chained, unit
from swept.polyhedral.screw import ScrewSegment, matrix, screw_between
from swept.sde.keyframes import read_keyframes

SUPPORTED = (
    "a mesh moves by one rotation or screw whose angle, or one translation whose offset, is "
    'affine in its one parameter (other [[motions]] constant), or by type = "keyframes"'
)
Fail = Callable[[str, str], SpecError]
Rigid = tuple[np.ndarray, np.ndarray]


def _numbers(values, fail: Fail, key: str) -> np.ndarray:
    try:
        return np.array([float(v) for v in values], dtype=float)
    except TypeError:
        raise fail(key, "must be a real constant") from None


def _constant(motion: Motion, key: str, fail: Fail) -> Rigid:
    rotation, shift = motion.rigid()
    return _numbers(rotation, fail, key).reshape(3, 3), _numbers(shift, fail, key)


def _compose(parts: Sequence[Rigid]) -> Rigid:
    """The rigid maps applied in order, the first first (the model's composition, in
    floats)."""
    return chained(parts, np.eye(3), np.zeros(3))


def _rate(expression: sp.Expr, v: sp.Symbol, key: str, fail: Fail) -> float:
    """d expression / dv, which must be a constant: the motion is affine in v."""
    rate = sp.diff(sp.sympify(expression), v)
    if rate.free_symbols:
        raise fail(key, f"not affine in {v}; {SUPPORTED}")
    return float(rate)


def parametric_segments(
    motions: Sequence[Motion], keys: Sequence[str], parameter: Parameter, fail: Fail
) -> tuple[tuple[ScrewSegment, ...], str, tuple[str, ...]]:
    """(segments, kind, notes) of the spec's motions over ``parameter``'s range."""
    v = parameter.symbol
    lo, hi = parameter.bounds
    moving = [i for i, m in enumerate(motions) if v in _symbols(m)]
    if not moving:
        raise fail(f"parameters.{parameter.name}", "does not appear in the motions")
    if len(moving) > 1:
        first, second = (keys[i] for i in moving[:2])
        raise fail("motions", f"{first} and {second} both depend on {v}; {SUPPORTED}")
    k = moving[0]
    motion, key = motions[k], keys[k]
    before = _compose([_constant(m, keys[i], fail) for i, m in enumerate(motions[:k])])
    after = _compose([_constant(m, keys[k + 1 + i], fail) for i, m in enumerate(motions[k + 1 :])])
    notes: tuple[str, ...] = ()
    if isinstance(motion, (Rotation, Screw)):
        axis = _numbers(unit(motion.axis), fail, f"{key}.axis")
        origin = _numbers(motion.origin, fail, f"{key}.origin")
        pitch = 0.0
        if isinstance(motion, Screw):
            pitch = float(_numbers([motion.pitch], fail, f"{key}.pitch")[0])
        rate = _rate(motion.angle, v, f"{key}.angle", fail)
        start = float(_numbers([sp.sympify(motion.angle).subs(v, lo)], fail, f"{key}.angle")[0])
        turn = rate * (hi - lo)
        if not pitch and abs(turn) > 2 * math.pi:
            notes += (f"{key}: a turn of {abs(turn):.6g} rad is cut to one full turn (2 pi)",)
            turn = math.copysign(2 * math.pi, turn)
        r = matrix(axis, start)
        held = (r, origin - r @ origin + pitch * start * axis)
        omega = turn * axis
        velocity = -np.cross(omega, origin) + pitch * turn * axis
    elif isinstance(motion, Translation):
        rates = np.array(
            [_rate(c, v, f"{key}.offset[{i}]", fail) for i, c in enumerate(motion.offset)]
        )
        offset = [sp.sympify(c).subs(v, lo) for c in motion.offset]
        held = (np.eye(3), _numbers(offset, fail, f"{key}.offset"))
        omega, velocity = np.zeros(3), rates * (hi - lo)
    else:
        raise fail(key, f"a {motion.kind} motion of {v}; {SUPPORTED}")
    rotation, translation = _compose([before, held, after])
    (rb, xb) = before
    segment = ScrewSegment(
        rotation, translation, rb.T @ omega, rb.T @ (np.cross(omega, xb) + velocity)
    )
    kind = "translation" if not segment.angle else "screw" if segment.advance else "rotation"
    return (segment,), kind, notes


def _symbols(motion: Motion) -> set[sp.Symbol]:
    rotation, shift = motion.rigid()
    return set(rotation.free_symbols) | set(shift.free_symbols)


def keyframe_segments(path: Path, key: str, fail: Fail) -> tuple[ScrewSegment, ...]:
    """The screws between consecutive keyframes of the CSV ``path`` (poses of the mesh's
    frame in the world: body point p -> R_k p + x_k at keyframe k)."""
    try:
        _, rotations, positions = read_keyframes(path).poses()
    except SpecError as exc:  # the file's own problem, named by its path
        raise fail(key, str(exc)) from None
    return tuple(
        screw_between(rotations[i], positions[i], rotations[i + 1], positions[i + 1])
        for i in range(len(rotations) - 1)
    )
