"""quatkit: fast, accurate, vectorised quaternions and 3D rotations for numpy.

The maths runs in Rust (the ``quat-core`` batch kernels: run-time SIMD dispatch, every result within
a stated error bound); the package handles the arrays. This module only re-exports the public
functions of its topic modules (``algebra``, ``conversions``, ``representations``, ``interp``,
``stats``, ``construct``, ``threads``).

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
* :func:`resample` times are int64 nanoseconds or datetime64/timedelta64 (exact), or floats in any
  unit (interpolated in float64); unsorted or non-finite times are a ``ValueError``; queries
  outside the keys give NaN.
* A single float64 or float32 rotation (a C-contiguous ndarray of shape (4,), (3,) or (3, 3)) takes
  a fast path of well under a microsecond per call for the conversions, ``multiply``, ``rotate``
  and ``slerp``; the result has its dtype.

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

from . import _xp
from ._quatkit import __version__ as __version__
from .algebra import angle, canonical, conjugate, inverse, multiply, normalize, rotate
from .construct import identity, is_valid, random
from .conversions import (
    MATRIX_TOL,
    GimbalLockWarning,
    as_axis_angle,
    as_euler,
    as_matrix,
    as_mrp,
    as_rotvec,
    from_axis_angle,
    from_euler,
    from_matrix,
    from_mrp,
    from_rotvec,
)
from .interp import UnflipState, resample, slerp, unflip
from .representations import convert
from .stats import angle_between, mean
from .threads import get_num_threads, set_num_threads

# Arrays of other libraries (torch, JAX, array-api-strict: anything with __dlpack__, on the CPU)
# in, the same kind out, through DLPack views (_xp.py); numpy calls go straight through.
(angle, canonical, conjugate, inverse, multiply, normalize, rotate, is_valid) = map(
    _xp.kinded, (angle, canonical, conjugate, inverse, multiply, normalize, rotate, is_valid)
)
(as_axis_angle, as_euler, as_matrix, as_mrp, as_rotvec) = map(
    _xp.kinded, (as_axis_angle, as_euler, as_matrix, as_mrp, as_rotvec)
)
(from_axis_angle, from_euler, from_matrix, from_mrp, from_rotvec) = map(
    _xp.kinded, (from_axis_angle, from_euler, from_matrix, from_mrp, from_rotvec)
)
(resample, slerp, unflip, convert, angle_between, mean) = map(
    _xp.kinded, (resample, slerp, unflip, convert, angle_between, mean)
)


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
