"""The orthonormal frame completing one direction, built the same way everywhere (a
screw's axis, a disk's normal, an arc's axis, a rotation's axis in the membership test)."""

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
