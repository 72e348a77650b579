"""``Slerp``: spherical linear interpolation between key rotations at strictly increasing times
(scipy's ``Slerp``), on quat-core's resampling kernel: between the keys ``q_i`` and ``q_i+1``
it follows the shorter arc at constant angular rate, ``q_i exp(alpha log(q_i^-1 q_i+1))``,
within 2 eps of the exact rotation (2.5 eps between keys over 2 rad apart); at a key time the
key itself.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _quatkit as _rs
from . import _quat as qu
from ._rotation import Rotation


class Slerp:
    """Interpolate rotations ``rotations`` (a 1-D ``Rotation``) keyed at ``times``; call the
    object with times in ``[times[0], times[-1]]``.

    >>> import numpy as np
    >>> from quatkit.transform import Rotation as R, Slerp
    >>> s = Slerp([0.0, 1.0], R.from_euler("z", [[0], [90]], degrees=True))
    >>> np.round(s(0.5).as_euler("zyx", degrees=True), 9) + 0.0
    array([45.,  0.,  0.])
    """

    def __init__(self, times: Any, rotations: Rotation):
        if not isinstance(rotations, Rotation):
            raise TypeError("`rotations` must be a `Rotation` instance.")
        if rotations.single or len(rotations) == 1:
            raise ValueError("`rotations` must be a sequence of at least 2 rotations.")
        if rotations._quat.ndim > 2:
            raise ValueError("Rotations with more than 1 leading dimension are not supported.")
        t = np.asarray(times, dtype=qu.F64)
        if t.ndim != 1:
            raise ValueError(
                f"Expected times to be specified in a 1 dimensional array, got {t.ndim} dimensions."
            )
        if t.shape[0] != len(rotations):
            raise ValueError(
                "Expected number of rotations to be equal to number of timestamps given, got "
                f"{len(rotations)} rotations and {t.shape[0]} timestamps."
            )
        self.times = t
        self.timedelta = np.diff(t)
        if np.any(self.timedelta <= 0):
            raise ValueError("Times must be in strictly increasing order.")
        self.rotations = rotations
        self._keys = qu.c_of(rotations._quat, rotations._quat.dtype)

    def __call__(self, times: Any) -> Rotation:
        t = np.asarray(times, dtype=qu.F64)
        if t.ndim > 1:
            raise ValueError("`times` must be at most 1-dimensional.")
        flat = np.ascontiguousarray(np.atleast_1d(t))
        if np.any(flat < self.times[0]) or np.any(flat > self.times[-1]):
            raise ValueError(
                f"Interpolation times must be within the range [{self.times[0]}, "
                f"{self.times[-1]}], both inclusive."
            )
        # The kernel walks sorted query times; others are sorted and the result put back.
        order = None if np.all(flat[1:] >= flat[:-1]) else np.argsort(flat, kind="stable")
        sorted_t = flat if order is None else np.ascontiguousarray(flat[order])
        out = np.empty(flat.shape + (4,), self._keys.dtype)
        _rs.resample(self.times, self._keys, sorted_t, out, qu.ORDER, "slerp")
        if order is not None:
            out[order] = out.copy()
        return Rotation._raw(out[0] if t.ndim == 0 else out)
