"""The schema of report.json, once: pydantic models of what ``swept run`` writes for a
sweep, a machining job and a mesh sweep (docs/report.md, docs/machining.md and
docs/meshes.md explain each field).

``swept schema`` prints them as JSON Schema; the tests validate every report against
them, so the report and its documentation cannot drift apart unseen. Unknown fields are
errors: a new field is added here first.
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

Point = list[float]
Box = list[Point]


class _Fields(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Check(_Fields):
    """The membership test's check of a mesh at random points (volumes in units³)."""

    points: int
    mc_volume: float
    mc_stderr: float
    estimate: float
    estimate_stderr: float
    disagree: int
    band: int
    surface_points: int
    walls: int
    area_estimate: float | None
    area_stderr: float | None
    reason: str | None


class Boundary(_Fields):
    """The solid: volume and area extrapolated, the written mesh's own figures, its check."""

    volume: float
    area: float
    bbox: Box
    watertight: bool
    components: int
    voids: int
    mesh_volume: float
    mesh_area: float
    mesh_volume_error: float | None
    volume_error: float
    mesh_area_error: float | None = None
    area_error: float | None = None
    triangles: int
    certified: bool
    check: Check | None = None


class Stratum(_Fields):
    """One candidate surface of the boundary, in closed form where it could be solved."""

    id: str
    kind: Literal["face", "interior", "mixed"]
    fixed: dict[str, str]
    condition: str
    point: list[str] = Field(min_length=3, max_length=3)
    free: list[str]
    closed_form: bool
    also: list[dict[str, str]] = []
    equations: list[str] | None = None
    area: float
    on_boundary: Literal["all", "part", "none"] | None


class Domain(_Fields):
    """A domain that is not a box, as the image of one."""

    entity: Literal["implicit", "parametric"]
    parameters: dict[str, list[float]]
    constraints: list[str]
    substitution: dict[str, str]
    notes: list[str]


class SweepReport(_Fields):
    """report.json of ``swept run`` for a sweep."""

    name: str
    description: str
    parameters: dict[str, list[float]]
    map: list[str] = Field(min_length=3, max_length=3)
    domain: Domain | None = None
    tolerance: float
    strata: list[Stratum]
    boundary: Boundary | None = None
    notes: list[str]
    timings: dict[str, float]


class Cutter(_Fields):
    shape: Literal["flat", "ball", "bull", "taper"]
    diameter: float
    length: float
    corner_radius: float
    angle: float
    volume: float


class Program(_Fields):
    source: str
    units: str
    pivot_length: float  # mm: a head's pivot length; 0 is tool-centre-point
    moves: int
    rapid: int
    line: int
    arc: int
    length: float
    warnings: list[str]


class Swept(_Fields):
    """The region the tool passes through."""

    volume: float
    area: float
    bbox: Box
    watertight: bool
    volume_error: float | None = None


class LineVolume(_Fields):
    """A program line and a volume (mm³): what a move removed first, or a collision."""

    line: int
    volume: float


class Stock(_Fields):
    source: str
    bbox: Box
    volume: float
    removed_volume: float
    removed_volume_error: float
    part_volume: float
    removed_by_segment: list[LineVolume]
    collisions: list[LineVolume]


class MachiningReport(_Fields):
    """report.json of ``swept run`` for a cutter moved by G-code."""

    name: str
    description: str
    cutter: Cutter
    program: Program
    tolerance: float
    swept: Swept
    certified: bool
    check: Check
    notes: list[str]
    timings: dict[str, float]
    stock: Stock | None = None


class MeshEntity(_Fields):
    """The moved mesh as read (its file's frame, times ``scale``)."""

    type: Literal["mesh"]
    file: str
    faces: int
    vertices: int
    volume: float
    bbox: Box
    scale: float
    repaired: bool


