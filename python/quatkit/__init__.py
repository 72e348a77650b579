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

Choices worth knowing (each function's docstring has the details):

* :func:`from_matrix` tests every matrix (``|M^T M - I|_F`` within a dtype tolerance and
  ``det > 0``): rotations convert exactly; others get the nearest rotation, as scipy's
  orthogonalisation does (NaN for reflections, singular or non-finite matrices), or a
  ``ValueError`` with ``errors="raise"``.
* :func:`resample` times are int64 nanoseconds, float seconds (read to the nanosecond) or
  datetime64/timedelta64; unsorted times are a ``ValueError``; queries outside the keys give NaN.
* A single float64 rotation (a C-contiguous ndarray of shape (4,), (3,) or (3, 3)) takes a fast
  path of well under a microsecond per call for the conversions, ``multiply`` and ``rotate``.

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
    "MATRIX_TOL",
    "UnflipState",
    "angle",
    "angle_between",
    "as_axis_angle",
    "as_euler",
    "as_matrix",
    "as_mrp",
    "as_rotvec",
    "canonical",
    "conjugate",
    "convert",
    "from_axis_angle",
    "from_euler",
    "from_matrix",
    "from_mrp",
    "from_rotvec",
    "get_num_threads",
    "identity",
    "inverse",
    "is_valid",
    "mean",
    "multiply",
    "normalize",
    "random",
    "resample",
    "rotate",
    "set_num_threads",
    "slerp",
    "unflip",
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
# Shapes of one rotation, for the single-rotation fast paths (a float64 C-contiguous ndarray of
# exactly this shape goes straight to the compiled function; a non-contiguous one is refused
# there and takes the general path).
_S3, _S4, _S33 = (3,), (4,), (3, 3)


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


def _raise_first(lead: tuple, what: str, count: int, first: int) -> None:
    where = f"row {first}"
    if len(lead) > 1:
        where += f" (index {tuple(int(i) for i in np.unravel_index(first, lead))})"
    elif len(lead) == 0:
        where = "the only row"
    raise ValueError(f"{count} invalid row(s) ({what}); first at {where}")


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
    if (
        out is None
        and type(p) is np.ndarray
        and type(q) is np.ndarray
        and p.dtype is _F64
        and q.dtype is _F64
        and p.shape == _S4
        and q.shape == _S4
        and errors == "propagate"
    ):
        try:
            return _rs.one2("multiply", p, q, order)
        except ValueError:
            pass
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
    if (
        out is None
        and type(q) is np.ndarray
        and type(v) is np.ndarray
        and q.dtype is _F64
        and v.dtype is _F64
        and q.shape == _S4
        and v.shape == _S3
        and errors == "propagate"
    ):
        try:
            return _rs.one2("rotate", q, v, order)
        except ValueError:
            pass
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


# ----------------------------------------------------------------------------------------------
# Conversions


def _warn_gimbal(locked: int, n: int, seq: str) -> None:
    warnings.warn(
        f"{locked} of {n} rotation(s) at gimbal lock for {seq!r}: the third angle was set to 0 "
        "(pass return_gimbal=True for the per-row mask and no warning)",
        GimbalLockWarning,
        stacklevel=3,
    )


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
    if (
        out is None
        and type(q) is np.ndarray
        and q.dtype is _F64
        and q.shape == _S4
        and not degrees
        and errors == "propagate"
    ):
        try:
            r, locked = _rs.one_as_euler(q, seq, order)
        except ValueError:
            pass
        else:
            if return_gimbal:
                return r, np.bool_(locked)
            if locked:
                _warn_gimbal(1, 1, seq)
            return r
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
        _warn_gimbal(locked, int(np.prod(lead, dtype=np.int64)), seq)
    res = _finish(work, target, out)
    if return_gimbal:
        return res, (gimbal[()] if gimbal.ndim == 0 else gimbal)
    return res


def _map(kernel, x, n_in, tail_out, order, out, strict, name, what, bad, *extra, in_tail=None):
    """Runs a one-input kernel ``kernel(x, work, *extra, order)`` on x (..., n_in)."""
    a = _float(x, name)
    if in_tail is None:
        _trailing(a, n_in, name)
        lead = a.shape[:-1]
    else:
        if a.shape[-len(in_tail):] != in_tail or a.ndim < len(in_tail):
            raise ValueError(
                f"`{name}` must have shape (..., {', '.join(map(str, in_tail))}), got {a.shape}"
            )
        lead = a.shape[: -len(in_tail)]
    if strict:
        _raise_bad(lead, what, bad(a))
    a = _c(a)
    work, target = _out(out, lead + tail_out, a.dtype, (a,))
    kernel(a, work, *extra, order)
    return _finish(work, target, out)


def _bad_mat_rows(m: np.ndarray) -> np.ndarray:
    return ~np.isfinite(m).all(axis=(-2, -1))


_QUAT_BAD = "non-finite or zero quaternion in `q`"

#: Default tolerance of :func:`from_matrix` on ``|M^T M - I|_F`` per dtype.
MATRIX_TOL = {np.dtype(np.float64): 1e-12, np.dtype(np.float32): 1e-5}


def as_matrix(
    q: ArrayLike,
    *,
    order: str = "wxyz",
    out: Optional[np.ndarray] = None,
    errors: str = "propagate",
) -> NDArray[np.floating]:
    """Rotation matrices of quaternions (active, acting on column vectors, row-major as numpy).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Unit quaternions in ``order`` (a non-unit ``q`` gives ``|q|^2 R(q/|q|)``; normalise
        first if your data drift).
    order : {"wxyz", "xyzw"}
    out : ndarray, shape (..., 3, 3), optional
    errors : {"propagate", "raise"}
        Non-finite rows give NaN matrices, or a ``ValueError`` with ``"raise"``.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``R @ v`` rotates ``v`` as :func:`rotate` does. Each element within 2 eps.

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> q = [np.cos(np.pi / 4), 0.0, 0.0, np.sin(np.pi / 4)]  # 90 degrees about z
    >>> np.round(qk.as_matrix(q), 12) + 0.0
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    if (
        out is None
        and type(q) is np.ndarray
        and q.dtype is _F64
        and q.shape == _S4
        and errors == "propagate"
    ):
        try:
            return _rs.one("as_matrix", q, order)
        except ValueError:
            pass
    order = _check_order(order)
    strict = _check_errors(errors)
    return _map(_rs.quat_to_matrix, q, 4, (3, 3), order, out, strict, "q", _QUAT_BAD, _bad_quat_rows)


def from_matrix(
    m: ArrayLike,
    *,
    order: str = "wxyz",
    out: Optional[np.ndarray] = None,
    errors: str = "propagate",
    nearest: bool = False,
    tol: Optional[float] = None,
) -> NDArray[np.floating]:
    """Unit quaternions of rotation matrices (row-major, acting on column vectors).

    Every row is tested in the same pass: a rotation within ``tol`` (all entries finite,
    ``|M^T M - I|_F <= tol`` and ``det M > 0``) is converted exactly (Shepperd/Markley, within
    2 eps, 180 degrees included).

    Rows that fail the test:

    * ``errors="propagate"`` (default): like scipy (which orthogonalises every input), a finite
      matrix with ``det > 0`` gives the quaternion of its **nearest rotation** (Frobenius norm; any
      noise, drift or uniform scale absorbed, within 10 eps of the SVD optimum); a non-finite
      matrix or one with ``det <= 0`` (reflection, singular) gives a NaN row, where scipy would
      give a rotation for a reflection, or raise.
    * ``errors="raise"``: a ``ValueError`` naming the first such row and their count (nothing is
      written).

    Parameters
    ----------
    m : array_like, shape (..., 3, 3)
    order : {"wxyz", "xyzw"}
        Order of the result.
    nearest : bool
        Convert every row through the nearest rotation (slower: an iterative 4x4 eigen solve per
        row) without the test; ``errors`` then only catches non-finite rows.
    tol : float, optional
        Orthogonality tolerance; default 1e-12 for float64 and 1e-5 for float32 (a rounded
        rotation has an error of a few eps). Rows within ``tol`` of a rotation but not on it are
        converted by the exact formula, whose result differs from the nearest rotation by about
        ``tol`` radians at most.

    Returns
    -------
    ndarray, shape (..., 4)
        Sign: not canonicalised (use :func:`canonical`).

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> m = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]  # 90 degrees about z
    >>> np.round(qk.from_matrix(m), 12) + 0.0
    array([0.70710678, 0.        , 0.        , 0.70710678])
    >>> qk.from_matrix(np.diag([1.0, 1.0, -1.0]), errors="raise")
    Traceback (most recent call last):
    ...
    ValueError: 1 invalid row(s) (not a rotation matrix within tol=1e-12: non-finite, not orthogonal, or det <= 0); first at the only row
    """
    if (
        out is None
        and type(m) is np.ndarray
        and m.dtype is _F64
        and m.shape == _S33
        and errors == "propagate"
        and not nearest
        and tol is None
    ):
        try:
            return _rs.one("from_matrix", m, order)
        except ValueError:
            pass
    order = _check_order(order)
    strict = _check_errors(errors)
    a = _float(m, "m")
    if a.ndim < 2 or a.shape[-2:] != (3, 3):
        raise ValueError(f"`m` must have shape (..., 3, 3), got {a.shape}")
    lead = a.shape[:-2]
    a = _c(a)
    t = MATRIX_TOL[a.dtype] if tol is None else float(tol)
    what = f"not a rotation matrix within tol={t:g}: non-finite, not orthogonal, or det <= 0"
    if strict and not nearest:
        bad, first = _rs.matrix_to_quat(a, a, order, "validate", t)
        if bad:
            _raise_first(lead, what, bad, first)
    if strict and nearest:
        _raise_bad(lead, "non-finite matrix in `m`", _bad_mat_rows(a))
    work, target = _out(out, lead + (4,), a.dtype, (a,))
    _rs.matrix_to_quat(a, work, order, "nearest" if nearest else "checked", t)
    return _finish(work, target, out)


def from_euler(
    angles: ArrayLike,
    seq: str,
    degrees: bool = False,
    *,
    order: str = "wxyz",
    out: Optional[np.ndarray] = None,
    errors: str = "propagate",
) -> NDArray[np.floating]:
    """Quaternions of Euler angles, in any of the 24 conventions (see :func:`as_euler` for ``seq``).

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        The three angles in the order of ``seq`` (``from_euler([yaw, pitch, roll], "ZYX")``).
    seq : str
        ``"xyz"`` lowercase extrinsic, ``"XYZ"`` uppercase intrinsic, or ``"sxyz"`` / ``"rzyx"``.
    degrees : bool
    errors : {"propagate", "raise"}
        Non-finite angles give NaN rows, or a ``ValueError`` with ``"raise"``.

    Returns
    -------
    ndarray, shape (..., 4)
        Within 2 eps (float32: computed in float64, then rounded).

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> np.round(qk.from_euler([90.0, 0.0, 0.0], "ZYX", degrees=True), 12) + 0.0
    array([0.70710678, 0.        , 0.        , 0.70710678])
    """
    if (
        out is None
        and type(angles) is np.ndarray
        and angles.dtype is _F64
        and angles.shape == _S3
        and not degrees
        and errors == "propagate"
    ):
        try:
            return _rs.one_euler(angles, seq, order)
        except ValueError:
            pass
    order = _check_order(order)
    strict = _check_errors(errors)
    _rs.parse_euler_seq(seq)
    a = _float(angles, "angles")
    if degrees:
        a = np.radians(a)
    return _map(
        lambda x, w, o: _rs.euler_to_quat(x, seq, w, o), a, 3, (4,), order, out, strict,
        "angles", "non-finite angle in `angles`", _bad_vec_rows,
    )


def from_rotvec(
    v: ArrayLike,
    degrees: bool = False,
    *,
    order: str = "wxyz",
    out: Optional[np.ndarray] = None,
    errors: str = "propagate",
) -> NDArray[np.floating]:
    """Quaternions of rotation vectors ``angle * unit_axis`` (the exponential map).

    Parameters
    ----------
    v : array_like, shape (..., 3)
        Radians (or degrees with ``degrees=True``); any length (angles beyond pi wrap).

    Returns
    -------
    ndarray, shape (..., 4)
        ``(cos(t/2), sin(t/2) v/t)``, ``t = |v|``; relative error 2 eps at every angle.

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> np.round(qk.from_rotvec([0.0, 0.0, np.pi / 2]), 12) + 0.0
    array([0.70710678, 0.        , 0.        , 0.70710678])
    """
    if (
        out is None
        and type(v) is np.ndarray
        and v.dtype is _F64
        and v.shape == _S3
        and not degrees
        and errors == "propagate"
    ):
        try:
            return _rs.one("from_rotvec", v, order)
        except ValueError:
            pass
    order = _check_order(order)
    strict = _check_errors(errors)
    a = _float(v, "v")
    if degrees:
        a = np.radians(a)
    return _map(
        _rs.rotvec_to_quat, a, 3, (4,), order, out, strict, "v", "non-finite rotation vector",
        _bad_vec_rows,
    )


def as_rotvec(
    q: ArrayLike,
    degrees: bool = False,
    *,
    order: str = "wxyz",
    out: Optional[np.ndarray] = None,
    errors: str = "propagate",
) -> NDArray[np.floating]:
    """Rotation vectors ``angle * unit_axis`` of quaternions (the log map), angle in ``[0, pi]``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions (need not be unit; ``q`` and ``-q`` give the same vector).
    degrees : bool

    Returns
    -------
    ndarray, shape (..., 3)
        ``2 atan2(|v|, |w|)`` times the unit axis; relative error 2 eps at every angle. Zero or
        non-finite rows give NaN.

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> np.round(qk.as_rotvec([np.cos(0.25), 0.0, np.sin(0.25), 0.0]), 12) + 0.0
    array([0. , 0.5, 0. ])
    """
    if (
        out is None
        and type(q) is np.ndarray
        and q.dtype is _F64
        and q.shape == _S4
        and not degrees
        and errors == "propagate"
    ):
        try:
            return _rs.one("as_rotvec", q, order)
        except ValueError:
            pass
    order = _check_order(order)
    strict = _check_errors(errors)
    r = _map(_rs.quat_to_rotvec, q, 4, (3,), order, out, strict, "q", _QUAT_BAD, _bad_quat_rows)
    if degrees:
        np.degrees(r, out=r)
    return r


def from_mrp(
    p: ArrayLike,
    *,
    order: str = "wxyz",
    out: Optional[np.ndarray] = None,
    errors: str = "propagate",
) -> NDArray[np.floating]:
    """Quaternions of modified Rodrigues parameters ``p = axis tan(angle / 4)`` (scipy's
    ``from_mrp``; any length, shadow sets included).

    Returns
    -------
    ndarray, shape (..., 4)
        ``((1 - |p|^2), 2 p) / (1 + |p|^2)``: unit, within 2 eps.

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> np.round(qk.from_mrp([0.0, 0.0, np.tan(np.pi / 8)]), 12) + 0.0
    array([0.70710678, 0.        , 0.        , 0.70710678])
    """
    if out is None and type(p) is np.ndarray and p.dtype is _F64 and p.shape == _S3 and errors == "propagate":
        try:
            return _rs.one("from_mrp", p, order)
        except ValueError:
            pass
    order = _check_order(order)
    strict = _check_errors(errors)
    return _map(_rs.mrp_to_quat, p, 3, (4,), order, out, strict, "p", "non-finite MRP", _bad_vec_rows)


def as_mrp(
    q: ArrayLike,
    *,
    order: str = "wxyz",
    out: Optional[np.ndarray] = None,
    errors: str = "propagate",
) -> NDArray[np.floating]:
    """Modified Rodrigues parameters ``axis tan(angle / 4)`` of quaternions, ``|p| <= 1`` (the sign
    of ``q`` with ``w >= 0`` is used, as scipy's ``as_mrp``).

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> np.round(qk.as_mrp([np.cos(np.pi / 4), 0.0, 0.0, np.sin(np.pi / 4)]), 12) + 0.0
    array([0.        , 0.        , 0.41421356])
    """
    if out is None and type(q) is np.ndarray and q.dtype is _F64 and q.shape == _S4 and errors == "propagate":
        try:
            return _rs.one("as_mrp", q, order)
        except ValueError:
            pass
    order = _check_order(order)
    strict = _check_errors(errors)
    return _map(_rs.quat_to_mrp, q, 4, (3,), order, out, strict, "q", _QUAT_BAD, _bad_quat_rows)


def from_axis_angle(
    axis: ArrayLike,
    angle: ArrayLike,
    degrees: bool = False,
    *,
    order: str = "wxyz",
    out: Optional[np.ndarray] = None,
    errors: str = "propagate",
) -> NDArray[np.floating]:
    """Quaternions of rotations by ``angle`` about ``axis`` (right-hand rule).

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Need not be unit (it is normalised); a zero axis gives a NaN row.
    angle : array_like, shape (...)
        Broadcasts with ``axis.shape[:-1]``. Radians, or degrees with ``degrees=True``.

    Returns
    -------
    ndarray, shape (broadcast(...), 4)

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> np.round(qk.from_axis_angle([0.0, 0.0, 2.0], 90.0, degrees=True), 12) + 0.0
    array([0.70710678, 0.        , 0.        , 0.70710678])
    """
    order = _check_order(order)
    strict = _check_errors(errors)
    dt, (ax, an) = _floats((axis, "axis"), (angle, "angle"))
    _trailing(ax, 3, "axis")
    if degrees:
        an = np.radians(an)
    try:
        lead = np.broadcast_shapes(ax.shape[:-1], an.shape)
    except ValueError:
        raise ValueError(
            f"leading shapes do not broadcast: `axis` {ax.shape}, `angle` {an.shape}"
        ) from None
    if strict:
        _raise_bad(
            lead,
            "zero or non-finite axis, or non-finite angle",
            _bad_vec_rows(ax) | ~(ax != 0).any(axis=-1),
            ~np.isfinite(an),
        )
    ax = _broadcast(ax, lead)
    an = _c(np.broadcast_to(an, lead))
    work, target = _out(out, lead + (4,), dt, (ax, an))
    _rs.axis_angle_to_quat(ax, an, work, order)
    return _finish(work, target, out)


def as_axis_angle(
    q: ArrayLike,
    degrees: bool = False,
    *,
    order: str = "wxyz",
    errors: str = "propagate",
) -> Tuple[Any, Any]:
    """Unit axis and angle in ``[0, pi]`` of each quaternion (``w >= 0`` chosen).

    Returns
    -------
    axis : ndarray, shape (..., 3)
        The identity gives ``[1, 0, 0]``.
    angle : ndarray, shape (...); a numpy scalar for one quaternion
        Relative error 2 eps at every angle.

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> axis, angle = qk.as_axis_angle([np.cos(0.25), 0.0, 0.0, -np.sin(0.25)])
    >>> axis + 0.0, round(float(angle), 12)
    (array([ 0.,  0., -1.]), 0.5)
    """
    order = _check_order(order)
    strict = _check_errors(errors)
    a = _quat_input(q)
    lead = a.shape[:-1]
    if strict:
        _raise_bad(lead, _QUAT_BAD, _bad_quat_rows(a))
    a = _c(a)
    axis = np.empty(lead + (3,), a.dtype)
    ang = np.empty(lead, a.dtype)
    _rs.quat_to_axis_angle(a, axis, ang, order)
    if degrees:
        np.degrees(ang, out=ang)
    return axis, (ang[()] if ang.ndim == 0 else ang)


# ----------------------------------------------------------------------------------------------
# Interpolation and series


def slerp(
    q0: ArrayLike,
    q1: ArrayLike,
    t: ArrayLike,
    *,
    order: str = "wxyz",
    out: Optional[np.ndarray] = None,
    errors: str = "propagate",
) -> NDArray[np.floating]:
    """Spherical linear interpolation from ``q0`` (``t = 0``) to ``q1`` (``t = 1``), along the
    shortest arc (``q1`` flipped into ``q0``'s hemisphere), at constant angular speed.

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
    t : float or array_like, shape (...)
        ``q0``, ``q1`` and ``t`` broadcast together: ``slerp(a, b, np.linspace(0, 1, 5))`` gives
        5 quaternions for one pair. ``t`` outside ``[0, 1]`` extrapolates. A Python float or a 0-d
        ``t`` is one fraction for every row.

    Returns
    -------
    ndarray, shape (broadcast(...), 4)
        Rotation error 2 eps, unit within 2 eps, exactly ``q0`` at ``t = 0`` and ``+-q1`` at
        ``t = 1``, never NaN for ``q1 = +-q0``. Zero or non-finite rows (or ``t``) give NaN.

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> z90 = [np.cos(np.pi / 4), 0.0, 0.0, np.sin(np.pi / 4)]
    >>> np.round(qk.as_rotvec(qk.slerp(qk.identity(), z90, [0.5, 1.0])), 12) + 0.0
    array([[0.        , 0.        , 0.78539816],
           [0.        , 0.        , 1.57079633]])
    """
    if (
        out is None
        and type(q0) is np.ndarray
        and type(q1) is np.ndarray
        and type(t) is float
        and q0.dtype is _F64
        and q1.dtype is _F64
        and q0.shape == _S4
        and q1.shape == _S4
        and errors == "propagate"
    ):
        try:
            return _rs.one_slerp(q0, q1, t, order)
        except ValueError:
            pass
    order = _check_order(order)
    strict = _check_errors(errors)
    scalar_t = isinstance(t, (float, int)) and not isinstance(t, bool)
    if scalar_t:
        dt, (q0, q1) = _floats((q0, "q0"), (q1, "q1"))
        tt = None
    else:
        dt, (q0, q1, tt) = _floats((q0, "q0"), (q1, "q1"), (t, "t"))
        if tt.ndim == 0:
            scalar_t, t = True, float(tt)
    _trailing(q0, 4, "q0")
    _trailing(q1, 4, "q1")
    lead = _lead(q0, q1, names=("q0", "q1"))
    if not scalar_t:
        try:
            lead = np.broadcast_shapes(lead, tt.shape)
        except ValueError:
            raise ValueError(
                f"shapes do not broadcast: `q0` {q0.shape}, `q1` {q1.shape}, `t` {tt.shape}"
            ) from None
    if strict:
        masks = [_bad_quat_rows(q0), _bad_quat_rows(q1)]
        if not scalar_t:
            masks.append(~np.isfinite(tt))
        elif not np.isfinite(t):
            masks.append(np.ones(lead, bool))
        _raise_bad(lead, "non-finite or zero quaternion in `q0` or `q1`, or non-finite `t`", *masks)
    q0, q1 = _broadcast(q0, lead), _broadcast(q1, lead)
    targ = float(t) if scalar_t else _c(np.broadcast_to(tt, lead))
    ins = (q0, q1) if scalar_t else (q0, q1, targ)
    work, target = _out(out, lead + (4,), dt, ins)
    _rs.slerp(q0, q1, targ, work, order)
    return _finish(work, target, out)


_NS = np.dtype("int64")


def _times_ns(times: ArrayLike, new_times: ArrayLike) -> Tuple[np.ndarray, np.ndarray]:
    """Both time arrays as int64 nanoseconds (see :func:`resample`)."""
    a, b = np.asarray(times), np.asarray(new_times)
    if a.ndim != 1 or b.ndim != 1:
        raise ValueError(
            f"`times` and `new_times` must be 1-D, got shapes {a.shape} and {b.shape}"
        )
    kinds = {a.dtype.kind, b.dtype.kind}
    if kinds <= {"i", "u"}:
        return _c(a.astype(_NS, copy=False)), _c(b.astype(_NS, copy=False))
    if kinds <= {"M"} or kinds <= {"m"}:
        unit = a.dtype.str[-3:-1] if a.dtype.kind == "M" else None  # noqa: F841
        ns = "M8[ns]" if a.dtype.kind == "M" else "m8[ns]"
        return _c(a.astype(ns).view(_NS)), _c(b.astype(ns).view(_NS))
    if kinds <= {"f", "i", "u"}:
        a64, b64 = a.astype(np.float64), b.astype(np.float64)
        if not (np.isfinite(a64).all() and np.isfinite(b64).all()):
            raise ValueError("`times` and `new_times` must be finite")
        t0 = a64[0] if a64.size else 0.0
        return (
            np.rint((a64 - t0) * 1e9).astype(_NS),
            np.rint((b64 - t0) * 1e9).astype(_NS),
        )
    raise TypeError(
        "`times` and `new_times` must both be integers (nanoseconds), floats (seconds), "
        f"datetime64 or timedelta64; got {a.dtype} and {b.dtype}"
    )


def resample(
    times: ArrayLike,
    q: ArrayLike,
    new_times: ArrayLike,
    *,
    order: str = "wxyz",
    method: str = "slerp",
    out: Optional[np.ndarray] = None,
    errors: str = "propagate",
) -> NDArray[np.floating]:
    """Keyframes ``(times[k], q[k])`` interpolated at ``new_times`` (scipy's ``Slerp(times, r)(new_times)``
    in one O(N + M) pass).

    Parameters
    ----------
    times : array_like, shape (N,)
        Key times, non-decreasing (a repeated time is a step: the later key is taken). Either
        **integers, read as nanoseconds** (exact), or **floats, read as seconds** (converted to
        integer nanoseconds relative to ``times[0]``, so 1 ns resolution), or ``datetime64`` /
        ``timedelta64`` (any unit). ``new_times`` must be of the same kind.
    q : array_like, shape (N, 4)
        Key rotations in ``order``.
    new_times : array_like, shape (M,)
        Query times, non-decreasing.
    method : {"slerp", "nlerp", "nearest"}
        Slerp (constant speed, shortest arc), normalised lerp (faster, not constant speed), or the
        nearer key (the later at the exact middle).
    errors : {"propagate", "raise"}
        Queries outside ``[times[0], times[-1]]`` give NaN rows (no extrapolation; scipy raises
        there), or a ``ValueError`` with ``"raise"``; ``"raise"`` also rejects non-finite or zero
        keys.

    Raises
    ------
    ValueError
        Unsorted ``times`` or ``new_times`` (the first offending index is named).

    Returns
    -------
    ndarray, shape (M, 4)
        A query at a key time gives that key exactly.

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> keys = qk.from_rotvec([[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    >>> np.round(qk.as_rotvec(qk.resample([0.0, 2.0], keys, [0.5, 1.0, 3.0])), 12)
    array([[0.  , 0.  , 0.25],
           [0.  , 0.  , 0.5 ],
           [ nan,  nan,  nan]])
    """
    order = _check_order(order)
    strict = _check_errors(errors)
    if method not in ("slerp", "nlerp", "nearest"):
        raise ValueError(f"method must be 'slerp', 'nlerp' or 'nearest', got {method!r}")
    a = _quat_input(q)
    if a.ndim != 2:
        raise ValueError(f"`q` must have shape (N, 4), got {a.shape}")
    ts, ns = _times_ns(times, new_times)
    if ts.shape[0] != a.shape[0]:
        raise ValueError(f"`times` has {ts.shape[0]} elements but `q` has {a.shape[0]} rows")
    if strict:
        _raise_bad(a.shape[:-1], "non-finite or zero key quaternion in `q`", _bad_quat_rows(a))
        if ts.size:
            outside = (ns < ts[0]) | (ns > ts[-1])
        else:
            outside = np.ones(ns.shape, bool)
        _raise_bad(ns.shape, "query time outside the key times", outside)
    a = _c(a)
    work, target = _out(out, ns.shape + (4,), a.dtype, (a,))
    _rs.resample(ts, a, ns, work, order, method)
    return _finish(work, target, out)


class UnflipState:
    """What :func:`unflip` carries from one chunk of a series to the next: the last usable output
    row (``last``, wxyz float64, or None at the start). Create with ``UnflipState()``."""

    __slots__ = ("last",)

    def __init__(self, last: Optional[Sequence[float]] = None) -> None:
        self.last = None if last is None else tuple(float(v) for v in last)

    def __repr__(self) -> str:
        return f"UnflipState(last={self.last!r})"


def unflip(
    q: ArrayLike,
    *,
    order: str = "wxyz",
    out: Optional[np.ndarray] = None,
    state: Optional[UnflipState] = None,
    return_state: bool = False,
) -> Any:
    """Sign continuity of a series: each row is negated where needed so that consecutive rows
    are in the same hemisphere (``dot >= 0``); the rotations are unchanged (exact).

    Parameters
    ----------
    q : array_like, shape (N, 4), or (..., N, 4) for several series along axis -2
    state : UnflipState, optional
        Only for one series (``q`` of shape (N, 4)): continue a series from an earlier chunk. The
        result of chunks processed in turn with the state equals that of one call on the whole.
    return_state : bool
        Also return the :class:`UnflipState` after this chunk.

    NaN or zero rows pass through unchanged and are skipped as the reference.

    Returns
    -------
    ndarray, shape of ``q``; with ``return_state=True`` a tuple ``(array, UnflipState)``

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> q = np.array([[1.0, 0.0, 0.0, 0.0], [-0.99, 0.1, 0.0, 0.0], [0.98, -0.2, 0.0, 0.0]])
    >>> qk.unflip(q)
    array([[ 1.  ,  0.  ,  0.  ,  0.  ],
           [ 0.99, -0.1 , -0.  , -0.  ],
           [ 0.98, -0.2 ,  0.  ,  0.  ]])
    >>> a, st = qk.unflip(q[:2], return_state=True)
    >>> b = qk.unflip(q[2:], state=st)
    >>> bool((np.concatenate([a, b]) == qk.unflip(q)).all())
    True
    """
    order = _check_order(order)
    a = _quat_input(q)
    if a.ndim > 2 and (state is not None or return_state):
        raise ValueError(f"`state` needs one series of shape (N, 4), got {a.shape}")
    a = _c(a)
    work, target = _out(out, a.shape, a.dtype, (a,))
    st = None if state is None else state.last
    if a.ndim <= 2:
        _, st = _rs.unflip(a, work, order, st)
    else:
        flat_in = a.reshape((-1,) + a.shape[-2:])
        flat_out = work.reshape(flat_in.shape)
        for i in range(flat_in.shape[0]):
            _rs.unflip(flat_in[i], flat_out[i], order, None)
    res = _finish(work, target, out)
    if return_state:
        return res, UnflipState(st)
    return res


def mean(
    q: ArrayLike,
    weights: Optional[ArrayLike] = None,
    *,
    order: str = "wxyz",
    errors: str = "propagate",
) -> NDArray[np.floating]:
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
    order = _check_order(order)
    strict = _check_errors(errors)
    if weights is None:
        a = _quat_input(q)
        w = None
    else:
        _, (a, w) = _floats((q, "q"), (weights, "weights"))
        _trailing(a, 4, "q")
        if w.shape != a.shape[:-1]:
            raise ValueError(f"`weights` must have shape {a.shape[:-1]}, got {w.shape}")
        w = _c(w.reshape(-1))
    flat_q = _c(a).reshape(-1, 4)
    if strict:
        masks = [_bad_quat_rows(flat_q)]
        if w is not None:
            masks.append(~(np.isfinite(w) & (w >= 0)))
        _raise_bad(flat_q.shape[:-1], "non-finite or zero quaternion, or bad weight", *masks)
        if flat_q.shape[0] == 0:
            raise ValueError("mean of no rotations")
        if w is not None and not w.sum() > 0:
            raise ValueError("the weights sum to zero")
    res = np.empty(4, a.dtype)
    _rs.mean(flat_q, res, order, w)
    return res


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
    p, q = _broadcast(p, lead), _broadcast(q, lead)
    work, target = _out(out, lead, dt, (p, q))
    _rs.angle_between(p, q, work, order)
    return _finish(work, target, out)


# ----------------------------------------------------------------------------------------------
# convert


_REPR_HELP = (
    '"quat" (= "quat:wxyz"), "quat:xyzw", "matrix", "rotvec", "rotvec:deg", "mrp", '
    '"euler:<SEQ>", "euler:<SEQ>:deg" (SEQ as in as_euler, e.g. "euler:ZYX:deg"), '
    '"axis_angle", "axis_angle:deg" (a tuple (axis, angle))'
)


def _parse_repr(s: str, name: str) -> Tuple[str, Optional[str], bool]:
    """(kind, detail, degrees) of a representation string."""
    if not isinstance(s, str):
        raise TypeError(f"`{name}` must be a string, got {type(s).__name__}")
    parts = s.split(":")
    kind = parts[0]
    bad = ValueError(f"unknown representation {s!r} for `{name}`; valid: {_REPR_HELP}")
    if kind == "quat":
        if len(parts) == 1:
            return "quat", "wxyz", False
        if len(parts) == 2 and parts[1] in _ORDERS:
            return "quat", parts[1], False
        raise bad
    if kind in ("matrix", "mrp"):
        if len(parts) == 1:
            return kind, None, False
        raise bad
    if kind in ("rotvec", "axis_angle"):
        if len(parts) == 1:
            return kind, None, False
        if len(parts) == 2 and parts[1] == "deg":
            return kind, None, True
        raise bad
    if kind == "euler":
        if len(parts) in (2, 3) and (len(parts) == 2 or parts[2] == "deg"):
            try:
                _rs.parse_euler_seq(parts[1])
            except ValueError as e:
                raise ValueError(f"{bad} ({e})") from None
            return "euler", parts[1], len(parts) == 3
        raise bad
    raise bad


def convert(x: Any, src: str, dst: str) -> Any:
    """Convert rotations between representations, named by strings.

    ``"quat"`` / ``"quat:wxyz"`` and ``"quat:xyzw"`` (..., 4); ``"matrix"`` (..., 3, 3);
    ``"rotvec"`` / ``"rotvec:deg"`` (..., 3); ``"mrp"`` (..., 3); ``"euler:<SEQ>"`` /
    ``"euler:<SEQ>:deg"`` (..., 3), ``SEQ`` any sequence :func:`as_euler` accepts;
    ``"axis_angle"`` / ``"axis_angle:deg"`` a tuple ``(axis (..., 3), angle (...))``. An unknown
    string is a ``ValueError`` listing these. Goes through quaternions (in float64 or float32 as
    the input); bad rows propagate as NaN (matrices: see :func:`from_matrix`).

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> np.round(qk.convert([0.0, 0.0, 90.0], "rotvec:deg", "euler:ZYX:deg"), 9) + 0.0
    array([90.,  0.,  0.])
    >>> qk.convert([0.0, 0.0, 0.0, 1.0], "quat:xyzw", "quat")
    array([1., 0., 0., 0.])
    """
    sk, sd, sdeg = _parse_repr(src, "src")
    dk, dd, ddeg = _parse_repr(dst, "dst")
    order = "wxyz"
    if sk == "quat":
        q = _quat_input(x, "x")
        order = sd
    elif sk == "matrix":
        q = from_matrix(x)
    elif sk == "rotvec":
        q = from_rotvec(x, degrees=sdeg)
    elif sk == "mrp":
        q = from_mrp(x)
    elif sk == "euler":
        q = from_euler(x, sd, degrees=sdeg)
    else:
        if not (isinstance(x, tuple) and len(x) == 2):
            raise TypeError('"axis_angle" input must be a tuple (axis, angle)')
        q = from_axis_angle(x[0], x[1], degrees=sdeg)
    if dk == "quat":
        if dd == order:
            return np.array(q, copy=True)
        return np.roll(q, 1 if dd == "wxyz" else -1, axis=-1)
    if dk == "matrix":
        return as_matrix(q, order=order)
    if dk == "rotvec":
        return as_rotvec(q, degrees=ddeg, order=order)
    if dk == "mrp":
        return as_mrp(q, order=order)
    if dk == "euler":
        r, _ = as_euler(q, dd, degrees=ddeg, order=order, return_gimbal=True)
        return r
    return as_axis_angle(q, degrees=ddeg, order=order)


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
    order = _check_order(order)
    a = _c(_quat_input(q))
    if tol is None:
        tol = max(1e-6, 64 * float(np.finfo(a.dtype).eps))
    ok = np.empty(a.shape[:-1], dtype=bool)
    _rs.validity(a, float(tol), ok, order)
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
