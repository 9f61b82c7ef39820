"""TOML spec -> :class:`~swept.model.Sweep` (the format of docs/report.md §1).

The TOML structure is validated by pydantic models (unknown keys and wrong types are
errors), expressions by :mod:`swept.expr` (never evaluated). Every problem is one
:class:`~swept.errors.SpecError` line: ``file: key: problem``.
"""

from __future__ import annotations

import ast
import keyword
import math
import re
import tomllib
import warnings
from collections.abc import Iterable
from dataclasses import replace
from pathlib import Path
from typing import Annotated, Literal, TypeVar

import numpy as np
import sympy as sp
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from swept import examples
from swept.deadline import deadline
from swept.errors import DomainError, SpecError
from swept.expr import BUILTIN_NAMES, FUNCTIONS, MAX_MAGNITUDE, parse_expression, parse_inequality
from swept.lambdified import vectorise
from swept.machining.cutter import Cutter
from swept.machining.gcode import read_gcode
from swept.machining.job import Machining, Stock
from swept.model import (
    Constraint,
    DHJoint,
    ImplicitEntity,
    MatrixMotion,
    Motion,
    Parameter,
    ParametricEntity,
    Rotation,
    Screw,
    Sweep,
    Translation,
    decompose,
)
from swept.model.clip import clipping_bounds
from swept.model.solid_file import read_solid_mesh
from swept.model.sweep import MapError
from swept.polyhedral.job import MeshSweep
from swept.polyhedral.motion import SUPPORTED, keyframe_segments, parametric_segments
from swept.polyhedral.trajectory import ArmTrajectory, Chain, Link, read_joint_table
from swept.polyhedral.workspace import ArmWorkspace, JointRange

Scalar = float | int | str
IDENTIFIER = r"[A-Za-z_][A-Za-z0-9_]*"  # ASCII only: Python would fold look-alike letters
LOAD_SECONDS = 30.0
MAX_SPEC_BYTES = 1 << 20
MAX_TERMS = 2000
DEFAULT_TOLERANCE = 1e-3  # of the diagonal: an arm's screws are sampled for swept run's default
Triple = Annotated[list[Scalar], Field(min_length=3, max_length=3)]
_Item = TypeVar("_Item")


def _three(items: Iterable[_Item]) -> tuple[_Item, _Item, _Item]:
    """The items of an xyz triple as a 3-tuple (the schema has checked that there are 3)."""
    x, y, z = items
    return x, y, z


class _Raw(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)


ConstraintEntry = str | Annotated[list[Scalar], Field(min_length=3, max_length=3)]
Bounds = Annotated[list[Scalar], Field(min_length=2, max_length=2)]


class RawParametric(_Raw):
    type: Literal["parametric"]
    point: Triple
    constraints: list[ConstraintEntry] = []


class RawImplicit(_Raw):
    type: Literal["implicit"]
    variables: dict[str, Bounds]
    constraints: Annotated[list[ConstraintEntry], Field(min_length=1)]


class RawRotation(_Raw):
    type: Literal["rotation"]
    axis: Triple
    angle: Scalar
    origin: Triple = [0, 0, 0]


class RawTranslation(_Raw):
    type: Literal["translation"]
    offset: Triple


class RawScrew(_Raw):
    type: Literal["screw"]
    axis: Triple
    angle: Scalar
    pitch: Scalar
    origin: Triple = [0, 0, 0]


class RawMatrix(_Raw):
    type: Literal["matrix"]
    rotation: Annotated[list[Triple], Field(min_length=3, max_length=3)]
    translation: Triple = [0, 0, 0]


class RawDHRow(_Raw):
    theta: Scalar = 0
    d: Scalar = 0
    a: Scalar = 0
    alpha: Scalar = 0


class RawRobot(_Raw):
    dh: Annotated[list[RawDHRow], Field(min_length=1)]
    tool: Triple = [0, 0, 0]
    links: list[str] | None = None  # with trajectory: the link meshes swept (docs/meshes.md)
    base: str | None = None
    scale: Scalar = 1
    repair: bool = False
    trajectory: str | None = None


class RawCutter(_Raw):
    type: Literal["cutter"]
    shape: Literal["flat", "ball", "bull", "taper"]
    diameter: Scalar
    length: Scalar
    corner_radius: Scalar = 0
    angle: Scalar = 0


class RawGcode(_Raw):
    type: Literal["gcode"]
    file: str
    strict: bool = True
    start: Triple | None = None
    pivot_length: Scalar = 0


class RawMesh(_Raw):
    type: Literal["mesh"]
    file: str
    scale: Scalar = 1
    repair: bool = False


class RawKeyframes(_Raw):
    type: Literal["keyframes"]
    file: str


class RawStock(_Raw):
    box: Annotated[list[Triple], Field(min_length=2, max_length=2)] | None = None
    file: str | None = None
    scale: Scalar = 1


RawMotion = Annotated[
    RawRotation | RawTranslation | RawScrew | RawMatrix | RawGcode | RawKeyframes,
    Field(discriminator="type"),
]


