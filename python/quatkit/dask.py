"""quatkit on dask: the row-wise array functions on dask arrays, and many logs as one dataframe.

Needs the optional ``quatkit[dask]`` (dask[array,dataframe]).

Every function here is the quatkit function of the same name, applied block by block through
:func:`dask.array.apply_gufunc`: the rotation's axes (the trailing 4 of a quaternion, 3 of a
vector, 3 x 3 of a matrix) are core dimensions, rechunked into one chunk when they are split, and
the leading axes broadcast as in numpy. Each block's result is the numpy function's on that block,
within that function's stated error bound of the whole-array result (a row can take the SIMD or
the scalar kernel depending on where a block ends, which may change its last bit).
Keyword arguments (``order``, ``degrees``, ``errors``, ...) pass through; ``out=`` does not apply.
Functions along a time axis (``mean``, ``slerp`` over a series, ``resample``, ``unflip``) are not
block-wise and are not here: compute them per log.

>>> import dask.array as da, numpy as np, quatkit.dask as qd
>>> q = da.from_array(np.tile([1.0, 0.0, 0.0, 0.0], (10, 1)), chunks=(4, 2))  # split (..., 4)
>>> qd.as_matrix(q).chunks
((2, 2, 2, 2, 2), (3,), (3,))
"""

from __future__ import annotations

import functools
from typing import Callable, List, Sequence

import numpy as np

try:
    import dask.array as da
except ImportError:  # pragma: no cover - the message is the point
    raise ImportError("quatkit.dask needs dask: pip install 'quatkit[dask]'") from None

import quatkit as qk

from .io.formats import FORMATS, read

_SHAPES = {"q": "(q4)", "v": "(v3)", "m": "(m3,m3b)", "s": "()"}
_SIZES = {"q4": 4, "v3": 3, "m3": 3, "m3b": 3}


def _dtype(arrays: Sequence) -> np.dtype:
    """quatkit's rule: float32 only when every float input is float32, else float64."""
    kinds = [np.dtype(a.dtype) for a in arrays]
    return np.dtype(np.float32) if all(k == np.float32 for k in kinds) else np.dtype(np.float64)


def _blockwise(name: str, ins: str, outs: str) -> Callable:
    """A dask version of ``quatkit.<name>``, whose array arguments are the letters of ``ins``
    and results those of ``outs`` (q quaternion, v 3-vector, m 3x3 matrix, s scalar)."""
    f = getattr(qk, name)
    signature = ",".join(_SHAPES[c] for c in ins) + "->" + ",".join(_SHAPES[c] for c in outs)

    @functools.wraps(f)
    def wrapper(*arrays, **kwargs):
        if "out" in kwargs:
            raise TypeError("out= does not apply to dask arrays")
        arrays = [da.asarray(a) for a in arrays[: len(ins)]] + list(arrays[len(ins) :])
        dt = _dtype(arrays[: len(ins)])
        extra = arrays[len(ins) :]
        fn = functools.partial(_call, f, len(ins), extra, kwargs)
        return da.apply_gufunc(
            fn,
            signature,
            *arrays[: len(ins)],
            output_dtypes=[dt] * len(outs) if len(outs) > 1 else dt,
            output_sizes=_SIZES,
            allow_rechunk=True,
            vectorize=False,
        )

    wrapper.__doc__ = f"Dask version of :func:`quatkit.{name}` (block-wise)."
    return wrapper


def _call(f, n, extra, kwargs, *blocks):
    return f(*blocks[:n], *extra, **kwargs)


#: The block-wise functions by their arrays: the letters of the array arguments, and of the
#: results. ``as_euler`` and ``from_euler`` take ``seq`` after the array; ``slerp(p, q, t)`` is
#: row-wise, ``t`` broadcast with the rows.
_BLOCKWISE = {
    ("q", "q"): ("conjugate", "inverse", "normalize", "canonical"),
    ("qq", "q"): ("multiply",),
    ("qv", "v"): ("rotate",),
    ("q", "s"): ("angle",),
    ("qq", "s"): ("angle_between",),
    ("q", "m"): ("as_matrix",),
    ("m", "q"): ("from_matrix",),
    ("q", "v"): ("as_euler", "as_rotvec", "as_mrp"),
    ("v", "q"): ("from_euler", "from_rotvec", "from_mrp"),
    ("q", "vs"): ("as_axis_angle",),
    ("vs", "q"): ("from_axis_angle",),
    ("qqs", "q"): ("slerp",),
}
for (_ins, _outs), _names in _BLOCKWISE.items():
    for _name in _names:
        globals()[_name] = _blockwise(_name, _ins, _outs)


def _frame(path: str, fmt: str, opts: dict):
    import pandas as pd

    log = read(path, fmt, **opts)
    cols = {"t": log.t}
    for a, names in (
        (log.q, ["qw", "qx", "qy", "qz"]),
        (log.R, [f"r{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)]),
        (log.p, ["px", "py", "pz"]),
    ):
        if a is not None:
            cols.update({n: a[:, k] for k, n in enumerate(names)})
    if log.reset is not None:
        cols["reset"] = log.reset
    return pd.DataFrame(cols)


def read_many(paths: List[str], fmt: str, **opts):
    """Many logs of one format as one lazy ``dask.dataframe``, one partition per file in order.

    Columns: ``t`` (int64 nanoseconds, exact), then the format's rotation (``qw qx qy qz``, or
    ``r11 .. r33`` for KITTI), positions ``px py pz`` and PX4's ``reset`` when the format has
    them. ``opts`` are those of :func:`quatkit.io.iter_chunks`. The columns are taken from the
    first file (read once up front), and every file must give the same ones.
    """
    import dask.dataframe as dd

    if fmt not in FORMATS:
        raise ValueError(f"unknown format {fmt!r}; formats: {', '.join(FORMATS)}")
    paths = [str(p) for p in paths]
    if not paths:
        raise ValueError("read_many needs at least one path")
    meta = _frame(paths[0], fmt, opts).iloc[:0]
    return dd.from_map(_frame, paths, fmt=fmt, opts=opts, meta=meta, enforce_metadata=True)


__all__ = sorted([*(n for names in _BLOCKWISE.values() for n in names), "read_many"])