class ArmLink(_Fields):
    """One link of an arm (or its base, frame 0), in its DH frame's coordinates."""

    name: str
    file: str
    frame: int
    faces: int
    volume: float
    radius: float  # the largest distance of a vertex from the frame's origin
    segments: int  # its screws (sub-samples of the trajectory)
    interpolation_bound: float  # no point of it farther from its true pose
    swept_volume: float | None  # the volume it sweeps on its own


class ArmEntity(_Fields):
    """An arm's link meshes (as read, times ``scale``): totals and each link."""

    type: Literal["arm"]
    faces: int
    vertices: int
    volume: float
    scale: float
    repaired: bool
    links: list[ArmLink]


class Trajectory(_Fields):
    """The joint trajectory an arm follows and the screws it was sampled into."""

    file: str
    rows: int
    joints: list[str]
    subsamples: int
    fraction: float  # the sampling's bound, at most this of the tolerance
    interpolation_bound: float  # the screws' sweep within this of the true one (Hausdorff)


class WorkspaceStage(_Fields):
    """One stage of an arm over joint ranges (innermost first in the build, listed by row)."""

    row: int
    joint: str | None  # None: a fixed row, its transform only
    body_triangles: int  # the link and the stage after it, united
    steps: int
    pieces: int
    piece_triangles: int
    triangles: int  # of the stage's solid
    seconds: float
    volume: float  # of the stage's (fine) solid, in its frame


class Workspace(_Fields):
    """An arm's links over the box of its joints' ranges, built stage by stage."""

    joints: list[str]
    stage_tolerance: float  # each moving stage's chordal share
    hausdorff_bound: float  # the shares added: the solid's distance from the true one
    stages: list[WorkspaceStage]


class ScrewEntry(_Fields):
    """One segment: its turn about the axis through ``point`` (the start pose's frame),
    and its advance along it (a translation's length where the axis is null)."""

    angle: float
    axis: Point | None
    point: Point | None
    advance: float


class MeshMotion(_Fields):
    """The motion as constant-twist segments, and the grid and pieces the solid took."""

    kind: Literal["rotation", "translation", "screw", "keyframes", "trajectory", "workspace"]
    source: str | None
    parameter: dict[str, list[float]] | None
    segments: int
    turn: float
    centroid_path: float
    steps: int
    pieces: int
    exact: bool
    screws: list[ScrewEntry]
    trajectory: Trajectory | None = None  # an arm's only
    workspace: Workspace | None = None  # an arm's over joint ranges only


class MeshSweepReport(_Fields):
    """report.json of ``swept run`` for a triangle mesh moved by screws (docs/meshes.md)."""

    name: str
    description: str
    entity: MeshEntity | ArmEntity = Field(discriminator="type")
    motion: MeshMotion
    tolerance: float
    boundary: Boundary
    notes: list[str]
    timings: dict[str, float]


SCHEMAS: dict[str, type[BaseModel]] = {
    "sweep": SweepReport,
    "machining": MachiningReport,
    "mesh": MeshSweepReport,
}


def validate_report(report: dict) -> BaseModel:
    """The report parsed by its schema (a machining one has a ``cutter``, a mesh sweep's
    entity is of type "mesh" or "arm"); raises pydantic's ValidationError naming each field that
    does not fit."""
    entity = report.get("entity")
    if "cutter" in report:
        model: type[BaseModel] = MachiningReport
    elif isinstance(entity, dict) and entity.get("type") in ("mesh", "arm"):
        model = MeshSweepReport
    else:
        model = SweepReport
    return model.model_validate(report)


def json_schema() -> dict:
    """The JSON Schema of every kind of report.json."""
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "swept report.json",
        "oneOf": [{"$ref": f"#/$defs/{model.__name__}"} for model in SCHEMAS.values()],
        "$defs": {
            name: schema
            for model in SCHEMAS.values()
            for name, schema in {
                model.__name__: {
                    k: v for k, v in model.model_json_schema().items() if k != "$defs"
                },
                **model.model_json_schema().get("$defs", {}),
            }.items()
        },
    }
