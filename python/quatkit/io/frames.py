"""A :class:`~quatkit.io.Log` as an Arrow, polars or pandas table (:mod:`quatkit.io.tables` reads
one back).

Two layouts, both with the conventions in the schema metadata under the key ``quatkit`` (JSON:
``repr``, ``convention``, ``direction``, ``frames``, ``time``), exactly as
:func:`~quatkit.io.write_parquet` stores them, so a table written with ``pyarrow.parquet`` reads
back with :func:`~quatkit.io.read_parquet`:

- **shared** (the default of :meth:`Log.to_arrow` and :meth:`Log.to_polars`): ``t`` int64, ``q``
  a fixed-size list of 4 float64 (w, x, y, z) or ``R`` of 9 (row-major), ``p`` of 3, ``reset``
  int64. A fixed-size list's values are one flat buffer, which is what a C-ordered ``(n, 4)``
  array is, so every column is the Log's own memory: no copy.
- **flat** (``flat=True``, and :meth:`Log.to_pandas`): one float64 column per component, named
  as the Parquet writer names them (``t, px, py, pz, qw, qx, qy, qz``; ``r11 .. r33``). The
  components of a row-major array are strided, which an Arrow column cannot be, so ``q`` and
  ``p`` are copied; ``t`` is still shared.

Time is an int64 count of nanoseconds, not an Arrow ``timestamp("ns")``: the stamps of many logs
count from boot or from the start of a recording (PX4, TUM), and a timestamp type would show them
as dates in 1970; int64 is what the Parquet writer stores, what quat-io and the array API take, and
it converts without a copy either way. Stamps that are UTC can be cast where they are used
(``pl.col("t").cast(pl.Datetime("ns"))``); :func:`from_arrow` takes a ``timestamp("ns")`` column
as well.

>>> import quatkit.io as qio
>>> log = qio.read(qio.sample_path(), "tum")
>>> table = log.to_arrow()                     # pyarrow.Table over the Log's buffers
>>> table.column_names
['t', 'q', 'p']
>>> qio.from_arrow(table).q.shape
(2000, 4)
"""

from __future__ import annotations

import json

import numpy as np

from .. import _quatkit as _rs

META_KEY = b"quatkit"
DEFAULT_META = {
    "repr": "quat:wxyz",
    "convention": "hamilton",
    "direction": "body->world",
    "frames": None,
    "time": "int64 ns",
}
# The shared layout's list columns: the Log field and its values per row.
LIST_COLUMNS = (("q", 4), ("R", 9), ("p", 3))


def need_module(module: str, extra: str):
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise ImportError(f"this needs {module}: pip install 'quatkit[{extra}]'") from None


def _meta(log, **conventions) -> dict:
    """The Log's conventions (its ``meta``, else quatkit's defaults), updated by the non-None
    keyword arguments."""
    meta = dict(DEFAULT_META)
    meta.update(log.meta or {})
    meta.update({k: v for k, v in conventions.items() if v is not None})
    meta["repr"] = "quat:wxyz" if log.q is not None else "matrix"
    meta["time"] = "int64 ns"
    return meta


def _rows(a: np.ndarray, k: int) -> np.ndarray:
    """``a`` as a C-ordered float64 (n, k) array: the array itself when it is one already."""
    return np.ascontiguousarray(a, np.float64).reshape(-1, k)


def to_arrow(log, *, flat: bool = False, **conventions):
    """The Log as a ``pyarrow.Table`` (see the module's text for the two layouts).

    ``conventions`` (``convention``, ``direction``, ``frames``) override the Log's own ``meta``.
    """
    pa = need_module("pyarrow", "parquet")
    if log.q is None and log.R is None:
        raise ValueError("the log has no rotation (neither q nor R)")
    meta = _meta(log, **conventions)
    cols = {"t": pa.array(np.ascontiguousarray(log.t, np.int64), pa.int64())}
    if flat:
        if log.p is not None:
            p = _rows(log.p, 3)
            cols.update(px=p[:, 0], py=p[:, 1], pz=p[:, 2])
        rot = _rows(log.q, 4) if log.q is not None else _rows(log.R, 9)
        for k, name in enumerate(_rs.repr_columns(meta["repr"])):
            cols[name] = rot[:, k]
    else:
        for name, k in LIST_COLUMNS:
            a = getattr(log, name)
            if a is not None and (name != "R" or log.q is None):
                flat_values = pa.array(_rows(a, k).reshape(-1), pa.float64())
                cols[name] = pa.FixedSizeListArray.from_arrays(flat_values, k)
    if log.reset is not None:
        cols["reset"] = pa.array(np.ascontiguousarray(log.reset, np.int64), pa.int64())
    table = pa.table(cols)
    return table.replace_schema_metadata({META_KEY: json.dumps(meta).encode()})


def table_meta(table) -> dict:
    """The conventions a table's schema metadata holds (quatkit's defaults where it has none)."""
    raw = (table.schema.metadata or {}).get(META_KEY)
    meta = dict(DEFAULT_META)
    meta.update(json.loads(raw) if raw else {})
    return meta


def to_polars(log, *, flat: bool = False, **conventions):
    """The Log as a ``polars.DataFrame`` over :func:`to_arrow`'s table (shared buffers: ``q``
    and ``p`` become ``pl.Array`` columns). Polars frames have no metadata: the conventions are
    in ``Log.meta`` and go back in with ``from_polars(df, meta=...)``."""
    pl = need_module("polars", "polars")
    return pl.from_arrow(to_arrow(log, flat=flat, **conventions))


def to_pandas(log, **conventions):
    """The Log as a ``pandas.DataFrame`` of flat columns (``t, px, py, pz, qw, qx, qy, qz``;
    ``t`` int64 ns), the conventions in ``df.attrs["quatkit"]``."""
    table = to_arrow(log, flat=True, **conventions)
    df = table.to_pandas()
    df.attrs["quatkit"] = table_meta(table)
    return df
