"""Built-in example specs (package data): the papers' examples and analytic test cases."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import tomllib

DEFAULT = "paper-rotated-surface"


def names() -> list[str]:
    """Names of the built-in examples, sorted."""
    return sorted(p.name[: -len(".toml")] for p in _folder().iterdir() if p.name.endswith(".toml"))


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
