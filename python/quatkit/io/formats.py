"""Orientation log formats: streaming readers and atomic writers, over quat-io.

Every reader yields :class:`Chunk` objects: int64 nanosecond times and the rotation in the
format's native representation (``q`` as w, x, y, z for quaternion formats, ``R`` as row-major
3x3 flattened to 9 for KITTI), positions when the format has them, and PX4's
``quat_reset_counter``. The arrays are the Rust buffers, handed over without a copy.
"""

from __future__ import annotations

from typing import Dict, Iterator, Optional

import numpy as np

from .. import _quatkit as _rs
from .._names import LOG_FORMATS, VOCABULARIES
from .log import Chunk, Log, LogFormatError, collect

# Decimal digits between each time unit and the nanosecond: a time written in a unit is stored
# as its value times 10**digits, an int64 count of nanoseconds (quat-io's units, read off the
# nanoseconds of one unit).
TIME_DIGITS = {u: len(str(_rs.parse_time("1", u))) - 1 for u in VOCABULARIES["time_unit"]}
_UNIT_OF_DIGITS = {d: u for u, d in TIME_DIGITS.items()}
FORMATS = VOCABULARIES["format"]

# What each format's numbers mean (printed by the CLI), from quat-io's table of formats.
FORMAT_DEFAULTS: Dict[str, Dict[str, str]] = {
    name: dict(
        {k: f[k] for k in ("order", "convention", "direction", "time")},
        **({"frame": f["frames"]} if f["frames"] else {}),
    )
    for name, f in LOG_FORMATS.items()
}


def _unit(digits: int) -> str:
    try:
        return _UNIT_OF_DIGITS[digits]
    except KeyError:
        raise ValueError(
            f"digits must be one of 9 (s), 6 (ms), 3 (us), 0 (ns), not {digits!r}"
        ) from None


def parse_time_scalar(s: str, digits: int) -> int:
    """One decimal string -> integer count of ``10**-digits`` units, exactly (ValueError if not)."""
    return _rs.parse_time(s, _unit(digits))


def format_time_scalar(v: int, digits: int) -> str:
    """An integer count of ``10**-digits`` units -> the shortest exact decimal."""
    return _rs.format_time(int(v), _unit(digits))


def format_times(t: np.ndarray, digits: int) -> np.ndarray:
    """int64 counts of ``10**-digits`` units -> an array of shortest exact decimal strings."""
    return np.array([format_time_scalar(v, digits) for v in np.asarray(t, dtype=np.int64).tolist()])


def parse_columns(spec: Optional[str]) -> Dict[str, str]:
    """``"t=time,w=qw,x=qx,y=qy,z=qz"`` -> {"t": "time", ...}: the readers' own grammar (keys
    t, w, x, y, z, px, py, pz, reset; a ValueError for anything else)."""
    return dict(_rs.parse_columns(spec)) if spec else {}


def read_options(
    times=None,
    columns=None,
    time_unit=None,
    sep=",",
    on_error="error",
    block_bytes=None,
    order=None,
) -> dict:
    """The reader options as quat-io takes them (``columns`` as a string or a mapping)."""
    if isinstance(columns, dict):
        columns = ",".join(f"{k}={v}" for k, v in columns.items())
    return dict(
        times=times,
        columns=columns,
        time_unit=time_unit,
        sep=sep,
        on_error=on_error,
        block_bytes=block_bytes,
        in_order=order,
    )


def _chunk(d: dict) -> Chunk:
    return Chunk(
        t=d["t"],
        q=d.get("q"),
        R=d.get("R"),
        p=d.get("p"),
        reset=d.get("reset"),
        first_line=d["first_line"],
        skipped=d["skipped"],
    )


def read_ulog(path, topic="vehicle_attitude", instance=0):
    """(t int64 ns, q (n, 4) float64 w x y z, reset or None) of a ULog topic, through pyulog."""
    try:
        from pyulog import ULog
    except ImportError:
        raise ImportError("reading .ulg needs pyulog: pip install 'quatkit[ulog]'") from None
    if topic is None:
        topic = "vehicle_attitude"
    u = ULog(path, [topic])
    ds = [d for d in u.data_list if d.name == topic]
    if not ds:
        raise LogFormatError(f"{path}: no topic {topic!r} in the log")
    by_inst = {d.multi_id: d for d in ds}
    if instance not in by_inst:
        raise LogFormatError(
            f"{path}: topic {topic!r} has instances {sorted(by_inst)}, not {instance} (--instance)"
        )
    d = by_inst[instance].data
    if "q[0]" not in d:
        raise LogFormatError(f"{path}: topic {topic!r} has no q[0..3] fields")
    t = d["timestamp"].astype(np.int64) * 1000
    q = np.ascontiguousarray(np.stack([d[f"q[{k}]"].astype(np.float64) for k in range(4)], axis=1))
    reset = d["quat_reset_counter"].astype(np.int64) if "quat_reset_counter" in d else None
    return t, q, reset


