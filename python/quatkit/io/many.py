"""Many logs as one Arrow table or polars frame, with a ``source`` column."""

from __future__ import annotations

import os
from typing import Iterable, Optional

import numpy as np

from .. import _quatkit as _rs
from .formats import FORMAT_DEFAULTS, read
from .foxglove import read_foxglove
from .frames import DEFAULT_META, need_module, to_arrow
from .log import Log
from .parquet import read_parquet_meta


def _read_meta(path: str, fmt: Optional[str], **opts):
    fmt = fmt or _rs.guess_format(path)
    if fmt is None:
        raise ValueError(f"the format of {path} is ambiguous: give fmt")
    if fmt == "parquet":
        return read_parquet_meta(path)
    if fmt == "mcap":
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
    pa = need_module("pyarrow", "parquet")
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
    return table if kind == "arrow" else need_module("polars", "polars").from_arrow(table)
