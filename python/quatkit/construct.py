"""Constructing quaternion arrays (identity, uniform random) and checking them (is_valid)."""

from __future__ import annotations

from typing import Any, Optional, Sequence, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _plumbing as pl
from . import _quatkit as _rs
from ._names import check_order
from ._plumbing import Floats

ShapeLike = Union[int, Sequence[int], None]


def _shape(shape: ShapeLike) -> tuple:
    if shape is None:
        return ()
    if isinstance(shape, (int, np.integer)):
        return (int(shape),)
    return tuple(int(s) for s in shape)


def identity(shape: ShapeLike = None, *, dtype: Any = np.float64, order: str = "wxyz") -> Floats:
    """Identity quaternions of shape ``shape + (4,)`` (``shape=None``: one, shape ``(4,)``).

    Examples
    --------
    >>> import quatkit as qk
    >>> qk.identity(2, order="xyzw")
    array([[0., 0., 0., 1.],
           [0., 0., 0., 1.]])
    """
    order = check_order(order)
    dt = np.dtype(dtype)
    if dt not in (np.float32, np.float64):
        raise TypeError(f"dtype must be float32 or float64, got {dt}")
    q = np.zeros(_shape(shape) + (4,), dtype=dt)
    q[..., 0 if order == "wxyz" else 3] = 1
    return q


def random(
    n: ShapeLike = None, rng: Any = None, *, dtype: Any = np.float64, order: str = "wxyz"
) -> Floats:
    """Uniformly distributed random rotations (Shoemake's method), unit quaternions of shape
    ``n + (4,)`` (``n=None``: one, shape ``(4,)``).

    Parameters
    ----------
    n : int, tuple of int or None
    rng : numpy.random.Generator, int seed or None
        Passed through :func:`numpy.random.default_rng`.
    dtype : float32 or float64
        Sampled in float64, then rounded.

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> q = qk.random(1000, rng=0)
    >>> q.shape, bool(np.allclose(np.linalg.norm(q, axis=-1), 1))
    ((1000, 4), True)
    """
    order = check_order(order)
    dt = np.dtype(dtype)
    if dt not in (np.float32, np.float64):
        raise TypeError(f"dtype must be float32 or float64, got {dt}")
    gen = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    shape = _shape(n)
    u = gen.random((3,) + shape)
    r1, r2 = np.sqrt(1.0 - u[0]), np.sqrt(u[0])
    t1, t2 = 2.0 * np.pi * u[1], 2.0 * np.pi * u[2]
    w, x, y, z = r2 * np.cos(t2), r1 * np.sin(t1), r1 * np.cos(t1), r2 * np.sin(t2)
    comps = (w, x, y, z) if order == "wxyz" else (x, y, z, w)
    return np.stack(comps, axis=-1).astype(dt, copy=False)


def is_valid(
    q: ArrayLike, *, tol: Optional[float] = None, order: str = "wxyz"
) -> Union[NDArray[np.bool_], np.bool_]:
    """Mask of rows that are finite unit quaternions: ``| |q| - 1 | <= tol``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    tol : float, optional
        Default ``max(1e-6, 64 eps)`` of the dtype: 1e-6 for float64, 7.6e-6 for float32.

    Returns
    -------
    ndarray of bool, shape (...); a numpy bool for one quaternion

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> qk.is_valid([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [np.nan, 0.0, 0.0, 1.0]])
    array([ True, False, False])
    """
    a = pl.contiguous(pl.quat_input(q))
    if tol is None:
        tol = max(1e-6, 64 * float(np.finfo(a.dtype).eps))
    ok = np.empty(a.shape[:-1], dtype=bool)
    _rs.validity(a, ok, order, float(tol))
    return ok[()] if ok.ndim == 0 else ok
