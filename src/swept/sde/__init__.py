"""The sweep differential equation (Blackmore and Leu; docs/method.md §10).

Motions of time sigma_t(x) = xi(t) + A(t) x (from a spec, callables, keyframes or markers),
their sweep vector field X_sigma = xi' + B (x - xi), the autonomy test of Theorem 3.2, the
screw normal form, trajectories by solve_ivp (with the isometric frame path), type 1 / type 2
(Theorems 4.2, 4.3) and the inverse problem. ``analyze_motion(sweep)`` does it all for a
spec. The swept solid from the envelope of the grazing curves, built from the sweep vector
field, sits with the other solid builders (:mod:`swept.mesh.envelope`).
"""

from swept.sde.analysis import MotionAnalysis, MotionEntry, analyze_motion, analyze_time_motion
from swept.sde.autonomy import Autonomy, autonomy_of
from swept.sde.field import SweepField, sweep_field
from swept.sde.flow import Trajectories, integrate_frame, integrate_points, trajectories
from swept.sde.inverse import (
    ConvergenceStudy,
    MarkerFit,
    convergence_study,
    fit_markers,
    load_markers,
    markers_of,
)
from swept.sde.keyframes import (
    QUATERNION_ORDER,
    KeyframeTable,
    keyframe_motion,
    load_keyframes,
    read_keyframes,
)
from swept.sde.motion import (
    TimeMotion,
    callable_motion,
    composed_motion,
    rebased,
    spec_motions,
    symbolic_motion,
)
from swept.sde.normal_form import (
    ScrewForm,
    TimeChange,
    instantaneous_screws,
    planar_time_change,
    screw_form,
)
from swept.sde.sweep_type import Arc, PlanarRegion, SweepType, region_of_entity, sweep_type

__all__ = [
    "QUATERNION_ORDER",
    "KeyframeTable",
    "Arc",
    "Autonomy",
    "ConvergenceStudy",
    "MarkerFit",
    "MotionAnalysis",
    "MotionEntry",
    "PlanarRegion",
    "ScrewForm",
    "SweepField",
    "SweepType",
    "TimeChange",
    "TimeMotion",
    "Trajectories",
    "analyze_motion",
    "analyze_time_motion",
    "autonomy_of",
    "callable_motion",
    "composed_motion",
    "convergence_study",
    "fit_markers",
    "instantaneous_screws",
    "integrate_frame",
    "integrate_points",
    "keyframe_motion",
    "load_keyframes",
    "read_keyframes",
    "load_markers",
    "markers_of",
    "planar_time_change",
    "rebased",
    "region_of_entity",
    "screw_form",
    "spec_motions",
    "sweep_field",
    "sweep_type",
    "symbolic_motion",
    "trajectories",
]
