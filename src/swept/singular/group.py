"""A parameter a minor does not depend on: the last motion a one-parameter group in it.

Let x(q) = P G(v) B y, where G(v) = exp(v Xi) is a one-parameter group of rigid motions
(a rotation about a fixed axis by an angle linear in v, a screw of fixed axis and pitch,
a translation along a fixed direction, a DH joint whose theta and d are linear in v), y
the entity's point and the motions B before it free of v, the motions P after it free of
the columns u1, u2, v of the minor. Then x_ui = P_R G_R (B y)_ui and x_v = P_R G_R Xi(B y),
so

    det[x_u1, x_u2, x_v] = det(P_R G_R) det[(B y)_u1, (B y)_u2, Xi(B y)],

and det(P_R G_R) = 1: the minor is the same for every v, and is taken at v = 0, where
cos v = 1 and sin v = 0 (a surface swept by a joint: its grazing curves do not move
along the sweep; Blackmore and Leu's sweep vector field Xi is constant there). Computed
at v free, the determinant carried cos v and sin v through every product until the
reduction modulo cos^2 + sin^2 = 1 cancelled them: the RRPRR's last stage spent half of
its symbolic time there.
"""

from __future__ import annotations

import sympy as sp

from swept.model import Sweep
from swept.model.motions import DHJoint, Rotation, Screw, Translation


def group_parameter(sweep: Sweep, columns: tuple[sp.Symbol, ...]) -> sp.Symbol | None:
    """The parameter among ``columns`` whose minor det x_(columns) is free of it, or None.

    Examples
    --------
    >>> import swept
    >>> sweep = swept.loads('''
    ... name = "turned-square"
    ... [parameters]
    ... u = [0, 1]
    ... w = [0, 1]
    ... v = [0, "pi"]
    ... [entity]
    ... type = "parametric"
    ... point = ["1 + u", 0, "w"]
    ... [[motions]]
    ... type = "rotation"
    ... axis = [0, 0, 1]
    ... angle = "v"
    ... ''')
    >>> group_parameter(sweep, sweep.symbols)
    v
    """
    if sweep.domain is not None or len(columns) != 3:
        return None
    owned = sweep.motion_parameters
    for v in columns:
        if v in sweep.entity_parameters:
            continue
        moving = [i for i, symbols in enumerate(owned) if v in symbols]
        if len(moving) != 1:
            continue
        (j,) = moving
        after = frozenset().union(*owned[j:])
        if not after & (set(columns) - {v}) and _is_group(sweep.motions[j], v):
            return v
    return None


def _is_group(motion, v: sp.Symbol) -> bool:
    """Whether ``motion`` is A G(v) B with G a one-parameter group, A and B free of v."""
    if isinstance(motion, Rotation):
        return _free(v, *motion.axis, *motion.origin) and _linear(motion.angle, v)
    if isinstance(motion, Screw):
        return _free(v, *motion.axis, *motion.origin, motion.pitch) and _linear(motion.angle, v)
    if isinstance(motion, Translation):
        return all(_linear(c, v) for c in motion.offset)
    if isinstance(motion, DHJoint):  # Rot_z(theta) Trans_z(d): a screw about z
        return (
            _free(v, motion.a, motion.alpha) and _linear(motion.theta, v) and _linear(motion.d, v)
        )
    return False


def _free(v: sp.Symbol, *exprs) -> bool:
    return all(v not in sp.sympify(e).free_symbols for e in exprs)


def _linear(expr, v: sp.Symbol) -> bool:
    """Whether ``expr`` is a + b v with a, b free of v."""
    return _free(v, sp.diff(sp.sympify(expr), v))