def _iter_ulog(path, topic="vehicle_attitude", instance=0, chunk_rows=1 << 20):
    t, q, reset = read_ulog(path, topic, instance)
    for a in range(0, len(t), chunk_rows):
        b = a + chunk_rows
        yield Chunk(
            t=t[a:b], q=q[a:b], reset=None if reset is None else reset[a:b], first_line=a + 1
        )


def iter_chunks(path: str, fmt: str, *, topic=None, instance=0, **opts) -> Iterator[Chunk]:
    """Stream a log in chunks of bounded size (one block of about 8 MiB of text each).

    Options: ``times`` (KITTI), ``columns``, ``time_unit``, ``sep`` (csv), ``on_error``
    ("error" or "skip"), ``block_bytes``, ``order`` (the stored order when it is not the format's),
    ``topic`` and ``instance`` (ULog; ``topic`` also for ``mcap``, Foxglove's schemas: read
    whole, one chunk).
    """
    if fmt not in FORMATS:
        raise ValueError(f"unknown format {fmt!r}; formats: {', '.join(FORMATS)}")
    if fmt == "ulog":
        return _iter_ulog(path, topic, instance)
    if fmt == "mcap":
        from .foxglove import read_foxglove

        log = read_foxglove(path, topic)
        return iter([Chunk(t=log.t, q=log.q, p=log.p, first_line=1)])
    if fmt == "rerun":
        from .rrd import read_rerun

        log = read_rerun(path)
        return iter([Chunk(t=log.t, q=log.q, p=log.p, first_line=1)])
    return (_chunk(d) for d in _rs.io_chunks(path, fmt, read_options(**opts)))


def read(path: str, fmt: str, **opts) -> Log:
    """Read a whole log: ``Log(t=int64 ns, q=(n,4) wxyz | R=(n,9), p=(n,3) | None, reset)``."""
    return collect(iter_chunks(path, fmt, **opts))


def _f64(a, cols):
    return None if a is None else np.ascontiguousarray(a, dtype=np.float64).reshape(-1, cols)


class FormatWriter:
    """Append rows to a log file of a given format, atomically: :meth:`commit` renames the file
    into place, :meth:`abort` (or an exception inside ``with``) removes it. ``path`` None or "-"
    writes to stdout (not atomic). csv takes the column names (time first) and ``time_unit``;
    KITTI takes ``times``, the stamps file."""

    def __init__(self, path, fmt, times=None, columns=None, time_unit="s", sep=","):
        if sep != ",":
            raise ValueError("the writers use ',' (csv) or the format's own separator")
        self.fmt = fmt
        self._w = _rs.io_writer(
            path, fmt, times=times, columns=list(columns) if columns else None, time_unit=time_unit
        )

    @property
    def rows(self) -> int:
        return self._w.rows

    def write(self, t, q=None, R=None, p=None, reset=None, values=None):
        t = np.ascontiguousarray(t, dtype=np.int64)
        if self.fmt in ("tum", "euroc", "kitti") and p is None:
            p = np.zeros((len(t), 3))
        if reset is not None:
            reset = np.ascontiguousarray(reset, dtype=np.int64)
        if values is not None:
            values = np.ascontiguousarray(values, dtype=np.float64).reshape(len(t), -1)
        self._w.write(
            t,
            q=_f64(q, 4) if R is None else None,
            r=_f64(R, 9),
            p=_f64(p, 3),
            reset=reset,
            values=values,
        )

    def write_chunk(self, c: Chunk):
        self.write(c.t, q=c.q, R=c.R, p=c.p, reset=c.reset)

    def commit(self):
        self._w.commit()

    def abort(self):
        self._w.abort()

    def __enter__(self):
        return self

    def __exit__(self, et, ev, tb):
        if et is None:
            self.commit()
        else:
            self.abort()
        return False


def write(path, fmt, log: Log, **opts) -> int:
    """Write a whole :class:`Log` in a format's native layout (atomically); returns the rows."""
    with FormatWriter(path, fmt, **opts) as w:
        w.write(log.t, q=log.q, R=log.R, p=log.p, reset=log.reset)
    return w.rows
