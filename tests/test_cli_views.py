"""The built-in examples' view.html: under 2 MB, plotly.js loaded from the folder itself."""

from __future__ import annotations

import re

from plotly.offline import get_plotlyjs

from swept.output.viewer import PLOTLY_SCRIPT
from test_cli import run

CHEAP = ["torus", "capsule", "cube-edge-rotation"]
MAX_PAGE = 2_000_000  # bytes


def test_examples_views_are_small_and_load_plotly_from_their_folder(tmp_path):
    done = run(["run", *CHEAP, "--out", "out"], tmp_path)
    assert done.returncode == 0, done.stderr
    bundle = get_plotlyjs()
    for name in CHEAP:
        folder = tmp_path / "out" / name
        page = folder / "view.html"
        assert page.stat().st_size < MAX_PAGE, f"{name}: view.html is {page.stat().st_size} B"
        text = page.read_text(encoding="utf-8")
        sources = re.findall(r"<script[^>]*\bsrc=\"([^\"]+)\"", text)
        assert sources == [PLOTLY_SCRIPT], f"{name}: scripts {sources}"
        assert (folder / sources[0]).read_text(encoding="utf-8") == bundle
        assert "Plotly.newPlot" in text
        assert f"wrote boundary.stl, view.html, {PLOTLY_SCRIPT}, view.png, report.json" in (
            done.stdout
        )
