"""Delimited text tables, exactly: streaming blocks, exact decimal times, shortest round-trip floats.

Three parsing engines, tried in this order on each block of lines:

1. polars (optional, multithreaded Rust CSV parser with correctly rounded float parsing),
2. numpy (``np.loadtxt``'s C parser: any whitespace, ``#`` comments),
3. the Python ``csv`` module / ``str.split`` line by line -- only when a block fails in the fast
   engines; it knows every line's number, so it names ``file:line`` for a malformed line, or skips
   and counts it with ``on_error="skip"``.

Times are parsed from their decimal strings into int64 integers of ``10**-digits`` units without any
float round trip (``"1305031102.175304"`` with 9 digits -> ``1305031102175304000``), and written
back as the shortest exact decimal. Floats are written as the shortest string that round-trips
(polars' ``ryu`` formatting, or numpy's Dragon4 ``repr`` in the fallback); never ``%.18e``.
"""

from __future__ import annotations

import csv
import io
import os
import re
import tempfile
import warnings
from decimal import Decimal, InvalidOperation
from typing import Iterator, List, Optional, Sequence, Tuple

import numpy as np

try:  # optional fast path
    import polars as _pl
except Exception:  # pragma: no cover - depends on the environment
    _pl = None

ENGINE_ENV = "QUATKIT_IO_ENGINE"  # "polars" | "numpy" | "python": force one (tests, debugging)
# 8 MiB of text per block: bounded memory whatever the file size (QUATKIT_IO_BLOCK_BYTES overrides)
BLOCK_BYTES = int(os.environ.get("QUATKIT_IO_BLOCK_BYTES", 1 << 23))

_INT64_MAX = np.iinfo(np.int64).max
_TIME_RE = re.compile(r"^[+-]?\d+(\.\d*)?$")


class LogFormatError(ValueError):
    """A malformed input line (the message names ``file:line``) or an inconsistent input."""


def engine() -> str:
    forced = os.environ.get(ENGINE_ENV, "").strip().lower()
    if forced in ("polars", "numpy", "python"):
        if forced == "polars" and _pl is None:
            return "numpy"
        return forced
    return "polars" if _pl is not None else "numpy"


# ---------------------------------------------------------------------------------------------
# exact time strings <-> int64


def parse_time_scalar(s: str, digits: int) -> int:
    """One decimal string -> integer count of ``10**-digits`` units, exactly (ValueError if not)."""
    s = s.strip()
    try:
        d = Decimal(s)
    except InvalidOperation:
        raise ValueError(f"not a number: {s!r}") from None
    if not d.is_finite():
        raise ValueError(f"not a finite time: {s!r}")
    v = d.scaleb(digits)
    if v != v.to_integral_value():
        raise ValueError(f"time {s!r} has more precision than 1e-{digits} (nanoseconds)")
    i = int(v)
    if abs(i) > _INT64_MAX:
        raise ValueError(f"time {s!r} overflows int64 nanoseconds")
    return i


def _np_time_from_strings(s: np.ndarray, digits: int) -> np.ndarray:
    """Vectorised exact parse of a numpy string array (raises ValueError on anything unusual)."""
    st = np.strings
    s = st.strip(s)
    neg = st.startswith(s, "-")
    body = st.lstrip(s, "+-")
    ip, dot, fp = st.partition(body, ".")
    if np.any(st.str_len(ip) == 0) or not np.all(st.isdecimal(ip)):
        raise ValueError("time column: not plain decimals")
    has_frac = st.str_len(fp) > 0
    if np.any(has_frac & ~st.isdecimal(np.where(has_frac, fp, "0"))):
        raise ValueError("time column: not plain decimals")
    if np.any(st.str_len(ip) > 19 - digits):
        raise ValueError("time column: overflows int64")
    out = ip.astype(np.int64) * np.int64(10**digits)
    if digits:
        head = st.slice(fp, 0, digits)
        tail = st.slice(fp, digits, None)
        if np.any(st.str_len(st.rstrip(tail, "0")) > 0):
            raise ValueError(f"time column: more precision than 1e-{digits}")
        out += st.ljust(head, digits, "0").astype(np.int64)
    elif np.any(st.str_len(st.rstrip(fp, "0")) > 0):
        raise ValueError("time column: fractional integer time")
    return np.where(neg, -out, out)