NAME_PATTERN = r"^[A-Za-z0-9_][A-Za-z0-9_.\-]{0,99}$"
"""A spec's name, the folder swept-out/NAME: no path separators, no leading dot (so neither
``.`` nor ``..`` nor a hidden name), at most 100 characters."""


def is_name(text: str) -> bool:
    """Whether ``text`` may name a sweep (and so its output folder)."""
    return re.fullmatch(NAME_PATTERN, text) is not None


class RawSpec(_Raw):
    name: str
    description: str = ""
    constants: dict[str, Scalar] = {}
    parameters: dict[str, Bounds] = {}
    constraints: list[ConstraintEntry] = []
    entity: (
        Annotated[RawParametric | RawImplicit | RawCutter | RawMesh, Field(discriminator="type")]
        | None
    ) = None
    motions: list[RawMotion] = []
    robot: RawRobot | None = None
    stock: RawStock | None = None


def _arm_keys(robot: RawRobot) -> set[str]:
    """The keys of [robot] given that only an arm along a trajectory takes."""
    given = robot.model_fields_set & {"links", "base", "scale", "repair", "trajectory"}
    return {key for key in given if getattr(robot, key) is not None}


def read(source: str | Path) -> tuple[str, str]:
    """(text, label): ``source`` is a path to a TOML file, or TOML text itself.

    A file is UTF-8, a leading byte-order mark dropped.
    """
    if isinstance(source, Path) or (source.strip() and "\n" not in source and "=" not in source):
        path = Path(source)
        try:
            if path.exists() and not path.is_file():  # a folder, a device or a pipe
                raise SpecError(f"{path}: not a regular file")
            if path.exists() and path.stat().st_size > MAX_SPEC_BYTES:
                raise SpecError(f"{path}: larger than {MAX_SPEC_BYTES} bytes; not a spec")
            return path.read_text(encoding="utf-8-sig"), str(path)
        except SpecError:
            raise
        except UnicodeDecodeError as exc:
            raise SpecError(
                f"{path}: not UTF-8 text (byte 0x{exc.object[exc.start]:02x} at offset {exc.start})"
            ) from None
        except (OSError, ValueError) as exc:
            raise SpecError(
                f"{path}: cannot read ({getattr(exc, 'strerror', None) or exc})"
            ) from None
    return source, "<spec>"


def load(source: str | Path) -> Sweep | Machining | MeshSweep:
    """Parse a spec into a validated :class:`Sweep`: ``source`` is a path, a built-in
    example's name (``swept examples``) where no such file exists, or TOML text.

    Parameters
    ----------
    source : str or pathlib.Path
        A path to a TOML spec (UTF-8; files the spec names are relative to its folder), the
        name of a built-in example, or the TOML text itself (anything with a line break or
        an ``=`` in it).

    Returns
    -------
    Sweep or Machining or MeshSweep
        The sweep map x(q) on its parameter box; a :class:`Machining` job for a cutter
        moved by G-code, a :class:`MeshSweep` for a triangle mesh moved by screws.

    Raises
    ------
    SpecError
        The file cannot be read, is not TOML, or a key or value is invalid (the message is
        one line: ``file: key: problem``); also when x(q) is not real, infinite or beyond
        1e100 at a sample of the box (:class:`~swept.model.sweep.MapError`), or when loading
        takes over 30 s.
    MotionError
        A keyframe, marker or joint table the spec names does not parse (a
        :class:`SpecError` too).

    Examples
    --------
    >>> import swept
    >>> sweep = swept.load("capsule")
    >>> [p.name for p in sweep.parameters]
    ['rho', 'theta', 'phi', 's']
    >>> swept.load("no-such-example.toml")
    Traceback (most recent call last):
        ...
    swept.errors.SpecError: no-such-example.toml: cannot read (No such file or directory)
    """
    if isinstance(source, str) and source in examples.names() and not Path(source).exists():
        source = examples.path(source) or source
    return loads(*read(source))


