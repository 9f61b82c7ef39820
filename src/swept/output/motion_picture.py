"""The picture of ``swept motion``: the entity at a few poses, trajectories of sample points,
the screw axis with its direction, labelled axes at one scale."""

from __future__ import annotations

import io
from dataclasses import dataclass

import numpy as np

from swept.mplconfig import private_config
from swept.sde.flow import trajectories
from swept.sde.normal_form import ScrewForm

SECTIONS = (0.0, 0.25, 0.5, 0.75, 1.0)  # the times of the entity's drawn poses
TRACKS = 24
FLOOR = 0.15  # no axis shorter than this share of the longest (a flat box would be a sliver)
MARGIN = 0.05
UNITS_NOTE = "lengths in the units of the spec or CSV; t, the motion's time, from 0 to 1"


def default_points(dim: int) -> np.ndarray:
    """A small grid about the origin, for motions that come without an object: the points
    of a 3 x ... x 3 grid (``dim`` axes), row-major."""
    axis = np.linspace(-0.5, 0.5, 3)
    return np.stack(np.meshgrid(*[axis] * dim, indexing="ij"), -1).reshape(-1, dim)


@dataclass(frozen=True)
class AxisLine:
    """What the picture draws for a screw: the segment of its axis across the box (a
    translation: the line of its direction through the box centre), the unit direction
    (the rotation's, right-handed; a translation's), and a label."""

    segment: np.ndarray  # (2, dim)
    direction: np.ndarray  # (dim,)
    label: str


def axis_line(screw: ScrewForm, lo: np.ndarray, hi: np.ndarray) -> AxisLine | None:
    """The screw axis within the box [lo, hi] (a translation: its direction's line through
    the box centre); where the line misses the box, its stretch nearest the box centre, as
    long as the box's diagonal. None for the identity and a planar rotation (whose axis is
    the point :attr:`ScrewForm.axis_point`)."""
    if screw.axis_direction is None or (screw.dim == 2 and screw.kind == "rotation"):
        return None
    assert screw.axis_point is not None  # a ScrewForm has both or (the identity) neither
    u = np.asarray(screw.axis_direction, dtype=float)
    centre = (lo + hi) / 2
    base = centre if screw.kind == "translation" else np.asarray(screw.axis_point, dtype=float)
    base = base + ((centre - base) @ u) * u  # the line's point nearest the box centre
    inside = np.abs(u) > 1e-12
    with np.errstate(divide="ignore", invalid="ignore"):
        ends = np.sort(np.stack([(lo - base) / u, (hi - base) / u]), axis=0)[:, inside]
    first, last = float(ends[0].max(initial=-np.inf)), float(ends[1].min(initial=np.inf))
    misses = np.any(~inside & ((base < lo) | (base > hi)))
    if misses or not first < last:
        half = float(np.linalg.norm(hi - lo)) / 2
        first, last = -half, half
    segment = base + np.outer([first, last], u)
    along = _coordinates(u)
    if screw.kind == "translation":
        label = f"translation, direction ({along})"
    else:
        through = _coordinates(screw.axis_point)
        label = f"screw axis through ({through}), along ({along})"
        if screw.kind == "twist":
            label += f", pitch {screw.pitch:.3g}"
    return AxisLine(segment, u, label)


def _coordinates(x: np.ndarray) -> str:
    """``1, 0, -2.5``: three significant digits, no ``-0`` for a rounding error's sign."""
    return ", ".join(f"{c:.3g}" for c in np.round(np.asarray(x, dtype=float), 12) + 0.0)


def equal_limits(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi): the limits of a box about ``points`` (n, dim) drawn at one scale on all
    axes: each axis at least :data:`FLOOR` of the longest, a margin around (a unit box
    about a single point)."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    longest = float((hi - lo).max())
    single = longest <= 1e-9 * (1.0 + float(np.abs(points).max()))
    floor = 1.0 if single else FLOOR * longest  # one point: a unit box about it
    extent = np.maximum(hi - lo, floor) * (1 + 2 * MARGIN)
    centre = (lo + hi) / 2
    return centre - extent / 2, centre + extent / 2