def _pl_time_from_strings(s, digits: int) -> np.ndarray:
    """Exact: polars' decimal parser at scale ``digits``; lines it would round go to the slow path."""
    pl = _pl
    if s.null_count():
        raise ValueError("time column: empty field")
    if s.str.contains("[eE ]").any():
        raise ValueError("time column: exponent or spaces (slow exact path)")
    n = s.str.len_bytes()
    dot = s.str.find(".", literal=True)
    frac_len = (n - dot - 1).fill_null(0)
    if (frac_len > digits).any():
        tail_ok = s.str.slice(dot + 1 + digits).str.strip_chars_end("0").str.len_bytes().fill_null(0) == 0
        if not tail_ok.all():
            raise ValueError(f"time column: more precision than 1e-{digits}")
        s = pl.select(pl.when(frac_len > digits).then(s.str.slice(0, dot + 1 + digits)).otherwise(s)).to_series()
    d = s.cast(pl.Decimal(38, digits), strict=True)
    return d.to_physical().cast(pl.Int64, strict=True).to_numpy()


def format_time_scalar(v: int, digits: int) -> str:
    v = int(v)
    sign = "-" if v < 0 else ""
    ip, fp = divmod(abs(v), 10**digits)
    if digits == 0 or fp == 0:
        return f"{sign}{ip}"
    return f"{sign}{ip}.{str(fp).zfill(digits).rstrip('0')}"


def format_times(t: np.ndarray, digits: int) -> np.ndarray:
    """int64 -> numpy array of shortest exact decimal strings (``digits`` fractional places max)."""
    t = np.asarray(t, dtype=np.int64)
    if digits == 0:
        return t.astype(str)
    st = np.strings
    a = np.abs(t)
    ip, fp = np.divmod(a, np.int64(10**digits))
    frac = st.rstrip(st.zfill(fp.astype(str), digits), "0")
    s = np.where(fp != 0, st.add(st.add(ip.astype(str), "."), frac), ip.astype(str))
    return np.where(t < 0, st.add("-", s), s)


