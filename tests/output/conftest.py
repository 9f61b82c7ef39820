"""Hand-made strata and patches: a cut sphere (face), a plane (interior), a band (mixed)."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from swept.mesh.patch import Patch
from swept.model import Parameter, ParametricEntity, Sweep
from swept.singular.stratum import Stratum


def sweep(name: str, point: str, **bounds: tuple[object, object]) -> Sweep:
    """A motionless sweep of the entity ``point`` (text) over the box ``bounds``."""
    parameters = tuple(Parameter(n, sp.sympify(a), sp.sympify(b)) for n, (a, b) in bounds.items())
    names = {p.name: p.symbol for p in parameters}
    entity = ParametricEntity(tuple(sp.sympify(point, locals=names)))
    return Sweep(name, parameters, entity)


def grid_faces(n: int, m: int) -> np.ndarray:
    """Two triangles per cell of an n x m vertex grid (row-major vertex numbering)."""
    i, j = np.meshgrid(np.arange(n - 1), np.arange(m - 1), indexing="ij")
    a = (i * m + j).ravel()
    b, c, d = a + m, a + 1, a + m + 1
    return np.concatenate([np.stack([a, b, c], 1), np.stack([c, b, d], 1)])


def make_patch(stratum: Stratum, n: int, m: int) -> Patch:
    """Tessellate ``stratum`` on an n x m grid of its free parameters."""
    points, q, _ = stratum.evaluate(stratum.grid(n, m))
    return Patch(stratum.id, points.reshape(-1, 3), grid_faces(n, m), q.reshape(n * m, -1))


@pytest.fixture(scope="session")
def strata() -> list[Stratum]:
    ball = sweep(
        "ball", "(r*cos(t)*sin(p), r*sin(t)*sin(p), r*cos(p))", r=(0, 1), t=(0, "2*pi"), p=(0, "pi")
    )
    box = sweep("box", "(x, y, z)", x=(-1, 1), y=(-1, 1), z=(-2, 0))
    tube = sweep("tube", "(r*cos(t), r*sin(t), h)", r=(0, 2), t=(0, "2*pi"), h=(-1, 1))
    r, t, p = ball.symbols
    x, y, z = box.symbols
    rb, tb, h = tube.symbols
    return [
        Stratum(
            id="S1",
            kind="face",
            fixed={r: sp.Integer(1)},
            free=(t, p),
            domain=((np.pi, 2.5 * np.pi), (0.15 * np.pi, 0.85 * np.pi)),
            condition="r - 1 = 0 (upper face of r)",
            face=(t, p),
            sweep=ball,
        ),
        Stratum(
            id="S2",
            kind="interior",
            fixed={z: sp.Rational(-3, 2)},
            free=(x, y),
            domain=((-1.0, 1.0), (-1.0, 1.0)),
            condition="det(J) = 0 < x & y > 0",
            face=(),
            sweep=box,
        ),
        Stratum(
            id="S3",
            kind="mixed",
            fixed={rb: sp.Float(1.25)},
            free=(tb, h),
            domain=((0.0, 2 * np.pi), (-0.4, 0.4)),
            condition="numeric zero set",
            face=(tb,),
            sweep=tube,
            closed_form=False,
        ),
    ]


@pytest.fixture(scope="session")
def patches(strata: list[Stratum]) -> list[Patch]:
    sizes = [(40, 30), (6, 6), (60, 5)]
    return [make_patch(s, n, m) for s, (n, m) in zip(strata, sizes, strict=True)]


@pytest.fixture(scope="session")
def fine_patches(strata: list[Stratum], patches: list[Patch]) -> list[Patch]:
    """The same strata with a sphere of 239,202 triangles: above the views' budgets."""
    return [make_patch(strata[0], 400, 300), *patches[1:]]


@pytest.fixture(scope="session")
def big_patches(strata: list[Stratum]) -> list[Patch]:
    """Every stratum on a 260 x 260 grid (134,162 triangles each): above the views' budgets."""
    return [make_patch(s, 260, 260) for s in strata]
