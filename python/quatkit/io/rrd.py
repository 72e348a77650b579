"""Orientation logs as Rerun recordings (``.rrd``), to look at in 3D (``quatkit[rerun]``:
rerun-sdk).

What a recording holds, on the timeline ``time`` (the log's int64 ns stamps as an Arrow
``timestamp[ns]``: exact; stamps counted from boot show as dates in 1970):

- ``world/body``: the pose of each row, a ``Transform3D`` (translation, quaternion x y z w;
  rerun stores both as float32) with its axes drawn (``TransformAxes3D``), so scrubbing the
  timeline moves the body's frame;
- ``world/path``: the whole trajectory as one 3D line (static);
- ``world/axes``: the body's x, y, z axes (red, green, blue arrows) every ``stride`` rows
  (static), the orientation along the path at a glance;
- ``errors/NAME``: each array of ``scalars`` (one value per row: the comparison's errors) as
  ``Scalars`` on the same timeline.

:func:`read_rerun` reads ``world/body`` back with rerun's dataframe API (its catalog server,
``rerun-sdk[catalog]``): the stamps exactly, the poses to float32.
"""

from __future__ import annotations

import os
from typing import Dict, Optional

import numpy as np

from .._files import put_in_place
from .log import Log, LogFormatError

TIMELINE = "time"
BODY = "world/body"


def _rr():
    try:
        import rerun
    except ImportError:
        raise ImportError("Rerun recordings need rerun-sdk: pip install 'quatkit[rerun]'") from None
    return rerun


def _poses(log: Log):
    import quatkit as qk

    if log.q is not None:
        q = np.asarray(log.q, np.float64).reshape(-1, 4)
    elif log.R is not None:
        q = qk.from_matrix(np.asarray(log.R, np.float64).reshape(-1, 3, 3))
    else:
        raise ValueError("the log has no rotation (neither q nor R)")
    p = np.zeros((len(q), 3)) if log.p is None else np.asarray(log.p, np.float64).reshape(-1, 3)
    return q, p


def default_stride(n: int) -> int:
    """About 100 sets of axes along a path of ``n`` rows."""
    return max(1, n // 100)


def write_rerun(
    path,
    log: Log,
    *,
    stride: Optional[int] = None,
    axis_length: Optional[float] = None,
    scalars: Optional[Dict[str, np.ndarray]] = None,
) -> int:
    """Writes ``log`` as a Rerun recording at ``path`` (see the module's text), atomically;
    returns the rows. ``axis_length`` defaults to 5% of the path's extent (1 without
    positions)."""
    rr = _rr()
    import quatkit as qk

    t = np.ascontiguousarray(log.t, np.int64)
    q, p = _poses(log)
    n = len(t)
    stride = stride or default_stride(n)
    if stride < 1:
        raise ValueError(f"stride must be at least 1, not {stride}")
    extent = float(np.ptp(p, axis=0).max()) if n else 0.0
    length = axis_length or (0.05 * extent if extent > 0 else 1.0)
    xyzw = q[:, [1, 2, 3, 0]]
    path = os.fspath(path)
    tmp = f"{path}.quatkit-tmp"
    try:
        rec = rr.RecordingStream("quatkit")
        rec.save(tmp)
        time = [rr.TimeColumn(TIMELINE, timestamp=t.view("datetime64[ns]"))]
        rec.send_columns(
            BODY,
            indexes=time,
            columns=rr.Transform3D.columns(translation=p, quaternion=xyzw),
        )
        rec.log(BODY, rr.TransformAxes3D(axis_length=length), static=True)
        rec.log("world/path", rr.LineStrips3D([p]), static=True)
        at = slice(None, None, stride)
        m = qk.as_matrix(q[at])  # the body's axes are the matrix's columns
        origins = np.repeat(p[at], 3, axis=0)
        vectors = np.swapaxes(m, 1, 2).reshape(-1, 3) * length
        colors = np.tile([[230, 40, 40], [40, 200, 40], [40, 90, 230]], (len(m), 1))
        rec.log(
            "world/axes", rr.Arrows3D(origins=origins, vectors=vectors, colors=colors), static=True
        )
        for name, values in (scalars or {}).items():
            v = np.asarray(values, np.float64).reshape(-1)
            if len(v) != n:
                raise ValueError(f"scalars {name!r} has {len(v)} values for {n} rows")
            rec.send_columns(f"errors/{name}", indexes=time, columns=rr.Scalars.columns(scalars=v))
        rec.flush()
        rec.disconnect()
        put_in_place(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return n


def read_rerun(path) -> Log:
    """``world/body`` of a recording written by :func:`write_rerun`, through rerun's dataframe
    API: ``Log(t=int64 ns, q=(n, 4) w x y z, p=(n, 3))`` (q and p float32 values in float64)."""
    rr = _rr()
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{path}: no such file")
    try:
        with rr.server.Server(datasets={"log": [path]}) as server:
            ds = server.client().get_dataset("log")
            table = ds.filter_contents([f"/{BODY}"]).reader(index=TIMELINE).to_arrow_table()
    except (ValueError, RuntimeError, OSError) as e:
        raise LogFormatError(f"{path}: not a readable Rerun recording ({e})") from None
    names = table.column_names
    want = [f"/{BODY}:Transform3D:quaternion", f"/{BODY}:Transform3D:translation"]
    if TIMELINE not in names or any(w not in names for w in want):
        raise LogFormatError(f"{path}: no {BODY} poses on the timeline {TIMELINE!r}")
    table = table.sort_by(TIMELINE)
    t = table.column(TIMELINE).cast("int64").to_numpy()

    def rows(name, k):
        col = table.column(name).combine_chunks()
        return col.flatten().flatten().to_numpy().astype(np.float64).reshape(-1, k)

    xyzw, p = rows(want[0], 4), rows(want[1], 3)
    q = np.ascontiguousarray(xyzw[:, [3, 0, 1, 2]])
    return Log(t=t, q=q, p=p, meta={"convention": "hamilton", "direction": "body->world"})
