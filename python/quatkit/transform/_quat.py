"""Array helpers of ``quatkit.transform``: its inputs as float arrays, and the quaternion
operations the classes share, each over the compiled kernels with their single-row path.
Quaternions here are scalar-last (``x, y, z, w``), scipy's order, so that ``as_quat`` is a copy.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _quatkit as _rs

ORDER = "xyzw"
F32 = np.dtype(np.float32)
F64 = np.dtype(np.float64)
_CONJ = {F64: np.array([-1.0, -1.0, -1.0, 1.0]), F32: np.array([-1.0, -1.0, -1.0, 1.0], F32)}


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
    """Unit quaternions (a new array, quat-core's normalise); a zero row is scipy's
    ``ValueError``. Non-finite rows become NaN, as in scipy."""
    out = _rs.one_normalize(q, ORDER)
    if out is not None:
        if out[3] != out[3] and not q.any():
            raise ValueError("Found zero norm quaternions in `quat`.")
        return out
    q = c_of(q, q.dtype)
    out = np.empty(q.shape, q.dtype)
    _rs.normalize(q, out, ORDER)
    if out.size and np.isnan(out[..., 3]).any() and not np.all(q.any(axis=-1)):
        raise ValueError("Found zero norm quaternions in `quat`.")
    return out


def unit(q: np.ndarray) -> np.ndarray:
    """``q`` normalised, for products of unit quaternions (no zero rows possible)."""
    one = _rs.one_normalize(q, ORDER)
    if one is not None:
        return one
    out = np.empty(q.shape, q.dtype)
    _rs.normalize(q, out, ORDER)
    return out


def row_map(x: np.ndarray, one, many, n_in: int, tail: tuple) -> np.ndarray:
    """A compiled row kernel over ``x`` (trailing ``n_in`` axes per row): the single-row function
    ``one`` when ``x`` is one C-contiguous row (it returns None otherwise), else ``many`` into a
    new array of shape ``lead + tail``."""
    r = one(x, ORDER)
    if r is not None:
        return r
    x = c_of(x, x.dtype)
    out = np.empty(x.shape[: x.ndim - n_in] + tail, x.dtype)
    many(x, out, ORDER)
    return out


def compose(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The Hamilton products ``p q`` of broadcast rows (``q`` first, then ``p``)."""
    one = _rs.one_multiply(p, q, ORDER)
    if one is not None:
        return one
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
    """Conjugates (the inverse of unit quaternions), exact, keeping ``w``'s sign."""
    if q.ndim == 1:
        return q * _CONJ[q.dtype]
    q = c_of(q, q.dtype)
    out = np.empty(q.shape, q.dtype)
    _rs.conjugate(q, out, ORDER)
    return out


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


def angle_between(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The angles of the relative rotations ``p^-1 q`` of broadcast rows (quat-core's
    ``2 atan2(|p ^ q|, |p . q|)``: a few eps relative at every angle, no normalising)."""
    dt = common(p, q)
    if p.shape == q.shape and p.dtype == q.dtype:
        pb, qb, lead = p, q, p.shape[:-1]
    else:
        lead = np.broadcast_shapes(p.shape[:-1], q.shape[:-1])
        pb = c_of(np.broadcast_to(p, lead + (4,)), dt)
        qb = c_of(np.broadcast_to(q, lead + (4,)), dt)
    out = np.empty(lead, dt)
    _rs.angle_between(pb, qb, out, ORDER)
    return out[()]


def to_matrix(q: np.ndarray) -> np.ndarray:
    return row_map(q, _rs.one_as_matrix, _rs.quat_to_matrix, 1, (3, 3))


def to_rotvec(q: np.ndarray) -> np.ndarray:
    return row_map(q, _rs.one_as_rotvec, _rs.quat_to_rotvec, 1, (3,))


def from_rotvec(v: np.ndarray) -> np.ndarray:
    return row_map(v, _rs.one_from_rotvec, _rs.rotvec_to_quat, 1, (4,))


def about(axis: Any, angle: Any) -> np.ndarray:
    """The rotations by ``angle`` about ``axis`` (any length; the two broadcast), float64,
    through the rotation-vector kernel."""
    axis = np.asarray(axis, F64)
    axis = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
    return from_rotvec(c_of(axis * np.asarray(angle, F64)[..., None], F64))


def to_mrp(q: np.ndarray) -> np.ndarray:
    return row_map(q, _rs.one_as_mrp, _rs.quat_to_mrp, 1, (3,))


def from_mrp(p: np.ndarray) -> np.ndarray:
    return row_map(p, _rs.one_from_mrp, _rs.mrp_to_quat, 1, (4,))


def rotate(q: np.ndarray, v: np.ndarray, lead: tuple) -> np.ndarray:
    """``q v q*`` with the leading shapes of ``q`` and ``v`` broadcast to ``lead``."""
    one = _rs.one_rotate(q, v, ORDER)
    if one is not None:
        return one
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
