"""quatkit: fast, accurate, vectorised quaternions and 3D rotations for numpy.

The maths runs in Rust (the ``quat-core`` batch kernels: run-time SIMD dispatch, every result within
a stated error bound); this module handles the arrays.

Conventions (the same in every function):

* Quaternions are arrays of shape ``(..., 4)``. ``order="wxyz"`` (the default, scalar first as in
  the maths) or ``order="xyzw"`` (scalar last: ROS, scipy, Eigen storage) says how the four
  components are stored; nothing is ever guessed.
* Hamilton product (``i j = k``). Rotations are active: ``rotate(q, v)`` turns the vector ``v``;
  ``multiply(p, q)`` is the rotation ``q`` followed by ``p``.
* ``q`` and ``-q`` are the same rotation; results keep the sign they compute, except
  :func:`canonical` (``w > 0``, or if ``w == 0`` the first non-zero of ``x, y, z`` positive).
* Euler sequences are scipy's strings: ``"xyz"`` lowercase = extrinsic (fixed axes), ``"XYZ"``
  uppercase = intrinsic (moving axes), 12 sequences each way; transforms3d's ``"sxyz"`` (static)
  and ``"rzyx"`` (rotating) are accepted too. Angles are in radians unless ``degrees=True``.

Arrays:

* Any leading shape; where two arrays meet, their leading shapes broadcast as in numpy.
* float32 in gives float32 out, float64 gives float64 (float32 with float64 gives float64),
  integer arrays become float64, any other dtype is a ``TypeError``.
* Non-contiguous, Fortran-order, negative-stride and read-only inputs are accepted (copied only
  when needed); empty arrays work.
* ``out=``: an array of the result's exact shape and dtype to write into (it may be an input:
  ``normalize(q, out=q)`` works); it is returned.
* A wrong trailing shape is a ``ValueError`` naming the expected and the actual shape.
* Invalid rows (non-finite components, zero quaternions) give NaN (or meaningless) rows, never a
  failed batch; ``errors="raise"`` turns them into a ``ValueError`` that names the first bad row
  and their count, before anything is written.

Large arrays (65536 rows and more) run on all cores, with the GIL released; see
:func:`set_num_threads` and the ``QUATKIT_NUM_THREADS`` environment variable.

>>> import numpy as np, quatkit as qk
>>> q = np.array([np.cos(np.pi / 4), 0.0, 0.0, np.sin(np.pi / 4)])  # 90 degrees about z, wxyz
>>> np.round(qk.rotate(q, [1.0, 0.0, 0.0]), 12) + 0.0
array([0., 1., 0.])
>>> np.round(qk.as_euler(q, "zyx", degrees=True), 9) + 0.0
array([90.,  0.,  0.])
"""

from __future__ import annotations

import os
import warnings
from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _quatkit as _rs

__version__ = "0.1.0"

__all__ = [
    "GimbalLockWarning",
    "angle",
    "angle_between",
    "as_euler",
    "canonical",
    "conjugate",
    "get_num_threads",
    "identity",
    "inverse",
    "is_valid",
    "multiply",
    "normalize",
    "random",
    "rotate",
    "set_num_threads",
]

_ORDERS = ("wxyz", "xyzw")
_ERRORS = ("propagate", "raise")
ShapeLike = Union[int, Sequence[int], None]


class GimbalLockWarning(UserWarning):
    """Some rows of :func:`as_euler` were at gimbal lock (the third angle was set to 0).

    Ask for the per-row mask with ``return_gimbal=True`` to get no warning.
    """


# ----------------------------------------------------------------------------------------------
# Array plumbing (no maths here: shapes, dtypes, contiguity, out=, errors=)


def _check_order(order: str) -> str:
    if order not in _ORDERS:
        raise ValueError(f"order must be 'wxyz' or 'xyzw', got {order!r}")
    return order


