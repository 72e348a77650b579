"""Interpolation and time series: pairwise slerp, keyframe resampling on exact integer
nanoseconds, and sign continuity (unflip) across chunks."""

from __future__ import annotations

from typing import Any, Optional, Sequence, Tuple

import numpy as np
from numpy.typing import ArrayLike

from . import _plumbing as pl
from . import _quatkit as _rs
from ._names import check_errors, check_order
from ._plumbing import Floats, Out


def slerp(
    q0: ArrayLike,
    q1: ArrayLike,
    t: ArrayLike,
    *,
    order: str = "wxyz",
    out: Out = None,
    errors: str = "propagate",
) -> Floats:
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
        Rotation error 2 eps (2.5 eps for rotations over 2 rad apart), unit within 2 eps beyond
        the inputs' own norm error, exactly ``q0`` at ``t = 0`` and ``+-q1`` at ``t = 1``, never
        NaN for ``q1 = +-q0``. Zero or non-finite rows (or ``t``) give NaN.

    Examples
    --------
    >>> import numpy as np, quatkit as qk
    >>> z90 = [np.cos(np.pi / 4), 0.0, 0.0, np.sin(np.pi / 4)]
    >>> np.round(qk.as_rotvec(qk.slerp(qk.identity(), z90, [0.5, 1.0])), 12) + 0.0
    array([[0.        , 0.        , 0.78539816],
           [0.        , 0.        , 1.57079633]])
    """
    if out is None and errors == "propagate" and isinstance(t, float):
        r = _rs.one_slerp(q0, q1, t, order)
        if r is not None:
            return r
    strict = check_errors(errors)
    scalar_t = isinstance(t, (float, int)) and not isinstance(t, bool)
    if scalar_t:
        dt, (q0, q1) = pl.as_floats((q0, "q0"), (q1, "q1"))
        tt = None
    else:
        dt, (q0, q1, tt) = pl.as_floats((q0, "q0"), (q1, "q1"), (t, "t"))
        if tt.ndim == 0:
            scalar_t, t = True, float(tt)
    pl.trailing(q0, 4, "q0")
    pl.trailing(q1, 4, "q1")
    lead = pl.lead_shape(q0, q1, names=("q0", "q1"))
    if not scalar_t:
        try:
            lead = np.broadcast_shapes(lead, tt.shape)
        except ValueError:
            raise ValueError(
                f"shapes do not broadcast: `q0` {q0.shape}, `q1` {q1.shape}, `t` {tt.shape}"
            ) from None
    if strict:
        masks = [pl.bad_quat_rows(q0), pl.bad_quat_rows(q1)]
        if not scalar_t:
            masks.append(~np.isfinite(tt))
        elif not np.isfinite(t):
            masks.append(np.ones(lead, bool))
        pl.raise_bad(
            lead, "non-finite or zero quaternion in `q0` or `q1`, or non-finite `t`", *masks
        )
    q0, q1 = pl.broadcast(q0, lead), pl.broadcast(q1, lead)
    targ = float(t) if scalar_t else pl.contiguous(np.broadcast_to(tt, lead))
    ins = (q0, q1) if scalar_t else (q0, q1, targ)
    work, target = pl.output(out, lead + (4,), dt, ins)
    _rs.slerp(q0, q1, targ, work, order)
    return pl.finish(work, target, out)


_NS = np.dtype("int64")


def _times(times: ArrayLike, new_times: ArrayLike) -> Tuple[np.ndarray, np.ndarray]:
    """Both time arrays in one kind: int64 nanoseconds (integers, datetime64, timedelta64: exact)
    or float64 in the unit given (floats, or floats with integers); see :func:`resample`."""
    a, b = np.asarray(times), np.asarray(new_times)
    if a.ndim != 1 or b.ndim != 1:
        raise ValueError(f"`times` and `new_times` must be 1-D, got shapes {a.shape} and {b.shape}")
    kinds = {a.dtype.kind, b.dtype.kind}
    if kinds <= {"i", "u"}:
        return pl.contiguous(a.astype(_NS, copy=False)), pl.contiguous(b.astype(_NS, copy=False))
    if kinds <= {"M"} or kinds <= {"m"}:
        ns = "M8[ns]" if a.dtype.kind == "M" else "m8[ns]"
        return pl.contiguous(a.astype(ns).view(_NS)), pl.contiguous(b.astype(ns).view(_NS))
    if kinds <= {"f", "i", "u"}:
        return (
            pl.contiguous(a.astype(np.float64, copy=False)),
            pl.contiguous(b.astype(np.float64, copy=False)),
        )
    raise TypeError(
        "`times` and `new_times` must both be integers (nanoseconds), floats (any unit), "
        f"datetime64 or timedelta64; got {a.dtype} and {b.dtype}"
    )


def resample(
    times: ArrayLike,
    q: ArrayLike,
    new_times: ArrayLike,
    *,
    order: str = "wxyz",
    method: str = "slerp",
    out: Out = None,
    errors: str = "propagate",
) -> Floats:
    """Keyframes ``(times[k], q[k])`` interpolated at ``new_times`` (scipy's
    ``Slerp(times, r)(new_times)`` in one O(N + M) pass).

    Parameters
    ----------
    times : array_like, shape (N,)
        Key times, non-decreasing (a repeated time is a step: the later key is taken). Either
        **integers, read as nanoseconds** (exact), or ``datetime64`` / ``timedelta64`` (any unit,
        exact), or **floats in any unit** (seconds, hours, microseconds: the fraction
        ``(s - times[j]) / (times[j + 1] - times[j])`` is computed in float64, with no rounding to
        a grid, so within about 1.5 ulp of the exact fraction of the given times, as in scipy's
        ``Slerp``). ``new_times`` must be of the same kind (integers mixed with floats are read
        as floats in the same unit).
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
        Unsorted, NaN or infinite ``times`` or ``new_times`` (the first offending index is named).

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
    strict = check_errors(errors)
    a = pl.quat_input(q)
    if a.ndim != 2:
        raise ValueError(f"`q` must have shape (N, 4), got {a.shape}")
    ts, ns = _times(times, new_times)
    if ts.shape[0] != a.shape[0]:
        raise ValueError(f"`times` has {ts.shape[0]} elements but `q` has {a.shape[0]} rows")
    if strict:
        pl.raise_bad(a.shape[:-1], "non-finite or zero key quaternion in `q`", pl.bad_quat_rows(a))
        if ts.size:
            outside = (ns < ts[0]) | (ns > ts[-1])
        else:
            outside = np.ones(ns.shape, bool)
        pl.raise_bad(ns.shape, "query time outside the key times", outside)
    a = pl.contiguous(a)
    work, target = pl.output(out, ns.shape + (4,), a.dtype, (a,))
    _rs.resample(ts, a, ns, work, order, method)
    return pl.finish(work, target, out)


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
    out: Out = None,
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
    check_order(order)  # the loop over several series below may not reach the core
    a = pl.quat_input(q)
    if a.ndim > 2 and (state is not None or return_state):
        raise ValueError(f"`state` needs one series of shape (N, 4), got {a.shape}")
    a = pl.contiguous(a)
    work, target = pl.output(out, a.shape, a.dtype, (a,))
    st = None if state is None else state.last
    if a.ndim <= 2:
        _, st = _rs.unflip(a, work, order, st)
    else:
        flat_in = a.reshape((-1,) + a.shape[-2:])
        flat_out = work.reshape(flat_in.shape)
        for i in range(flat_in.shape[0]):
            _rs.unflip(flat_in[i], flat_out[i], order, None)
    res = pl.finish(work, target, out)
    if return_state:
        return res, UnflipState(st)
    return res
