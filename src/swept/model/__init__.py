"""The objects a spec becomes: parameters, entities, motions and the sweep map x(q)."""

from swept.model.cylindrical import decompose
from swept.model.domain import Constraint, Domain
from swept.model.entity import ImplicitEntity, ParametricEntity
from swept.model.motions import DHJoint, MatrixMotion, Motion, Rotation, Screw, Translation
from swept.model.parameter import Parameter
from swept.model.sweep import Sweep

__all__ = [
    "Constraint",
    "DHJoint",
    "Domain",
    "ImplicitEntity",
    "MatrixMotion",
    "Motion",
    "ParametricEntity",
    "Parameter",
    "Rotation",
    "Screw",
    "Sweep",
    "Translation",
    "decompose",
]