def _pose_parts(moved: np.ndarray, shape: tuple[int, ...] | None) -> list[np.ndarray]:
    """The entity at one pose as grids to draw: the (a, b, dim) surface of two parameters,
    the six faces of a grid of three, the (a, 1, dim) curve of one; [] for a bare cloud."""
    if shape is None or int(np.prod(shape)) != len(moved) or not 1 <= len(shape) <= 3:
        return []
    grid = moved.reshape(*shape, moved.shape[-1])
    if len(shape) == 1:
        return [grid[:, None]]
    if len(shape) == 2:
        return [grid]
    faces = [np.take(grid, end, axis=axis) for axis in range(3) for end in (0, -1)]
    return [face for face in faces if _is_sheet(face)]


def _is_sheet(face: np.ndarray) -> bool:
    """Whether a face of the grid spans a surface (not a point or a curve: a ball's r = 0)."""
    flat = face.reshape(-1, face.shape[-1])
    size = np.linalg.svd(flat - flat.mean(axis=0), compute_uv=False)
    return len(size) >= 2 and size[1] > 1e-9 * max(float(size[0]), 1e-300)


def motion_figure(entry, points: np.ndarray | None, title: str, shape=None):
    """The matplotlib Figure (on an Agg canvas of its own: the user's backend is left as it
    is) for one analysed motion (a MotionEntry); ``points`` of the entity, ``shape`` the
    grid they come in (parameters' counts, row-major), or None for a bare cloud."""
    private_config()
    from matplotlib import colormaps
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator
    from mpl_toolkits.mplot3d import Axes3D

    motion = entry.motion
    dim = motion.dim
    if points is None:
        points, shape = default_points(dim), (3,) * dim
    points = np.asarray(points, dtype=float)
    rng = np.random.default_rng(0)
    tracked = points if len(points) <= TRACKS else points[rng.choice(len(points), TRACKS, False)]
    paths = trajectories(entry.field, tracked, 101).positions
    sections = motion.apply(points, np.array(SECTIONS))
    everything = np.concatenate([paths.reshape(-1, dim), sections.reshape(-1, dim)])
    lo, hi = equal_limits(everything)
    screws = [entry.screw] if entry.screw is not None else [s for _, s in entry.instantaneous]
    lines = [line.segment for s in screws if (line := axis_line(s, lo, hi)) is not None]
    centres = [s.axis_point[None] for s in screws if s.dim == 2 and s.kind == "rotation"]
    extra = np.concatenate([np.empty((0, dim)), *lines, *centres])
    if np.any((extra < lo) | (extra > hi)):  # an axis that misses the box, a centre off it
        lo, hi = equal_limits(np.concatenate([everything, extra, [lo, hi]]))
    fig = Figure(figsize=(8, 7), dpi=110)
    FigureCanvasAgg(fig)
    box = (0.02, 0.06, 0.96, 0.86) if dim == 3 else (0.1, 0.1, 0.86, 0.8)
    ax = fig.add_axes(box, projection="3d" if dim == 3 else None)
    if isinstance(ax, Axes3D):
        ax.computed_zorder = False  # drawn in order: the axis over the copies
    for k in range(paths.shape[1]):
        ax.plot(*paths[:, k].T, color="0.6", lw=0.6, zorder=1)
    colours = colormaps["viridis"](np.linspace(0, 0.9, len(SECTIONS)))
    for t, section, colour in zip(SECTIONS, sections, colours, strict=True):
        _draw_pose(ax, section, shape, colour, f"entity at t = {t:g}")
    for i, screw in enumerate(screws):
        _draw_axis(ax, screw, lo, hi, whole=entry.screw is not None, first=i == 0)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    if isinstance(ax, Axes3D):
        ax.set_zlim(lo[2], hi[2])
        ax.set_zlabel("z")
        ax.set_box_aspect(hi - lo)  # one scale on all three axes
        for axis, extent in zip((ax.xaxis, ax.yaxis, ax.zaxis), hi - lo, strict=True):
            bins = max(2, round(8 * extent / float((hi - lo).max())))  # short axes: few ticks
            axis.set_major_locator(MaxNLocator(nbins=bins))
    else:
        ax.set_aspect("equal")
    fig.suptitle(title, fontsize=10)
    fig.text(0.5, 0.015, f"{UNITS_NOTE}; grey: paths of points", ha="center", fontsize=7.5)
    ax.legend(fontsize=7, loc="upper left", framealpha=0.85)
    return fig


