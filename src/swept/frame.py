"""Frames and turns about an axis, built the same way everywhere: the orthonormal frame
completing one direction (a screw's axis, a disk's normal, an arc's axis, a rotation's
axis in the membership test) and Rodrigues' turn of vectors about a unit axis."""

from __future__ import annotations

import numpy as np


def complete_frame(u: np.ndarray) -> np.ndarray:
    """(3, 3) columns e1, e2, u: a right-handed orthonormal frame whose third axis is the
    unit vector ``u``; e1 = (h x u) / |h x u| for h the coordinate axis least along u.

    >>> e1, e2, u = complete_frame(np.array([0.0, 0.0, 1.0])).T + 0.0
    >>> e1.tolist(), e2.tolist()
    ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0])
    """
    helper = np.eye(3)[int(np.abs(u).argmin())]
    e1 = np.cross(helper, u)
    e1 /= np.linalg.norm(e1)
    return np.column_stack([e1, np.cross(u, e1), u])


def rotate(v: np.ndarray, n: np.ndarray, angle: np.ndarray | float) -> np.ndarray:
    """Rodrigues, ``v cos a + (n x v) sin a + n (n . v)(1 - cos a)``: vectors ``v`` (..., 3)
    turned about the unit axis ``n`` by ``angle``, a scalar or one per leading row of v.

    >>> rotate(np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0]), np.pi / 2).round(12)
    array([0., 1., 0.])
    """
    angle = np.asarray(angle, dtype=float)
    a = np.reshape(angle, angle.shape + (1,) * (v.ndim - angle.ndim))
    c, s = np.cos(a), np.sin(a)
    return v * c + np.cross(n, v) * s + (v @ n)[..., None] * n * (1 - c)
