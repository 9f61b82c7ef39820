"""Membership in a swept solid: is the point y in x(Q)? (docs/method.md §8)

y is in x(Q) exactly when ``d(y) = min_{q in Q} |x(q) - y|`` is zero: a bounded nonlinear
least-squares problem. It is solved for many points at once, every array holding one row per
(point, start); Python loops run over iterations and stages only.

0. **Reach shell.** A point farther from the sweep's centre c than its proven outer reach,
   or nearer than its inner one (by more than the tolerance), is outside for certain, with
   no solve (:mod:`swept.mesh.reach`: c where the last motions drop out of ``|x - c|``, a
   robot's shoulder; the radii by interval arithmetic). Most of a robot's bounding box
   outside its workspace is rejected here.
1. **Seeds.** x is evaluated on a cell-centred grid of Q (cell centres: no seed sits on a
   degenerate limit such as a ball's rho = 0) whose spacing h_i makes every ``C_i h_i`` about
   equal, ``C_i`` the largest ``|dx/dq_i|``. Each y starts from its nearest node image (scipy
   cKDTree). Every q is within ``h_i / 2`` of a node, so every point of x(Q) is within
   ``cover = sum_i C_i h_i / 2`` of a node image: a y farther than ``cover + tolerance`` from
   all of them is outside with no solve (``C_i`` is the grid maximum times 1.5).
2. **Batched Levenberg-Marquardt** in box-normalised u = (q - q^L) / (q^U - q^L): the step
   solves ``(J^T J + lam (diag J^T J + delta)) du = -J^T r`` with the parameters at a limit
   that the gradient pushes outward held, then is projected onto the box.
3. **More starts** for the points not found inside: among the 32 nearest nodes the 3 farthest
   apart in u (other sheets of a folded map), and 4 uniform random q; then 8 more random q for
   those whose best start still ended within 1e-2 of the diagonal (a near miss: where the
   wrong answers seen in development were, near a robot's base axis with the elbow folded).
4. **scipy.optimize.least_squares(bounds=...)** for the few whose best descent neither
   reached the tolerance nor became stationary within the iteration budget.

x and x_q come from one lambdified function with common subexpressions shared (about 4x
faster than evaluating them apart).

**Axis symmetry.** When the last motion turns about a fixed axis by an angle affine in a
parameter theta used nowhere else (a ``rotation`` motion, or a robot's base DH joint), a
point's distance rho to the axis and height h along it do not depend on theta, and
``|x - y|^2 = (h_x - h_y)^2 + rho_x^2 + rho_y^2 - 2 rho_x rho_y cos(azimuth gap)``. So theta
is solved in closed form: after every evaluation x is turned to y's azimuth (variable
projection). For a full revolution every azimuth is reachable, the problem is exactly the
reduced ``min |(rho, h)(q') - (rho, h)(y)|`` in the other N - 1 parameters, and the seed grid
covers only those, matched in the (rho, h) plane. For a partial one the turn is made only
where it is reachable, and seeds are matched in space.

**Error.** A True is certified: a q with ``|x(q) - y| <= tolerance`` was found. A False from
the reach shell is certified too (no x(q) is that near); any other False means every start
ended farther away, so a wrong False (a point of x(Q) called outside) is the only possible
error. The default tolerance is 1e-6 of the diagonal of x(Q)'s bounding box (taken
from samples of Q with its corners: within 0.1 % on the ground-truth cases). Measured, on
points x(q) for uniform random q in Q: 0 wrong in 5 * 10^5 for each of the capsule, torus,
ball torus, partial revolution, both rotated cubes, helix, hollow ball, a folded
self-overlapping 4-parameter solid and two 3R arms (one folding past its base axis), i.e. a
rate below 6e-6 per sweep (95 %); 2 * 10^4 per sweep in tests/mesh/test_contains.py. On
points more than 1e-3 of the diagonal inside or outside the exact capsule and torus, every
answer right; points 0.5 tolerance off their surfaces are in, 2 tolerances off are out.

**Speed** (2-core machine, loaded): 10^5 points x(q) of a 4-parameter sweep in 0.7-1.2 s;
10^5 points uniform in the bounding box (about half of them outside, each of those needing
all its starts) in 2-6 s for the capsule, helix, hollow ball and rotated cubes, 10-13 s for
the folded solid and the folded arm; building the grid and tree takes 0.1-0.2 s (plus SymPy's
lambdify on first use), the reach shell 0.1-0.5 s. On robots the shell decides most of the
outside: 10^5 bounding-box points of the RRPRR arm 18.5-31x faster than without it (0.97 s
against 30.2 s), of the 3R arm 3.7-5.2x (benchmarks/bench_contains.py, same answers).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np
import sympy as sp
from scipy.optimize import least_squares
from scipy.spatial import cKDTree

from swept.errors import ArgumentError
from swept.frame import complete_frame, rotate
from swept.lambdified import vectorise
from swept.mesh.reach import Shell, reach_shell
from swept.model.motions import DHJoint, Rotation, unit
from swept.model.sweep import Sweep

GRID_NODES = 1 << 16  # seed grid size: x on 65536 q costs milliseconds, matches most y closely
RELATIVE_TOLERANCE = 1e-6  # default tolerance, relative to the bounding-box diagonal of x(Q)
NEIGHBOURS = 32  # nearest grid nodes among which the extra seeds are chosen
EXTRA_NODES = 3  # diversified grid seeds per point still outside after the first descent
RANDOM_STARTS = 4  # uniform random seeds per such point
NEAR = 1e-2  # a point whose best start ends closer than this (x diagonal) gets RETRY_STARTS more
RETRY_STARTS = 8
FIRST_ITERATIONS = 30
MORE_ITERATIONS = 60
STALL = 1e-3  # a descent improving |r|^2 by less than this fraction per step is stationary
COVER_SAFETY = 1.5  # C_i is estimated at the grid nodes; the sup over a cell can be larger


@dataclass(frozen=True)
class AxisSymmetry:
    """The last motion turns x(q) about a fixed axis by ``slope * theta + offset``."""

    index: int  # position of theta in q
    axis: np.ndarray  # unit direction n
    origin: np.ndarray  # a point on the axis
    slope: float
    offset: float
    angles: tuple[float, float]  # reachable angles, lower <= upper

    @property
    def full(self) -> bool:
        """Every azimuth is reachable: the angle range spans a whole turn."""
        return self.angles[1] - self.angles[0] >= 2 * np.pi

    @property
    def frame(self) -> tuple[np.ndarray, np.ndarray]:
        """Two unit vectors e1, e2 completing n to a right-handed frame (the complete
        frame's first two axes turned by pi, as the azimuths here were first measured)."""
        frame = complete_frame(self.axis)
        return -frame[:, 0], -frame[:, 1]

    def invariants(self, x: np.ndarray) -> np.ndarray:
        """(rho, h): distance to the axis and height along it, unchanged by the rotation."""
        v = x - self.origin
        h = v @ self.axis
        rho = np.linalg.norm(v - h[..., None] * self.axis, axis=-1)
        return np.stack([rho, h], -1)

    def azimuth(self, x: np.ndarray) -> np.ndarray:
        e1, e2 = self.frame
        v = x - self.origin
        return np.arctan2(v @ e2, v @ e1)

    def align(
        self, x: np.ndarray, jac: np.ndarray, q: np.ndarray, y: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Turn each x(q) about the axis to y's azimuth, where that angle is reachable.

        That angle minimises |x - y| over theta, because ``|x - y|^2 = (h_x - h_y)^2 +
        rho_x^2 + rho_y^2 - 2 rho_x rho_y cos(gap)``. With alpha the current angle, y's
        azimuth needs ``alpha + (phi_y - phi_x)`` (mod 2 pi). Where that is out of range,
        theta is left to the descent: jumping to the nearer end would be optimal for this
        q but traps it (near the axis, a small change of q flips x's azimuth by pi).
        The turn is a rigid map, so the Jacobian's columns turn with the point.
        """
        lower, upper = self.angles
        current = self.slope * q[:, self.index] + self.offset
        t = np.mod(current + self.azimuth(y) - self.azimuth(x) - lower, 2 * np.pi)
        turn = np.where(t <= upper - lower, lower + t - current, 0.0)
        q = q.copy()
        q[:, self.index] += turn / self.slope
        columns = rotate(np.swapaxes(jac, 1, 2), self.axis, turn)
        x = rotate(x - self.origin, self.axis, turn) + self.origin
        return x, np.swapaxes(columns, 1, 2), q


def axis_symmetry(sweep: Sweep) -> AxisSymmetry | None:
    """The closed-form structure of a last rotation (or base revolute joint), if there is one."""
    if not sweep.motions:
        return None
    last = sweep.motions[-1]
    if isinstance(last, Rotation):
        angle, axis, origin = last.angle, unit(last.axis), sp.Matrix(last.origin)
    elif isinstance(last, DHJoint) and not sp.Matrix([last.d, last.a, last.alpha]).free_symbols:
        # Rot_z(theta) (Rot_x(alpha) p + a e1) + d e3: a turn about the z axis
        angle, axis, origin = last.theta, sp.Matrix([0, 0, 1]), sp.zeros(3, 1)
    else:
        return None
    symbols = [s for s in sweep.symbols if s in angle.free_symbols]
    if len(symbols) != 1 or angle.free_symbols != {symbols[0]} or origin.free_symbols:
        return None
    theta = symbols[0]
    # theta must move nothing before the last motion (checked on the factors: composing
    # them unexpanded builds a tree whose free symbols took minutes for 24 rotations)
    earlier = [sp.Matrix(sweep.entity_point)]
    earlier += [m for motion in sweep.motions[:-1] for m in motion.rigid()]
    slope = sp.diff(angle, theta)
    if any(theta in m.free_symbols for m in earlier) or slope.free_symbols or slope == 0:
        return None
    index = sweep.symbols.index(theta)
    lo, hi = sweep.parameters[index].bounds
    offset = float(angle.subs(theta, 0))
    ends = sorted((float(slope) * lo + offset, float(slope) * hi + offset))
    return AxisSymmetry(
        index=index,
        axis=np.array(axis, dtype=float).ravel(),
        origin=np.array(origin, dtype=float).ravel(),
        slope=float(slope),
        offset=offset,
        angles=(ends[0], ends[1]),
    )


@dataclass(frozen=True, eq=False)
class Descent:
    """The best start of each point: its parameters, distance, and whether it settled."""

    q: np.ndarray  # (M, N)
    distance: np.ndarray  # (M,) |x(q) - y|
    settled: np.ndarray  # (M,) reached the tolerance or a stationary point


@dataclass(frozen=True, eq=False)
class Membership:
    """Everything about one sweep that the membership test precomputes (grid, tree, scale)."""

    sweep: Sweep
    evaluator: Evaluator
    symmetry: AxisSymmetry | None
    nodes: np.ndarray  # (S, N) seed grid in Q
    tree: cKDTree  # over the nodes' images, or their (rho, h) for a full revolution
    cover: float  # every point of x(Q) is within this of a node image (key)
    shell: Shell | None  # proven inner <= |x(q) - c| <= outer, where interval arithmetic holds

    @property
    def diagonal(self) -> float:
        """Of the bounding box of x(Q) (sampled, limits included)."""
        return self.sweep.diagonal

    @classmethod
    def build(cls, sweep: Sweep, nodes: int = GRID_NODES) -> Membership:
        symmetry = axis_symmetry(sweep)
        evaluator = Evaluator.of(sweep)
        lower, upper = sweep.lower, sweep.upper
        searched = np.ones(len(lower), dtype=bool)
        if symmetry is not None and symmetry.full:
            searched[symmetry.index] = False
        reach = np.linalg.norm(evaluator(sweep.sample(1024))[1], axis=1).max(0) * (upper - lower)
        counts = _counts(np.where(searched, reach, 0.0), nodes)
        grid = lower + (upper - lower) * _grid(counts)
        grid[:, ~searched] = lower[~searched]
        images, jac = evaluator(grid)
        spacing = np.linalg.norm(jac, axis=1).max(0) * (upper - lower) / counts
        cover = 0.5 * COVER_SAFETY * float(spacing[searched].sum())
        empty = cKDTree(np.empty((0, 3)))
        membership = cls(sweep, evaluator, symmetry, grid, empty, cover, reach_shell(sweep))
        return replace(membership, tree=cKDTree(membership.key(images)))

    @property
    def reduced(self) -> bool:
        """Seeds are matched by (rho, h) alone: right when every azimuth is reachable."""
        return self.symmetry is not None and self.symmetry.full

    @property
    def default_tolerance(self) -> float:
        return RELATIVE_TOLERANCE * self.diagonal

    def key(self, points: np.ndarray) -> np.ndarray:
        if not self.reduced:
            return points
        assert self.symmetry is not None  # reduced: there is a symmetry, and a full one
        return self.symmetry.invariants(points)

    def contains(self, points: np.ndarray, tolerance: float | None = None) -> np.ndarray:
        """True where ``min_q |x(q) - y| <= tolerance`` was shown (certified), else False."""
        tol = self.default_tolerance if tolerance is None else float(tolerance)
        return self.locate(points, tol).distance <= tol

    def locate(self, points: np.ndarray, tolerance: float) -> Descent:
        """Best q found for each point, by the staged multi-start search of the module doc."""
        y = np.asarray(points, dtype=float)
        if y.ndim != 2 or y.shape[1] != 3:
            raise ArgumentError(f"points must be an (M, 3) array, got shape {y.shape}")
        if not np.isfinite(y).all():
            raise ArgumentError("points must be finite")
        m, n = len(y), len(self.nodes[0])
        q = np.zeros((m, n))
        distance = np.full(m, np.inf)
        settled = np.ones(m, dtype=bool)
        if m == 0:
            return Descent(q, distance, settled)
        key = self.key(y)
        rows = (
            np.arange(m)
            if self.shell is None
            else np.flatnonzero(~self.shell.outside(y, tolerance))
        )
        reach = self.cover + tolerance  # bounded: a far point of a flat image would
        gaps, near = self.tree.query(key[rows], distance_upper_bound=reach)  # search most of it
        best = Descent(q, distance, settled)
        rows, near = rows[gaps <= reach], near[gaps <= reach]
        self.restart(best, y, rows, self.nodes[near, None], tolerance, FIRST_ITERATIONS)
        rows = rows[distance[rows] > tolerance]
        if rows.size:
            randoms = self.sweep.sample(RANDOM_STARTS * rows.size, seed=1)
            seeds = np.concatenate(
                [self.spread(key[rows]), randoms.reshape(rows.size, RANDOM_STARTS, n)], axis=1
            )
            self.restart(best, y, rows, seeds, tolerance, MORE_ITERATIONS)
        rows = rows[(distance[rows] > tolerance) & (distance[rows] < NEAR * self.diagonal)]
        if rows.size:
            randoms = self.sweep.sample(RETRY_STARTS * rows.size, seed=2)
            seeds = randoms.reshape(rows.size, RETRY_STARTS, n)
            self.restart(best, y, rows, seeds, tolerance, MORE_ITERATIONS)
        for i in np.flatnonzero(~settled & (distance > tolerance)):
            q[i], distance[i] = self.polish(y[i], q[i])
        return Descent(q, distance, np.ones(m, dtype=bool))

    def restart(
        self,
        best: Descent,
        y: np.ndarray,
        rows: np.ndarray,
        seeds: np.ndarray,
        tol: float,
        iterations: int,
    ) -> None:
        """Descend from ``seeds[i]`` (K starts each) for the points ``rows[i]``; keep in
        ``best`` (updated in place) each point's closest result."""
        if not rows.size:
            return
        starts, n = seeds.shape[1:]
        found = self.descend(
            np.repeat(y[rows], starts, axis=0), seeds.reshape(-1, n), tol, iterations
        )
        pick = np.arange(rows.size) * starts + np.argmin(found.distance.reshape(-1, starts), axis=1)
        better = found.distance[pick] < best.distance[rows]
        keep, pick = rows[better], pick[better]
        best.q[keep], best.distance[keep] = found.q[pick], found.distance[pick]
        best.settled[keep] = found.settled[pick]

    def spread(self, key: np.ndarray) -> np.ndarray:
        """Among each point's nearest nodes, the ones farthest apart in normalised q
        (greedy farthest-point picks, starting from the nearest node)."""
        lower, width = self.sweep.lower, self.sweep.upper - self.sweep.lower
        near = self.tree.query(key, k=min(NEIGHBOURS, len(self.nodes)))[1].reshape(len(key), -1)
        cand = (self.nodes[near] - lower) / width  # (R, K, N)
        rows = np.arange(len(near))
        chosen = np.zeros(len(near), dtype=int)
        gap = np.full(near.shape, np.inf)
        picks = []
        for _ in range(min(EXTRA_NODES, near.shape[1] - 1)):
            d = cand - cand[rows, chosen][:, None]
            gap = np.minimum(gap, np.einsum("rkn,rkn->rk", d, d))
            chosen = np.argmax(gap, axis=1)
            picks.append(chosen)
        return self.nodes[near[rows[:, None], np.stack(picks, axis=1)]]

    def position(self, q: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """x(q) and x_q (3 x N), with theta eliminated in closed form under an axis symmetry."""
        x, jac = self.evaluator(q)
        return (x, jac, q) if self.symmetry is None else self.symmetry.align(x, jac, q, y)

    def descend(self, y: np.ndarray, q: np.ndarray, tol: float, iterations: int) -> Descent:
        """Projected Levenberg-Marquardt on all rows at once; a row leaves when it settles.

        A row settles at the tolerance, or when stationary: projected gradient below 1e-7 of
        ``|r| |J|_F``, relative progress below ``STALL``, or a step (or damping) that rounding
        cannot turn into progress.
        """
        lower, width = self.sweep.lower, self.sweep.upper - self.sweep.lower
        x, jac, q = self.position(np.clip(q, self.sweep.lower, self.sweep.upper), y)
        r = x - y
        f = np.einsum("bk,bk->b", r, r)
        best_q, best_f, settled = q.copy(), f.copy(), f <= tol**2
        rows = np.flatnonzero(~settled)
        q, r, f, y, jac = q[rows], r[rows], f[rows], y[rows], jac[rows] * width
        lam = np.full(len(rows), 1e-3)
        n = q.shape[1]
        eye = np.eye(n, dtype=bool)
        for _ in range(iterations):
            if not rows.size:
                break
            u = (q - lower) / width
            jt = np.swapaxes(jac, 1, 2)
            g = (jt @ r[..., None])[..., 0]
            h = jt @ jac
            blocked = ((u <= 0) & (g > 0)) | ((u >= 1) & (g < 0))
            g[blocked] = 0.0
            diag = np.diagonal(h, axis1=1, axis2=2)
            trace = diag.sum(1)
            stop = np.einsum("bn,bn->b", g, g) <= 1e-14 * f * trace + 1e-300
            damp = lam[:, None] * (diag + 1e-6 * trace[:, None] / n + 1e-300)
            a = np.where(blocked[:, :, None] | blocked[:, None, :], 0.0, h)
            a[:, eye] = np.where(blocked, 1.0, diag + damp)
            step = -np.linalg.solve(a, g[..., None])[..., 0]
            trial_x, trial_jac, trial_q = self.position(lower + width * np.clip(u + step, 0, 1), y)
            trial_r = trial_x - y
            trial_f = np.einsum("bk,bk->b", trial_r, trial_r)
            better = (trial_f < f) & ~stop
            stop |= (better & (trial_f > (1 - STALL) * f)) | (np.abs(step).max(1) < 1e-12)
            q[better], r[better], f[better] = trial_q[better], trial_r[better], trial_f[better]
            jac[better] = trial_jac[better] * width
            lam = np.where(better, np.maximum(lam / 3, 1e-12), lam * 4)
            done = stop | (lam > 1e10) | (f <= tol**2)
            best_q[rows[done]], best_f[rows[done]], settled[rows[done]] = q[done], f[done], True
            keep = ~done
            rows, q, r, f, y, jac, lam = (v[keep] for v in (rows, q, r, f, y, jac, lam))
        best_q[rows], best_f[rows] = q, f
        return Descent(best_q, np.sqrt(best_f), settled)

    def polish(self, y: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, float]:
        """scipy's bounded trust-region least squares, for a start that did not settle."""
        lower, upper = self.sweep.lower, self.sweep.upper
        inset = 1e-12 * (upper - lower)
        fit = least_squares(
            lambda p: self.evaluator(p[None])[0][0] - y,
            np.clip(q, lower + inset, upper - inset),
            jac=lambda p: self.evaluator(p[None])[1][0],
            bounds=(lower, upper),
            xtol=1e-15,
            ftol=1e-15,
            gtol=1e-15,
            max_nfev=200,
        )
        return fit.x, float(np.linalg.norm(fit.fun))


@dataclass(frozen=True, eq=False)
class Evaluator:
    """x(q) and x_q together from one lambdified function with common subexpressions shared
    (trigonometric factors recur across the 3 + 3N entries; about 4x faster than separately)."""

    function: Callable[[np.ndarray], np.ndarray]
    count: int  # N

    @classmethod
    def of(cls, sweep: Sweep) -> Evaluator:
        exprs = list(sweep.point) + list(sweep.jacobian)
        return cls(vectorise(exprs, sweep.symbols, cse=True), len(exprs) // 3 - 1)

    def __call__(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        values = self.function(q)
        return values[:, :3], values[:, 3:].reshape(-1, 3, self.count)


def _counts(reach: np.ndarray, total: int) -> np.ndarray:
    """Grid counts per parameter, about ``total`` in all, in proportion to ``reach`` (the
    spatial extent along each parameter, so cells are about equally long in space);
    parameters of zero reach get one."""
    counts = np.ones(len(reach), dtype=int)
    active = reach > 0
    for _ in range(len(reach)):  # drop parameters rounded to one node, share among the rest
        if not active.any():
            break
        scale = (total / np.prod(reach[active])) ** (1 / active.sum())
        counts = np.where(active, np.maximum(np.round(reach * scale), 1), 1).astype(int)
        active &= counts > 1
    return counts


def _grid(counts: np.ndarray) -> np.ndarray:
    """The cell centres of a grid of [0, 1]^N: seeds never sit on a degenerate limit."""
    axes = [(np.arange(c) + 0.5) / c for c in counts]
    return np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, len(counts))


@lru_cache(maxsize=16)
def membership(sweep: Sweep) -> Membership:
    """The precomputed membership test of a sweep (cached: building it takes ~0.1 s)."""
    return Membership.build(sweep)


def contains(sweep: Sweep, points: np.ndarray, tolerance: float | None = None) -> np.ndarray:
    """Which of the (M, 3) ``points`` lie in the swept solid x(Q), as an (M,) bool array.

    ``tolerance`` (absolute; default 1e-6 of the bounding-box diagonal of x(Q)) is how close
    some x(q) must come to y. True is certified; a wrong False is the only possible error
    (see the module docstring for its measured rate).

    Parameters
    ----------
    sweep : Sweep
        The sweep whose image x(Q) is tested (no solid needs to be built).
    points : (M, 3) float array
        The points y, finite.
    tolerance : float, optional
        Absolute: y is inside when some x(q) comes within it. Default 1e-6 of the diagonal
        of x(Q)'s bounding box.

    Returns
    -------
    (M,) bool array
        True where a q with ``|x(q) - y| <= tolerance`` was found.

    Raises
    ------
    ArgumentError
        ``points`` is not an (M, 3) array, or holds a value that is not finite.

    Examples
    --------
    >>> import numpy as np
    >>> import swept
    >>> from swept.mesh.contains import contains
    >>> torus = swept.load("torus")  # a disk of radius 1 at distance 3 from z, revolved
    >>> contains(torus, np.array([[2.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, -3.0, 0.5]]))
    array([ True, False,  True])
    >>> contains(torus, np.zeros((2, 2)))
    Traceback (most recent call last):
        ...
    swept.errors.ArgumentError: points must be an (M, 3) array, got shape (2, 2)
    """
    return membership(sweep).contains(points, tolerance)
