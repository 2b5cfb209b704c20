"""Attitude conversions between the direction cosines [ℓ] (Eq. 10), Euler angles θ and the unit
quaternion of the body relative to the orbital axes abc."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["euler_from_dcm", "quaternion_from_dcm"]


def quaternion_from_dcm(ell: np.ndarray) -> np.ndarray:
    """(e0, e1, e2, e3) with [ℓ] = (e0² − ē·ē)1 + 2ēēᵀ − 2e0[ẽ] (Shepperd's method, e0 ≥ 0)."""
    c = np.asarray(ell, dtype=float)
    tr = np.trace(c)
    cands = [1 + tr, 1 + 2 * c[0, 0] - tr, 1 + 2 * c[1, 1] - tr, 1 + 2 * c[2, 2] - tr]
    k = int(np.argmax(cands))
    s = 2 * math.sqrt(cands[k])  # = 4 |e_k|
    a, b, d = c[1, 2] - c[2, 1], c[2, 0] - c[0, 2], c[0, 1] - c[1, 0]  # 4 e0 (e1, e2, e3)
    if k == 0:
        e = [s / 4, a / s, b / s, d / s]
    elif k == 1:
        e = [a / s, s / 4, (c[0, 1] + c[1, 0]) / s, (c[0, 2] + c[2, 0]) / s]
    elif k == 2:
        e = [b / s, (c[0, 1] + c[1, 0]) / s, s / 4, (c[1, 2] + c[2, 1]) / s]
    else:
        e = [d / s, (c[0, 2] + c[2, 0]) / s, (c[1, 2] + c[2, 1]) / s, s / 4]
    e = np.array(e)
    return e if e[0] >= 0 else -e


def euler_from_dcm(ell: np.ndarray) -> np.ndarray:
    """(θ1, θ2, θ3) of Eq. (10): ℓ32 = s1, (ℓ31, ℓ33) = c1(s2, c2), (ℓ12, ℓ22) = c1(s3, c3)."""
    ell = np.asarray(ell)
    th1 = np.arcsin(np.clip(ell[..., 2, 1], -1.0, 1.0))
    th2 = np.arctan2(ell[..., 2, 0], ell[..., 2, 2])
    th3 = np.arctan2(ell[..., 0, 1], ell[..., 1, 1])
    return np.stack([th1, th2, th3], axis=-1)
