"""Make the examples gallery: docs/gallery.md and its pictures, and docs/demo.png.

Each example is solved as ``swept run NAME`` solves it and saved into a scratch folder; its
view.png (scaled to GALLERY_SIZE) goes to docs/gallery/NAME.png and its summary, as the run
prints it (less the timings, which depend on the machine), to the page. The default
example's view.png, at full size, is docs/demo.png (the README's picture). Run:
``python docs/make_gallery.py`` (the examples of GALLERY, a few minutes) or
``python docs/make_gallery.py NAME ...`` to redo some of them.
"""

from __future__ import annotations

import argparse
import re
import shutil
import sys
import tempfile
from pathlib import Path

from PIL import Image  # a dependency of matplotlib

import swept
from swept import examples

DOCS = Path(__file__).resolve().parent
GALLERY_SIZE = (600, 450)
# the built-in examples that run in under a minute, one of each kind of entity and motion
GALLERY = (
    "paper-rotated-surface",
    "torus",
    "capsule",
    "cube-edge-rotation",
    "triangle-revolved",
    "screw-disk",
    "implicit-hollow-ball",
    "implicit-cut-ball",
    "implicit-cone-slide",
    "implicit-cylinder-rotated",
    "mesh-bracket",
    "machining-pocket",
)
SECTION = re.compile(r"^## (?P<name>\S+)\n.*?(?=^## |\Z)", re.S | re.M)
HEAD = """# Examples gallery

The built-in examples (`swept examples` lists them all), each as `swept run NAME` draws and
summarises it: view.png and the summary it prints (less its timings). Made by
[make_gallery.py](make_gallery.py): `python docs/make_gallery.py [NAME ...]`.

"""


def section(name: str, folder: Path) -> str:
    """The page's section for one example, solved and saved into ``folder``."""
    result = swept.solve(swept.load(name))
    result.save(folder / name)
    picture = Image.open(folder / name / "view.png")
    if name == examples.DEFAULT:
        shutil.copyfile(folder / name / "view.png", DOCS / "demo.png")
    picture.thumbnail(GALLERY_SIZE)
    picture.save(DOCS / "gallery" / f"{name}.png", optimize=True)
    summary = [line for line in str(result).splitlines() if not line.startswith("timings:")]
    notes = [f"note: {note}" for note in result.notes]
    return (
        f"## {name}\n\n{examples.description(name)}\n\n![{name}](gallery/{name}.png)\n\n"
        "```text\n" + "\n".join(summary + notes) + "\n```\n\n"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", help="examples to redo (default: all of GALLERY)")
    names = parser.parse_args(argv).names or list(GALLERY)
    unknown = [name for name in names if name not in GALLERY]
    if unknown:
        print(f"not in GALLERY: {', '.join(unknown)}", file=sys.stderr)
        return 2
    page = DOCS / "gallery.md"
    kept = {m["name"]: m[0] for m in SECTION.finditer(page.read_text())} if page.exists() else {}
    (DOCS / "gallery").mkdir(exist_ok=True)
    with tempfile.TemporaryDirectory() as folder:
        for name in names:
            print(name, file=sys.stderr)
            kept[name] = section(name, Path(folder))
    page.write_text(HEAD + "".join(kept[name] for name in GALLERY if name in kept).rstrip() + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
