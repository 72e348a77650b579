"""Reductions of rotation arrays: the mean over axes and the reduction by symmetry groups.

* Mean: Markley's chordal L2 mean (Markley, Cheng, Crassidis and Oshman, 2007), the principal
  eigenvector of ``K = sum w q q^T``, independent of the rows' signs: quat-core's mean (sums in
  float64, a symmetric 4x4 eigen solve), over all rows or, for some axes, one per kept index.
* Reduce: ``l * p * r`` over all ``l`` of the left and ``r`` of the right group, keeping the one
  of largest ``|w|`` (the smallest rotation angle).
"""

from __future__ import annotations

from typing import Any, Optional, Tuple

import numpy as np

from .. import _quatkit as _rs
from . import _quat as qu


def axes_of(axis: Any, lead: tuple, what: str = "rotation") -> tuple:
    """``axis`` of a mean over ``lead`` as sorted non-negative axes (None: all of them)."""
    ndim = len(lead)
    if axis is None:
        return tuple(range(ndim))
    if isinstance(axis, (int, np.integer)):
        axis = (int(axis),)
    if not isinstance(axis, tuple):
        raise ValueError("`axis` must be None, int, or tuple of ints.")
    if axis and (min(axis) < -ndim or max(axis) >= ndim):
        raise ValueError(f"axis {axis} is out of bounds for {what} with shape {lead}.")
    return tuple(sorted({a % ndim for a in axis}))


def mean_quat(quat: np.ndarray, weights: Any, axis: Any) -> np.ndarray:
    q = quat[None] if quat.ndim == 1 else quat
    lead = q.shape[:-1]
    if lead[0] == 0:
        raise ValueError("Mean of an empty rotation set is undefined.")
    axes = axes_of(axis, lead)
    w = None
    if weights is not None:
        w = np.asarray(weights, dtype=qu.F64)
        if np.any(w < 0):
            raise ValueError("`weights` must be non-negative.")
        try:
            w = np.broadcast_to(w, lead)
        except ValueError:
            raise ValueError(
                "Expected `weights` to be broadcastable to rotation shape, got shape "
                f"{np.shape(weights)} for {lead} rotations."
            ) from None
    if not axes:
        return q.copy()
    keep = tuple(i for i in range(len(lead)) if i not in axes)
    # The reduced axes last and flattened: each kept index is one group of contiguous rows (all
    # rows one group when every axis is reduced).
    order = keep + axes
    qq = np.moveaxis(q, order, tuple(range(len(lead))))
    kept = qq.shape[: len(keep)]
    qq = qu.c_of(qq.reshape(kept + (-1, 4)), quat.dtype)
    ww = None
    if w is not None:
        ww = np.moveaxis(w, order, tuple(range(len(lead))))
        ww = qu.c_of(ww.reshape(kept + (-1,)), quat.dtype)
    out = np.empty(kept + (4,), quat.dtype)
    _rs.mean(qq, out, qu.ORDER, ww)
    return out


def reduce_quat(
    quat: np.ndarray, left: Optional[np.ndarray], right: Optional[np.ndarray]
) -> Tuple[np.ndarray, Any, Any]:
    if left is None and right is None:
        return quat.copy(), None, None
    ident = qu.identity((1,), quat.dtype)
    lq = ident if left is None else np.atleast_2d(left)
    rq = ident if right is None else np.atleast_2d(right)
    p = quat.reshape(-1, 4)
    pr = qu.compose(p[:, None, :], rq[None, :, :])
    # The scalar part of l * x is l_w x_w - l_v . x_v: a dot product with (-l_v, l_w).
    lw = np.concatenate([-lq[:, :3], lq[:, 3:]], axis=-1)
    scal = np.abs(np.einsum("lk,nrk->nlr", lw, pr))
    best = np.argmax(scal.reshape(len(p), -1), axis=1)
    li, ri = best // len(rq), best % len(rq)
    reduced = qu.compose(lq[li], qu.compose(p, rq[ri]))
    lead = quat.shape[:-1]
    reduced = reduced.reshape(lead + (4,))
    li, ri = li.reshape(lead), ri.reshape(lead)
    return reduced, (None if left is None else li), (None if right is None else ri)
