"""Conversions between quaternions and the other representations of a rotation: Euler angles,
matrices, rotation vectors, modified Rodrigues parameters and axis-angle."""

from __future__ import annotations

import warnings
from typing import Any, Optional, Tuple

import numpy as np
from numpy.typing import ArrayLike

from . import _plumbing as pl
from . import _quatkit as _rs
from ._names import check_errors
from ._plumbing import Floats, Out


class GimbalLockWarning(UserWarning):
    """Some rows of :func:`as_euler` were at gimbal lock (the third angle was set to 0).

    Ask for the per-row mask with ``return_gimbal=True`` to get no warning.
    """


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
    out: Out = None,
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
        transforms3d spellings ``"sxyz"`` (static = extrinsic) and ``"rzyx"`` (rotating =
        intrinsic).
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
    if out is None and errors == "propagate" and not degrees:
        # One rotation away from gimbal lock (None otherwise: the general path below).
        r = _rs.one_as_euler(q, order, seq)
        if r is not None:
            return (r, np.False_) if return_gimbal else r
    strict = check_errors(errors)
    a = pl.quat_input(q)
    lead = a.shape[:-1]
    if strict:
        pl.raise_bad(lead, "non-finite or zero quaternion in `q`", pl.bad_quat_rows(a))
    a = pl.contiguous(a)
    work, target = pl.output(out, lead + (3,), a.dtype, (a,))
    gimbal = np.empty(lead, dtype=bool) if return_gimbal else None
    locked = _rs.quat_to_euler(a, work, order, seq, gimbal)
    if degrees:
        np.degrees(work, out=work)
    if locked and not return_gimbal:
        _warn_gimbal(locked, int(np.prod(lead, dtype=np.int64)), seq)
    res = pl.finish(work, target, out)
    if return_gimbal:
        return res, (gimbal[()] if gimbal.ndim == 0 else gimbal)
    return res


def _bad_mat_rows(m: np.ndarray) -> np.ndarray:
    return ~np.isfinite(m).all(axis=(-2, -1))


#: Default tolerance of :func:`from_matrix` on ``|M^T M - I|_F`` per dtype.
MATRIX_TOL = {np.dtype(np.float64): 1e-12, np.dtype(np.float32): 1e-5}
_ONE_TOLS = (MATRIX_TOL[np.dtype(np.float64)], MATRIX_TOL[np.dtype(np.float32)])


def as_matrix(
    q: ArrayLike, *, order: str = "wxyz", out: Out = None, errors: str = "propagate"
) -> Floats:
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
    if out is None and errors == "propagate":
        r = _rs.one_as_matrix(q, order)
        if r is not None:
            return r
    return pl.map_rows(_rs.quat_to_matrix, q, "q", 4, (3, 3), order, out, errors)


