"""Parquet orientation logs for pandas, polars and DuckDB (pyarrow: ``quatkit[parquet]``).

Why pyarrow and not the Rust arrow/parquet crates: a Parquet log is read or written whole as
columns, which is what pyarrow does at disk speed in C++; the crates would add a large
dependency tree to every build of the extension for no speed the user can see, and pyarrow is
what pandas, polars and DuckDB users have installed already.

Columns: ``t`` (int64 ns), ``px, py, pz`` (float64, when the log has positions), then the
rotation in the chosen representation, named as ``quatkit convert --to csv`` names them
(``qw qx qy qz`` or ``qx qy qz qw``, ``r11..r33``, ``rotvec_x..``, ``mrp_x..``, Euler angles).
The file's key-value metadata ``quatkit`` holds JSON: the representation, the convention, the
direction, the frames and the time unit; :func:`read_parquet` reads them back and returns the
rotation as ``w, x, y, z`` quaternions again.
"""

from __future__ import annotations

import json
import os
from typing import Optional, Tuple

import numpy as np

from .. import _quatkit as _rs
from .._files import put_in_place
from .._names import check_order
from .frames import META_KEY
from .log import Log, LogFormatError
from .tables import from_arrow


def _pa():
    try:
        import pyarrow  # noqa: F401
        import pyarrow.parquet  # noqa: F401
    except ImportError:
        raise ImportError("Parquet needs pyarrow: pip install 'quatkit[parquet]'") from None
    import pyarrow

    return pyarrow


def write_parquet(
    path,
    log: Log,
    *,
    order: str = "wxyz",
    values: Optional[np.ndarray] = None,
    repr: Optional[str] = None,
    convention: str = "hamilton",
    direction: str = "body->world",
    frames: Optional[str] = None,
) -> int:
    """Writes ``log`` (t int64 ns, q (n, 4) w x y z, p) as Parquet, atomically.

    The rotation is written as quaternions in ``order``, or, with ``values`` (n, k) and ``repr``
    (a representation of ``quatkit convert --repr``), as those columns. ``convention``,
    ``direction`` and ``frames`` say what the rotation means; they are stored in the metadata.
    Returns the rows written.
    """
    pa = _pa()
    import pyarrow.parquet as pq

    order = check_order(order)
    t = np.ascontiguousarray(log.t, np.int64)
    if values is None:
        rep = f"quat:{order}"
        q = np.asarray(log.q, np.float64).reshape(-1, 4)
        values = q if order == "wxyz" else q[:, [1, 2, 3, 0]]
    else:
        if repr is None:
            raise ValueError("values need their repr")
        rep = repr
    names = _rs.repr_columns(rep)
    values = np.asarray(values, np.float64).reshape(len(t), len(names))
    cols = {"t": pa.array(t, pa.int64())}
    if log.p is not None:
        p = np.asarray(log.p, np.float64).reshape(-1, 3)
        cols.update(px=p[:, 0], py=p[:, 1], pz=p[:, 2])
    for k, name in enumerate(names):
        cols[name] = values[:, k]
    meta = dict(
        repr=rep, convention=convention, direction=direction, frames=frames, time="int64 ns"
    )
    table = pa.table(cols).replace_schema_metadata({META_KEY: json.dumps(meta).encode()})
    path = os.fspath(path)
    tmp = f"{path}.quatkit-tmp"
    try:
        pq.write_table(table, tmp)
        put_in_place(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return len(t)


def read_parquet_meta(path) -> Tuple[Log, dict]:
    """(the log as :func:`read_parquet` gives it, the conventions stored in the file)."""
    pa = _pa()
    import pyarrow.parquet as pq

    path = os.fspath(path)
    if not os.path.exists(path):
        raise FileNotFoundError(f"{path}: no such file")
    try:
        table = pq.read_table(path)
    except (OSError, pa.ArrowException) as e:
        why = str(e).split(". ")[-2] if ". " in str(e) else str(e)
        raise LogFormatError(f"{path}: not a readable Parquet file ({why})") from None
    log = from_arrow(table, where=path)
    if log.q is None:
        import quatkit as qk

        log.q = qk.from_matrix(log.R.reshape(-1, 3, 3))
    return log, log.meta


def read_parquet(path) -> Log:
    """A Parquet log: ``Log(t=int64 ns, q=(n, 4) w x y z, p=(n, 3) or None)``, its conventions
    in ``Log.meta``. Either layout of :mod:`quatkit.io.frames` reads (the flat columns this
    module writes, or ``Log.to_arrow``'s lists)."""
    return read_parquet_meta(path)[0]