def _check_errors(errors: str) -> bool:
    """True when invalid rows must raise."""
    if errors not in _ERRORS:
        raise ValueError(f"errors must be 'propagate' or 'raise', got {errors!r}")
    return errors == "raise"


def _float(x: ArrayLike, name: str) -> np.ndarray:
    """``x`` as a float32 or float64 array (integers become float64, other dtypes TypeError)."""
    a = np.asarray(x)
    dt = a.dtype
    if dt == np.float64 or dt == np.float32:
        return a
    if dt.kind in "iu":
        return a.astype(np.float64)
    raise TypeError(
        f"`{name}` must be an array of float32, float64 or integers, got dtype {dt}"
    )


_F32 = np.dtype(np.float32)
_F64 = np.dtype(np.float64)


def _floats(*named: Tuple[ArrayLike, str]) -> Tuple[np.dtype, list]:
    """Several inputs in one common float dtype: float32 only when all are float32."""
    arrs = [_float(x, n) for x, n in named]
    if all(a.dtype == _F32 for a in arrs):
        return _F32, arrs
    return _F64, [a if a.dtype == _F64 else a.astype(_F64) for a in arrs]


def _trailing(a: np.ndarray, n: int, name: str) -> None:
    if a.ndim == 0 or a.shape[-1] != n:
        raise ValueError(f"`{name}` must have shape (..., {n}), got {a.shape}")


def _c(a: np.ndarray) -> np.ndarray:
    """C-contiguous, copying only when needed."""
    return a if a.flags.c_contiguous else np.ascontiguousarray(a)


def _broadcast(a: np.ndarray, lead: tuple) -> np.ndarray:
    """``a`` (..., k) broadcast to leading shape ``lead``, C-contiguous."""
    if a.shape[:-1] != lead:
        a = np.broadcast_to(a, lead + a.shape[-1:])
    return _c(a)


def _lead(*arrs: np.ndarray, names: Sequence[str]) -> tuple:
    first = arrs[0].shape[:-1]
    if all(a.shape[:-1] == first for a in arrs[1:]):
        return first
    try:
        return np.broadcast_shapes(*(a.shape[:-1] for a in arrs))
    except ValueError:
        shapes = ", ".join(f"`{n}` {a.shape}" for a, n in zip(arrs, names))
        raise ValueError(f"leading shapes do not broadcast: {shapes}") from None


def _out(out: Optional[np.ndarray], shape: tuple, dtype: np.dtype, inputs: Sequence[np.ndarray]):
    """(array the kernel writes, array to copy it into afterwards or None)."""
    if out is None:
        return np.empty(shape, dtype), None
    if not isinstance(out, np.ndarray):
        raise TypeError(f"`out` must be a numpy array, got {type(out).__name__}")
    if out.dtype != dtype:
        raise TypeError(f"`out` must have dtype {dtype}, got {out.dtype}")
    if out.shape != shape:
        raise ValueError(f"`out` must have shape {shape}, got {out.shape}")
    if not out.flags.writeable:
        raise ValueError("`out` is read-only")
    if out.flags.c_contiguous and not any(np.may_share_memory(out, a) for a in inputs):
        return out, None
    return np.empty(shape, dtype), out


def _finish(work: np.ndarray, target: Optional[np.ndarray], out: Optional[np.ndarray]):
    if target is not None:
        target[...] = work
        return target
    if out is None and work.ndim == 0:
        return work[()]
    return work


def _bad_quat_rows(q: np.ndarray) -> np.ndarray:
    """Mask of rows that are not usable quaternions: a non-finite component or all zero."""
    return ~np.isfinite(q).all(axis=-1) | ~(q != 0).any(axis=-1)


def _bad_vec_rows(v: np.ndarray) -> np.ndarray:
    return ~np.isfinite(v).all(axis=-1)


