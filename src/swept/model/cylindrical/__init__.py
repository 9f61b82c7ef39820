"""Cylindrical decomposition: a constrained domain written as the image of a box.

D = {q in a box : l_i <= f_i(q) <= h_i} (docs/method.md §1) is taken one variable at a time. Each
constraint on the variable w must be linear in w, or quadratic with a constant leading
coefficient (w between two roots, or on the one side of a hole the domain keeps); over the
rest of D the largest lower and the smallest upper bound are chosen (checked on samples),
and w becomes, preferring the first form over all variables,

    w = m + h sin(phi_w),  phi_w in [-pi/2, pi/2]   the bounds the roots m -+ h of one quadric
    w in [lo, hi]                                    constant bounds (a tightened box)
    w = lo + (hi - lo) t_w,  t_w in [0, 1]           otherwise (lo, hi functions of the rest)

with ``lo <= hi`` (or h^2 >= 0) passed on as a constraint on the rest. The sine keeps nested
square roots polynomial: 1 - sin^2 = cos^2, so a ball becomes (r sin a, r cos a sin b,
r cos a cos b sin c), a trigonometric polynomial the (c_i, s_i) algebra of swept.singular
takes as it is; a root vanishing at a bound of p takes p = lo + tau^2. An equation f = v
removes its variable (w = a root; the branch inside the bounds). A positive definite
quadric with a hole, lo <= f <= hi and no other constraint on its variables (a hollow
ball, a pipe), takes a radius and angles instead. Where the bounds cross in every order,
an oblique linear constraint is made a variable of its own by a shear (a ball cut by
x + y + z <= c). Redundancy, dominance and sign conditions are decided on random points of
D (relative to each constraint's size), and phi(box) is checked to lie in D before use.

One module a concern: ``state`` (the values the steps pass on), ``sampling`` (the numeric
checks), ``shells``, ``equations``, ``bounds`` and ``elimination`` (the steps), ``roots``
(phi's square roots rewritten), ``steps`` (the steps in order, the result checked) and
``shear`` (the oblique plane's frame).
"""

from __future__ import annotations

from swept.errors import DomainError
from swept.model.cylindrical.shear import decompose_sheared, plane_shear
from swept.model.cylindrical.steps import run
from swept.model.domain import Constraint, Domain
from swept.model.parameter import Parameter

__all__ = ["decompose"]


def decompose(
    parameters: tuple[Parameter, ...],
    constraints: tuple[Constraint, ...],
    implicit: bool = False,
    keys: dict[str, str] | None = None,
) -> Domain:
    """The box and the map phi with phi(box) = {q in the box of ``parameters`` : constraints}.

    Raises :class:`DomainError` (naming the constraint) where D is empty, has no interior,
    or a constraint cannot be solved for any of its variables. ``keys`` names the spec key
    of each parameter's bounds (default ``parameters.<name>``), for those messages. Where
    the variables in their own order fail, each oblique plane's shear is tried in turn; the
    first failure is raised if none succeeds.
    """
    keys = keys or {}
    try:
        return run(parameters, constraints, keys, implicit)
    except DomainError as failure:
        for plane in constraints:
            shear = plane_shear(plane, parameters)
            if shear is not None:
                try:
                    return decompose_sheared(parameters, constraints, implicit, keys, shear)
                except DomainError:
                    continue
        raise failure
