"""Quaternion algebra: the Hamilton product, conjugate, inverse, normalisation, the canonical
sign, rotating vectors and the rotation angle."""

from __future__ import annotations

from typing import Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _plumbing as pl
from . import _quatkit as _rs
from ._plumbing import Floats, Out


def multiply(
    p: ArrayLike, q: ArrayLike, *, order: str = "wxyz", out: Out = None, errors: str = "propagate"
) -> Floats:
    """Hamilton product ``p * q`` row by row: the rotation ``q`` first, then ``p``.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Quaternions in ``order``; leading shapes broadcast (one quaternion against many costs no
        copy).
    order : {"wxyz", "xyzw"}
        Component order of ``p``, ``q`` and the result.
    out : ndarray, optional
        Result array of the broadcast shape and the result dtype.
    errors : {"propagate", "raise"}
        ``"raise"``: a ``ValueError`` if any row of ``p`` or ``q`` is non-finite or zero.

    Returns
    -------
    ndarray, shape (broadcast(...), 4)
        ``p * q``; error at most 2 eps per component (of ``|p| |q|``).

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> i = [0.0, 1.0, 0.0, 0.0]; j = [0.0, 0.0, 1.0, 0.0]
    >>> qk.multiply(i, j)  # i j = k
    array([0., 0., 0., 1.])
    """
    if out is None and errors == "propagate":
        r = _rs.one_multiply(p, q, order)
        if r is not None:
            return r
    dt, p, q, lead = pl.two_inputs(p, q, (4, 4), ("p", "q"), errors)
    if p.ndim == 1 and q.ndim > 1:
        q = pl.contiguous(q)
        work, target = pl.output(out, q.shape, dt, (p, q))
        _rs.compose_one(pl.contiguous(p), q, work, order, False)
    elif q.ndim == 1 and p.ndim > 1:
        p = pl.contiguous(p)
        work, target = pl.output(out, p.shape, dt, (p, q))
        _rs.compose_one(pl.contiguous(q), p, work, order, True)
    else:
        p, q = pl.broadcast(p, lead), pl.broadcast(q, lead)
        work, target = pl.output(out, lead + (4,), dt, (p, q))
        _rs.compose(p, q, work, order)
    return pl.finish(work, target, out)


def conjugate(q: ArrayLike, *, order: str = "wxyz", out: Out = None) -> Floats:
    """Quaternion conjugate ``(w, -x, -y, -z)``: the inverse rotation of a unit quaternion. Exact.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    order : {"wxyz", "xyzw"}

    Returns
    -------
    ndarray, shape (..., 4), the dtype of ``q``

    Examples
    --------
    >>> import quatkit as qk
    >>> qk.conjugate([1.0, 2.0, 3.0, 4.0])
    array([ 1., -2., -3., -4.])
    """
    return pl.map_rows(_rs.conjugate, q, "q", 4, (4,), order, out, "propagate")


def inverse(
    q: ArrayLike, *, order: str = "wxyz", out: Out = None, errors: str = "propagate"
) -> Floats:
    """Quaternion inverse ``q* / |q|^2`` row by row (also for non-unit ``q``).

    Parameters
    ----------
    q : array_like, shape (..., 4)
    order : {"wxyz", "xyzw"}
    out : ndarray, optional
    errors : {"propagate", "raise"}
        Zero rows give NaN (``"propagate"``) or a ``ValueError`` (``"raise"``).

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import quatkit as qk
    >>> qk.inverse([1.0, 2.0, 2.0, 4.0])
    array([ 0.04, -0.08, -0.08, -0.16])
    """
    return pl.map_rows(_rs.inverse, q, "q", 4, (4,), order, out, errors)


def normalize(
    q: ArrayLike, *, order: str = "wxyz", out: Out = None, errors: str = "propagate"
) -> Floats:
    """``q / |q|`` row by row (overflow- and underflow-safe).

    Zero or non-finite rows give NaN, or a ``ValueError`` with ``errors="raise"``.

    Examples
    --------
    >>> import quatkit as qk
    >>> qk.normalize([[0.0, 3.0, 0.0, 4.0]])
    array([[0. , 0.6, 0. , 0.8]])
    """
    return pl.map_rows(_rs.normalize, q, "q", 4, (4,), order, out, errors)


def canonical(
    q: ArrayLike, *, order: str = "wxyz", out: Out = None, errors: str = "propagate"
) -> Floats:
    """The sign of each row that makes ``w > 0`` (if ``w == 0``: the first non-zero of ``x, y, z``
    positive), as scipy's ``as_quat(canonical=True)``. Exact.

    Examples
    --------
    >>> import quatkit as qk
    >>> qk.canonical([-1.0, 0.0, 0.0, 0.0])
    array([ 1., -0., -0., -0.])
    """
    return pl.map_rows(_rs.canonical, q, "q", 4, (4,), order, out, errors)


def rotate(
    q: ArrayLike, v: ArrayLike, *, order: str = "wxyz", out: Out = None, errors: str = "propagate"
) -> Floats:
    """Rotate vectors: ``q v q*`` (active rotation; the same as ``as_matrix(q) @ v``).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Unit quaternions in ``order``.
    v : array_like, shape (..., 3)
        Vectors; leading shapes broadcast with ``q``'s. One quaternion of shape ``(4,)`` with many
        vectors is converted to a matrix once.
    errors : {"propagate", "raise"}
        ``"raise"``: a ``ValueError`` for non-finite or zero quaternion rows and non-finite vectors.

    Returns
    -------
    ndarray, shape (broadcast(...), 3)
        Error at most 3 eps of ``|v|``.

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> q = [np.cos(np.pi / 4), 0.0, 0.0, np.sin(np.pi / 4)]  # 90 degrees about z
    >>> np.round(qk.rotate(q, [[1.0, 0.0, 0.0], [0.0, 0.0, 2.0]]), 12) + 0.0
    array([[0., 1., 0.],
           [0., 0., 2.]])
    """
    if out is None and errors == "propagate":
        r = _rs.one_rotate(q, v, order)
        if r is not None:
            return r
    dt, q, v, lead = pl.two_inputs(q, v, (4, 3), ("q", "v"), errors)
    if q.ndim == 1:
        v = pl.contiguous(v)
        work, target = pl.output(out, v.shape, dt, (q, v))
        _rs.rotate_by_one(pl.contiguous(q), v, work, order)
    else:
        q, v = pl.broadcast(q, lead), pl.broadcast(v, lead)
        work, target = pl.output(out, lead + (3,), dt, (q, v))
        _rs.rotate(q, v, work, order)
    return pl.finish(work, target, out)


def angle(
    q: ArrayLike, *, order: str = "wxyz", out: Out = None, errors: str = "propagate"
) -> Union[NDArray[np.floating], np.floating]:
    """Rotation angle of each quaternion, in ``[0, pi]`` radians (relative error 2 eps at any
    angle).

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (...); a numpy scalar for a single quaternion of shape ``(4,)``

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> float(qk.angle([np.cos(0.25), np.sin(0.25), 0.0, 0.0]))
    0.5
    """
    return pl.map_rows(_rs.angle, q, "q", 4, (), order, out, errors)
