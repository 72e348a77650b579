"""Array helpers of ``quatkit.transform``: its inputs as float arrays of the right trailing shape,
and the few quaternion operations the classes share. Quaternions here are scalar-last
(``x, y, z, w``), scipy's order, so that ``as_quat`` is a copy.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _quatkit as _rs

ORDER = "xyzw"
F32 = np.dtype(np.float32)
F64 = np.dtype(np.float64)


def floats(x: Any) -> np.ndarray:
    """``x`` as a float array: float32 stays float32, everything else becomes float64."""
    a = np.asarray(x)
    if a.dtype == F64 or a.dtype == F32:
        return a
    return a.astype(F64)


def common(*xs: np.ndarray) -> np.dtype:
    """float32 when every array is float32, else float64 (numpy's promotion of the two)."""
    return F32 if all(x.dtype == F32 for x in xs) else F64


def c_of(a: np.ndarray, dtype: np.dtype) -> np.ndarray:
    """``a`` C-contiguous in ``dtype`` (copied only when needed)."""
    return np.ascontiguousarray(a, dtype=dtype)


def identity(lead: tuple, dtype: np.dtype = F64) -> np.ndarray:
    q = np.zeros(lead + (4,), dtype)
    q[..., 3] = 1.0
    return q


def normalized(q: np.ndarray) -> np.ndarray:
    """Unit quaternions; a zero row is scipy's ``ValueError``."""
    norm = np.sqrt(np.einsum("...i,...i->...", q, q))
    if np.any(norm == 0):
        raise ValueError("Found zero norm quaternions in `quat`.")
    return q / norm[..., None]


def compose(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The Hamilton products ``p q`` of broadcast rows (``q`` first, then ``p``)."""
    dt = common(p, q)
    lead = np.broadcast_shapes(p.shape[:-1], q.shape[:-1])
    out = np.empty(lead + (4,), dt)
    if out.size == 0:
        return out
    if p.ndim == 1 or q.ndim == 1:
        # compose_one's flag says the one quaternion is the right factor (applied first).
        one, many, one_first = (p, q, False) if p.ndim == 1 else (q, p, True)
        many = c_of(np.broadcast_to(many, lead + (4,)), dt)
        _rs.compose_one(c_of(one, dt), many, out, ORDER, one_first)
        return out
    pb = c_of(np.broadcast_to(p, lead + (4,)), dt)
    qb = c_of(np.broadcast_to(q, lead + (4,)), dt)
    _rs.compose(pb, qb, out, ORDER)
    return out


def inverse(q: np.ndarray) -> np.ndarray:
    """Conjugates (the inverse of unit quaternions), keeping ``w``'s sign."""
    r = q.copy()
    r[..., :3] *= -1.0
    return r


def canonical(q: np.ndarray) -> np.ndarray:
    """``w >= 0``, ties broken by the first non-zero of ``x, y, z`` (scipy's choice)."""
    q = c_of(q, q.dtype)
    out = np.empty_like(q)
    _rs.canonical(q, out, ORDER)
    return out


def magnitude(q: np.ndarray) -> np.ndarray:
    """Rotation angles in ``[0, pi]`` (2 eps relative at any angle)."""
    q = c_of(q, q.dtype)
    out = np.empty(q.shape[:-1], q.dtype)
    _rs.angle(q, out, ORDER)
    return out[()]


def to_matrix(q: np.ndarray) -> np.ndarray:
    q = c_of(q, q.dtype)
    out = np.empty(q.shape[:-1] + (3, 3), q.dtype)
    _rs.quat_to_matrix(q, out, ORDER)
    return out


def to_rotvec(q: np.ndarray) -> np.ndarray:
    q = c_of(q, q.dtype)
    out = np.empty(q.shape[:-1] + (3,), q.dtype)
    _rs.quat_to_rotvec(q, out, ORDER)
    return out


def from_rotvec(v: np.ndarray) -> np.ndarray:
    v = c_of(v, v.dtype)
    out = np.empty(v.shape[:-1] + (4,), v.dtype)
    _rs.rotvec_to_quat(v, out, ORDER)
    return out


def rotate(q: np.ndarray, v: np.ndarray, lead: tuple) -> np.ndarray:
    """``q v q*`` with the leading shapes of ``q`` and ``v`` broadcast to ``lead``."""
    dt = common(q, v)
    out = np.empty(lead + (3,), dt)
    if out.size == 0:
        return out
    if q.ndim == 1:
        _rs.rotate_by_one(c_of(q, dt), c_of(np.broadcast_to(v, lead + (3,)), dt), out, ORDER)
        return out
    qb = c_of(np.broadcast_to(q, lead + (4,)), dt)
    vb = c_of(np.broadcast_to(v, lead + (3,)), dt)
    _rs.rotate(qb, vb, out, ORDER)
    return out
