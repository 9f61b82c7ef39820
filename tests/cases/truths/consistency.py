"""Checks that a spec and its model describe the same sweep (used by the tests).

Only swept's parser is used: the spec's map x(q) over the user's own parameters (no
domain decomposition, no geometry) is compared with the model's at random admissible q,
and each of the spec's constraints is evaluated with SymPy against the model's domain.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import sympy as sp

import swept
from cases.truths.geometry import dh_matrices
from cases.truths.models import Model, SurfaceArm


def _sympify(text, symbols=()):
    names = {"pi": sp.pi, "deg": lambda x: x * sp.pi / 180, **{str(s): s for s in symbols}}
    return sp.sympify(str(text), locals=names)


def _surface_arm(model: Model, spec: str) -> None:
    """swept refuses a 2-parameter spec at load (rightly): read its DH rows directly."""
    raw = tomllib.loads(spec)
    assert tuple(raw["parameters"]) == model.names
    bounds = [[float(_sympify(v)) for v in raw["parameters"][n]] for n in model.names]
    np.testing.assert_allclose(bounds, model.bounds, atol=1e-15)
    symbols = sp.symbols(model.names)
    q = model.sample(500, np.random.default_rng(3))
    t = np.broadcast_to(np.eye(4), (len(q), 4, 4))
    for row in raw["robot"]["dh"]:
        values = [
            sp.lambdify(symbols, _sympify(row[k], symbols))(*q.T)
            for k in ("theta", "d", "a", "alpha")
        ]
        t = t @ dh_matrices(*(np.broadcast_to(v, (len(q),)) for v in values))
    tool = np.append(np.array(raw["robot"]["tool"], dtype=float), 1)
    np.testing.assert_allclose((t @ tool)[:, :3], model.point(q), atol=1e-12)


def check_spec(model: Model, spec: str | Path) -> None:
    """Assert that ``spec`` (a path or TOML text) is ``model``: parameter names and bounds,
    x(q) at random admissible q, and the domain its constraints cut out. A joint swept
    drops (the point does not move with it) must be one the model's point ignores."""
    text = spec.read_text() if isinstance(spec, Path) else spec
    if isinstance(model, SurfaceArm):
        _surface_arm(model, text)
        return
    sweep = swept.load(spec)
    user = sweep.unconstrained
    names = tuple(p.name for p in user.parameters)
    kept = [model.names.index(n) for n in names]  # swept drops a joint the point ignores
    assert kept == sorted(kept) and len(set(names)) == len(names)
    np.testing.assert_allclose(
        [p.bounds for p in user.parameters], [model.bounds[k] for k in kept], atol=1e-14
    )
    rng = np.random.default_rng(3)
    q = model.sample(2000, rng)
    np.testing.assert_allclose(user.evaluate(q[:, kept]), model.point(q), atol=1e-12)
    dropped = [k for k in range(len(model.names)) if k not in kept]
    moved = q.copy()
    moved[:, dropped] = model.sample(2000, rng)[:, dropped]
    np.testing.assert_allclose(model.point(moved), model.point(q), atol=1e-12)
    if sweep.domain is None:
        assert model.inequalities(q).shape[1] == 0 and model.equations(q).shape[1] == 0
        return
    box = rng.uniform(model.lower, model.upper, (20_000, len(model.names)))
    spec_inside = np.ones(len(box), dtype=bool)
    margin = np.full(len(box), np.inf)
    for c in sweep.domain.constraints:
        f = sp.lambdify(user.symbols, c.f)
        at_model, at_box = (np.broadcast_to(f(*p.T), (len(p),)) for p in (q, box))
        for bound, sign in ((c.lower, 1), (c.upper, -1)):
            if bound is None:
                continue
            value = float(bound)
            assert np.all(sign * (at_model - value) >= -1e-9), c
            if c.is_equation:
                continue
            spec_inside &= sign * (at_box - value) >= 0
            margin = np.minimum(margin, np.abs(at_box - value))
    equations = [c for c in sweep.domain.constraints if c.is_equation]
    assert len(equations) == model.equations(q).shape[1]
    np.testing.assert_allclose(model.equations(q), 0, atol=1e-9)
    if not equations:
        model_inside = (model.inequalities(box) >= 0).all(axis=1)
        clear = margin > 1e-9
        assert spec_inside[clear].any() and not spec_inside[clear].all()
        np.testing.assert_array_equal(spec_inside[clear], model_inside[clear])
