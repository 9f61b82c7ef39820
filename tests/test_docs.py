"""The docs a user reads match the code: the gallery holds what its script makes, and every
relative link in the README and docs/ names a file that is there."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

from swept import examples

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
LINK = re.compile(r"\]\((?!https?://|#)([^)#\s]+)")


def gallery_names() -> tuple[str, ...]:
    spec = importlib.util.spec_from_file_location("make_gallery", ROOT / "docs/make_gallery.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.GALLERY


def test_the_gallery_shows_each_of_its_examples_with_its_picture():
    names = gallery_names()
    assert set(names) <= set(examples.names()) and examples.DEFAULT in names
    page = (ROOT / "docs/gallery.md").read_text(encoding="utf-8")
    assert re.findall(r"^## (\S+)$", page, re.M) == list(names)
    for name in names:
        assert (ROOT / "docs/gallery" / f"{name}.png").is_file()
        assert examples.description(name) in page


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_every_relative_link_names_a_file(page):
    missing = [
        link
        for link in LINK.findall(page.read_text(encoding="utf-8"))
        if not (page.parent / link).exists()
    ]
    assert not missing, f"{page.name} links to {missing}"
