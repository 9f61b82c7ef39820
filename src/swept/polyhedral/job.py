"""A mesh sweep: a closed triangle mesh and the constant-twist segments that move it.

What a spec with ``[entity] type = "mesh"`` loads into (:mod:`swept.spec`);
:func:`swept.polyhedral.solve.sweep_mesh` builds and certifies its solid.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np
import trimesh

from swept.polyhedral.screw import ScrewSegment
from swept.polyhedral.trajectory import ArmTrajectory, Sampling
from swept.polyhedral.workspace import ArmWorkspace

ARM_CONTAINS = 1e-4  # an arm's default membership tolerance, of the diagonal

KINDS = ("rotation", "translation", "screw", "keyframes", "trajectory", "sampled", "workspace")


@dataclass(frozen=True, eq=False)
class Body:
    """One closed, outward ``mesh`` moved along ``segments`` (a link of an arm, or the
    one mesh of a mesh sweep)."""

    name: str
    file: str
    mesh: trimesh.Trimesh = field(repr=False)
    segments: tuple[ScrewSegment, ...] = field(repr=False)

    def membership(self):
        from swept.polyhedral.membership import MeshMembership

        return MeshMembership(self.mesh, self.segments)


@dataclass(frozen=True, eq=False)
class MeshSweep:
    """``bodies`` (closed, outward, in their files' frames times ``scale``), each moved
    along its segments: one body for a mesh moved by a motion of the spec (``parameter``
    its name and range) or along a ``keyframes`` file (a segment per pair of rows); an
    arm's links (and base) along a joint ``trajectory``, sub-sampled into screws for a
    chordal tolerance (``sampling``, :meth:`sampled`); an arm's links over the box of its
    joints' ranges (``workspace``: no bodies, built stage by stage)."""

    name: str
    bodies: tuple[Body, ...] = field(repr=False)
    motion: str  # one of KINDS
    description: str = ""
    source: str = "<python>"
    scale: float = 1.0
    repaired: bool = False
    parameter: tuple[str, float, float] | None = None
    keyframes: str | None = None
    notes: tuple[str, ...] = ()
    trajectory: ArmTrajectory | None = field(default=None, repr=False)
    sampling: Sampling | None = field(default=None, repr=False)
    workspace: ArmWorkspace | None = field(default=None, repr=False)

    @classmethod
    def of_mesh(
        cls,
        name: str,
        mesh: trimesh.Trimesh,
        file: str,
        segments: Sequence[ScrewSegment],
        motion: str,
        **rest,
    ) -> MeshSweep:
        """One mesh moved along ``segments``."""
        return cls(name, (Body(file, file, mesh, tuple(segments)),), motion, **rest)

    @classmethod
    def of_arm(cls, name: str, trajectory: ArmTrajectory, tolerance: float, **rest) -> MeshSweep:
        """An arm's links along ``trajectory``, sampled for the chordal ``tolerance``
        relative to the diagonal of its rough bounding box."""
        lower, upper = trajectory.rough_bounds
        job = cls(name, (), "trajectory", trajectory=trajectory, **rest)
        return job.sampled(tolerance * float(np.linalg.norm(upper - lower)))

    @classmethod
    def of_workspace(cls, name: str, workspace: ArmWorkspace, **rest) -> MeshSweep:
        """An arm's links over the box of its joints' ranges."""
        return cls(name, (), "workspace", workspace=workspace, **rest)

    def sampled(self, tolerance: float) -> MeshSweep:
        """This sweep with its links' screws within FRACTION of the absolute chordal
        ``tolerance`` of their true motion (itself for a mesh moved by screws)."""
        if self.trajectory is None or (
            self.sampling is not None and self.sampling.tolerance == tolerance
        ):
            return self
        sampling = self.trajectory.sample(tolerance)
        bodies = tuple(
            Body(link.name, link.file, link.mesh, segments)
            for link, segments in zip(self.trajectory.links, sampling.segments)
        )
        return replace(self, bodies=bodies, sampling=sampling)

    def _single(self) -> Body:
        if len(self.bodies) != 1:
            raise ValueError(f"{self.name}: {len(self.bodies)} bodies, not one mesh")
        return self.bodies[0]

    @property
    def mesh(self) -> trimesh.Trimesh:
        """The moved mesh (of a sweep of one body)."""
        return self._single().mesh

    @property
    def file(self) -> str:
        return self._single().file

    @property
    def segments(self) -> tuple[ScrewSegment, ...]:
        """The constant-twist segments (of a sweep of one body)."""
        return self._single().segments

    @cached_property
    def bounds(self) -> np.ndarray:
        """(2, 3) the swept solid's bounding box (estimated: :func:`swept_bounds`; an arm's
        from its true motion, :attr:`ArmTrajectory.rough_bounds`)."""
        from swept.polyhedral.assembly import swept_bounds

        if self.trajectory is not None:  # the true motion's, as the sampling's scale
            return self.trajectory.rough_bounds
        if self.workspace is not None:
            return self.workspace.rough_bounds
        boxes = np.array([swept_bounds(b.mesh, b.segments) for b in self.bodies])
        return np.array([boxes[:, 0].min(axis=0), boxes[:, 1].max(axis=0)])

    @property
    def diagonal(self) -> float:
        lower, upper = self.bounds
        return float(np.linalg.norm(upper - lower))

    def membership(self):
        """The independent membership test of the swept solid: in it where in some
        body's."""
        from swept.polyhedral.membership import AnyMembership

        if self.workspace is not None:
            return self.workspace.membership()
        members = [body.membership() for body in self.bodies]
        return members[0] if len(members) == 1 else AnyMembership(tuple(members))

    def contains(self, points, tolerance: float | None = None) -> np.ndarray:
        """Which (n, 3) points lie in the swept solid, to ``tolerance`` (absolute; default
        1e-6 of the swept solid's diagonal, 1e-4 for an arm, whose links are then sampled
        within FRACTION of it and searched within the rest)."""
        points = np.asarray(points, dtype=float)
        if self.workspace is not None:
            tolerance = ARM_CONTAINS * self.diagonal if tolerance is None else tolerance
            return self.membership().contains(points, tolerance)
        if self.trajectory is None:
            tolerance = 1e-6 * self.diagonal if tolerance is None else tolerance
            return self.membership().contains(points, tolerance)
        tolerance = ARM_CONTAINS * self.diagonal if tolerance is None else tolerance
        job = self.sampled(tolerance)
        assert job.sampling is not None  # sampled() samples a trajectory
        return job.membership().contains(points, tolerance - job.sampling.bound)

    def describe_entity(self, volumes: Sequence[float | None] = ()) -> dict:
        """report.json's ``entity``: the mesh as read, or the arm's links (``volumes``:
        the volume each body sweeps on its own, where known)."""
        if self.workspace is not None:
            return self._describe_workspace(self.workspace)
        if self.trajectory is None:
            mesh = self.mesh
            return {
                "type": "mesh",
                "file": self.file,
                "faces": len(mesh.faces),
                "vertices": len(mesh.vertices),
                "volume": float(mesh.volume),
                "bbox": np.asarray(mesh.bounds, dtype=float).tolist(),
                "scale": self.scale,
                "repaired": self.repaired,
            }
        assert self.sampling is not None  # of_arm samples its trajectory
        return {
            "type": "arm",
            "faces": sum(len(b.mesh.faces) for b in self.bodies),
            "vertices": sum(len(b.mesh.vertices) for b in self.bodies),
            "volume": float(sum(b.mesh.volume for b in self.bodies)),
            "scale": self.scale,
            "repaired": self.repaired,
            "links": [
                {
                    "name": body.name,
                    "file": body.file,
                    "frame": link.frame,
                    "faces": len(body.mesh.faces),
                    "volume": float(body.mesh.volume),
                    "radius": link.radius,
                    "segments": len(body.segments),
                    "interpolation_bound": bound,
                    "swept_volume": volume,
                }
                for body, link, bound, volume in zip(
                    self.bodies,
                    self.trajectory.links,
                    self.sampling.bounds,
                    [*volumes, *[None] * (len(self.bodies) - len(volumes))],
                )
            ],
        }

    def _describe_workspace(self, workspace: ArmWorkspace) -> dict:
        """report.json's ``entity`` of an arm over joint ranges (``workspace``, this job's):
        its links as read."""
        links = workspace.links
        return {
            "type": "arm",
            "faces": sum(len(link.mesh.faces) for link in links),
            "vertices": sum(len(link.mesh.vertices) for link in links),
            "volume": float(sum(link.mesh.volume for link in links)),
            "scale": self.scale,
            "repaired": self.repaired,
            "links": [
                {
                    "name": link.name,
                    "file": link.file,
                    "frame": link.frame,
                    "faces": len(link.mesh.faces),
                    "volume": float(link.mesh.volume),
                    "radius": link.radius,
                    "segments": 0,
                    "interpolation_bound": 0.0,
                    "swept_volume": None,
                }
                for link in links
            ],
        }
