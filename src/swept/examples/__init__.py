"""Built-in example specs (package data): the papers' examples and analytic test cases."""

from __future__ import annotations

import tomllib
from importlib import resources
from pathlib import Path

DEFAULT = "paper-rotated-surface"


KINDS = {"cutter": "machining", "mesh": "mesh"}  # entity type -> kind; "sweep" otherwise


def names(kind: str | None = None) -> list[str]:
    """Names of the built-in examples, sorted; ``kind`` "sweep", "machining" (a cutter
    along G-code) or "mesh" (triangle meshes moved by screws: a part, or an arm's links
    along a joint trajectory or over joint ranges) keeps those of that kind."""
    every = sorted(p.name[: -len(".toml")] for p in _folder().iterdir() if p.name.endswith(".toml"))
    if kind is None:
        return every
    return [name for name in every if _kind(name) == kind]


def _kind(name: str) -> str:
    """The example's kind: by its entity's type, "mesh" for an arm's links along a joint
    trajectory, "sweep" otherwise."""
    spec = path(name)
    data = tomllib.loads(spec.read_text(encoding="utf-8")) if spec else {}
    entity, robot = data.get("entity"), data.get("robot")
    if isinstance(robot, dict) and ("trajectory" in robot or "links" in robot):
        return "mesh"
    kind = entity.get("type") if isinstance(entity, dict) else None
    return KINDS.get(kind, "sweep") if isinstance(kind, str) else "sweep"


def path(name: str) -> Path | None:
    """The spec file of a built-in example, or None if there is none by that name."""
    if name not in names():
        return None
    candidate = _folder() / f"{name}.toml"
    return Path(str(candidate)) if candidate.is_file() else None


def description(name: str) -> str:
    spec = path(name)
    return tomllib.loads(spec.read_text(encoding="utf-8")).get("description", "") if spec else ""


def _folder():
    return resources.files(__name__)
