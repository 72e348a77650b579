"""A :class:`~quatkit.io.Log` back from an Arrow, polars or pandas table of either layout of
:mod:`quatkit.io.frames` (its conventions in ``Log.meta``)."""

from __future__ import annotations

import json
from typing import Optional

import numpy as np

from .. import _quatkit as _rs
from .frames import LIST_COLUMNS, META_KEY, need_module, table_meta
from .log import Log, LogFormatError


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
    if kind == "axis_angle":
        return qk.from_axis_angle(v[:, :3], v[:, 3], deg)
    if kind == "euler":
        return qk.from_euler(v, flags[0], deg)
    raise LogFormatError(f"a table in representation {rep!r} cannot be read back")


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
            for name, k in LIST_COLUMNS:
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


def from_polars(df, *, meta: Optional[dict] = None) -> Log:
    """A Log from a ``polars.DataFrame`` of either layout, with the conventions ``meta``."""
    table = df.to_arrow()
    if meta is not None:
        table = table.replace_schema_metadata({META_KEY: json.dumps(meta).encode()})
    return from_arrow(table, where="the polars frame")


def from_pandas(df) -> Log:
    """A Log from a ``pandas.DataFrame`` of flat columns named as :func:`to_pandas` names them;
    the conventions from ``df.attrs["quatkit"]`` when it has them."""
    pa = need_module("pyarrow", "parquet")
    table = pa.Table.from_pandas(df, preserve_index=False)
    meta = df.attrs.get("quatkit")
    if meta is not None:
        table = table.replace_schema_metadata({META_KEY: json.dumps(meta).encode()})
    return from_arrow(table, where="the pandas frame")
