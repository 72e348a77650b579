"""Conversion between representations named by strings (the grammar of :mod:`quatkit._names`)."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _plumbing as pl
from . import conversions as cv
from ._names import parse_representation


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
    sk, sd, sdeg, _ = parse_representation(src, "src")
    dk, dd, ddeg, _ = parse_representation(dst, "dst")
    order = "wxyz"
    if sk == "quat":
        q = pl.quat_input(x, "x")
        order = sd
    elif sk == "matrix":
        q = cv.from_matrix(x)
    elif sk == "rotvec":
        q = cv.from_rotvec(x, degrees=sdeg)
    elif sk == "mrp":
        q = cv.from_mrp(x)
    elif sk == "euler":
        q = cv.from_euler(x, sd, degrees=sdeg)
    else:
        if not (isinstance(x, tuple) and len(x) == 2):
            raise TypeError('"axis_angle" input must be a tuple (axis, angle)')
        q = cv.from_axis_angle(x[0], x[1], degrees=sdeg)
    if dk == "quat":
        if dd == order:
            return np.array(q, copy=True)
        return np.roll(q, 1 if dd == "wxyz" else -1, axis=-1)
    if dk == "matrix":
        return cv.as_matrix(q, order=order)
    if dk == "rotvec":
        return cv.as_rotvec(q, degrees=ddeg, order=order)
    if dk == "mrp":
        return cv.as_mrp(q, order=order)
    if dk == "euler":
        r, _ = cv.as_euler(q, dd, degrees=ddeg, order=order, return_gimbal=True)
        return r
    return cv.as_axis_angle(q, degrees=ddeg, order=order)
