"""A :class:`~quatkit.io.Log` as an Arrow, polars or pandas table, and back.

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
import os
from typing import Iterable, Optional

import numpy as np

from .. import _quatkit as _rs
from .formats import Log, LogFormatError

META_KEY = b"quatkit"
DEFAULT_META = {
    "repr": "quat:wxyz",
    "convention": "hamilton",
    "direction": "body->world",
    "frames": None,
    "time": "int64 ns",
}
# The shared layout's list columns: the Log field and its values per row.
_LISTS = (("q", 4), ("R", 9), ("p", 3))


def _need(module: str, extra: str):
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise ImportError(f"this needs {module}: pip install 'quatkit[{extra}]'") from None


def _meta(log: Log, **conventions) -> dict:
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


def to_arrow(log: Log, *, flat: bool = False, **conventions):
    """The Log as a ``pyarrow.Table`` (see the module's text for the two layouts).

    ``conventions`` (``convention``, ``direction``, ``frames``) override the Log's own ``meta``.
    """
    pa = _need("pyarrow", "parquet")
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
        for name, k in _LISTS:
            a = getattr(log, name)
            if a is not None and (name != "R" or log.q is None):
                flat_values = pa.array(_rows(a, k).reshape(-1), pa.float64())
                cols[name] = pa.FixedSizeListArray.from_arrays(flat_values, k)
    if log.reset is not None:
        cols["reset"] = pa.array(np.ascontiguousarray(log.reset, np.int64), pa.int64())
    table = pa.table(cols)
    return table.replace_schema_metadata({META_KEY: json.dumps(meta).encode()})


def _numpy(column, dtype) -> np.ndarray:
    """An Arrow column of one chunk (or several, joined) as numpy, without a copy when it has
    one chunk and no nulls."""
    import pyarrow as pa

    if isinstance(column, pa.ChunkedArray):
        column = column.combine_chunks() if column.num_chunks != 1 else column.chunk(0)
    if column.null_count:
        raise LogFormatError(f"a column holds {column.null_count} nulls")
    if pa.types.is_timestamp(column.type) or pa.types.is_duration(column.type):
        if column.type.unit != "ns":
            raise LogFormatError(f"time must be in ns, not {column.type}")
        column = column.cast(pa.int64())
    return column.to_numpy(zero_copy_only=False).astype(dtype, copy=False)


def _list_rows(column, k: int) -> np.ndarray:
    import pyarrow as pa

    if isinstance(column, pa.ChunkedArray):
        column = column.combine_chunks() if column.num_chunks != 1 else column.chunk(0)
    if not pa.types.is_fixed_size_list(column.type) or column.type.list_size != k:
        raise LogFormatError(f"column of type {column.type}, not a fixed-size list of {k}")
    if column.null_count or column.values.null_count:
        raise LogFormatError("a list column holds nulls")
    # flatten() honours the array's offset (a sliced table): still a view of the values.
    values = column.flatten().to_numpy(zero_copy_only=False)
    return values.astype(np.float64, copy=False).reshape(-1, k)


def _to_quat(rep: str, v: np.ndarray) -> np.ndarray:
    import quatkit as qk

    kind, *flags = rep.split(":")
    deg = "deg" in flags
    if kind == "quat":
        return v if not flags or flags[0] == "wxyz" else v[:, [3, 0, 1, 2]]
    if kind == "matrix":
        return qk.from_matrix(v.reshape(-1, 3, 3))
    if kind == "rotvec":
        return qk.from_rotvec(v, deg)
    if kind == "mrp":
        return qk.from_mrp(v)
    if kind == "euler":
        return qk.from_euler(v, flags[0], deg)
    raise LogFormatError(f"a table in representation {rep!r} cannot be read back")


def table_meta(table) -> dict:
    """The conventions a table's schema metadata holds (quatkit's defaults where it has none)."""
    raw = (table.schema.metadata or {}).get(META_KEY)
    meta = dict(DEFAULT_META)
    meta.update(json.loads(raw) if raw else {})
    return meta


def from_arrow(table, *, where: str = "the table") -> Log:
    """A Log from a ``pyarrow.Table`` of either layout; its conventions in ``Log.meta``.

    The shared layout gives the table's buffers back without a copy. A flat table's rotation
    columns are read in the representation its metadata names (quaternions in either order,
    matrices, rotation vectors, MRPs, Euler angles) and returned as w, x, y, z quaternions.
    ``where`` names the table in the errors.
    """
    meta = table_meta(table)
    names = table.column_names
    try:
        if "t" not in names:
            raise LogFormatError(f"no column t (columns: {', '.join(names)})")
        fields = dict(t=_numpy(table.column("t"), np.int64))
        if "q" in names or "R" in names:
            for name, k in _LISTS:
                if name in names:
                    fields[name] = _list_rows(table.column(name), k)
        else:
            rot = _rs.repr_columns(meta["repr"])
            missing = [c for c in rot if c not in names]
            if missing:
                raise LogFormatError(
                    f"no column {', '.join(missing)} (columns: {', '.join(names)})"
                )
            v = np.stack([_numpy(table.column(c), np.float64) for c in rot], axis=1)
            fields["q"] = np.ascontiguousarray(_to_quat(meta["repr"], v), np.float64)
            if all(c in names for c in ("px", "py", "pz")):
                cols = [_numpy(table.column(c), np.float64) for c in ("px", "py", "pz")]
                fields["p"] = np.stack(cols, axis=1)
        if "reset" in names:
            fields["reset"] = _numpy(table.column("reset"), np.int64)
    except LogFormatError as e:
        raise LogFormatError(f"{where}: {e}") from None
    return Log(**fields, meta=meta)


def to_polars(log: Log, *, flat: bool = False, **conventions):
    """The Log as a ``polars.DataFrame`` over :func:`to_arrow`'s table (shared buffers: ``q``
    and ``p`` become ``pl.Array`` columns). Polars frames have no metadata: the conventions are
    in ``Log.meta`` and go back in with ``from_polars(df, meta=...)``."""
    pl = _need("polars", "polars")
    return pl.from_arrow(to_arrow(log, flat=flat, **conventions))


def from_polars(df, *, meta: Optional[dict] = None) -> Log:
    """A Log from a ``polars.DataFrame`` of either layout, with the conventions ``meta``."""
    table = df.to_arrow()
    if meta is not None:
        table = table.replace_schema_metadata({META_KEY: json.dumps(meta).encode()})
    return from_arrow(table, where="the polars frame")


def to_pandas(log: Log, **conventions):
    """The Log as a ``pandas.DataFrame`` of flat columns (``t, px, py, pz, qw, qx, qy, qz``;
    ``t`` int64 ns), the conventions in ``df.attrs["quatkit"]``."""
    table = to_arrow(log, flat=True, **conventions)
    df = table.to_pandas()
    df.attrs["quatkit"] = table_meta(table)
    return df


def from_pandas(df) -> Log:
    """A Log from a ``pandas.DataFrame`` of flat columns named as :func:`to_pandas` names them;
    the conventions from ``df.attrs["quatkit"]`` when it has them."""
    pa = _need("pyarrow", "parquet")
    table = pa.Table.from_pandas(df, preserve_index=False)
    meta = df.attrs.get("quatkit")
    if meta is not None:
        table = table.replace_schema_metadata({META_KEY: json.dumps(meta).encode()})
    return from_arrow(table, where="the pandas frame")


def _read_meta(path: str, fmt: Optional[str], **opts):
    from .formats import FORMAT_DEFAULTS, read
    from .parquet import read_parquet_meta

    fmt = fmt or _rs.guess_format(path)
    if fmt is None:
        raise ValueError(f"the format of {path} is ambiguous: give fmt")
    if fmt == "parquet":
        return read_parquet_meta(path)
    if fmt == "mcap":
        from .foxglove import read_foxglove

        log = read_foxglove(path, opts.get("topic"))
        return log, dict(DEFAULT_META, frames=None)
    # The readers return every format's rotation as Hamilton body->world.
    return read(path, fmt, **opts), dict(DEFAULT_META, frames=FORMAT_DEFAULTS[fmt].get("frame"))


def read_many(paths: Iterable, fmt: Optional[str] = None, *, kind: str = "arrow", **opts):
    """The logs at ``paths`` as one table (``kind`` "arrow" or "polars"), with a ``source``
    column (dictionary-encoded: the path each row came from) before the shared layout's columns.

    ``fmt`` is the format of every file (by default, each file's extension names its own), and
    ``opts`` the reader options of :func:`~quatkit.io.read`. The files must agree on their
    conventions: a fleet in two conventions is an error naming the first file that differs.
    The tables are joined without a copy (one chunk per file).
    """
    pa = _need("pyarrow", "parquet")
    if kind not in ("arrow", "polars"):
        raise ValueError(f"kind must be 'arrow' or 'polars', not {kind!r}")
    tables, first = [], None
    for path in map(os.fspath, paths):
        log, meta = _read_meta(path, fmt, **opts)
        meta = {k: meta.get(k, DEFAULT_META[k]) for k in ("convention", "direction", "frames")}
        if first is None:
            first = (path, meta)
        elif meta != first[1]:
            raise ValueError(f"{path} has conventions {meta}, {first[0]} has {first[1]}")
        log.meta = meta
        table = to_arrow(Log(t=log.t, q=log.q, R=log.R, p=log.p, meta=meta))
        source = pa.DictionaryArray.from_arrays(
            pa.array(np.zeros(len(log), np.int32)), pa.array([path])
        )
        tables.append(table.add_column(0, "source", source))
    if not tables:
        raise ValueError("read_many needs at least one path")
    table = pa.concat_tables(tables, promote_options="permissive")
    return table if kind == "arrow" else _need("polars", "polars").from_arrow(table)
