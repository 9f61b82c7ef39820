"""The objects a spec becomes: parameters, entities, motions and the sweep map x(q)."""

from swept.model.entity import ParametricEntity
from swept.model.motions import DHJoint, MatrixMotion, Motion, Rotation, Screw, Translation
from swept.model.parameter import Parameter
from swept.model.sweep import Sweep

__all__ = [
    "DHJoint",
    "MatrixMotion",
    "Motion",
    "ParametricEntity",
    "Parameter",
    "Rotation",
    "Screw",
    "Sweep",
    "Translation",
]
