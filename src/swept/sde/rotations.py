"""Small rotation helpers shared by the motion, keyframe and inverse modules.

The projection onto SO(n) is the one SVD formula behind both the nearest rotation to a noisy
matrix and orthogonal Procrustes (Kabsch): for M = U S V^T the rotation closest to M in the
Frobenius norm is U diag(1, ..., 1, det(U V^T)) V^T.
"""

from __future__ import annotations

import numpy as np


def nearest_rotation(m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(R, distance): the rotations closest to the (..., n, n) matrices m, and ||m - R||_F."""
    m = np.asarray(m, dtype=float)
    u, _, vt = np.linalg.svd(m)
    d = np.ones(m.shape[:-1])
    d[..., -1] = np.sign(np.linalg.det(u @ vt))
    r = (u * d[..., None, :]) @ vt
    return r, np.linalg.norm(m - r, axis=(-2, -1))


def hat(w: np.ndarray) -> np.ndarray:
    """The skew matrix [w]x of (..., 3) vectors, so that [w]x v = w x v."""
    w = np.asarray(w, dtype=float)
    z = np.zeros(w.shape[:-1])
    return np.stack(
        [
            np.stack([z, -w[..., 2], w[..., 1]], -1),
            np.stack([w[..., 2], z, -w[..., 0]], -1),
            np.stack([-w[..., 1], w[..., 0], z], -1),
        ],
        -2,
    )


def vee(b: np.ndarray) -> np.ndarray:
    """The vector w of a (..., 3, 3) skew matrix B = [w]x: (B32, B13, B21)."""
    return np.stack([b[..., 2, 1], b[..., 0, 2], b[..., 1, 0]], -1)


def embed_planar(a: np.ndarray) -> np.ndarray:
    """(..., 2, 2) rotations as rotations about z in 3-space."""
    out = np.zeros(a.shape[:-2] + (3, 3))
    out[..., :2, :2] = a
    out[..., 2, 2] = 1.0
    return out