def loads(text: str, label: str = "<spec>") -> Sweep | Machining | MeshSweep:
    """Parse spec TOML text into a validated :class:`Sweep` (a :class:`Machining` job for a
    cutter moved by G-code, a :class:`MeshSweep` for a triangle mesh); ``label`` names it in
    errors (and, as a path, the folder that the files a spec names are relative to).

    Parameters
    ----------
    text : str
        The spec's TOML (docs/spec.md lists every key).
    label : str, default "<spec>"
        The name errors begin with; as a path, the folder the files a spec names (meshes,
        G-code, keyframes) are relative to.

    Returns
    -------
    Sweep or Machining or MeshSweep
        As :func:`load` returns.

    Raises
    ------
    SpecError
        Empty or invalid TOML, an unknown key, a wrong type or value, or a map x(q) that is
        not real, infinite or beyond 1e100 at a sample of its box; one line,
        ``label: key: problem``.
    MotionError
        A keyframe, marker or joint table the spec names does not parse.

    Examples
    --------
    >>> import swept
    >>> sweep = swept.loads('''
    ... name = "slab"
    ... [parameters]
    ... u = [0, 1]
    ... v = [0, 1]
    ... s = [0, 2]
    ... [entity]
    ... type = "parametric"
    ... point = ["u", "v", 0]
    ... [[motions]]
    ... type = "translation"
    ... offset = [0, 0, "s"]
    ... ''')
    >>> print(sweep)
    Sweep 'slab': x(u, v, s), u in [0, 1], v in [0, 1], s in [0, 2]
    >>> swept.loads("", label="slab.toml")
    Traceback (most recent call last):
        ...
    swept.errors.SpecError: slab.toml: the spec is empty
    """
    if not text.strip():
        raise SpecError(f"{label}: the spec is empty")
    try:
        data = tomllib.loads(text)
    except (tomllib.TOMLDecodeError, ValueError) as exc:  # ValueError: an int of 4300+ digits
        raise SpecError(f"{label}: not valid TOML ({exc})") from None
    try:
        raw = RawSpec.model_validate(data)
    except ValidationError as exc:
        raise SpecError(f"{label}: {_validation_message(exc)}") from None
    too_long = SpecError(
        f"{label}: reading the spec took more than {LOAD_SECONDS:g} s (composing or "
        "decomposing its map); simplify its expressions, motions or constraints"
    )
    with deadline(LOAD_SECONDS, error=lambda: too_long):
        return _Builder(raw, label).build()


_TAGS = {
    "parametric",
    "implicit",
    "cutter",
    "mesh",
    "rotation",
    "translation",
    "screw",
    "matrix",
    "gcode",
    "keyframes",
}
_SCALARS = {"float", "int", "str"}


def _validation_message(exc: ValidationError) -> str:
    """``key.path[i]: problem`` from pydantic's first error, without its union bookkeeping."""
    error = exc.errors()[0]
    key, scalar = "", False
    for part in error["loc"]:
        if isinstance(part, int):
            key += f"[{part}]"
        elif part in _SCALARS:
            scalar = True
        elif part not in _TAGS and "[" not in part:
            key += f".{part}" if key else part
    problem = error["msg"]
    if scalar:
        problem = f"expected a number or an expression string, got {error['input']!r}"
    return f"{key or '(top level)'}: {problem}"


