"""Regions of a 3-face cut along a fold known only by numbers, where det x_q is a
function of two of its parameters.

A surface s(a, b) carried by a one-parameter group of rigid motions M(v) (a revolute or
prismatic joint, a rotation, a screw) has x_a = M s_a, x_b = M s_b, x_v = M (xi s): its
det x_q = det(s_a, s_b, xi s) does not depend on v. Its zero set is then a curve F(a, b) =
0 times the whole range of v, and the face is cut in the plane (a, b) alone: at the
values of a where the signs of F along b change their pattern (a branch turns back, meets
an end of b's range, or F vanishes along a whole line a = const), and, between those, into
slabs along b between the roots b_1(a) < ... < b_m(a), found by bisection to rounding.
That is a cylindrical decomposition of the plane, computed where no closed form of the
fold came out in time (a KUKA iiwa's wrist strata swept by its shoulder).
"""

from __future__ import annotations

from collections.abc import Callable
from functools import partial

import numpy as np

from swept.mesh.regions import Region, triple
from swept.model import Sweep

ALONG = 513  # samples of F along b, where its sign changes are read
ACROSS = 1025  # values of a where the pattern of those changes is compared
STEADY = 1e-9  # det x_q at three values of v agrees to this share of its scale: v-free
BISECTIONS = 60


def numeric_regions(sweep: Sweep, axes: tuple[int, int, int], base: np.ndarray):
    """Slabs of the face with free ``axes`` (indices into q; the others at ``base``) on
    which det x_q keeps its sign, or None where det depends on all three parameters.

    Returns regions in the order: intervals of a, then layers along b.
    """
    plane = _plane(sweep, axes, base)
    if plane is None:
        return None
    (ia, ib, iv), f = plane
    lower, upper = sweep.lower[list(axes)], sweep.upper[list(axes)]
    a0, a1 = lower[ia], upper[ia]
    b = np.linspace(lower[ib], upper[ib], ALONG)
    scale = np.abs(f(np.linspace(a0, a1, 33)[:, None], b[None, :])).max()
    if not np.isfinite(scale) or scale == 0:
        return None
    pattern = partial(_pattern, f, b, scale)
    a = np.linspace(a0, a1, ACROSS)
    states = pattern(a)
    cuts = [a0]
    for i in np.flatnonzero((states[1:] != states[:-1]).any(1)):
        cuts.append(_change(pattern, a[i], a[i + 1]))
    cuts.append(a1)
    out = []
    for lo, hi in zip(cuts[:-1], cuts[1:]):
        if hi - lo <= 1e-12 * (a1 - a0):
            continue
        count = int(pattern(np.array([(lo + hi) / 2]))[0][1])
        roots = _Roots(f, b, scale, count, (lo, hi), 0 if ia < iv else 1)
        walls = tuple(partial(roots.wall, j) for j in range(count))
        box_lo, box_hi = lower.astype(float).copy(), upper.astype(float).copy()
        box_lo[ia], box_hi[ia] = lo, hi
        for layer in range(count + 1):
            out.append(
                Region(axes, triple(box_lo), triple(box_hi), tuple(base), (), ib, layer, walls)
            )
    return out


