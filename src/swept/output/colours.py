"""The one colour map of the outputs, so the interactive view and the picture agree."""

from __future__ import annotations

from typing import Final

import numpy as np

# Okabe-Ito colours: distinct for colour-blind readers and in greyscale.
KIND_COLOURS: Final[dict[str, str]] = {
    "face": "#0072B2",  # blue
    "interior": "#D55E00",  # vermillion
    "mixed": "#009E73",  # bluish green
}
# The solid's faces by role (swept.output.shells), in the same palette.
ROLE_COLOURS: Final[dict[str, str]] = {
    "outer": "#56B4E9",  # sky blue
    "void": "#E69F00",  # orange
    "section": "#999999",  # grey: the cut, as a drawing's section
}
ROLE_LABELS: Final[dict[str, str]] = {
    "outer": "outer boundary",
    "void": "void boundary",
    "section": "section (cut away to show the voids)",
}
# Opacity of strata that lie off the true boundary (on_boundary == "none").
DIMMED_OPACITY: Final = 0.2


def kind_colour(kind: str) -> str:
    """The hex colour of a stratum kind; a clear error for a kind the map does not know."""
    try:
        return KIND_COLOURS[kind]
    except KeyError:
        known = ", ".join(KIND_COLOURS)
        raise ValueError(f"unknown stratum kind {kind!r} (expected one of {known})") from None


def hex_to_rgb(colour: str) -> np.ndarray:
    """``"#rrggbb"`` as RGB floats in [0, 1]."""
    return np.array([int(colour[i : i + 2], 16) for i in (1, 3, 5)], dtype=float) / 255.0
