"""swept: exact swept volumes.

``load`` a spec (a path, or a built-in example's name) or ``loads`` its TOML text,
``solve`` it, and read the strata, mesh and report off the result; ``contains`` tests
points against the swept region, ``analyze_motion`` studies the motion itself.

>>> import swept
>>> sweep = swept.load("capsule")
>>> [p.name for p in sweep.parameters]
['rho', 'theta', 'phi', 's']

The names are imported on first use (PEP 562): ``import swept`` and ``swept --help`` do
not pay for SymPy, SciPy, trimesh or manifold3d until a name that needs them is touched.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING

from swept.errors import SpecError, SweptError

_LAZY = {
    "Result": "swept.pipeline",
    "solve": "swept.pipeline",
    "Solid": "swept.mesh.solid",
    "Stratum": "swept.singular.stratum",
    "Sweep": "swept.model.sweep",
    "load": "swept.spec",
    "loads": "swept.spec",
    "contains": "swept.mesh.contains",
    "analyze_motion": "swept.sde.analysis",
}

__all__ = [
    "Result",
    "Solid",
    "SpecError",
    "Stratum",
    "Sweep",
    "SweptError",
    "analyze_motion",
    "contains",
    "load",
    "loads",
    "solve",
]

if TYPE_CHECKING:
    from swept.mesh.contains import contains
    from swept.mesh.solid import Solid
    from swept.model.sweep import Sweep
    from swept.pipeline import Result, solve
    from swept.sde.analysis import analyze_motion
    from swept.singular.stratum import Stratum
    from swept.spec import load, loads


def __getattr__(name: str) -> object:
    if name not in _LAZY:
        raise AttributeError(f"module 'swept' has no attribute {name!r}")
    value = getattr(import_module(_LAZY[name]), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return __all__
