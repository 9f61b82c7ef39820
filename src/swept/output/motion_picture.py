"""The picture of ``swept motion``: trajectories of sample points, the screw axis, t-sections."""

from __future__ import annotations

import io

import numpy as np

from swept.mplconfig import private_config
from swept.sde.flow import trajectories
from swept.sde.normal_form import ScrewForm

SECTIONS = (0.0, 0.25, 0.5, 0.75, 1.0)
TRACKS = 24


def default_points(dim: int) -> np.ndarray:
    """A small grid about the origin, for motions that come without an object."""
    axis = np.linspace(-0.5, 0.5, 3)
    return np.stack(np.meshgrid(*[axis] * dim, indexing="ij"), -1).reshape(-1, dim)


def _axis_segment(screw: ScrewForm, lo: np.ndarray, hi: np.ndarray) -> np.ndarray | None:
    """The screw axis (a translation: its direction through the box centre) across the box."""
    if screw.axis_direction is None or (screw.dim == 2 and screw.kind == "rotation"):
        return None
    centre, half = (lo + hi) / 2, float(np.linalg.norm(hi - lo)) / 2 + 1e-9
    base = centre if screw.kind == "translation" else screw.axis_point
    s = (centre - base) @ screw.axis_direction
    return base + np.outer([s - half, s + half], screw.axis_direction)


def motion_png(entry, points: np.ndarray | None, title: str) -> bytes:
    """PNG bytes of the picture for one analysed motion (a MotionEntry), drawn on an Agg
    canvas of its own: the user's matplotlib backend is left as it is."""
    private_config()
    from matplotlib import colormaps
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    motion = entry.motion
    dim = motion.dim
    points = default_points(dim) if points is None else np.asarray(points, dtype=float)
    rng = np.random.default_rng(0)
    tracked = points if len(points) <= TRACKS else points[rng.choice(len(points), TRACKS, False)]
    paths = trajectories(entry.field, tracked, 101).positions
    sections = motion.apply(points, np.array(SECTIONS))
    everything = np.concatenate([paths.reshape(-1, dim), sections.reshape(-1, dim)])
    lo, hi = everything.min(axis=0), everything.max(axis=0)
    fig = Figure(figsize=(7, 6), dpi=110)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d" if dim == 3 else None)
    for k in range(paths.shape[1]):
        ax.plot(*paths[:, k].T, color="0.55", lw=0.7)
    colours = colormaps["viridis"](np.linspace(0, 1, len(SECTIONS)))
    for t, section, colour in zip(SECTIONS, sections, colours, strict=True):
        ax.scatter(*section.T, s=4, color=colour, label=f"sigma_t(M), t = {t:g}")
    screws = [entry.screw] if entry.screw is not None else [s for _, s in entry.instantaneous]
    for i, screw in enumerate(screws):
        segment = _axis_segment(screw, lo, hi)
        style = dict(color="crimson", lw=1.6 if entry.screw is not None else 0.8)
        if segment is not None:
            ax.plot(*segment.T, **style, label="screw axis" if i == 0 else None)
        elif dim == 2 and screw.kind == "rotation":
            ax.scatter(*screw.axis_point, marker="x", s=40, **style)
    if dim == 2:
        ax.set_aspect("equal")
    else:
        ax.set_box_aspect(np.maximum(hi - lo, 1e-3 * np.ptp(everything)))
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    return buffer.getvalue()