def _pl_format_times(t: np.ndarray, digits: int):
    pl = _pl
    s = pl.Series(np.asarray(t, dtype=np.int64))
    if digits == 0:
        return s.cast(pl.String)
    a = s.abs()
    ip = (a // (10**digits)).cast(pl.String)
    fp = a % (10**digits)
    frac = fp.cast(pl.String).str.zfill(digits).str.strip_chars_end("0")
    df = pl.DataFrame({"ip": ip, "fp": fp, "frac": frac, "neg": s < 0})
    return df.select(
        pl.when(pl.col("neg")).then(pl.lit("-")).otherwise(pl.lit(""))
        + pl.when(pl.col("fp") != 0)
        .then(pl.col("ip") + "." + pl.col("frac"))
        .otherwise(pl.col("ip"))
    ).to_series()


# ---------------------------------------------------------------------------------------------
# reading


def iter_blocks(path: str, block_bytes: Optional[int] = None, skip_bytes: int = 0) -> Iterator[Tuple[int, bytes]]:
    """(line number of the block's first line, block of whole lines), in bounded memory."""
    block_bytes = block_bytes or BLOCK_BYTES
    with open(path, "rb") as f:
        if skip_bytes:
            f.seek(skip_bytes)
        line = 1
        rest = b""
        while True:
            data = f.read(block_bytes)
            if not data:
                if rest:
                    yield line, rest if rest.endswith(b"\n") else rest + b"\n"
                return
            buf = rest + data if rest else data
            cut = buf.rfind(b"\n")
            if cut < 0:
                rest = buf
                continue
            block, rest = buf[: cut + 1], buf[cut + 1 :]
            yield line, block
            line += block.count(b"\n")


class TableSpec:
    """What to take from each data line of a delimited table.

    sep: a one-character delimiter, or None for any run of whitespace.
    ncols: the number of fields every data line must have (None: at least enough for the columns).
    time_col: the index of the time field (or None), parsed exactly with ``time_digits`` decimals.
    float_cols: the indices of the float fields, in the order wanted.
    """

    def __init__(self, sep, ncols, time_col, time_digits, float_cols, path="<input>"):
        self.sep = sep
        self.ncols = ncols
        self.time_col = time_col
        self.time_digits = time_digits
        self.float_cols = list(float_cols)
        self.path = path
        need = [c for c in [time_col] + self.float_cols if c is not None]
        self.min_cols = (max(need) + 1) if need else 1

    def check_width(self, n):
        return n == self.ncols if self.ncols is not None else n >= self.min_cols


def _parse_polars(block: bytes, spec: TableSpec):
    pl = _pl
    # irregular whitespace (double or trailing spaces) gives empty or extra fields, which fail below
    if spec.sep is None and (b"\t" in block or b"\r" in block):
        raise ValueError("irregular whitespace")
    ncols = spec.ncols
    if ncols is None:
        raise ValueError("variable width")
    schema = {}
    for i in range(ncols):
        schema[f"c{i}"] = pl.String if i == spec.time_col else pl.Float64
    df = pl.read_csv(
        block, separator=spec.sep or " ", has_header=False, comment_prefix="#",
        schema=schema, quote_char=None, truncate_ragged_lines=False, raise_if_empty=False,
    )
    n = df.height
    t = None
    if df.null_count().sum_horizontal().item():
        raise ValueError("empty field")
    if spec.time_col is not None:
        t = _pl_time_from_strings(df.get_column(f"c{spec.time_col}"), spec.time_digits)
    if spec.float_cols:
        sub = df.select([f"c{i}" for i in spec.float_cols])
        F = sub.to_numpy(order="c").astype(np.float64, copy=False)
    else:
        F = np.empty((n, 0))
    return t, F


def _parse_numpy(block: bytes, spec: TableSpec):
    lines = block.decode("utf-8").splitlines()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # "line contained no data" (blank lines)
        A = np.loadtxt(lines, dtype=str, delimiter=spec.sep, comments="#", ndmin=2)
    if A.shape[0] and not spec.check_width(A.shape[1]):
        raise ValueError("wrong number of columns")
    t = None
    if spec.time_col is not None:
        t = _np_time_from_strings(A[:, spec.time_col], spec.time_digits)
    F = A[:, spec.float_cols].astype(np.float64) if spec.float_cols else np.empty((A.shape[0], 0))
    return t, F


def _parse_python(block: bytes, spec: TableSpec, first_line: int, on_error: str):
    """Line by line: names file:line for the first bad line, or skips and counts bad lines."""
    text = block.decode("utf-8", errors="replace").splitlines()
    ts, rows, skipped = [], [], 0
    reader = csv.reader(text, delimiter=spec.sep) if spec.sep is not None else None
    for k, line in enumerate(text):
        lineno = first_line + k
        raw = line.strip()
        if not raw or raw.startswith("#"):
            if reader is not None:
                next(reader)
            continue
        try:
            fields = next(reader) if reader is not None else raw.split()
            fields = [f.strip() for f in fields]
            if not spec.check_width(len(fields)):
                want = spec.ncols if spec.ncols is not None else f"at least {spec.min_cols}"
                raise ValueError(f"expected {want} fields, found {len(fields)}")
            t = parse_time_scalar(fields[spec.time_col], spec.time_digits) if spec.time_col is not None else None
            vals = [float(fields[i]) for i in spec.float_cols]
        except ValueError as e:
            if on_error == "skip":
                skipped += 1
                continue
            raise LogFormatError(f"{spec.path}:{lineno}: {e}: {line[:120]!r}") from None
        ts.append(t)
        rows.append(vals)
    t = np.array(ts, dtype=np.int64) if spec.time_col is not None else None
    F = np.array(rows, dtype=np.float64).reshape(len(rows), len(spec.float_cols))
    return t, F, skipped


def parse_block(block: bytes, spec: TableSpec, first_line: int, on_error: str = "error"):
    """-> (times int64 or None, floats (n, k) float64, number of skipped lines)."""
    eng = engine()
    if eng == "polars":
        try:
            t, F = _parse_polars(block, spec)
            return t, F, 0
        except Exception:
            pass
    if eng in ("polars", "numpy"):
        try:
            t, F = _parse_numpy(block, spec)
            return t, F, 0
        except Exception:
            pass
    return _parse_python(block, spec, first_line, on_error)


def split_fields(line: str, sep) -> List[str]:
    if sep is None:
        return line.split()
    return [f.strip() for f in next(csv.reader([line], delimiter=sep))]


def _is_number(s: str) -> bool:
    try:
        float(s)
        return True
    except ValueError:
        return False


def read_preamble(path: str, sep, numeric_header: bool = False, max_lines: int = 1000):
    """Scan leading comment/blank/header lines.

    -> (header fields or None, byte offset of the first data line, its line number). A header is
    the last leading line (a ``#`` comment or not) whose first field is not a number; for
    ``numeric_header`` formats (whitespace TUM/KITTI) non-numeric leading lines are skipped.
    """
    header = None
    offset = 0
    line_no = 1
    with open(path, "rb") as f:
        for _ in range(max_lines):
            raw = f.readline()
            if not raw:
                break
            s = raw.decode("utf-8", errors="replace").strip()
            if not s:
                offset += len(raw)
                line_no += 1
                continue
            body = s.lstrip("#").strip() if s.startswith("#") else s
            fields = split_fields(body, sep) if body else []
            if s.startswith("#") or not fields or not _is_number(fields[0]):
                if fields and not (s.startswith("#") and _is_number(fields[0])):
                    header = fields
                offset += len(raw)
                line_no += 1
                continue
            break
    return header, offset, line_no


def iter_table(path: str, spec: TableSpec, offset: int, first_line: int,
               on_error: str = "error", block_bytes: Optional[int] = None):
    """Yield (first line number, times, floats, skipped) per block, from byte ``offset``."""
    for rel_line, block in iter_blocks(path, block_bytes, offset):
        line0 = first_line + rel_line - 1
        t, F, skipped = parse_block(block, spec, line0, on_error)
        yield line0, t, F, skipped


# ---------------------------------------------------------------------------------------------
# writing


def format_floats(x: np.ndarray) -> np.ndarray:
    """Shortest round-trip strings (numpy Dragon4; the polars writer is used when available)."""
    return np.asarray(x, dtype=np.float64).astype(str)


class TableWriter:
    """Append blocks of columns to a delimited text file, atomically.

    Writes to a temporary file in the destination's folder; :meth:`commit` renames it into place,
    :meth:`abort` (or an exception inside ``with``) removes it, so no half-written file is left.
    ``path`` None or "-" writes to stdout (not atomic).
    """

    def __init__(self, path: Optional[str], sep: str = " ", header: Optional[str] = None):
        self.path = path
        self.sep = sep
        self.rows = 0
        self._tmp = None
        if path in (None, "-"):
            import sys

            self._f = sys.stdout.buffer
            self._own = False
        else:
            d = os.path.dirname(os.path.abspath(path))
            fd, self._tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp", dir=d)
            self._f = os.fdopen(fd, "wb")
            self._own = True
        if header:
            self._f.write((header + "\n").encode())

    def write_columns(self, cols: Sequence[Tuple[str, np.ndarray, int]]):
        """cols: (kind, array, digits) with kind "time" (int64, exact decimal with ``digits``
        fractional places), "float" (shortest round trip) or "int"."""
        if not cols:
            return
        n = len(cols[0][1])
        if n == 0:
            return
        if engine() == "polars":
            pl = _pl
            data = {}
            for i, (kind, a, digits) in enumerate(cols):
                if kind == "time":
                    data[f"c{i}"] = _pl_format_times(a, digits)
                elif kind == "int":
                    data[f"c{i}"] = pl.Series(np.asarray(a, dtype=np.int64))
                else:
                    data[f"c{i}"] = pl.Series(np.ascontiguousarray(a, dtype=np.float64))
            pl.DataFrame(data).write_csv(self._f, include_header=False, separator=self.sep,
                                         quote_style="never", line_terminator="\n")
        else:
            st = np.strings
            acc = None
            for kind, a, digits in cols:
                if kind == "time":
                    s = format_times(a, digits)
                elif kind == "int":
                    s = np.asarray(a, dtype=np.int64).astype(str)
                else:
                    s = format_floats(a)
                acc = s if acc is None else st.add(st.add(acc, self.sep), s)
            self._f.write(("\n".join(acc.tolist()) + "\n").encode())
        self.rows += n

    def commit(self):
        if self._own:
            self._f.close()
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(self._tmp, 0o666 & ~umask)
            os.replace(self._tmp, self.path)
            self._tmp = None
        else:
            self._f.flush()

    def abort(self):
        if self._own and self._tmp is not None:
            try:
                self._f.close()
            finally:
                try:
                    os.unlink(self._tmp)
                except OSError:
                    pass
                self._tmp = None

    def __enter__(self):
        return self

    def __exit__(self, et, ev, tb):
        if et is None:
            self.commit()
        else:
            self.abort()
        return False
