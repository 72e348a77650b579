"""Orientation log formats: readers (streaming chunks) and writers.

Every reader yields :class:`Chunk` objects: int64 nanosecond times, and the rotation in the
format's native representation (``q`` as w,x,y,z for quaternion formats, ``R`` as row-major 3x3
for KITTI), positions when the format has them, and PX4's ``quat_reset_counter``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Dict, Iterator, List, Optional

import numpy as np

from . import _text
from ._text import LogFormatError, TableSpec, TableWriter

TIME_DIGITS = {"s": 9, "ms": 6, "us": 3, "ns": 0}
FORMATS = ("tum", "euroc", "kitti", "px4", "ulog", "csv")

# What each format's numbers mean (printed by the CLI; see conventions.py for the names).
FORMAT_DEFAULTS: Dict[str, Dict[str, str]] = {
    "tum": {"order": "xyzw", "convention": "hamilton", "direction": "body->world", "time": "s"},
    "euroc": {"order": "wxyz", "convention": "hamilton", "direction": "body->world", "time": "ns"},
    "kitti": {"order": "matrix row-major 3x4", "convention": "-", "direction": "body->world", "time": "s (--times)"},
    "px4": {"order": "wxyz", "convention": "hamilton", "direction": "body->world", "frame": "NED/FRD", "time": "us"},
    "ulog": {"order": "wxyz", "convention": "hamilton", "direction": "body->world", "frame": "NED/FRD", "time": "us"},
    "csv": {"order": "by --columns", "convention": "hamilton", "direction": "body->world", "time": "--time-unit"},
}


@dataclass
class Chunk:
    t: np.ndarray  # int64 ns, shape (n,)
    q: Optional[np.ndarray] = None  # (n, 4) float64, w x y z
    R: Optional[np.ndarray] = None  # (n, 9) float64, row-major
    p: Optional[np.ndarray] = None  # (n, 3) float64 positions
    reset: Optional[np.ndarray] = None  # (n,) int64 PX4 quat_reset_counter
    first_line: int = 0
    skipped: int = 0
    extra: Dict[str, np.ndarray] = field(default_factory=dict)

    def __len__(self):
        return len(self.t)


@dataclass
class Log:
    """A whole log in memory (the concatenation of the chunks)."""

    t: np.ndarray
    q: Optional[np.ndarray] = None
    R: Optional[np.ndarray] = None
    p: Optional[np.ndarray] = None
    reset: Optional[np.ndarray] = None
    skipped: int = 0

    def __len__(self):
        return len(self.t)


def _cat(chunks: List[Chunk], name):
    vals = [getattr(c, name) for c in chunks]
    if not vals or any(v is None for v in vals):
        return None
    return np.concatenate(vals)


def collect(chunks) -> Log:
    chunks = list(chunks)
    t = _cat(chunks, "t")
    return Log(
        t=t if t is not None else np.empty(0, np.int64),
        q=_cat(chunks, "q"),
        R=_cat(chunks, "R"),
        p=_cat(chunks, "p"),
        reset=_cat(chunks, "reset"),
        skipped=sum(c.skipped for c in chunks),
    )


# ---------------------------------------------------------------------------------------------
# column mapping for header formats

def parse_columns(spec: Optional[str]) -> Dict[str, str]:
    """``"t=time,w=qw,x=qx,y=qy,z=qz"`` -> {"t": "time", ...}."""
    out = {}
    if not spec:
        return out
    for item in spec.split(","):
        if "=" not in item:
            raise ValueError(f"--columns: {item!r} is not KEY=COLUMN (keys: t, w, x, y, z, px, py, pz)")
        k, v = item.split("=", 1)
        k = k.strip()
        if k not in ("t", "w", "x", "y", "z", "px", "py", "pz", "reset"):
            raise ValueError(f"--columns: unknown key {k!r} (keys: t, w, x, y, z, px, py, pz, reset)")
        out[k] = v.strip()
    return out


_AUTO = {
    "t": ["t", "time", "timestamp", "#timestamp", "stamp", "time_ns", "t_ns"],
    "w": ["qw", "q_w", "w", "quat_w", "q_rs_w []", "q_rs_w"],
    "x": ["qx", "q_x", "x", "quat_x", "q_rs_x []", "q_rs_x"],
    "y": ["qy", "q_y", "y", "quat_y", "q_rs_y []", "q_rs_y"],
    "z": ["qz", "q_z", "z", "quat_z", "q_rs_z []", "q_rs_z"],
}


def _index(header: List[str], name: str, path: str) -> int:
    low = [h.strip().lower() for h in header]
    if name.strip().lower() in low:
        return low.index(name.strip().lower())
    raise LogFormatError(f"{path}: no column {name!r} in the header {header}")


def auto_columns(header: List[str]) -> Optional[Dict[str, str]]:
    """The mapping when the header names t, qw, qx, qy, qz unambiguously, else None."""
    low = [h.strip().lower() for h in header]
    out = {}
    for k, names in _AUTO.items():
        hits = [h for h in names if h in low]
        if len(hits) != 1:
            return None
        out[k] = header[low.index(hits[0])]
    return out


# ---------------------------------------------------------------------------------------------
# readers


def _table_chunks(path, spec, offset, line0, on_error, block_bytes, build):
    for first, t, F, skipped in _text.iter_table(path, spec, offset, line0, on_error, block_bytes):
        c = build(t, F)
        c.first_line = first
        c.skipped = skipped
        yield c


def iter_tum(path, on_error="error", block_bytes=None, **_):
    _, off, line0 = _text.read_preamble(path, None)
    spec = TableSpec(None, 8, 0, 9, [1, 2, 3, 7, 4, 5, 6], path)
    return _table_chunks(path, spec, off, line0, on_error, block_bytes,
                         lambda t, F: Chunk(t=t, p=F[:, :3], q=F[:, 3:7]))


def _header_csv(path, sep=","):
    header, off, line0 = _text.read_preamble(path, sep)
    if header is None:
        raise LogFormatError(f"{path}:1: a header line naming the columns is required")
    return header, off, line0


def iter_euroc(path, on_error="error", block_bytes=None, **_):
    header, off, line0 = _text.read_preamble(path, ",")
    ncols = len(header) if header else None
    if ncols is not None and ncols < 8:
        raise LogFormatError(f"{path}: EuRoC needs at least 8 columns (t, p xyz, q wxyz), header has {ncols}")
    spec = TableSpec(",", ncols, 0, 0, [1, 2, 3, 4, 5, 6, 7], path)
    return _table_chunks(path, spec, off, line0, on_error, block_bytes,
                         lambda t, F: Chunk(t=t, p=F[:, :3], q=F[:, 3:7]))


def iter_kitti(path, times=None, on_error="error", block_bytes=None, **_):
    if times is None:
        raise LogFormatError(f"{path}: KITTI poses have no timestamps: give --times FILE (seconds, one per line)")
    _, off, line0 = _text.read_preamble(path, None)
    _, toff, tline0 = _text.read_preamble(times, None)
    spec = TableSpec(None, 12, None, 0, list(range(12)), path)
    tspec = TableSpec(None, 1, 0, 9, [], times)
    tit = _text.iter_table(times, tspec, toff, tline0, "error", block_bytes)
    tbuf = np.empty(0, np.int64)
    for first, _t, F, skipped in _text.iter_table(path, spec, off, line0, on_error, block_bytes):
        while len(tbuf) < len(F):
            try:
                tbuf = np.concatenate([tbuf, next(tit)[1]])
            except StopIteration:
                raise LogFormatError(f"{times}: fewer timestamps than poses in {path}") from None
        t, tbuf = tbuf[: len(F)], tbuf[len(F):]
        M = F.reshape(-1, 3, 4)
        yield Chunk(t=t, R=np.ascontiguousarray(M[:, :, :3]).reshape(-1, 9), p=np.ascontiguousarray(M[:, :, 3]),
                    first_line=first, skipped=skipped)
    rest = len(tbuf) + sum(len(x[1]) for x in tit)
    if rest:
        raise LogFormatError(f"{times}: {rest} more timestamps than poses in {path}")


def iter_px4(path, on_error="error", block_bytes=None, **_):
    header, off, line0 = _header_csv(path)
    ti = _index(header, "timestamp", path)
    qi = [_index(header, f"q[{k}]", path) for k in range(4)]
    low = [h.strip().lower() for h in header]
    ri = low.index("quat_reset_counter") if "quat_reset_counter" in low else None
    cols = qi + ([ri] if ri is not None else [])
    spec = TableSpec(",", len(header), ti, 3, cols, path)

    def build(t, F):
        return Chunk(t=t, q=F[:, :4], reset=F[:, 4].astype(np.int64) if ri is not None else None)

    return _table_chunks(path, spec, off, line0, on_error, block_bytes, build)


def iter_csv(path, columns=None, time_unit=None, sep=",", on_error="error", block_bytes=None, **_):
    header, off, line0 = _header_csv(path, sep)
    mapping = parse_columns(columns) if isinstance(columns, str) else dict(columns or {})
    if not mapping:
        mapping = auto_columns(header)
        if mapping is None:
            raise LogFormatError(
                f"{path}: cannot tell the columns from the header {header}: give "
                "--columns t=TIME,w=QW,x=QX,y=QY,z=QZ")
    for k in ("t", "w", "x", "y", "z"):
        if k not in mapping:
            raise LogFormatError(f"{path}: --columns lacks {k}= (need t, w, x, y, z)")
    if time_unit is None:
        raise LogFormatError(f"{path}: the time unit of column {mapping['t']!r} is unknown: give --time-unit s|ms|us|ns")
    if time_unit not in TIME_DIGITS:
        raise ValueError(f"--time-unit must be one of s, ms, us, ns, not {time_unit!r}")
    ti = _index(header, mapping["t"], path)
    qi = [_index(header, mapping[k], path) for k in "wxyz"]
    has_p = all(k in mapping for k in ("px", "py", "pz"))
    pi = [_index(header, mapping[k], path) for k in ("px", "py", "pz")] if has_p else []
    ri = [_index(header, mapping["reset"], path)] if "reset" in mapping else []
    spec = TableSpec(sep, len(header), ti, TIME_DIGITS[time_unit], qi + pi + ri, path)

    def build(t, F):
        return Chunk(t=t, q=F[:, :4], p=F[:, 4:7] if has_p else None,
                     reset=F[:, -1].astype(np.int64) if ri else None)

    return _table_chunks(path, spec, off, line0, on_error, block_bytes, build)


def iter_ulog(path, topic="vehicle_attitude", instance=0, chunk_rows=1 << 20, **_):
    try:
        from pyulog import ULog
    except ImportError:
        raise ImportError("reading .ulg needs pyulog: pip install 'quatkit[ulog]'") from None
    u = ULog(path, [topic])
    ds = [d for d in u.data_list if d.name == topic]
    if not ds:
        raise LogFormatError(f"{path}: no topic {topic!r} in the log")
    by_inst = {d.multi_id: d for d in ds}
    if instance not in by_inst:
        raise LogFormatError(f"{path}: topic {topic!r} has instances {sorted(by_inst)}, not {instance} (--instance)")
    d = by_inst[instance].data
    if "q[0]" not in d:
        raise LogFormatError(f"{path}: topic {topic!r} has no q[0..3] fields")
    t = d["timestamp"].astype(np.int64) * 1000
    q = np.stack([d[f"q[{k}]"].astype(np.float64) for k in range(4)], axis=1)
    reset = d["quat_reset_counter"].astype(np.int64) if "quat_reset_counter" in d else None
    for a in range(0, len(t), chunk_rows):
        b = a + chunk_rows
        yield Chunk(t=t[a:b], q=q[a:b], reset=None if reset is None else reset[a:b], first_line=a)


READERS = {"tum": iter_tum, "euroc": iter_euroc, "kitti": iter_kitti, "px4": iter_px4,
           "csv": iter_csv, "ulog": iter_ulog}


def guess_format(path: str) -> Optional[str]:
    ext = os.path.splitext(path)[1].lower()
    return {".ulg": "ulog", ".tum": "tum"}.get(ext)


def iter_chunks(path: str, fmt: str, **opts) -> Iterator[Chunk]:
    """Stream a log in chunks of bounded size (about 16 MiB of text each)."""
    if fmt not in READERS:
        raise ValueError(f"unknown format {fmt!r}; formats: {', '.join(FORMATS)}")
    return READERS[fmt](path, **opts)


def read(path: str, fmt: str, **opts) -> Log:
    """Read a whole log: ``Log(t=int64 ns, q=(n,4) wxyz | R=(n,9), p=(n,3) | None, reset)``."""
    return collect(iter_chunks(path, fmt, **opts))


# ---------------------------------------------------------------------------------------------
# writers (native representation of each format)


EUROC_HEADER = "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []"


class FormatWriter:
    """Append chunks to a log file of a given format; atomic (see :class:`TableWriter`)."""

    def __init__(self, path, fmt, times=None, columns=None, time_unit="s", sep=","):
        self.fmt = fmt
        self.time_unit = time_unit
        self.columns = columns
        self._times = None
        if fmt == "tum":
            self._w = TableWriter(path, " ", "# timestamp tx ty tz qx qy qz qw")
        elif fmt == "euroc":
            self._w = TableWriter(path, ",", EUROC_HEADER)
        elif fmt == "kitti":
            self._w = TableWriter(path, " ")
            if times is None:
                raise ValueError("writing KITTI needs a times file for the stamps (--times-out FILE)")
            self._times = TableWriter(times, " ")
        elif fmt == "px4":
            self._w = TableWriter(path, ",", "timestamp,q[0],q[1],q[2],q[3],quat_reset_counter")
        elif fmt == "csv":
            if not columns:
                raise ValueError("csv writer needs column names")
            self._w = TableWriter(path, sep, sep.join(columns))
        else:
            raise ValueError(f"cannot write format {fmt!r}")
        self.rows = 0

    def write(self, t, q=None, R=None, p=None, reset=None, values=None):
        n = len(t)
        z = None
        if p is None and self.fmt in ("tum", "euroc", "kitti"):
            z = np.zeros(n)
            p = np.zeros((n, 3))
        f = "float"
        if self.fmt == "tum":
            cols = [("time", t, 9)] + [(f, p[:, i], 0) for i in range(3)] + [(f, q[:, i], 0) for i in (1, 2, 3, 0)]
        elif self.fmt == "euroc":
            cols = [("time", t, 0)] + [(f, p[:, i], 0) for i in range(3)] + [(f, q[:, i], 0) for i in range(4)]
        elif self.fmt == "kitti":
            cols = []
            for r in range(3):
                cols += [(f, R[:, 3 * r + c], 0) for c in range(3)] + [(f, p[:, r], 0)]
            self._times.write_columns([("time", t, 9)])
        elif self.fmt == "px4":
            if np.any(np.asarray(t) % 1000):
                raise ValueError("px4 timestamps are whole microseconds; these times have sub-us parts")
            cols = [("time", np.asarray(t) // 1000, 0)] + [(f, q[:, i], 0) for i in range(4)]
            cols.append(("int", reset if reset is not None else np.zeros(n, np.int64), 0))
        else:
            V = np.asarray(values, dtype=np.float64).reshape(n, -1)
            cols = [("time", t, TIME_DIGITS[self.time_unit])] + [(f, V[:, i], 0) for i in range(V.shape[1])]
        del z
        self._w.write_columns(cols)
        self.rows += n

    def write_chunk(self, c: Chunk):
        self.write(c.t, q=c.q, R=c.R, p=c.p, reset=c.reset)

    def commit(self):
        self._w.commit()
        if self._times is not None:
            self._times.commit()

    def abort(self):
        self._w.abort()
        if self._times is not None:
            self._times.abort()

    def __enter__(self):
        return self

    def __exit__(self, et, ev, tb):
        if et is None:
            self.commit()
        else:
            self.abort()
        return False


def write(path, fmt, log: Log, **opts):
    """Write a whole :class:`Log` in a format's native layout (atomically)."""
    with FormatWriter(path, fmt, **opts) as w:
        w.write(log.t, q=log.q, R=log.R, p=log.p, reset=log.reset)
    return w.rows