def _draw_pose(ax, moved: np.ndarray, shape, colour, label: str) -> None:
    """One faded copy of the entity: its surface with its outline, a solid's faces, a curve,
    or its points where it has no grid."""
    parts = _pose_parts(moved, shape)
    fill = (*colour[:3], 0.2 if len(parts) == 1 else 0.12)
    if not parts:
        ax.scatter(*moved.T, s=5, color=colour, alpha=0.6, label=label, zorder=2)
        return
    if parts[0].shape[1] == 1:  # a curve
        ax.plot(*parts[0][:, 0].T, color=colour, lw=1.4, label=label, zorder=2)
        return
    for i, part in enumerate(parts):
        edge = np.concatenate([part[0], part[1:, -1], part[-1, -2::-1], part[-2::-1, 0]])
        if len(parts) == 1:  # a surface: its outline too (a solid's would clutter it)
            ax.plot(*edge.T, color=colour, lw=1.0, alpha=0.9, label=label, zorder=2)
        named = label if len(parts) > 1 and i == 0 else None
        if moved.shape[-1] == 3:
            xyz = np.moveaxis(part, -1, 0)
            ax.plot_surface(*xyz, color=fill, shade=False, lw=0, zorder=2, label=named)
        else:
            ax.fill(*edge.T, color=fill, lw=0, label=named)


def _draw_axis(ax, screw: ScrewForm, lo, hi, *, whole: bool, first: bool) -> None:
    """The screw axis and an arrow along its direction (instantaneous axes thinner, no
    arrow); a planar rotation's centre as a cross, its sense in the label."""
    line = axis_line(screw, lo, hi)
    colour, width = "crimson", 1.8 if whole else 0.7
    if line is not None:
        label = line.label if whole else ("instantaneous screw axes" if first else None)
        ax.plot(*line.segment.T, color=colour, lw=width, label=label, zorder=4)
        if whole:
            length = 0.2 * float(np.linalg.norm(hi - lo))
            tip = line.segment[1] - 0.05 * (line.segment[1] - line.segment[0])
            start = tip - length * line.direction
            arrow: dict[str, float | str]
            if len(lo) == 3:
                arrow = {"arrow_length_ratio": 0.3, "lw": 2.2}
            else:
                arrow = {"angles": "xy", "scale_units": "xy", "scale": 1, "width": 0.006}
            ax.quiver(*start, *(length * line.direction), color=colour, zorder=5, **arrow)
    elif screw.dim == 2 and screw.kind == "rotation":
        assert screw.axis_point is not None and screw.axis_direction is not None  # a rotation's
        sense = "counter-clockwise" if screw.axis_direction[-1] > 0 else "clockwise"
        where = _coordinates(screw.axis_point)
        label = f"rotation centre ({where}), {sense}" if whole else None
        label = label or ("instantaneous rotation centres" if first else None)
        ax.scatter(*screw.axis_point, marker="x", s=60, color=colour, label=label, zorder=4)


def motion_png(entry, points: np.ndarray | None, title: str, shape=None) -> bytes:
    """PNG bytes of :func:`motion_figure`."""
    fig = motion_figure(entry, points, title, shape)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    return buffer.getvalue()