def _raise_bad(lead: tuple, what: str, *masks: np.ndarray) -> None:
    """ValueError naming the first bad row and the count, if any mask has a True row."""
    bad = None
    for m in masks:
        m = np.broadcast_to(m, lead)
        bad = m if bad is None else (bad | m)
    if bad is None or not bad.any():
        return
    flat = np.flatnonzero(bad)
    first = int(flat[0])
    where = f"row {first}"
    if len(lead) > 1:
        where += f" (index {tuple(int(i) for i in np.unravel_index(first, lead))})"
    elif len(lead) == 0:
        where = "the only row"
    raise ValueError(
        f"{flat.size} invalid row(s) ({what}); first at {where}"
    )


def _quat_input(q: ArrayLike, name: str = "q") -> np.ndarray:
    a = _float(q, name)
    _trailing(a, 4, name)
    return a


def _unary(kernel, q, order, out, errors, name="q"):
    order = _check_order(order)
    strict = _check_errors(errors)
    a = _quat_input(q, name)
    if strict:
        _raise_bad(a.shape[:-1], f"non-finite or zero quaternion in `{name}`", _bad_quat_rows(a))
    a = _c(a)
    work, target = _out(out, a.shape, a.dtype, (a,))
    kernel(a, work, order)
    return _finish(work, target, out)


# ----------------------------------------------------------------------------------------------
# Algebra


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
    order = _check_order(order)
    strict = _check_errors(errors)
    dt, (p, q) = _floats((p, "p"), (q, "q"))
    _trailing(p, 4, "p")
    _trailing(q, 4, "q")
    lead = _lead(p, q, names=("p", "q"))
    if strict:
        _raise_bad(
            lead, "non-finite or zero quaternion in `p` or `q`", _bad_quat_rows(p), _bad_quat_rows(q)
        )
    if p.ndim == 1 and q.ndim > 1:
        q = _c(q)
        work, target = _out(out, q.shape, dt, (p, q))
        _rs.compose_one(_c(p), False, q, work, order)
    elif q.ndim == 1 and p.ndim > 1:
        p = _c(p)
        work, target = _out(out, p.shape, dt, (p, q))
        _rs.compose_one(_c(q), True, p, work, order)
    else:
        p, q = _broadcast(p, lead), _broadcast(q, lead)
        work, target = _out(out, lead + (4,), dt, (p, q))
        _rs.compose(p, q, work, order)
    return _finish(work, target, out)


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
    order = _check_order(order)
    a = _quat_input(q)
    work, target = _out(out, a.shape, a.dtype, (a,))
    work[...] = a
    vec = work[..., 1:] if order == "wxyz" else work[..., :3]
    np.negative(vec, out=vec)
    return _finish(work, target, out)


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
    return _unary(_rs.inverse, q, order, out, errors)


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
    return _unary(_rs.normalize, q, order, out, errors)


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
    return _unary(_rs.canonical, q, order, out, errors)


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
    order = _check_order(order)
    strict = _check_errors(errors)
    dt, (q, v) = _floats((q, "q"), (v, "v"))
    _trailing(q, 4, "q")
    _trailing(v, 3, "v")
    lead = _lead(q, v, names=("q", "v"))
    if strict:
        _raise_bad(
            lead,
            "non-finite or zero quaternion in `q`, or non-finite vector in `v`",
            _bad_quat_rows(q),
            _bad_vec_rows(v),
        )
    if q.ndim == 1:
        v = _c(v)
        work, target = _out(out, v.shape, dt, (q, v))
        _rs.rotate_by_one(_c(q), v, work, order)
    else:
        q, v = _broadcast(q, lead), _broadcast(v, lead)
        work, target = _out(out, lead + (3,), dt, (q, v))
        _rs.rotate(q, v, work, order)
    return _finish(work, target, out)