class _Builder:
    """Turns a validated :class:`RawSpec` into model objects, checking the semantics."""

    def __init__(self, raw: RawSpec, label: str):
        self.raw = raw
        self.label = label
        self.names: dict[str, sp.Expr] = {}
        self.parameters_: list[Parameter] = []

    def fail(self, key: str, problem: str) -> SpecError:
        return SpecError(f"{self.label}: {key}: {problem}")

    def expr(self, value: Scalar, key: str) -> sp.Expr:
        return parse_expression(value, self.names, f"{self.label}: {key}")

    def triple(self, values: list[Scalar], key: str) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
        return _three(self.expr(v, f"{key}[{i}]") for i, v in enumerate(values))

    def claim(self, name: str, key: str) -> None:
        if not re.fullmatch(IDENTIFIER, name):
            raise self.fail(
                key,
                f"{name!r} is not a valid name (ASCII letters, digits and _, not a digit first)",
            )
        if name.startswith("__") and name.endswith("__"):
            raise self.fail(key, f"{name!r} is reserved (names of the form __x__ are Python's)")
        if name in self.names:
            raise self.fail(key, f"duplicate name {name!r}")
        if name in BUILTIN_NAMES or name in FUNCTIONS:
            raise self.fail(key, f"{name!r} is a built-in name")
        if keyword.iskeyword(name):
            raise self.fail(key, f"{name!r} is a reserved word of the expression syntax")

    def constant(self, value: Scalar, key: str) -> sp.Expr:
        return self.real(self.expr(value, key), value, key)

    def real(self, result: sp.Expr, value: object, key: str) -> sp.Expr:
        """``result`` (parsed from ``value``) if it is a finite real constant."""
        if result.free_symbols:
            raise self.fail(key, "must not depend on a parameter")
        try:
            number = float(result)
        except TypeError:
            raise self.fail(key, f"{value!r} is not a real number") from None
        if not math.isfinite(number):
            raise self.fail(key, f"{value!r} is not finite")
        return result

    def build(self) -> Sweep | Machining | MeshSweep:
        raw = self.raw
        if not is_name(raw.name):
            raise self.fail(
                "name",
                f"{raw.name!r} cannot name the output folder: use letters, digits, '_', '.', "
                "'-' (at most 100, not starting with '.')",
            )
        constants = {}
        for name, value in raw.constants.items():
            key = f"constants.{name}"
            self.claim(name, key)
            constants[name] = self.names[name] = self.constant(value, key)
        if (
            isinstance(raw.entity, RawCutter)
            or raw.stock is not None
            or any(isinstance(m, RawGcode) for m in raw.motions)
        ):
            return self.machining()
        if isinstance(raw.entity, RawMesh):
            return self.mesh_sweep(raw.entity)
        if raw.robot is not None and _arm_keys(raw.robot):
            return self.arm_sweep(raw.robot)
        keyframes = [i for i, m in enumerate(raw.motions) if isinstance(m, RawKeyframes)]
        if keyframes:
            raise self.fail(f"motions[{keyframes[0]}]", 'keyframes move an [entity] type = "mesh"')
        if (raw.entity is None) == (raw.robot is None):
            raise self.fail("entity", "give exactly one of [entity] or [robot]")
        implicit = isinstance(raw.entity, RawImplicit)
        variables = (
            self.bounded(raw.entity.variables, "entity.variables")
            if isinstance(raw.entity, RawImplicit)
            else []
        )
        if implicit and len(variables) != 3:
            raise self.fail(
                "entity.variables",
                f"an implicit entity has 3 free variables (its point), got {len(variables)}",
            )
        parameters = self.parameters_ = variables + self.bounded(raw.parameters, "parameters")
        if len(parameters) < 3:
            raise self.fail(
                "parameters",
                f"{len(parameters)} free parameter(s); a swept solid needs at least 3 "
                "(fewer give a curve or a surface)",
            )
        motion_keys = [f"motions[{i}]" for i in range(len(raw.motions))]
        entity: ParametricEntity | ImplicitEntity
        motions: list[Motion]
        if isinstance(raw.entity, RawImplicit):
            entity_key = "entity.variables"
            entity = ImplicitEntity(_three(p.symbol for p in variables))
            motions = [self.motion(m, key) for m, key in zip(raw.motions, motion_keys)]
        elif raw.entity is not None:
            entity_key = "entity.point"
            entity = ParametricEntity(self.triple(raw.entity.point, "entity.point"))
            motions = [self.motion(m, key) for m, key in zip(raw.motions, motion_keys)]
        else:
            assert raw.robot is not None  # exactly one of [entity], [robot]: checked above
            entity_key = "robot.tool"
            entity, joints = self.robot(raw.robot)
            motions = [*joints, *(self.motion(m, key) for m, key in zip(raw.motions, motion_keys))]
            motion_keys = [f"robot.dh[{i}]" for i in reversed(range(len(raw.robot.dh)))]
            motion_keys += [f"motions[{i}]" for i in range(len(raw.motions))]
        entries = [(f"constraints[{i}]", c) for i, c in enumerate(raw.constraints)]
        if raw.entity is not None:
            entries = [
                (f"entity.constraints[{i}]", c) for i, c in enumerate(raw.entity.constraints)
            ] + entries
        constraints = tuple(self.constraint(entry, key) for key, entry in entries)
        sweep = Sweep(
            name=raw.name,
            parameters=tuple(parameters),
            entity=entity,
            motions=tuple(motions),
            description=raw.description,
            constants=constants,
            source=self.label,
        )
        terms = sum(len(sp.Add.make_args(c)) for c in sweep.point)
        if terms > MAX_TERMS:
            raise self.fail(
                "robot.dh" if raw.robot is not None else "motions" if motions else entity_key,
                f"the composed map has {terms} terms (at most {MAX_TERMS}); use fewer motions "
                "or simpler expressions",
            )
        used = sweep.point.free_symbols.union(*(c.f.free_symbols for c in constraints))
        idle = [p for p in parameters if p.symbol not in used]
        if idle and raw.robot is not None:  # a joint that only turns the tool about its point
            for p in idle:
                warnings.warn(
                    f"{self.label}: parameters.{p.name}: the tool point does not move with "
                    "this joint (it turns the tool about the point); it is dropped",
                    stacklevel=2,
                )
            parameters = [p for p in parameters if p not in idle]
            if len(parameters) < 3:
                raise self.fail(
                    "parameters",
                    f"{len(parameters)} joint(s) move the tool point; a swept solid needs at "
                    "least 3",
                )
            sweep = replace(sweep, parameters=tuple(parameters))
        elif idle:
            raise self.fail(f"parameters.{idle[0].name}", "does not appear in the sweep map")
        if implicit:
            for variable, side in clipping_bounds(variables, constraints):
                warnings.warn(
                    f"{self.label}: entity.variables.{variable.name}: its {side} bound "
                    f"{getattr(variable, side)} cuts K (the constraints hold beyond it); K is "
                    "clipped to the variables' box",
                    stacklevel=2,
                )
        if constraints:
            try:
                keys = {p.name: f"entity.variables.{p.name}" for p in variables}
                domain = decompose(sweep.parameters, constraints, implicit, keys)
            except DomainError as exc:
                raise self.fail(exc.key, exc.problem) from None
            sweep = replace(sweep, parameters=domain.parameters, domain=domain)
        try:
            sweep.check()
        except MapError as exc:
            raise self.located(sweep, exc, entity_key, motion_keys) from None
        return sweep

    def machining(self) -> Machining:
        """A cutter moved by one G-code program, through an optional stock."""
        raw = self.raw
        if not isinstance(raw.entity, RawCutter):
            raise self.fail("entity", 'a G-code program or a stock needs type = "cutter"')
        for key, given in (("parameters", raw.parameters), ("constraints", raw.constraints)):
            if given:
                raise self.fail(key, "a machining job takes its motion from the G-code alone")
        if raw.robot is not None:
            raise self.fail("robot", "a machining job moves a cutter, not a robot")
        if len(raw.motions) != 1 or not isinstance(raw.motions[0], RawGcode):
            raise self.fail("motions", 'a cutter moves by exactly one type = "gcode" motion')
        entity, motion = raw.entity, raw.motions[0]
        sizes = {
            key: float(self.constant(getattr(entity, key), f"entity.{key}"))
            for key in ("diameter", "length", "corner_radius", "angle")
        }
        try:
            cutter = Cutter(entity.shape, **sizes)
        except SpecError as exc:  # its keys are cutter.*, the spec's entity.*
            raise SpecError(f"{self.label}: entity{str(exc).removeprefix('cutter')}") from None
        start = None
        if motion.start is not None:
            start = _three(
                float(self.constant(v, f"motions[0].start[{i}]"))
                for i, v in enumerate(motion.start)
            )
        pivot = float(self.constant(motion.pivot_length, "motions[0].pivot_length"))
        if not 0 <= pivot <= 1e6:
            raise self.fail("motions[0].pivot_length", f"must be in [0, 1e6] mm, got {pivot:g}")
        try:
            program = read_gcode(
                self.relative(motion.file), strict=motion.strict, start=start, pivot=pivot
            )
        except SpecError as exc:
            raise self.fail("motions[0].file", str(exc)) from None
        for warning in program.warnings:
            warnings.warn(f"{self.label}: motions[0].file: {warning}", stacklevel=2)
        return Machining(
            name=raw.name,
            cutter=cutter,
            program=program,
            stock=self.stock(raw.stock) if raw.stock is not None else None,
            description=raw.description,
            source=self.label,
        )

    def mesh_sweep(self, entity: RawMesh) -> MeshSweep:
        """A closed triangle mesh (the spec's ``entity``) moved by one rigid motion of one
        parameter, or along keyframes (swept.polyhedral)."""
        raw = self.raw
        if raw.robot is not None:
            raise self.fail("robot", "a mesh entity is moved by [[motions]], not a robot")
        if raw.constraints:
            raise self.fail("constraints", f"a mesh sweep takes no constraints; {SUPPORTED}")
        scale = float(self.constant(entity.scale, "entity.scale"))
        if not scale > 0:
            raise self.fail("entity.scale", f"must be positive, got {scale:g}")
        mesh = read_solid_mesh(
            self.relative(entity.file), f"{self.label}: entity.file", scale, entity.repair
        )
        common = {
            "name": raw.name,
            "mesh": mesh,
            "file": entity.file,
            "description": raw.description,
            "source": self.label,
            "scale": scale,
            "repaired": entity.repair,
        }
        if not raw.motions:
            raise self.fail("motions", f"no [[motions]]; {SUPPORTED}")
        keyframes = [m for m in raw.motions if isinstance(m, RawKeyframes)]
        if keyframes:
            if len(raw.motions) > 1:
                raise self.fail(
                    "motions", f'type = "keyframes" must be the only motion; {SUPPORTED}'
                )
            if raw.parameters:
                raise self.fail(
                    "parameters", "keyframes take no [parameters]: the file is the motion"
                )
            key = "motions[0].file"
            segments = keyframe_segments(self.relative(keyframes[0].file), key, self.fail)
            return MeshSweep.of_mesh(
                segments=segments, motion="keyframes", keyframes=keyframes[0].file, **common
            )
        parameters = self.bounded(raw.parameters, "parameters")
        if len(parameters) != 1:
            names = ", ".join(p.name for p in parameters) or "none"
            raise self.fail(
                "parameters",
                f"{len(parameters)} motion parameters ({names}); a mesh sweep takes one: "
                f"{SUPPORTED}",
            )
        self.parameters_ = parameters
        keys = [f"motions[{i}]" for i in range(len(raw.motions))]
        motions = [self.motion(m, key) for m, key in zip(raw.motions, keys)]
        segments, kind, notes = parametric_segments(motions, keys, parameters[0], self.fail)
        parameter = (parameters[0].name, *parameters[0].bounds)
        return MeshSweep.of_mesh(
            segments=segments, motion=kind, parameter=parameter, notes=notes, **common
        )

    def arm_sweep(self, robot: RawRobot) -> MeshSweep:
        """A serial arm's link meshes (and base) swept along a joint trajectory CSV: its
        joints linear between rows, sub-sampled into screws (swept.polyhedral.trajectory)."""
        raw = self.raw
        if robot.links is not None and robot.trajectory is None and raw.parameters:
            return self.arm_workspace(robot, robot.links)
        if robot.links is None or robot.trajectory is None:
            first = "links" if robot.links is not None else next(iter(_arm_keys(robot)))
            raise self.fail(
                f"robot.{first}",
                "an arm's link meshes are swept along a joint trajectory or over joint ranges: "
                "give robot.links (one mesh per dh row) and robot.trajectory (a CSV of t and "
                "the joints) or the joints' ranges in [parameters]",
            )
        for key, given in (
            ("parameters", raw.parameters),
            ("constraints", raw.constraints),
            ("motions", raw.motions),
        ):
            if given:
                raise self.fail(key, "an arm along a trajectory takes none: the file is the motion")
        scale = self.arm_scale(robot, robot.links, "an arm along a trajectory")
        joints = self.joint_names(robot)
        try:
            table = read_joint_table(self.relative(robot.trajectory), joints)
        except SpecError as exc:
            raise self.fail("robot.trajectory", str(exc)) from None
        symbols = []
        for name in joints:
            self.claim(name, "robot.trajectory")
            symbols.append(self.names.setdefault(name, sp.Symbol(name, real=True)))
        _, rows = self.robot(robot, set(symbols))
        links = self.arm_links(robot, robot.links, scale)
        arm = ArmTrajectory(
            robot.trajectory, table, Chain(tuple(rows[::-1]), tuple(symbols)), links
        )
        return MeshSweep.of_arm(
            raw.name,
            arm,
            DEFAULT_TOLERANCE,
            description=raw.description,
            source=self.label,
            scale=scale,
            repaired=robot.repair,
        )

    def arm_scale(self, robot: RawRobot, links: list[str], what: str) -> float:
        """The checks an arm of link meshes (``links``, its robot.links) shares in both forms
        (no tool, one link per dh row, a positive scale); its scale. ``what`` names the form
        in the errors."""
        if any(float(self.constant(v, f"robot.tool[{i}]")) for i, v in enumerate(robot.tool)):
            raise self.fail("robot.tool", f"{what} sweeps its links, not a tool")
        if len(links) != len(robot.dh):
            raise self.fail(
                "robot.links",
                f"{len(links)} link meshes for {len(robot.dh)} dh rows; give one per row "
                "(link i rides the frame after rows 1..i)",
            )
        scale = float(self.constant(robot.scale, "robot.scale"))
        if not scale > 0:
            raise self.fail("robot.scale", f"must be positive, got {scale:g}")
        return scale

    def arm_links(self, robot: RawRobot, links: list[str], scale: float) -> tuple[Link, ...]:
        """The link meshes ``links`` (and the base, frame 0, first), each in its DH frame."""
        files = [(f"robot.links[{i}]", f, i + 1) for i, f in enumerate(links)]
        if robot.base is not None:
            files.insert(0, ("robot.base", robot.base, 0))
        return tuple(
            Link(
                Path(name).stem,
                name,
                read_solid_mesh(self.relative(name), f"{self.label}: {key}", scale, robot.repair),
                frame,
            )
            for key, name, frame in files
        )

    def arm_workspace(self, robot: RawRobot, links: list[str]) -> MeshSweep:
        """A serial arm's link meshes ``links`` (and base) over the box of its joints' ranges
        (swept.polyhedral.workspace): each row's joint must enter theta and d affinely."""
        raw = self.raw
        for key, given in (("constraints", raw.constraints), ("motions", raw.motions)):
            if given:
                raise self.fail(key, "an arm over joint ranges takes none: the box is the motion")
        scale = self.arm_scale(robot, links, "an arm over joint ranges")
        joints = self.joint_names(robot)
        for name in raw.parameters:
            if name not in joints:
                raise self.fail(
                    f"parameters.{name}",
                    "is no joint variable of robot.dh (the names its rows use: "
                    f"{', '.join(joints)})",
                )
        missing = [name for name in joints if name not in raw.parameters]
        if missing:
            raise self.fail(
                "parameters",
                f"no range for the joint {missing[0]!r} of robot.dh; give "
                f'{missing[0]} = ["lower", "upper"] (or make it a constant)',
            )
        parameters = self.parameters_ = self.bounded(raw.parameters, "parameters")
        symbols = {p.symbol: p for p in parameters}
        _, rows = self.robot(robot, set(symbols))
        rows = rows[::-1]
        ranges: list[JointRange] = []
        owner: dict[sp.Symbol, int] = {}
        for i, joint in enumerate(rows):
            ranges.append(self.joint_range(i, joint, symbols, owner))
        # one variable per row, a placeholder for a fixed one: joint values go by row
        by_row = [sp.Dummy(f"fixed{i}") for i in range(len(rows))]
        for symbol, i in owner.items():
            by_row[i] = symbol
        chain = Chain(tuple(rows), tuple(by_row))
        workspace = ArmWorkspace(
            self.label, chain, tuple(ranges), self.arm_links(robot, links, scale)
        )
        if not workspace.moving:
            raise self.fail("parameters", "no joint moves over its range: the arm is still")
        return MeshSweep.of_workspace(
            raw.name,
            workspace,
            description=raw.description,
            source=self.label,
            scale=scale,
            repaired=robot.repair,
        )

    def joint_range(
        self,
        i: int,
        joint: DHJoint,
        symbols: dict[sp.Symbol, Parameter],
        owner: dict[sp.Symbol, int],
    ) -> JointRange:
        """Row i's joint: its variable and range, the rates of theta and d in it (affine),
        a and the largest |d| over the range."""
        key = f"robot.dh[{i}]"
        used = [
            s
            for s in symbols
            if any(s in getattr(joint, f).free_symbols for f in ("theta", "d", "a", "alpha"))
        ]
        a = float(joint.a) if not joint.a.free_symbols else None
        if not used:
            d = float(joint.d)
            return JointRange(None, 0.0, 0.0, 0.0, 0.0, float(joint.a), abs(d))
        (symbol,) = used
        if symbol in owner:
            raise self.fail(
                key,
                f"the joint {symbol} also moves robot.dh[{owner[symbol]}]; over ranges each "
                "joint moves one row",
            )
        owner[symbol] = i
        for field_name in ("a", "alpha"):
            if symbol in getattr(joint, field_name).free_symbols:
                raise self.fail(
                    f"{key}.{field_name}",
                    f"the joint {symbol} moves a or alpha; over ranges a joint turns theta or "
                    "slides d (affinely) only",
                )
        rates = []
        for field_name in ("theta", "d"):
            expr = getattr(joint, field_name)
            rate = sp.diff(expr, symbol)
            if rate.free_symbols:
                raise self.fail(
                    f"{key}.{field_name}",
                    f"{expr} is not affine in the joint {symbol} (its rate {rate} varies); over "
                    "ranges a row moves by one screw",
                )
            rates.append(float(rate))
        parameter = symbols[symbol]
        lower, upper = (float(v) for v in parameter.bounds)
        d_ends = [float(joint.d.subs(symbol, v)) for v in (lower, upper)]
        assert a is not None
        return JointRange(str(symbol), lower, upper, rates[0], rates[1], a, max(map(abs, d_ends)))

    def joint_names(self, robot: RawRobot) -> list[str]:
        """The names the dh rows use that are not constants or built-ins: the joint
        variables, which the trajectory's header must name (in the rows' order)."""
        found: list[str] = []
        for row in robot.dh:
            for value in (row.theta, row.d, row.a, row.alpha):
                if not isinstance(value, str):
                    continue
                try:
                    tree = ast.parse(value.strip(), mode="eval")
                except SyntaxError:
                    continue  # the expression's own parse says what is wrong
                for node in ast.walk(tree):
                    if (
                        isinstance(node, ast.Name)
                        and node.id not in self.names
                        and node.id not in BUILTIN_NAMES
                        and node.id not in FUNCTIONS
                        and node.id not in found
                    ):
                        found.append(node.id)
        if not found:
            raise self.fail("robot.dh", "no joint variable: the arm does not move")
        return found

    def relative(self, name: str) -> Path:
        """A file the spec names, relative to the spec file's folder."""
        base = Path(self.label).parent if Path(self.label).is_file() else Path(".")
        return base / name

    def stock(self, raw: RawStock) -> Stock:
        if (raw.box is None) == (raw.file is None):
            raise self.fail(
                "stock", "give exactly one of box = [[x0, y0, z0], [x1, y1, z1]] or file"
            )
        if raw.box is not None:
            lower, upper = (
                _three(float(self.constant(v, f"stock.box[{j}][{i}]")) for i, v in enumerate(c))
                for j, c in enumerate(raw.box)
            )
            if not all(a < b for a, b in zip(lower, upper)):
                raise self.fail(
                    "stock.box", f"the lower corner {lower} must be below {upper} on every axis"
                )
            return Stock(lower=lower, upper=upper)
        assert raw.file is not None  # exactly one of box, file: checked above
        scale = float(self.constant(raw.scale, "stock.scale"))
        if not scale > 0:
            raise self.fail("stock.scale", f"must be positive, got {scale:g}")
        mesh = read_solid_mesh(self.relative(raw.file), f"{self.label}: stock.file", scale)
        return Stock(solid=mesh, source=raw.file)

    def located(
        self, sweep: Sweep, error: MapError, entity_key: str, motion_keys: list[str]
    ) -> SpecError:
        """The error of a map that failed its numeric check, naming the first part (the
        entity, then each motion in order) that is itself bad at the failing parameters."""
        phi = sweep.domain.substitution if sweep.domain is not None else {}
        point = list(sweep.entity.position)
        parts = [(f"{entity_key}[{i}]", "the point", [c]) for i, c in enumerate(point)]
        if entity_key == "entity.variables":
            parts = [(entity_key, "the point", point)]
        for key, motion in zip(motion_keys, sweep.motions):
            rotation, translation = motion.rigid()
            parts.append((key, "the motion", [*rotation, *translation]))
        for key, what, exprs in parts:
            exprs = [sp.sympify(e).xreplace(phi) for e in exprs]
            with np.errstate(all="ignore"):
                values = vectorise(exprs, sweep.symbols)(error.q[None])[0]
            if not (np.abs(values) <= MAX_MAGNITUDE).all():
                return self.fail(key, f"{what} {error.problem} at {error.at}")
        return self.fail(
            "motions" if motion_keys else entity_key,
            f"the composed map x(q) {error.problem} at {error.at}",
        )

    def bounded(self, table: dict[str, list[Scalar]], section: str) -> list[Parameter]:
        """Parameters (or implicit variables) from ``name = [lower, upper]`` entries."""
        parameters = []
        for name, (lo_text, hi_text) in table.items():
            key = f"{section}.{name}"
            self.claim(name, key)
            lo, hi = self.constant(lo_text, key), self.constant(hi_text, key)
            if float(lo) > float(hi):
                raise self.fail(key, f"lower bound {lo} is above upper bound {hi}")
            if float(lo) == float(hi):
                warnings.warn(
                    f"{self.label}: {key}: equal bounds; {name} is the constant {lo}",
                    stacklevel=2,
                )
                self.names[name] = lo
                continue
            parameter = Parameter(name, lo, hi)
            self.names[name] = parameter.symbol
            parameters.append(parameter)
        return parameters

    def constraint(self, entry: str | list[Scalar], key: str) -> Constraint:
        """``"f <= c"`` (and the other forms of :func:`parse_inequality`) or ``[f, lo, hi]``."""
        where = f"{self.label}: {key}"
        if isinstance(entry, str):
            f, lower, upper = parse_inequality(entry, self.names, where)
            lower, upper = (v if v is None else self.real(v, entry, key) for v in (lower, upper))
        else:
            f = self.expr(entry[0], f"{key}[0]")
            lower, upper = (self.constant(entry[i], f"{key}[{i}]") for i in (1, 2))
        if not f.free_symbols:
            raise self.fail(key, "the constrained expression depends on no variable")
        return Constraint(f, lower, upper, key)

    def motion(self, raw: RawMotion, key: str) -> Motion:
        if isinstance(raw, RawRotation):
            return Rotation(
                self.axis(raw.axis, f"{key}.axis"),
                self.expr(raw.angle, f"{key}.angle"),
                self.triple(raw.origin, f"{key}.origin"),
            )
        if isinstance(raw, RawTranslation):
            return Translation(self.triple(raw.offset, f"{key}.offset"))
        if isinstance(raw, RawScrew):
            return Screw(
                self.axis(raw.axis, f"{key}.axis"),
                self.expr(raw.angle, f"{key}.angle"),
                self.expr(raw.pitch, f"{key}.pitch"),
                self.triple(raw.origin, f"{key}.origin"),
            )
        assert isinstance(raw, RawMatrix), "G-code makes a machining job, keyframes a mesh sweep"
        rows = _three(
            self.triple(row, f"{key}.rotation[{i}]") for i, row in enumerate(raw.rotation)
        )
        motion = MatrixMotion(rows, self.triple(raw.translation, f"{key}.translation"))
        self.check_rotation(motion, f"{key}.rotation")
        return motion

    def axis(self, values: list[Scalar], key: str) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
        axis = self.triple(values, key)
        for c in axis:
            if c.free_symbols:
                raise self.fail(key, "an axis must be constant")
        if all(float(c) == 0 for c in axis):
            raise self.fail(key, "the zero vector is not an axis")
        return axis

    def check_rotation(self, motion: MatrixMotion, key: str) -> None:
        """R must be orthogonal with det +1; checked numerically at sample parameters (as
        arrays: NumPy's NaN where R is undefined, not Python's complex powers)."""
        rotation = sp.Matrix(motion.rotation)
        symbols = tuple(sorted(rotation.free_symbols, key=str))
        bounds = {p.symbol: p.bounds for p in self.parameters_}
        rng = np.random.default_rng(0)
        values = np.array([[rng.uniform(*bounds[s]) for s in symbols] for _ in range(8)])
        with np.errstate(all="ignore"):
            r = vectorise(list(rotation), symbols)(values.reshape(8, len(symbols)))
            r = r.reshape(8, 3, 3)
            error = np.abs(np.swapaxes(r, 1, 2) @ r - np.eye(3)).max(axis=(1, 2))
            det = np.linalg.det(np.nan_to_num(r, nan=0.0, posinf=0.0, neginf=0.0))
        bad = ~((error <= 1e-9) & (det > 0))
        if bad.any():
            k = int(np.argmax(bad))
            at = ", ".join(f"{s} = {v:.4g}" for s, v in zip(symbols, values.reshape(8, -1)[k]))
            raise self.fail(
                key, f"not a rotation (|R^T R - I| = {error[k]:.2g}, det = {det[k]:.3g}) at {at}"
            )

    def robot(
        self, raw: RawRobot, symbols: set[sp.Symbol] | None = None
    ) -> tuple[ParametricEntity, list[DHJoint]]:
        """(tool point, DH joints from the last to the first); ``symbols`` the joint
        variables (the parameters' by default)."""
        joints = []
        if symbols is None:
            symbols = {p.symbol for p in self.parameters_}
        for i, row in enumerate(raw.dh):
            key = f"robot.dh[{i}]"
            joint = DHJoint(
                *(self.expr(getattr(row, f), f"{key}.{f}") for f in ("theta", "d", "a", "alpha"))
            )
            variables = set().union(
                *(e.free_symbols for e in (joint.theta, joint.d, joint.a, joint.alpha))
            )
            if len(variables & symbols) > 1:
                names = ", ".join(sorted(map(str, variables)))
                raise self.fail(key, f"a DH row takes one joint variable, got {names}")
            joints.append(joint)
        tool = ParametricEntity(self.triple(raw.tool, "robot.tool"))
        return tool, joints[::-1]
