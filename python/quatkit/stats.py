"""Statistics over rotations: the weighted mean rotation and the angle between rotations."""

from __future__ import annotations

from typing import Optional, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _plumbing as pl
from . import _quatkit as _rs
from ._names import check_errors
from ._plumbing import Floats, Out


def mean(
    q: ArrayLike,
    weights: Optional[ArrayLike] = None,
    *,
    order: str = "wxyz",
    errors: str = "propagate",
) -> Floats:
    """The weighted mean rotation of all rows of ``q`` (scipy's ``Rotation.mean``: Markley's
    chordal L2 mean, the eigenvector of the largest eigenvalue of ``sum w q q^T``; independent of
    the signs of the rows).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        All rows are averaged together (reshape to average groups separately).
    weights : array_like, shape (...), optional
        Non-negative, one per row.
    errors : {"propagate", "raise"}
        With a zero or non-finite row, a negative or non-finite weight, no rows or a zero total
        weight there is no mean: a NaN quaternion, or a ``ValueError`` with ``"raise"``.

    Returns
    -------
    ndarray, shape (4,)
        Unit, ``w >= 0``. Sums and solve in float64 (a float32 mean is the float64 mean rounded).

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> q = qk.from_rotvec([[0.0, 0.0, 0.2], [0.0, 0.0, 0.4]])
    >>> np.round(qk.as_rotvec(qk.mean(q * [[1], [-1]])), 12) + 0.0
    array([0. , 0. , 0.3])
    """
    strict = check_errors(errors)
    if weights is None:
        a = pl.quat_input(q)
        w = None
    else:
        _, (a, w) = pl.as_floats((q, "q"), (weights, "weights"))
        pl.trailing(a, 4, "q")
        if w.shape != a.shape[:-1]:
            raise ValueError(f"`weights` must have shape {a.shape[:-1]}, got {w.shape}")
        w = pl.contiguous(w.reshape(-1))
    flat_q = pl.contiguous(a).reshape(-1, 4)
    if strict:
        masks = [pl.bad_quat_rows(flat_q)]
        if w is not None:
            masks.append(~(np.isfinite(w) & (w >= 0)))
        pl.raise_bad(flat_q.shape[:-1], "non-finite or zero quaternion, or bad weight", *masks)
        if flat_q.shape[0] == 0:
            raise ValueError("mean of no rotations")
        if w is not None and not w.sum() > 0:
            raise ValueError("the weights sum to zero")
    res = np.empty(4, a.dtype)
    _rs.mean(flat_q, res, order, w)
    return res


def angle_between(
    p: ArrayLike, q: ArrayLike, *, order: str = "wxyz", out: Out = None, errors: str = "propagate"
) -> Union[NDArray[np.floating], np.floating]:
    """Angle of the rotation that takes ``p`` to ``q`` (the angle of ``conj(p) * q``), in
    ``[0, pi]`` radians; ``q`` and ``-q`` give the same angle.

    ``4 atan2(|q - p|, |q + p|)`` on the normalised rows after the hemisphere flip: accurate at
    every angle (no ``acos`` loss near 0): 2.5 eps relative above 1 rad, 2.5 eps absolute below.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Quaternions (normalised here); leading shapes broadcast.

    Returns
    -------
    ndarray, shape (broadcast(...)); a numpy scalar for two single quaternions

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> p = [1.0, 0.0, 0.0, 0.0]; q = [np.cos(0.25), 0.0, np.sin(0.25), 0.0]
    >>> round(float(qk.angle_between(p, q)), 12)
    0.5
    """
    dt, p, q, lead = pl.two_inputs(p, q, (4, 4), ("p", "q"), errors)
    p, q = pl.broadcast(p, lead), pl.broadcast(q, lead)
    work, target = pl.output(out, lead, dt, (p, q))
    _rs.angle_between(p, q, work, order)
    return pl.finish(work, target, out)