def angle(
    q: ArrayLike,
    *,
    order: str = "wxyz",
    out: Optional[np.ndarray] = None,
    errors: str = "propagate",
) -> Union[NDArray[np.floating], np.floating]:
    """Rotation angle of each quaternion, in ``[0, pi]`` radians (relative error 2 eps at any angle).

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
    order = _check_order(order)
    strict = _check_errors(errors)
    a = _quat_input(q)
    if strict:
        _raise_bad(a.shape[:-1], "non-finite or zero quaternion in `q`", _bad_quat_rows(a))
    a = _c(a)
    work, target = _out(out, a.shape[:-1], a.dtype, (a,))
    _rs.angle(a, work, order)
    return _finish(work, target, out)


def angle_between(
    p: ArrayLike,
    q: ArrayLike,
    *,
    order: str = "wxyz",
    out: Optional[np.ndarray] = None,
    errors: str = "propagate",
) -> Union[NDArray[np.floating], np.floating]:
    """Angle of the rotation that takes ``p`` to ``q`` (the angle of ``conj(p) * q``), in
    ``[0, pi]`` radians; ``q`` and ``-q`` give the same angle.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Unit quaternions; leading shapes broadcast.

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
    order = _check_order(order)
    strict = _check_errors(errors)
    dt, (p, q) = _floats((p, "p"), (q, "q"))
    _trailing(p, 4, "p")
    _trailing(q, 4, "q")
    lead = _lead(p, q, names=("p", "q"))
    if strict:
        _raise_bad(
            lead, "non-finite or zero quaternion in `p` or `q`", _bad_quat_rows(p), _bad_quat_rows(q)
        )
    rel = multiply(conjugate(p, order=order), q, order=order)
    rel = _c(rel)
    work, target = _out(out, lead, dt, (rel,))
    _rs.angle(rel, work, order)
    return _finish(work, target, out)


# ----------------------------------------------------------------------------------------------
# Conversions


def as_euler(
    q: ArrayLike,
    seq: str,
    degrees: bool = False,
    *,
    order: str = "wxyz",
    out: Optional[np.ndarray] = None,
    return_gimbal: bool = False,
    errors: str = "propagate",
) -> Any:
    """Euler angles of each quaternion, in any of the 24 conventions.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions in ``order`` (need not be unit).
    seq : str
        ``"xyz"`` ... lowercase: extrinsic (fixed axes); ``"XYZ"`` ... uppercase: intrinsic (moving
        axes); all 12 axis sequences each way (Tait-Bryan ``"zyx"``, proper ``"zxz"``), and the
        transforms3d spellings ``"sxyz"`` (static = extrinsic) and ``"rzyx"`` (rotating = intrinsic).
        The angles are given in the order of ``seq``: ``as_euler(q, "ZYX")`` is yaw, pitch, roll.
    degrees : bool
        Degrees instead of radians.
    return_gimbal : bool
        Also return a boolean mask of shape ``(...)``, True at gimbal lock; no warning is given.
        Without it, one :class:`GimbalLockWarning` per call names the number of locked rows.
    errors : {"propagate", "raise"}
        Non-finite rows give NaN angles, or a ``ValueError`` with ``"raise"``.

    Returns
    -------
    angles : ndarray, shape (..., 3)
        First and third angle in ``(-pi, pi]``; the middle one in ``[-pi/2, pi/2]`` (Tait-Bryan) or
        ``[0, pi]`` (proper). At gimbal lock the third angle is 0 (scipy's choice) and the first
        carries the whole rotation. Middle angle within 2 eps, round trip within 5 eps.
    gimbal : ndarray of bool, shape (...)
        Only with ``return_gimbal=True``.

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> q = [np.cos(0.5), 0.0, 0.0, np.sin(0.5)]  # 1 rad about z
    >>> np.round(qk.as_euler(q, "ZYX"), 12) + 0.0
    array([1., 0., 0.])
    >>> angles, locked = qk.as_euler([[1.0, 0.0, 1.0, 0.0]], "xyz", return_gimbal=True)
    >>> locked
    array([ True])
    """
    order = _check_order(order)
    strict = _check_errors(errors)
    _rs.parse_euler_seq(seq)
    a = _quat_input(q)
    lead = a.shape[:-1]
    if strict:
        _raise_bad(lead, "non-finite or zero quaternion in `q`", _bad_quat_rows(a))
    a = _c(a)
    work, target = _out(out, lead + (3,), a.dtype, (a,))
    gimbal = np.empty(lead, dtype=bool) if return_gimbal else None
    locked = _rs.quat_to_euler(a, seq, work, order, gimbal)
    if degrees:
        np.degrees(work, out=work)
    if locked and not return_gimbal:
        n = int(np.prod(lead, dtype=np.int64))
        warnings.warn(
            f"{locked} of {n} rotation(s) at gimbal lock for {seq!r}: the third angle was set to 0 "
            "(pass return_gimbal=True for the per-row mask and no warning)",
            GimbalLockWarning,
            stacklevel=2,
        )
    res = _finish(work, target, out)
    if return_gimbal:
        return res, (gimbal[()] if gimbal.ndim == 0 else gimbal)
    return res