def from_matrix(
    m: ArrayLike,
    *,
    order: str = "wxyz",
    out: Out = None,
    errors: str = "propagate",
    nearest: bool = False,
    tol: Optional[float] = None,
) -> Floats:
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
    >>> qk.from_matrix(np.diag([1.0, 1.0, -1.0]), errors="raise")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: 1 invalid row(s) (not a rotation matrix within tol=1e-12: ...); first at the only...
    """
    if out is None and errors == "propagate" and not nearest and tol is None:
        r = _rs.one_from_matrix(m, order, _ONE_TOLS)
        if r is not None:
            return r
    strict = check_errors(errors)
    a = pl.as_float(m, "m")
    if a.ndim < 2 or a.shape[-2:] != (3, 3):
        raise ValueError(f"`m` must have shape (..., 3, 3), got {a.shape}")
    lead = a.shape[:-2]
    a = pl.contiguous(a)
    t = MATRIX_TOL[a.dtype] if tol is None else float(tol)
    what = f"not a rotation matrix within tol={t:g}: non-finite, not orthogonal, or det <= 0"
    if strict and not nearest:
        bad, first = _rs.matrix_validity(a, t)
        if bad:
            pl.raise_first(lead, what, bad, first)
    if strict and nearest:
        pl.raise_bad(lead, "non-finite matrix in `m`", _bad_mat_rows(a))
    work, target = pl.output(out, lead + (4,), a.dtype, (a,))
    _rs.matrix_to_quat(a, work, order, "nearest" if nearest else "checked", t)
    return pl.finish(work, target, out)


def from_euler(
    angles: ArrayLike,
    seq: str,
    degrees: bool = False,
    *,
    order: str = "wxyz",
    out: Out = None,
    errors: str = "propagate",
) -> Floats:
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
    if out is None and errors == "propagate" and not degrees:
        r = _rs.one_euler(angles, order, seq)
        if r is not None:
            return r
    a = pl.as_float(angles, "angles")
    if degrees:
        a = np.radians(a)
    return pl.map_rows(
        lambda x, w, o: _rs.euler_to_quat(x, w, o, seq),
        a,
        "angles",
        3,
        (4,),
        order,
        out,
        errors,
        "non-finite angle in `angles`",
    )


def from_rotvec(
    v: ArrayLike,
    degrees: bool = False,
    *,
    order: str = "wxyz",
    out: Out = None,
    errors: str = "propagate",
) -> Floats:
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
    if out is None and errors == "propagate" and not degrees:
        r = _rs.one_from_rotvec(v, order)
        if r is not None:
            return r
    a = pl.as_float(v, "v")
    if degrees:
        a = np.radians(a)
    return pl.map_rows(
        _rs.rotvec_to_quat, a, "v", 3, (4,), order, out, errors, "non-finite rotation vector"
    )


def as_rotvec(
    q: ArrayLike,
    degrees: bool = False,
    *,
    order: str = "wxyz",
    out: Out = None,
    errors: str = "propagate",
) -> Floats:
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
    if out is None and errors == "propagate" and not degrees:
        r = _rs.one_as_rotvec(q, order)
        if r is not None:
            return r
    r = pl.map_rows(_rs.quat_to_rotvec, q, "q", 4, (3,), order, out, errors)
    if degrees:
        np.degrees(r, out=r)
    return r


def from_mrp(
    p: ArrayLike, *, order: str = "wxyz", out: Out = None, errors: str = "propagate"
) -> Floats:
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
    if out is None and errors == "propagate":
        r = _rs.one_from_mrp(p, order)
        if r is not None:
            return r
    return pl.map_rows(_rs.mrp_to_quat, p, "p", 3, (4,), order, out, errors, "non-finite MRP")


def as_mrp(
    q: ArrayLike, *, order: str = "wxyz", out: Out = None, errors: str = "propagate"
) -> Floats:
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
    if out is None and errors == "propagate":
        r = _rs.one_as_mrp(q, order)
        if r is not None:
            return r
    return pl.map_rows(_rs.quat_to_mrp, q, "q", 4, (3,), order, out, errors)


def from_axis_angle(
    axis: ArrayLike,
    angle: ArrayLike,
    degrees: bool = False,
    *,
    order: str = "wxyz",
    out: Out = None,
    errors: str = "propagate",
) -> Floats:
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
    strict = check_errors(errors)
    dt, (ax, an) = pl.as_floats((axis, "axis"), (angle, "angle"))
    pl.trailing(ax, 3, "axis")
    if degrees:
        an = np.radians(an)
    try:
        lead = np.broadcast_shapes(ax.shape[:-1], an.shape)
    except ValueError:
        raise ValueError(
            f"leading shapes do not broadcast: `axis` {ax.shape}, `angle` {an.shape}"
        ) from None
    if strict:
        pl.raise_bad(
            lead,
            "zero or non-finite axis, or non-finite angle",
            pl.bad_vec_rows(ax) | ~(ax != 0).any(axis=-1),
            ~np.isfinite(an),
        )
    ax = pl.broadcast(ax, lead)
    an = pl.contiguous(np.broadcast_to(an, lead))
    work, target = pl.output(out, lead + (4,), dt, (ax, an))
    _rs.axis_angle_to_quat(ax, an, work, order)
    return pl.finish(work, target, out)


def as_axis_angle(
    q: ArrayLike, degrees: bool = False, *, order: str = "wxyz", errors: str = "propagate"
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
    strict = check_errors(errors)
    a = pl.quat_input(q)
    lead = a.shape[:-1]
    if strict:
        pl.raise_bad(lead, pl.QUAT_BAD, pl.bad_quat_rows(a))
    a = pl.contiguous(a)
    axis = np.empty(lead + (3,), a.dtype)
    ang = np.empty(lead, a.dtype)
    _rs.quat_to_axis_angle(a, axis, ang, order)
    if degrees:
        np.degrees(ang, out=ang)
    return axis, (ang[()] if ang.ndim == 0 else ang)
