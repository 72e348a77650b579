"""Davenport angles: rotations about three arbitrary axes ``n1, n2, n3`` with ``n1 . n2 = 0`` and
``n2 . n3 = 0`` (Euler angles are the case of basis axes).

To read the angles of ``R = R_n3(c) R_n2(b) R_n1(a)`` (extrinsic), the problem is moved into the
frame ``M = [n1, n2, n1 x n2]``, where ``n1`` is ``x``, ``n2`` is ``y`` and ``n3 = R_y(lam) x``
with ``lam = atan2(-n3 . (n1 x n2), n3 . n1)``. There ``M^T R M = R_y(lam) R_x(c) R_y(b - lam)
R_x(a)``, so ``R_y(-lam) M^T R M`` is the extrinsic ``"xyx"`` Euler rotation of ``(a, b - lam,
c)``: quat-core's Euler kernel (the half-angle method of Bernardes and Viollet, 2022) reads it,
with its accuracy and its gimbal-lock rule (third angle 0). Of the two solutions the one with
``b`` in ``[-|lam|, pi - |lam|]`` is returned (``[-pi/2, pi/2]`` for Tait-Bryan axes, ``[0, pi]``
when ``n3 = n1``). Intrinsic angles are the extrinsic ones of the reversed axes, reversed.
Angles are wrapped to ``[-pi, pi)``, as scipy does.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any, Tuple

import numpy as np

from .. import _quatkit as _rs
from . import _quat as qu


def _extrinsic(order: Any) -> bool:
    if order in ("e", "extrinsic"):
        return True
    if order in ("i", "intrinsic"):
        return False
    raise ValueError(
        "order should be 'e'/'extrinsic' for extrinsic sequences or 'i'/'intrinsic' for "
        f"intrinsic sequences, got {order}"
    )


def _unit_axes(axes: np.ndarray, strict: bool) -> np.ndarray:
    axes = axes / np.linalg.norm(axes, axis=-1, keepdims=True)
    dots = np.einsum("...i,...i->...", axes[..., :-1, :], axes[..., 1:, :])
    if np.any((np.abs(dots) if strict else dots) > 1e-7):
        raise ValueError("Consecutive axes must be orthogonal.")
    return axes


def _frame(ax: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """For unit axes ``(..., 3, 3)``: the quaternion of ``M = [n1, n2, n1 x n2]`` and ``lam``."""
    n1, n2, n3 = ax[..., 0, :], ax[..., 1, :], ax[..., 2, :]
    n12 = np.cross(n1, n2)
    lam = np.arctan2(-np.einsum("...i,...i->...", n3, n12), np.einsum("...i,...i->...", n3, n1))
    frame = qu.c_of(np.stack([n1, n2, n12], axis=-1), qu.F64)
    m = np.empty(frame.shape[:-2] + (4,))
    _rs.matrix_to_quat(frame, m, qu.ORDER, "checked", np.inf)
    return m, lam


def _prepared(ax: np.ndarray, strict: bool, reverse: bool) -> tuple:
    """For axes ``(..., 3, 3)`` (normalised here, then reversed for intrinsic angles): the unit
    axes, ``lam``, ``R_y(-lam) M^T`` and ``M`` (reading angles), and ``M R_y(lam)`` and ``M^T``
    (composing them), as quaternions. One set of axes is prepared once and remembered."""
    if ax.ndim == 2:
        return _prepared_one(qu.c_of(ax, qu.F64).tobytes(), strict, reverse)
    return _prepare(ax.astype(qu.F64), strict, reverse)


def _prepare(ax: np.ndarray, strict: bool, reverse: bool) -> tuple:
    ax = _unit_axes(ax, strict)
    if reverse:
        ax = ax[..., ::-1, :]
    m, lam = _frame(ax)
    m_t = qu.inverse(m)
    y = np.array([0.0, 1.0, 0.0])
    return ax, lam, qu.compose(qu.about(y, -lam), m_t), m, qu.compose(m, qu.about(y, lam)), m_t


@lru_cache(maxsize=256)
def _prepared_one(key: bytes, strict: bool, reverse: bool) -> tuple:
    parts = _prepare(np.frombuffer(key).reshape(3, 3), strict, reverse)
    for p in parts:
        p.setflags(write=False)
    return parts


def _compose_three(prep: tuple, ang: np.ndarray, extrinsic: bool) -> np.ndarray:
    """Three axes of one set: ``R = M R_y(lam) E_xyx(a, b - lam, c) M^T`` (the frame identity
    of the module text, inverted), one Euler kernel call and two products per row."""
    _, lam, _, _, left, m_t = prep
    if not extrinsic:
        ang = ang[..., ::-1]
    e = qu.c_of(ang - [0.0, float(lam), 0.0], qu.F64)
    q = np.empty(e.shape[:-1] + (4,))
    _rs.euler_to_quat(e, q, qu.ORDER, "xyx")
    return qu.compose(left, qu.compose(q, m_t))


def from_davenport(axes: Any, order: Any, angles: Any, degrees: bool) -> np.ndarray:
    extrinsic = _extrinsic(order)
    ax = qu.floats(axes)
    if ax.ndim == 0 or ax.shape[-1] != 3:
        raise ValueError("Axes must be vectors of length 3.")
    ax = np.atleast_2d(ax)
    n = ax.shape[-2]
    if n < 1 or n > 3:
        raise ValueError(f"Expected up to 3 axes, got {n}")
    # Three axes of one set go through the Euler kernel (prepared once per set of axes).
    prep = _prepared(ax, True, not extrinsic) if n == 3 and ax.ndim == 2 else None
    if prep is None:
        ax = _unit_axes(ax, strict=True)
    ang = np.atleast_1d(qu.floats(angles))
    if degrees:
        ang = np.deg2rad(ang)
    try:
        np.broadcast_shapes(ax.shape[:-1], ang.shape)
        ok = ang.shape[-1] == n
    except ValueError:
        ok = False
    if not ok:
        raise ValueError(
            f"Expected `angles` to match number of axes, got {ang.shape} angles and "
            f"{ax.shape} axes."
        )
    dt = qu.common(ax, ang)
    if prep is not None:
        return _compose_three(prep, ang, extrinsic).astype(dt, copy=False)
    q = qu.identity(ang.shape[:-1], dt)
    for i in range(n):
        qi = qu.from_rotvec(qu.c_of(ang[..., i, None] * ax[..., i, :], dt))
        q = qu.compose(qi, q) if extrinsic else qu.compose(q, qi)
    return q


def as_davenport(quat: np.ndarray, axes: Any, order: Any, degrees: bool) -> Tuple[np.ndarray, int]:
    """(angles of shape (..., 3), the number of rows at gimbal lock)."""
    extrinsic = _extrinsic(order)
    ax = qu.floats(axes)
    if ax.ndim < 2 or ax.shape[-2] != 3:
        raise ValueError(f"Expected 3 axes, got {ax.shape}.")
    if ax.shape[-1] != 3:
        raise ValueError("Axes must be vectors of length 3.")
    try:
        lead = np.broadcast_shapes(ax.shape[:-2], quat.shape[:-1])
    except ValueError:
        raise ValueError(
            f"Expected `axes` to match number of rotations, got {ax.shape} axes and "
            f"{quat.shape} rotations."
        ) from None
    ax, lam, left, m, _, _ = _prepared(ax, False, not extrinsic)
    q = qu.compose(left, qu.compose(quat.astype(qu.F64, copy=False), m))
    if q.shape[:-1] != lead:
        q = qu.c_of(np.broadcast_to(q, lead + (4,)), qu.F64)
    angles = np.empty(lead + (3,))
    gimbal = np.empty(lead, dtype=bool)
    locked = _rs.quat_to_euler(q, angles, qu.ORDER, "xyx", gimbal)
    # The kernel's middle angle is in [0, pi], so b in [lam, lam + pi]; scipy's range is
    # [-|lam|, pi - |lam|]: for lam > 0 take the other solution (a + pi, -beta, c + pi). At
    # gimbal lock (beta 0 or pi) both are one rotation with the same wrapped angles.
    other = (lam > 0) & ~gimbal
    if other.any():
        other = np.broadcast_to(other, lead)
        angles[other] = angles[other] * [1.0, -1.0, 1.0] + [np.pi, 0.0, np.pi]
    angles[..., 1] += lam
    if not extrinsic:
        angles = angles[..., ::-1].copy()
        if locked:
            _first_carries(angles, gimbal, np.broadcast_to(ax, lead + (3, 3)))
    angles = (angles + np.pi) % (2.0 * np.pi) - np.pi
    if degrees:
        angles = np.rad2deg(angles)
    return angles.astype(quat.dtype, copy=False), locked


def _first_carries(angles: np.ndarray, gimbal: np.ndarray, rev_axes: np.ndarray) -> None:
    """At gimbal lock the intrinsic angles ``(0, b, t)`` become ``(s t, b, 0)`` (scipy's rule:
    the first angle carries the rotation), where ``s = n1 . R_n2(b) n3`` is +1 or -1: the first
    and the turned third axis coincide or oppose. ``rev_axes`` are the reversed axes."""
    n3, n2, n1 = rev_axes[gimbal, 0], rev_axes[gimbal, 1], rev_axes[gimbal, 2]
    b = angles[gimbal, 1]
    turned = qu.rotate(qu.from_rotvec(b[:, None] * n2), n3, b.shape)
    s = np.sign(np.einsum("ij,ij->i", n1, turned))
    t = angles[gimbal, 2]
    angles[gimbal, 0] = s * t
    angles[gimbal, 2] = 0.0