# ----------------------------------------------------------------------------------------------
# Construction and checks


def _shape(shape: ShapeLike) -> tuple:
    if shape is None:
        return ()
    if isinstance(shape, (int, np.integer)):
        return (int(shape),)
    return tuple(int(s) for s in shape)


def identity(
    shape: ShapeLike = None, *, dtype: Any = np.float64, order: str = "wxyz"
) -> NDArray[np.floating]:
    """Identity quaternions of shape ``shape + (4,)`` (``shape=None``: one, shape ``(4,)``).

    Examples
    --------
    >>> import quatkit as qk
    >>> qk.identity(2, order="xyzw")
    array([[0., 0., 0., 1.],
           [0., 0., 0., 1.]])
    """
    order = _check_order(order)
    dt = np.dtype(dtype)
    if dt not in (np.float32, np.float64):
        raise TypeError(f"dtype must be float32 or float64, got {dt}")
    q = np.zeros(_shape(shape) + (4,), dtype=dt)
    q[..., 0 if order == "wxyz" else 3] = 1
    return q


def random(
    n: ShapeLike = None,
    rng: Any = None,
    *,
    dtype: Any = np.float64,
    order: str = "wxyz",
) -> NDArray[np.floating]:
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
    order = _check_order(order)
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
    _check_order(order)
    a = _quat_input(q)
    if tol is None:
        tol = max(1e-6, 64 * float(np.finfo(a.dtype).eps))
    with np.errstate(over="ignore", invalid="ignore"):
        n = np.sqrt(np.sum(np.square(a, dtype=np.float64), axis=-1))
        ok = np.isfinite(a).all(axis=-1) & (np.abs(n - 1.0) <= tol)
    return ok[()] if ok.ndim == 0 else ok


# ----------------------------------------------------------------------------------------------
# Threads


def set_num_threads(n: Optional[int] = None) -> None:
    """Threads used for large arrays (65536 rows and more): ``n >= 1``, or ``None`` / 0 for all
    cores (the default). Also set by the ``QUATKIT_NUM_THREADS`` environment variable at import.
    Results are identical for every thread count.
    """
    if n is None:
        n = 0
    n = int(n)
    if n < 0:
        raise ValueError(f"the number of threads must be >= 0, got {n}")
    _rs.set_num_threads(n)


def get_num_threads() -> int:
    """The number of threads used for large arrays."""
    return int(_rs.get_num_threads())


def _init_threads() -> None:
    env = os.environ.get("QUATKIT_NUM_THREADS", "").strip()
    if not env:
        return
    try:
        n = int(env)
        if n < 0:
            raise ValueError
    except ValueError:
        warnings.warn(
            f"QUATKIT_NUM_THREADS={env!r} is not a non-negative integer; using all cores",
            RuntimeWarning,
            stacklevel=2,
        )
        return
    _rs.set_num_threads(n)


_init_threads()
