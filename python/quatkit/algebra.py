"""Quaternion algebra: the Hamilton product, conjugate, inverse, normalisation, the canonical
sign, rotating vectors and the rotation angle."""

from __future__ import annotations

from typing import Optional, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _quatkit as _rs
from ._names import check_errors, check_order
from ._plumbing import (
    S3,
    S4,
    as_floats,
    bad_quat_rows,
    bad_vec_rows,
    broadcast,
    contiguous,
    finish,
    lead_shape,
    one_rotation,
    output,
    quat_input,
    raise_bad,
    trailing,
    unary,
)


def multiply(
    p: ArrayLike,
    q: ArrayLike,
    *,
    order: str = "wxyz",
    out: Optional[np.ndarray] = None,
    errors: str = "propagate",
) -> NDArray[np.floating]:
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
    if out is None and errors == "propagate" and one_rotation(p, S4) and one_rotation(q, S4):
        try:
            return _rs.one_multiply(p, q, order)
        except ValueError:
            pass
    strict = check_errors(errors)
    dt, (p, q) = as_floats((p, "p"), (q, "q"))
    trailing(p, 4, "p")
    trailing(q, 4, "q")
    lead = lead_shape(p, q, names=("p", "q"))
    if strict:
        raise_bad(
            lead, "non-finite or zero quaternion in `p` or `q`", bad_quat_rows(p), bad_quat_rows(q)
        )
    if p.ndim == 1 and q.ndim > 1:
        q = contiguous(q)
        work, target = output(out, q.shape, dt, (p, q))
        _rs.compose_one(contiguous(p), q, work, order, False)
    elif q.ndim == 1 and p.ndim > 1:
        p = contiguous(p)
        work, target = output(out, p.shape, dt, (p, q))
        _rs.compose_one(contiguous(q), p, work, order, True)
    else:
        p, q = broadcast(p, lead), broadcast(q, lead)
        work, target = output(out, lead + (4,), dt, (p, q))
        _rs.compose(p, q, work, order)
    return finish(work, target, out)


def conjugate(
    q: ArrayLike, *, order: str = "wxyz", out: Optional[np.ndarray] = None
) -> NDArray[np.floating]:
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
    order = check_order(order)
    a = quat_input(q)
    work, target = output(out, a.shape, a.dtype, (a,))
    work[...] = a
    vec = work[..., 1:] if order == "wxyz" else work[..., :3]
    np.negative(vec, out=vec)
    return finish(work, target, out)


def inverse(
    q: ArrayLike,
    *,
    order: str = "wxyz",
    out: Optional[np.ndarray] = None,
    errors: str = "propagate",
) -> NDArray[np.floating]:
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
    return unary(_rs.inverse, q, order, out, errors)


def normalize(
    q: ArrayLike,
    *,
    order: str = "wxyz",
    out: Optional[np.ndarray] = None,
    errors: str = "propagate",
) -> NDArray[np.floating]:
    """``q / |q|`` row by row (overflow- and underflow-safe).

    Zero or non-finite rows give NaN, or a ``ValueError`` with ``errors="raise"``.

    Examples
    --------
    >>> import quatkit as qk
    >>> qk.normalize([[0.0, 3.0, 0.0, 4.0]])
    array([[0. , 0.6, 0. , 0.8]])
    """
    return unary(_rs.normalize, q, order, out, errors)


def canonical(
    q: ArrayLike,
    *,
    order: str = "wxyz",
    out: Optional[np.ndarray] = None,
    errors: str = "propagate",
) -> NDArray[np.floating]:
    """The sign of each row that makes ``w > 0`` (if ``w == 0``: the first non-zero of ``x, y, z``
    positive), as scipy's ``as_quat(canonical=True)``. Exact.

    Examples
    --------
    >>> import quatkit as qk
    >>> qk.canonical([-1.0, 0.0, 0.0, 0.0])
    array([ 1., -0., -0., -0.])
    """
    return unary(_rs.canonical, q, order, out, errors)


def rotate(
    q: ArrayLike,
    v: ArrayLike,
    *,
    order: str = "wxyz",
    out: Optional[np.ndarray] = None,
    errors: str = "propagate",
) -> NDArray[np.floating]:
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
    if out is None and errors == "propagate" and one_rotation(q, S4) and one_rotation(v, S3):
        try:
            return _rs.one_rotate(q, v, order)
        except ValueError:
            pass
    strict = check_errors(errors)
    dt, (q, v) = as_floats((q, "q"), (v, "v"))
    trailing(q, 4, "q")
    trailing(v, 3, "v")
    lead = lead_shape(q, v, names=("q", "v"))
    if strict:
        raise_bad(
            lead,
            "non-finite or zero quaternion in `q`, or non-finite vector in `v`",
            bad_quat_rows(q),
            bad_vec_rows(v),
        )
    if q.ndim == 1:
        v = contiguous(v)
        work, target = output(out, v.shape, dt, (q, v))
        _rs.rotate_by_one(contiguous(q), v, work, order)
    else:
        q, v = broadcast(q, lead), broadcast(v, lead)
        work, target = output(out, lead + (3,), dt, (q, v))
        _rs.rotate(q, v, work, order)
    return finish(work, target, out)


def angle(
    q: ArrayLike,
    *,
    order: str = "wxyz",
    out: Optional[np.ndarray] = None,
    errors: str = "propagate",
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
    return unary(_rs.angle, q, order, out, errors, tail_out=())
