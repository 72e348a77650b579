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


multiply = _blockwise("multiply", "qq", "q")
conjugate = _blockwise("conjugate", "q", "q")
inverse = _blockwise("inverse", "q", "q")
normalize = _blockwise("normalize", "q", "q")
canonical = _blockwise("canonical", "q", "q")
rotate = _blockwise("rotate", "qv", "v")
angle = _blockwise("angle", "q", "s")
angle_between = _blockwise("angle_between", "qq", "s")
as_matrix = _blockwise("as_matrix", "q", "m")
from_matrix = _blockwise("from_matrix", "m", "q")
as_euler = _blockwise("as_euler", "q", "v")  # as_euler(q, seq, degrees=...)
from_euler = _blockwise("from_euler", "v", "q")  # from_euler(angles, seq, degrees=...)
as_rotvec = _blockwise("as_rotvec", "q", "v")
from_rotvec = _blockwise("from_rotvec", "v", "q")
as_mrp = _blockwise("as_mrp", "q", "v")
from_mrp = _blockwise("from_mrp", "v", "q")
as_axis_angle = _blockwise("as_axis_angle", "q", "vs")
from_axis_angle = _blockwise("from_axis_angle", "vs", "q")
slerp = _blockwise("slerp", "qqs", "q")  # slerp(p, q, t): row-wise, t broadcast with the rows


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


__all__ = [
    "angle",
    "angle_between",
    "as_axis_angle",
    "as_euler",
    "as_matrix",
    "as_mrp",
    "as_rotvec",
    "canonical",
    "conjugate",
    "from_axis_angle",
    "from_euler",
    "from_matrix",
    "from_mrp",
    "from_rotvec",
    "inverse",
    "multiply",
    "normalize",
    "read_many",
    "rotate",
    "slerp",
]
