"""The maths of ``RigidTransform``: 4x4 SE(3) matrices ``[[R, t], [0, 1]]`` and their other
representations, exponential coordinates and unit dual quaternions.

The rotation parts go through the quatkit kernels (matrix <-> quaternion, rotation vectors,
Hamilton products); numpy does the 3-vector and 4x4 plumbing.

* Exponential coordinates ``(r, u)``, ``r`` the rotation vector of ``R`` (angle ``th = |r|`` in
  ``[0, pi]``): ``t = V u`` with ``V = I + k1 [r]x + k2 [r]x^2``, ``k1 = (1 - cos th) / th^2``,
  ``k2 = (th - sin th) / th^3``; the inverse is ``V^-1 = I - [r]x / 2 + k [r]x^2`` with
  ``k = (1 - (th / 2) cot(th / 2)) / th^2``.
* Dual quaternions ``(p, d)``, scalar-last: ``p`` the unit quaternion of ``R`` and
  ``d = (t, 0) p / 2``, so ``t = 2 vec(d p*)``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _quat as qu
from ._rotation import Rotation

# Below this angle k2 and k are their Taylor series: the closed forms lose ~eps / th^2 relative
# to cancellation, and the series' first omitted terms (th^8 / 11! and th^6 / 1209600) are far
# below eps here.
_SMALL = 1e-2


def assemble(rot: np.ndarray, t: np.ndarray) -> np.ndarray:
    """``[[rot, t], [0, 1]]`` for rotation matrices (..., 3, 3) and translations (..., 3) of
    broadcast leading shapes."""
    lead = np.broadcast_shapes(rot.shape[:-2], t.shape[:-1])
    m = np.zeros(lead + (4, 4), qu.common(rot, t))
    m[..., :3, :3] = rot
    m[..., :3, 3] = t
    m[..., 3, 3] = 1.0
    return m


def quats(m: np.ndarray) -> np.ndarray:
    """The unit quaternions of the rotation blocks, taken to be rotations (Shepperd's method)."""
    return Rotation.from_matrix(m[..., :3, :3], assume_valid=True)._quat


def _cross_terms(r: np.ndarray, v: np.ndarray, a: Any, b: Any) -> np.ndarray:
    """``v + a [r]x v + b [r]x^2 v``: ``a``, ``b`` numbers or arrays of shape (..., 1)."""
    rv = np.cross(r, v)
    return v + a * rv + b * np.cross(r, rv)


def _angles(r: np.ndarray) -> tuple:
    th = np.sqrt(np.einsum("...i,...i->...", r, r))
    small = th < _SMALL
    return th, small, np.where(small, 1.0, th).astype(r.dtype)


def exp(e: np.ndarray) -> np.ndarray:
    """SE(3) matrices (..., 4, 4) of exponential coordinates (..., 6): ``(r, u)`` ->
    ``[[exp([r]x), V u], [0, 1]]``."""
    r, u = qu.c_of(e[..., :3], e.dtype), e[..., 3:]
    th, small, safe = _angles(r)
    # 1 - cos th = 2 sin^2(th / 2): k1 = sinc^2(th / 2) / 2, accurate at every angle.
    k1 = 0.5 * np.sinc(th / (2 * np.pi)) ** 2
    th2 = th * th
    k2 = np.where(
        small,
        1 / 6 - th2 * (1 / 120 - th2 * (1 / 5040 - th2 / 362880)),
        (safe - np.sin(safe)) / safe**3,
    )
    t = _cross_terms(r, u, k1[..., None], k2[..., None])
    return assemble(qu.to_matrix(qu.from_rotvec(r)), t)


def log(m: np.ndarray) -> np.ndarray:
    """Exponential coordinates (..., 6) of SE(3) matrices (..., 4, 4): ``(r, V^-1 t)``."""
    r = qu.to_rotvec(quats(m))
    th, small, safe = _angles(r)
    th2 = th * th
    half = 0.5 * safe
    k = np.where(
        small,
        1 / 12 + th2 * (1 / 720 + th2 * (1 / 30240 + th2 / 1209600)),
        (1 - half / np.tan(half)) / safe**2,
    )
    u = _cross_terms(r, m[..., :3, 3], -0.5, k[..., None])
    return np.concatenate([r, u], axis=-1)


def to_dual_quat(m: np.ndarray) -> np.ndarray:
    """Unit dual quaternions (..., 8) ``(p, d)`` of SE(3) matrices, scalar-last."""
    p = quats(m)
    pure = np.zeros(p.shape, p.dtype)
    pure[..., :3] = m[..., :3, 3]
    return np.concatenate([p, 0.5 * qu.compose(pure, p)], axis=-1)


def normalized_dual_quat(p: np.ndarray, d: np.ndarray) -> tuple:
    """The unit dual quaternion nearest ``(p, d)``: ``|p| = 1`` and ``p . d = 0`` (the dual norm
    ``1 + 0 eps``); a zero ``p`` becomes the identity."""
    norm = np.sqrt(np.einsum("...i,...i->...", p, p))[..., None]
    zero = norm == 0
    p = np.where(zero, qu.identity((), p.dtype), p / np.where(zero, 1.0, norm))
    d = d / np.where(zero, 1.0, norm)
    d = d - np.einsum("...i,...i->...", p, d)[..., None] * p
    return p.astype(d.dtype), d


def from_dual_quat(dq: np.ndarray) -> np.ndarray:
    """SE(3) matrices of dual quaternions (..., 8), scalar-last, normalised first."""
    p, d = normalized_dual_quat(dq[..., :4], dq[..., 4:])
    p, d = qu.c_of(p, dq.dtype), qu.c_of(d, dq.dtype)
    t = 2.0 * qu.compose(d, qu.inverse(p))[..., :3]
    return assemble(qu.to_matrix(p), t)