def _plane(sweep: Sweep, axes, base) -> tuple[tuple[int, int, int], Callable] | None:
    """The face's axes as (a, b, v) with det independent of v, and F(a, b) on broadcast
    arrays; None where det changes with each of the three."""
    rng = np.random.default_rng(5)
    unit = rng.uniform(0.05, 0.95, (64, 3))
    lower, upper = sweep.lower[list(axes)], sweep.upper[list(axes)]

    def det(local: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        q = np.broadcast_to(np.asarray(base, dtype=float), local.shape[:-1] + (len(base),)).copy()
        q[..., list(axes)] = local
        with np.errstate(all="ignore"):
            jac = sweep.evaluate_jacobian(q)[..., list(axes)]
        return np.linalg.det(jac), np.prod(np.linalg.norm(jac, axis=-2), axis=-1)

    for iv in (2, 1, 0):
        values = []
        for t in (0.1, 0.5, 0.9):
            u = unit.copy()
            u[:, iv] = t
            values.append(det(lower + u * (upper - lower)))
        (d0, s0), (d1, _), (d2, _) = values
        ok = np.isfinite(d0) & np.isfinite(d1) & np.isfinite(d2) & (s0 > 0)
        if not ok.sum() >= 32:
            continue
        spread = np.maximum(np.abs(d1 - d0), np.abs(d2 - d0))[ok]
        if (spread <= STEADY * s0[ok]).all():
            ia, ib = (k for k in range(3) if k != iv)
            mid = (lower[iv] + upper[iv]) / 2

            def f(a, b, ia=ia, ib=ib, iv=iv, mid=mid):
                a, b = np.broadcast_arrays(a, b)
                local = np.empty(a.shape + (3,))
                local[..., ia], local[..., ib], local[..., iv] = a, b, mid
                return det(local)[0]

            return (ia, ib, iv), f
    return None


def _signs(f, b: np.ndarray, scale: float, a: np.ndarray) -> np.ndarray:
    """sign F(a_i, b_j), (len(a), len(b)); a zero (or undefined) sample takes the sign
    before it (after it at the start), so that it neither adds nor hides a change."""
    with np.errstate(all="ignore"):
        values = f(a[:, None], b[None, :])
    s = np.where(np.isfinite(values), np.sign(values), 0.0)
    s[np.abs(values) <= 1e-14 * scale] = 0.0
    for _ in range(2):  # forward, then backward fill
        idx = np.where(s != 0, np.arange(s.shape[1]), 0)
        np.maximum.accumulate(idx, axis=1, out=idx)
        s = np.take_along_axis(s, idx, axis=1)
        s = s[:, ::-1]
    return s


def _pattern(f, b, scale, a: np.ndarray) -> np.ndarray:
    """(first sign, number of sign changes) of F along b at each a, (len(a), 2)."""
    s = _signs(f, b, scale, a)
    return np.stack([s[:, 0], (s[:, 1:] != s[:, :-1]).sum(1)], -1)


def _change(pattern, lo: float, hi: float) -> float:
    """Where the pattern changes between lo and hi, by bisection."""
    left = pattern(np.array([lo]))[0]
    for _ in range(BISECTIONS):
        mid = (lo + hi) / 2
        if (pattern(np.array([mid]))[0] == left).all():
            lo = mid
        else:
            hi = mid
    return (lo + hi) / 2


class _Roots:
    """The roots b_1(a) < ... < b_m(a) of F(a, .) on one interval of a, cached per a (the
    lattices ask the same values of a again and again)."""

    def __init__(self, f, b: np.ndarray, scale: float, count: int, interval, column: int):
        self.f, self.b, self.scale, self.count = f, b, scale, count
        self.interval, self.column = interval, column
        self.cache: dict[float, np.ndarray] = {}

    def wall(self, j: int, at: np.ndarray) -> np.ndarray:
        """The j-th root at each row's a; ``at`` (n, 2) holds the slab's other two
        coordinates in index order (a in ``column``), as :class:`Region` passes them."""
        a = at[:, self.column]
        unique, inverse = np.unique(a, return_inverse=True)
        new = np.array([x for x in unique.tolist() if x not in self.cache])
        if len(new):
            self.cache.update(zip(new.tolist(), self._many(new)))
        return np.array([self.cache[x][j] for x in unique.tolist()])[inverse][:, None]

    def _many(self, a: np.ndarray) -> np.ndarray:
        """The roots at each of ``a`` (n, count): one bisection for all the rows whose
        samples show ``count`` sign changes, :meth:`_at` for the others."""
        rows = _signs(self.f, self.b, self.scale, a)
        changes = rows[:, 1:] != rows[:, :-1]
        plain = changes.sum(1) == self.count
        out = np.empty((len(a), self.count))
        if plain.any() and self.count:
            index = np.nonzero(changes[plain])[1].reshape(-1, self.count)
            at = np.repeat(a[plain], self.count)
            roots = self._bisect(at, self.b[index.ravel()], self.b[index.ravel() + 1])
            out[plain] = np.sort(roots.reshape(-1, self.count), axis=1)
        for i in np.flatnonzero(~plain):
            out[i] = self._at(float(a[i]))
        return out

    def _at(self, a: float) -> np.ndarray:
        """The roots at a; at an end of the interval, where a root may just be born or
        gone, from a hair inside it; where two roots lie closer than b's samples (beside a
        branch that turns back) both at the sample nearest to where F comes closest to 0."""
        lo, hi = self.interval
        middle = (lo + hi) / 2
        for step in (0.0, 1e-9, 1e-7, 1e-5):
            x = a + step * (hi - lo) * np.sign(middle - a)
            row = _signs(self.f, self.b, self.scale, np.array([x]))[0]
            change = np.flatnonzero(row[1:] != row[:-1])
            if len(change) == self.count:
                break
        brackets = [(self.b[i], self.b[i + 1]) for i in change[: self.count]]
        if len(change) < self.count:
            brackets += self._merged(x, row, change, self.count - len(change))
        lo, hi = (np.array(side) for side in zip(*brackets))
        return np.sort(self._bisect(np.full(len(lo), x), lo, hi))

    def _merged(self, a: float, row: np.ndarray, change: np.ndarray, missing: int):
        """Brackets of no width for ``missing`` roots that the samples of b cannot tell
        apart: in pairs, each at the sample where F, in the sign of its run, is least."""
        with np.errstate(all="ignore"):
            closeness = row * self.f(np.full(len(self.b), a), self.b)
        runs = np.split(np.arange(len(self.b)), change + 1)
        least = sorted(runs, key=lambda run: np.nanmin(closeness[run]))
        out = []
        for run in least[: max(1, (missing + 1) // 2)]:
            at = self.b[run[int(np.nanargmin(closeness[run]))]]
            out += [(at, at), (at, at)]
        return out[:missing]

    def _bisect(self, fa: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
        """Roots of F(fa, .) between ``lo`` and ``hi`` (a sign change or no width)."""
        with np.errstate(all="ignore"):
            flo = self.f(fa, lo)
            for _ in range(BISECTIONS):
                mid = (lo + hi) / 2
                fm = self.f(fa, mid)
                left = np.sign(fm) == np.sign(flo)
                lo, flo = np.where(left, mid, lo), np.where(left, fm, flo)
                hi = np.where(left, hi, mid)
        return (lo + hi) / 2
