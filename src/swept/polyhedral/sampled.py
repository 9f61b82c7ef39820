"""A closed mesh swept by a motion known only as a Python function of time.

The function gives poses (body point p -> R p + x) at fractions u of the motion, nothing
else: it is sampled into Chasles' screws until every point of the mesh stays within a
quarter of the chordal tolerance of its true pose (:mod:`.sampling`: the bound from the
sweep vector field's speed between the check times, Blackmore and Leu), and the screws'
sweep is built and certified as any mesh sweep's (:func:`.solve.sweep_mesh`). The bound is
stated in the result's notes: the certified solid is the screws' sweep, within that bound
of the true one (Hausdorff).

>>> import numpy as np, trimesh
>>> from scipy.spatial.transform import Rotation
>>> def quarter_turn(u):  # about the z axis, slow at first: not a screw in time
...     turn = Rotation.from_rotvec(np.outer(np.pi / 2 * u**2, [0, 0, 1]))
...     return turn.as_matrix(), np.zeros((len(u), 3))
>>> cube = trimesh.creation.box(bounds=[[0, 0, 0], [1, 1, 1]])
>>> result = sweep_motion(cube, quarter_turn, tolerance=1e-2)
>>> round(result.volume, 2), result.certified  # 1 + pi / 2, the cube about its edge
(2.57, True)
"""

from __future__ import annotations

import numpy as np
import trimesh

from swept.errors import ArgumentError, BuildError
from swept.mesh.certify import POINTS
from swept.model.solid_file import closure_problem, shape_problem
from swept.polyhedral.job import MeshSweep
from swept.polyhedral.sampling import FRACTION, PoseFunction, sampled_screws
from swept.polyhedral.solve import MeshResult, Progress, sweep_mesh

BOUNDS_SAMPLES = 257  # fractions at which the swept box is first estimated


def sweep_motion(
    mesh: trimesh.Trimesh,
    motion: PoseFunction,
    tolerance: float = 1e-3,
    name: str = "motion",
    progress: Progress | None = None,
    points: int = POINTS,
) -> MeshResult:
    """The solid the closed, outward ``mesh`` sweeps under ``motion``.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Closed and consistently oriented (turned outward if it faces in).
    motion : callable
        ``u`` (n,) fractions in [0, 1] (and a little beyond: the speed is taken by central
        differences) -> ``(R, x)``, (n, 3, 3) rotations and (n, 3) translations.
    tolerance : float
        Chordal, relative to the diagonal of the swept box.
    points : int
        Random points of the membership check (its bound shrinks as their square root).

    Returns
    -------
    MeshResult
        The certified (or not) solid of the sampled screws, their bound in ``notes``.
    """
    mesh = _closed(mesh)
    _check_motion(motion)
    lower, upper = _rough_bounds(mesh, motion)
    absolute = tolerance * float(np.linalg.norm(upper - lower))
    hull = np.asarray(mesh.convex_hull.vertices, dtype=float)

    def refuse(a: float, b: float) -> Exception:
        return BuildError(
            f"{name}: the motion cannot be followed within {FRACTION * absolute:.3g} by "
            f"screws between u = {a:g} and {b:g}; use a coarser tolerance"
        )

    found = sampled_screws(motion, hull, FRACTION * absolute, refuse)
    bound = max(b for _, _, b in found)
    note = (
        f"the motion sampled into {len(found)} screws: every point of the mesh within "
        f"{bound:.3g} of its true pose (at most {FRACTION:g} of the tolerance "
        f"{absolute:.3g}); the solid certified is the screws' sweep"
    )
    job = MeshSweep.of_mesh(
        name, mesh, "<python>", [s for _, s, _ in found], "sampled", notes=(note,)
    )
    return sweep_mesh(job, tolerance, progress=progress, points=points)


def _closed(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    if not isinstance(mesh, trimesh.Trimesh) or not len(mesh.faces):
        raise ArgumentError("mesh: a trimesh.Trimesh with triangles is needed")
    if not np.isfinite(mesh.vertices).all():
        raise ArgumentError("mesh: vertices that are not finite numbers")
    problem = closure_problem(np.asarray(mesh.faces)) or shape_problem(mesh)
    if problem:
        raise ArgumentError(f"mesh: {problem}")
    mesh = mesh.copy()
    if mesh.volume < 0:
        mesh.invert()
    if not mesh.volume > 0:
        raise ArgumentError("mesh: encloses no volume")
    return mesh


def _check_motion(motion: PoseFunction) -> None:
    """Poses of the right shapes, rotations that are rotations, at a few fractions."""
    u = np.linspace(0.0, 1.0, 5)
    try:
        rotation, shift = (np.asarray(a, dtype=float) for a in motion(u))
    except (TypeError, ValueError) as exc:
        raise ArgumentError(
            f"motion: must return (R, x) for an array of fractions ({exc})"
        ) from None
    if rotation.shape != (5, 3, 3) or shift.shape != (5, 3):
        raise ArgumentError(
            f"motion: for 5 fractions it gave shapes {rotation.shape} and {shift.shape}, "
            "not (5, 3, 3) and (5, 3)"
        )
    if not (np.isfinite(rotation).all() and np.isfinite(shift).all()):
        raise ArgumentError("motion: poses that are not finite numbers")
    error = np.abs(np.swapaxes(rotation, 1, 2) @ rotation - np.eye(3)).max()
    if error > 1e-9 or (np.linalg.det(rotation) <= 0).any():
        raise ArgumentError(f"motion: R is not a rotation (|R^T R - I| = {error:.2g})")


def _rough_bounds(mesh: trimesh.Trimesh, motion: PoseFunction) -> np.ndarray:
    """(2, 3) the box of the mesh's hull at BOUNDS_SAMPLES poses: the tolerance's scale."""
    hull = np.asarray(mesh.convex_hull.vertices, dtype=float)
    rotation, shift = motion(np.linspace(0.0, 1.0, BOUNDS_SAMPLES))
    placed = np.einsum("nij,kj->nki", rotation, hull) + np.asarray(shift)[:, None]
    placed = placed.reshape(-1, 3)
    return np.array([placed.min(axis=0), placed.max(axis=0)])
