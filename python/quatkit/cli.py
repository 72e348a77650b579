"""``quatkit`` command line: convert, check and plot orientation logs, exactly, at any size."""

from __future__ import annotations

import argparse
import os
import sys
import time
from typing import List, Optional

import numpy as np

from . import io as qio
from .io import conventions as cv
from .io.formats import FORMAT_DEFAULTS, FORMATS, TIME_DIGITS, guess_format

EPILOG_MAIN = """\
examples:
  quatkit convert sample.tum --from tum --to euroc -o sample.csv
  quatkit convert poses.txt --from kitti --times times.txt --to tum -o poses.tum
  quatkit convert log.ulg --from ulog --to csv --repr euler:ZYX:deg:unwrap -o rpy.csv
  quatkit info sample.tum --from tum
  quatkit plot sample.tum --from tum -o sample.png

Run 'quatkit COMMAND --help' for each command's options. The bundled sample log:
  python -c "import quatkit.io; print(quatkit.io.sample_path())"
"""

EPILOG_CONVERT = """\
examples:
  # TUM -> EuRoC, times and values exact
  quatkit convert gt.tum --from tum --to euroc -o gt.csv
  # KITTI poses + times -> TUM (positions kept)
  quatkit convert 00.txt --from kitti --times times.txt --to tum -o 00.tum
  # PX4 (NED/FRD) -> TUM in ENU/FLU, continuous signs, resampled at 100 Hz, no slerp over 50 ms gaps
  quatkit convert log_vehicle_attitude_0.csv --from px4 --to tum --frame-out ENU/FLU \\
      --unflip --resample 100 --max-gap 0.05 -o att.tum
  # phone CSV with reversed columns -> Euler degrees, unwrapped over time
  quatkit convert Orientation.csv --from csv --columns t=time,w=qw,x=qx,y=qy,z=qz --time-unit ns \\
      --to csv --repr euler:ZYX:deg:unwrap -o rpy.csv
  # rounded quaternions: renormalise within 1e-3, report rows beyond
  quatkit convert gt.tum --from tum --to euroc --renormalize 1e-3 --duplicates mean -o gt.csv

representations (--repr, for --to csv): quat[:wxyz|:xyzw], euler:SEQ[:deg][:unwrap] (SEQ as scipy:
ZYX intrinsic, zyx extrinsic), matrix (r11..r33 row-major), rotvec[:deg] (axis * angle).
conventions: --in-order/--out-order, --in-convention/--out-convention hamilton|jpl,
--in-direction/--out-direction body->world|world->body, --frame-in/--frame-out WORLD/BODY
(ENU, NED, NWU / FLU, FRD, RDF). Defaults per format are printed on stderr.
"""

EPILOG_INFO = """\
examples:
  quatkit info gt.tum --from tum
  quatkit info log.ulg --from ulog --topic vehicle_attitude --instance 0
"""

EPILOG_PLOT = """\
examples:
  quatkit plot gt.tum --from tum -o gt.png
  quatkit plot log.ulg --from ulog --euler ZYX -o att.png
(needs matplotlib: pip install 'quatkit[plot]')
"""


class CliError(Exception):
    pass


def _qk():
    import quatkit as qk

    return qk


# ---------------------------------------------------------------------------------------------
# argument parsing


def _add_input(p, with_times=True):
    p.add_argument("input", metavar="IN", help="input log")
    p.add_argument("--from", dest="src", choices=FORMATS, help="input format (default: from the extension, .ulg/.tum)")
    if with_times:
        p.add_argument("--times", help="KITTI: the times file (seconds, one per line)")
    p.add_argument("--topic", default="vehicle_attitude", help="ulog: topic (default vehicle_attitude)")
    p.add_argument("--instance", type=int, default=0, help="ulog: topic instance (multi_id, default 0)")
    p.add_argument("--columns", help="csv: mapping t=COL,w=COL,x=COL,y=COL,z=COL[,px=,py=,pz=,reset=]")
    p.add_argument("--time-unit", choices=list(TIME_DIGITS), help="csv: unit of the time column")
    p.add_argument("--sep", default=",", help="csv: delimiter (default ,)")
    p.add_argument("--on-error", choices=["error", "skip"], default="error",
                   help="a malformed line: error naming file:line (default), or skip and count it")
    p.add_argument("--in-order", choices=["wxyz", "xyzw"], help="override the format's quaternion column order")
    p.add_argument("--in-convention", choices=cv.CONVENTIONS, help="input quaternion convention (default hamilton)")
    p.add_argument("--in-direction", choices=cv.DIRECTIONS, help="input direction (default body->world)")
    p.add_argument("--frame-in", help="input frames WORLD/BODY (px4/ulog default NED/FRD)")


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="quatkit", description="Convert, check and plot orientation logs exactly (int64 ns times, "
        "shortest round-trip numbers), in constant memory.", epilog=EPILOG_MAIN,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    from . import __version__

    ap.add_argument("--version", action="version", version=f"quatkit {__version__}")
    sub = ap.add_subparsers(dest="cmd", metavar="COMMAND")

    c = sub.add_parser("convert", help="convert a log between formats, conventions and representations",
                       epilog=EPILOG_CONVERT, formatter_class=argparse.RawDescriptionHelpFormatter)
    _add_input(c)
    c.add_argument("-o", "--output", help="output file (default: stdout); written atomically")
    c.add_argument("--to", dest="dst", choices=[f for f in FORMATS if f != "ulog"], required=True, help="output format")
    c.add_argument("--times-out", help="kitti output: the times file (default OUT with _times.txt)")
    c.add_argument("--repr", default="quat", help="csv output representation (see below; default quat)")
    c.add_argument("--out-order", choices=["wxyz", "xyzw"], help="csv quaternion order (default wxyz)")
    c.add_argument("--out-time-unit", choices=list(TIME_DIGITS), default=None, help="csv output time unit (default s)")
    c.add_argument("--out-convention", choices=cv.CONVENTIONS, help="output quaternion convention (default hamilton)")
    c.add_argument("--out-direction", choices=cv.DIRECTIONS, help="output direction (default body->world)")
    c.add_argument("--frame-out", help="output frames WORLD/BODY, e.g. ENU/FLU (needs known input frames)")
    c.add_argument("--unflip", action="store_true", help="sign continuity (q.q_prev >= 0), across chunks")
    c.add_argument("--canonical", action="store_true", help="w >= 0 on every row")
    c.add_argument("--renormalize", type=float, metavar="TOL",
                   help="normalise every quaternion; count the rows with ||q|-1| > TOL")
    c.add_argument("--invalid", choices=["error", "drop", "nan"], default="error",
                   help="NaN/inf/all-zero quaternions: error (default), drop the row, or write NaN")
    c.add_argument("--duplicates", choices=["error", "first", "last", "mean"], default="error",
                   help="rows with the same stamp (default error)")
    c.add_argument("--unsorted", choices=["error", "drop"], default="error",
                   help="a stamp earlier than the previous one: error (default) or drop the row")
    c.add_argument("--resample", type=float, metavar="RATE", help="resample at RATE Hz (a grid from the first stamp)")
    c.add_argument("--at", metavar="OTHER_FILE", help="resample at the stamps of another log")
    c.add_argument("--at-from", choices=FORMATS, help="format of --at (default: the input format)")
    c.add_argument("--method", choices=["slerp", "nlerp", "nearest"], default="slerp", help="interpolation")
    c.add_argument("--max-gap", type=float, metavar="SECONDS",
                   help="no interpolation across a gap longer than this (or a PX4 reset)")
    c.add_argument("--gap-policy", choices=["split", "nan"], default="split",
                   help="queries inside a gap: no rows (split, default) or NaN rows")
    c.add_argument("--quiet", "-q", action="store_true", help="no defaults/summary on stderr")

    i = sub.add_parser("info", help="rows, duration, rate, gaps, duplicates, flips, norm error, NaN and gimbal rows",
                       epilog=EPILOG_INFO, formatter_class=argparse.RawDescriptionHelpFormatter)
    _add_input(i)
    i.add_argument("--gap", type=float, metavar="SECONDS", help="gap threshold (default 5 x median dt)")
    i.add_argument("--gimbal-deg", type=float, default=0.5, help="gimbal-lock band around ZYX pitch +-90 (degrees)")

    p = sub.add_parser("plot", help="Euler angles and quaternion components over time (matplotlib)",
                       epilog=EPILOG_PLOT, formatter_class=argparse.RawDescriptionHelpFormatter)
    _add_input(p)
    p.add_argument("-o", "--output", required=True, help="figure file (png, pdf, svg)")
    p.add_argument("--euler", default="ZYX", help="Euler sequence (default ZYX: yaw, pitch, roll)")
    p.add_argument("--gap", type=float, metavar="SECONDS", help="gap threshold (default 5 x median dt)")
    p.add_argument("--gimbal-deg", type=float, default=0.5, help="gimbal band (degrees)")
    return ap


def _err(msg):
    print(f"quatkit: {msg}", file=sys.stderr)


def _note(args, msg):
    if not getattr(args, "quiet", False):
        print(msg, file=sys.stderr)


def _src_format(args) -> str:
    fmt = args.src or guess_format(args.input)
    if fmt is None:
        raise CliError(f"the format of {args.input} is ambiguous: give --from ({'|'.join(FORMATS)})")
    return fmt


def _reader_opts(args, fmt):
    opts = dict(on_error=args.on_error)
    if fmt == "kitti":
        opts["times"] = args.times
    if fmt == "ulog":
        opts.update(topic=args.topic, instance=args.instance)
    if fmt == "csv":
        opts.update(columns=args.columns, time_unit=args.time_unit, sep=args.sep)
    return opts


class Progress:
    """A one-line progress report on a terminal only (nothing when stderr is piped)."""

    def __init__(self, path, enabled):
        self.on = enabled and sys.stderr.isatty()
        self.t0 = time.time()

    def update(self, rows):
        if self.on:
            print(f"\r  {rows:,} rows  {time.time() - self.t0:.1f} s", end="", file=sys.stderr, flush=True)

    def done(self):
        if self.on:
            print("\r" + " " * 40 + "\r", end="", file=sys.stderr, flush=True)


# ---------------------------------------------------------------------------------------------
# the conversion pipeline


class Stats(dict):
    KEYS = ["read", "skipped", "invalid", "dropped_invalid", "renormalised", "beyond_tolerance",
            "duplicates", "unsorted_dropped", "flipped", "gimbal", "outside", "in_gap", "written"]

    def __init__(self):
        super().__init__({k: 0 for k in self.KEYS})


def _input_chunks(args, fmt, stats):
    """Chunks in the internal convention: Hamilton w x y z, body->world, optional frame change."""
    qk = _qk()
    d = FORMAT_DEFAULTS[fmt]
    conv = args.in_convention or "hamilton"
    direc = args.in_direction or "body->world"
    frame_in = cv.parse_frame(args.frame_in, "--frame-in") or cv.parse_frame(d.get("frame"), "--frame-in")
    frame_out = cv.parse_frame(getattr(args, "frame_out", None), "--frame-out")
    change = None
    if frame_out is not None:
        if frame_in is None:
            raise CliError(f"--frame-out {args.frame_out}: the input frames of {fmt} are unknown: give --frame-in WORLD/BODY")
        change = cv.FrameChange(frame_in, frame_out)
    for c in qio.iter_chunks(args.input, fmt, **_reader_opts(args, fmt)):
        stats["read"] += len(c)
        stats["skipped"] += c.skipped
        if c.q is None and c.R is not None:
            c.q = qk.from_matrix(c.R.reshape(-1, 3, 3))
            c.R = None
        if args.in_order and args.in_order != _native_order(fmt):
            c.q = _reorder(c.q, _native_order(fmt), args.in_order)
        c.q = cv.to_internal(c.q, conv, direc)
        if change is not None:
            c.q = change.apply_q(c.q)
            c.p = change.apply_p(c.p)
        yield c


def _native_order(fmt):
    return "xyzw" if fmt == "tum" else "wxyz"


def _reorder(q, native, claimed):
    """The reader mapped columns as ``native``; the file really stores ``claimed``."""
    # columns in file order f0..f3; native xyzw reader gave (f3, f0, f1, f2); claimed wxyz -> (f0..f3)
    if native == "xyzw" and claimed == "wxyz":
        return np.roll(q, -1, axis=1)
    if native == "wxyz" and claimed == "xyzw":
        return np.roll(q, 1, axis=1)
    return q


def _sel(c, m):
    """A new chunk with the rows ``m`` (mask or indices) of ``c``."""
    return qio.Chunk(t=c.t[m], q=c.q[m], p=None if c.p is None else c.p[m],
                     reset=None if c.reset is None else c.reset[m], first_line=c.first_line)


def _cat_chunks(a, b):
    if a is None:
        return b
    out = qio.Chunk(t=np.concatenate([a.t, b.t]), q=np.concatenate([a.q, b.q]), first_line=a.first_line)
    out.p = np.concatenate([a.p, b.p]) if a.p is not None and b.p is not None else None
    out.reset = np.concatenate([a.reset, b.reset]) if a.reset is not None and b.reset is not None else None
    return out


def _clean(chunks, args, stats):
    """Invalid rows, renormalisation, unsorted and duplicate stamps (a held-back tail carries
    the last stamp's rows to the next chunk so that duplicates across chunks are seen)."""
    tail = None
    last_t = None
    row0 = 0
    for c in chunks:
        n = len(c)
        bad = ~np.isfinite(c.q).all(axis=1) | (c.q == 0).all(axis=1)
        if bad.any():
            stats["invalid"] += int(bad.sum())
            if args.invalid == "error":
                k = int(np.argmax(bad))
                raise CliError(f"{args.input}: invalid quaternion (NaN, inf or all zero) in data row "
                               f"{row0 + k + 1} ({int(bad.sum())} in this chunk): choose --invalid drop|nan")
            if args.invalid == "drop":
                stats["dropped_invalid"] += int(bad.sum())
                c = _sel(c, ~bad)
                bad = bad[~bad]
            else:
                c.q = c.q.copy()
                c.q[bad] = np.nan
        row0 += n
        if args.renormalize is not None and len(c):
            norm = np.linalg.norm(c.q, axis=1)
            ok = ~bad
            off = np.abs(norm - 1.0)
            stats["renormalised"] += int((ok & (off > 0)).sum())
            beyond = ok & (off > args.renormalize)
            stats["beyond_tolerance"] += int(beyond.sum())
            c.q = np.where(ok[:, None], c.q / np.where(norm == 0, 1, norm)[:, None], c.q)
        c = _cat_chunks(tail, c)
        if not len(c):
            continue
        # unsorted: a stamp earlier than the running maximum
        t = c.t
        prev = np.maximum.accumulate(np.concatenate([[last_t if last_t is not None else t[0]], t]))[:-1]
        back = t < prev
        if back.any():
            if args.unsorted == "error":
                k = int(np.argmax(back))
                raise CliError(f"{args.input}: stamp {qio.format_time_scalar(t[k], 9)} s goes backwards "
                               f"(after {qio.format_time_scalar(prev[k], 9)} s): give --unsorted drop")
            stats["unsorted_dropped"] += int(back.sum())
            c = _sel(c, ~back)
            t = c.t
        # hold back the rows of the last stamp
        if len(t):
            last = t[-1]
            k = int(np.searchsorted(t, last, "left"))  # t is non-decreasing here: a suffix
            tail = _sel(c, slice(k, None))
            c = _sel(c, slice(0, k))
            last_t = last
        if len(c):
            yield _dedupe(c, args, stats)
    if tail is not None and len(tail):
        yield _dedupe(tail, args, stats)


def _dedupe(c, args, stats):
    t = c.t
    if len(t) < 2:
        return c
    same = t[1:] == t[:-1]
    if not same.any():
        return c
    stats["duplicates"] += int(same.sum())
    if args.duplicates == "error":
        k = int(np.argmax(same))
        raise CliError(f"{args.input}: duplicate stamp {qio.format_time_scalar(t[k], 9)} s: "
                       "choose --duplicates first|last|mean")
    start = np.concatenate([[True], ~same])
    idx = np.flatnonzero(start)
    if args.duplicates == "first":
        return _sel(c, idx)
    if args.duplicates == "last":
        return _sel(c, np.concatenate([idx[1:] - 1, [len(t) - 1]]))
    # mean: sign-aligned to each group's first row, then normalised (chordal mean)
    grp = np.cumsum(start) - 1
    ref = c.q[idx][grp]
    s = np.where(np.sum(c.q * ref, axis=1) < 0, -1.0, 1.0)
    qs = np.add.reduceat(c.q * s[:, None], idx, axis=0)
    qs /= np.linalg.norm(qs, axis=1, keepdims=True)
    out = _sel(c, idx)
    out.q = qs
    if c.p is not None:
        cnt = np.diff(np.concatenate([idx, [len(t)]]))
        out.p = np.add.reduceat(c.p, idx, axis=0) / cnt[:, None]
    return out


def _signs(chunks, args, stats):
    qk = _qk()
    state = None
    for c in chunks:
        if args.unflip:
            q, state = qk.unflip(c.q, state=state, return_state=True)
            stats["flipped"] += int((np.sum(q * c.q, axis=1) < 0).sum())
            c.q = q
        elif args.canonical:
            q = qk.canonical(c.q)
            stats["flipped"] += int((np.sum(q * c.q, axis=1) < 0).sum())
            c.q = q
        yield c


def _grid(t0, rate):
    """Exact integer grid: t0 + floor(k * 1e9 / rate) for a rate given as a decimal."""
    from fractions import Fraction

    period = Fraction(10**9) / Fraction(str(rate))
    k = 0
    while True:
        ks = np.arange(k, k + (1 << 16), dtype=np.int64)
        yield t0 + (ks * period.numerator) // period.denominator
        k += 1 << 16


def _resample(chunks, args, stats):
    """Streaming resampling: queries between consecutive keys, the last key carried over."""
    if args.resample is None and args.at is None:
        yield from chunks
        return
    qk = _qk()
    if args.resample is not None and args.at is not None:
        raise CliError("--resample and --at are exclusive: give one")
    max_gap = None if args.max_gap is None else int(round(args.max_gap * 1e9))
    targets = None
    if args.at is not None:
        fmt = args.at_from or _src_format(args)
        targets = qio.read(args.at, fmt, **_reader_opts(args, fmt)).t
        if np.any(np.diff(targets) < 0):
            raise CliError(f"--at {args.at}: stamps are not sorted")
    grid = None
    pending = np.empty(0, np.int64)
    carry = None
    for c in chunks:
        keys = _cat_chunks(carry, c)
        if not len(keys):
            continue
        t = keys.t
        if targets is not None:
            lo = np.searchsorted(targets, t[0] if carry is None else carry.t[-1], "left" if carry is None else "right")
            hi = np.searchsorted(targets, t[-1], "right")
            if carry is None:
                stats["outside"] += int(lo)
            Q = targets[lo:hi]
        else:
            if grid is None:
                grid = _grid(int(t[0]), args.resample)
            while not len(pending) or pending[-1] <= t[-1]:
                pending = np.concatenate([pending, next(grid)])
            m = pending <= t[-1]
            Q, pending = pending[m], pending[~m]
        if len(Q):
            q = qk.resample(t, keys.q, Q, method=args.method)
            i = np.clip(np.searchsorted(t, Q, "right") - 1, 0, len(t) - 1)
            j = np.minimum(i + 1, len(t) - 1)
            at_key = t[i] == Q
            cut = np.zeros(len(Q), bool)
            if max_gap is not None:
                cut |= (t[j] - t[i]) > max_gap
            if keys.reset is not None:
                cut |= keys.reset[j] != keys.reset[i]
            cut &= ~at_key
            stats["in_gap"] += int(cut.sum())
            p = None
            if keys.p is not None:
                x = (t - t[0]).astype(np.float64)
                xq = (Q - t[0]).astype(np.float64)
                p = np.stack([np.interp(xq, x, keys.p[:, k]) for k in range(3)], axis=1)
            reset = keys.reset[i] if keys.reset is not None else None
            out = qio.Chunk(t=Q, q=q, p=p, reset=reset)
            if args.gap_policy == "nan":
                out.q[cut] = np.nan
                if p is not None:
                    out.p[cut] = np.nan
            else:
                out = _sel(out, ~cut)
            yield out
        carry = _sel(qio.Chunk(t=keys.t, q=keys.q, p=keys.p, reset=keys.reset), np.array([len(t) - 1]))
    if targets is not None and carry is not None:
        stats["outside"] += int(len(targets) - np.searchsorted(targets, carry.t[-1], "right"))


def _parse_repr(s: str):
    parts = s.split(":")
    kind = parts[0].lower()
    if kind in ("quat", "quaternion"):
        order = parts[1] if len(parts) > 1 else None
        if order not in (None, "wxyz", "xyzw"):
            raise CliError(f"--repr {s}: quaternion order must be wxyz or xyzw")
        return dict(kind="quat", order=order)
    if kind == "euler":
        if len(parts) < 2:
            raise CliError(f"--repr {s}: give the sequence, e.g. euler:ZYX (intrinsic) or euler:zyx (extrinsic)")
        flags = {x.lower() for x in parts[2:]}
        unknown = flags - {"deg", "rad", "unwrap", "wrap"}
        if unknown:
            raise CliError(f"--repr {s}: unknown flags {sorted(unknown)} (deg, rad, unwrap, wrap)")
        return dict(kind="euler", seq=parts[1], deg="deg" in flags, unwrap="unwrap" in flags)
    if kind == "matrix":
        return dict(kind="matrix")
    if kind == "rotvec":
        return dict(kind="rotvec", deg="deg" in {x.lower() for x in parts[1:]})
    raise CliError(f"--repr {s}: expected quat[:ORDER], euler:SEQ[:deg][:unwrap], matrix or rotvec[:deg]")


def _columns_for(rep, order):
    if rep["kind"] == "quat":
        return ["t"] + ["q" + a for a in order]
    if rep["kind"] == "euler":
        seq = rep["seq"]
        u = "deg" if rep["deg"] else "rad"
        return ["t"] + [f"{k + 1}_{seq[k]} [{u}]" for k in range(3)]
    if rep["kind"] == "matrix":
        return ["t"] + [f"r{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)]
    return ["t", "rx", "ry", "rz"]



def _rotation_matrices(q):
    """Row-major 3x3 rotation matrices (flattened to 9) of the rotations of `q`: the rotation of
    q/|q|, so that a log's rounded quaternions still give orthonormal matrices (as_matrix alone
    scales by |q|^2). The rotation is unchanged; --renormalize reports the norms."""
    qk = _qk()
    return qk.as_matrix(qk.normalize(q)).reshape(-1, 9)

def convert(args) -> int:
    qk = _qk()
    src = _src_format(args)
    dst = args.dst
    if args.unflip and args.canonical:
        raise CliError("--unflip and --canonical contradict each other: give one")
    d = FORMAT_DEFAULTS[src]
    conv_out = args.out_convention or "hamilton"
    dir_out = args.out_direction or "body->world"
    rep = _parse_repr(args.repr) if dst == "csv" else dict(kind={"kitti": "matrix"}.get(dst, "quat"))
    if dst != "csv" and args.repr != "quat":
        raise CliError(f"--repr is for --to csv; {dst} has a fixed layout")
    out_order = args.out_order or rep.get("order") or "wxyz"
    if rep["kind"] != "quat" and conv_out == "jpl":
        raise CliError("--out-convention jpl applies to quaternions only; use --repr quat")
    frame_in = args.frame_in or d.get("frame")
    _note(args, f"quatkit: input {src}: order {args.in_order or d['order']}, convention "
          f"{args.in_convention or d['convention']}, direction {args.in_direction or d['direction']}, "
          f"frames {frame_in or 'as in the file (unnamed)'}, time {d['time']}")
    _note(args, f"quatkit: output {dst}: {rep['kind']}"
          + (f" {out_order}" if rep["kind"] == "quat" and dst == "csv" else "")
          + f", convention {conv_out}, direction {dir_out}, frames {args.frame_out or frame_in or 'unchanged'}")

    times_out = args.times_out
    if dst == "kitti" and times_out is None:
        if args.output in (None, "-"):
            raise CliError("--to kitti on stdout: give --times-out FILE for the stamps")
        times_out = os.path.splitext(args.output)[0] + "_times.txt"
    out_unit = args.out_time_unit or "s"
    writer = qio.FormatWriter(args.output, dst, times=times_out, columns=_columns_for(rep, out_order)
                              if dst == "csv" else None, time_unit=out_unit, sep=",")
    stats = Stats()
    prog = Progress(args.input, not args.quiet and args.output not in (None, "-"))
    last_angles = None
    try:
        chunks = _resample(_signs(_clean(_input_chunks(args, src, stats), args, stats), args, stats), args, stats)
        for c in chunks:
            q = cv.from_internal(c.q, conv_out, dir_out)
            if dst == "tum" or dst == "euroc":
                writer.write(c.t, q=q, p=c.p)
            elif dst == "px4":
                writer.write(c.t, q=q, reset=c.reset)
            elif dst == "kitti":
                writer.write(c.t, R=_rotation_matrices(q), p=c.p)
            else:
                if rep["kind"] == "quat":
                    v = q if out_order == "wxyz" else q[:, [1, 2, 3, 0]]
                elif rep["kind"] == "euler":
                    v, locked = qk.as_euler(q, rep["seq"], degrees=rep["deg"], return_gimbal=True)
                    stats["gimbal"] += int(locked.sum())
                    if rep["unwrap"] and len(v):
                        period = 360.0 if rep["deg"] else 2 * np.pi
                        if last_angles is not None:
                            v = np.unwrap(np.vstack([last_angles, v]), axis=0, period=period)[1:]
                        else:
                            v = np.unwrap(v, axis=0, period=period)
                        last_angles = v[-1:]
                elif rep["kind"] == "matrix":
                    v = _rotation_matrices(q)
                else:
                    v = qk.as_rotvec(q, degrees=rep["deg"])
                writer.write(c.t, values=v)
            stats["written"] += len(c)
            prog.update(stats["read"])
    except BaseException:
        writer.abort()
        prog.done()
        raise
    writer.commit()
    prog.done()
    if not args.quiet:
        s = stats
        parts = [f"rows read {s['read']}", f"written {s['written']}", f"skipped (malformed) {s['skipped']}",
                 f"invalid {s['invalid']} ({args.invalid})"]
        if args.renormalize is not None:
            parts.append(f"renormalised {s['renormalised']} (beyond {args.renormalize:g}: {s['beyond_tolerance']})")
        parts += [f"duplicates {s['duplicates']} ({args.duplicates})", f"unsorted dropped {s['unsorted_dropped']}",
                  f"flipped {s['flipped']}"]
        if rep["kind"] == "euler":
            parts.append(f"gimbal-lock rows {s['gimbal']}")
        if args.resample or args.at:
            parts.append(f"queries in gaps {s['in_gap']} ({args.gap_policy}), outside the log {s['outside']}")
        print("quatkit: " + ", ".join(parts), file=sys.stderr)
    return 0


# ---------------------------------------------------------------------------------------------
# info and plot


def _load_all(args):
    fmt = _src_format(args)
    stats = Stats()
    args.frame_out = None
    chunks = list(_input_chunks(args, fmt, stats))
    log = qio.collect(chunks)
    return fmt, log, stats


def _analyse(log, gap_s=None, gimbal_deg=0.5):
    qk = _qk()
    t, q = log.t, log.q
    n = len(t)
    r = dict(rows=n)
    if n == 0:
        return r
    dt = np.diff(t)
    r["start_s"] = qio.format_time_scalar(t[0], 9)
    r["duration_s"] = (int(t.max()) - int(t.min())) / 1e9
    pos = dt[dt > 0]
    med = float(np.median(pos)) if len(pos) else 0.0
    r["median_dt_s"] = med / 1e9
    r["rate_hz"] = 1e9 / med if med else float("nan")
    thr = gap_s * 1e9 if gap_s is not None else 5 * med
    gaps = np.flatnonzero(dt > thr) if med else np.empty(0, int)
    r["gap_threshold_s"] = thr / 1e9
    r["gaps"] = len(gaps)
    r["longest_gap_s"] = float(dt.max()) / 1e9 if n > 1 else 0.0
    r["duplicates"] = int((dt == 0).sum())
    r["unsorted"] = int((dt < 0).sum())
    valid = np.isfinite(q).all(axis=1)
    zero = valid & (q == 0).all(axis=1)
    r["nan_rows"] = int((~valid).sum())
    r["zero_rows"] = int(zero.sum())
    good = valid & ~zero
    norm = np.linalg.norm(q, axis=1)
    err = np.abs(norm - 1)[good]
    r["norm_error_max"] = float(err.max()) if len(err) else 0.0
    r["norm_error_rms"] = float(np.sqrt(np.mean(err**2))) if len(err) else 0.0
    dots = np.sum(q[1:] * q[:-1], axis=1)
    r["sign_flips"] = int((dots < 0).sum())
    r["w_negative_rows"] = int((q[:, 0] < 0).sum())
    ang = np.full((n, 3), np.nan)
    if good.any():
        ang[good] = qk.as_euler(q[good] / norm[good, None], "ZYX", degrees=True, return_gimbal=True)[0]
    gim = np.abs(np.abs(ang[:, 1]) - 90.0) <= gimbal_deg
    r["gimbal_rows"] = int(gim.sum())
    if log.reset is not None:
        r["quat_resets"] = int((np.diff(log.reset) != 0).sum())
    return r, gaps, gim, ang


def info(args) -> int:
    fmt, log, stats = _load_all(args)
    res = _analyse(log, args.gap, args.gimbal_deg)
    r = res[0] if isinstance(res, tuple) else res
    r = dict(r)
    r["format"] = fmt
    r["skipped_lines"] = stats["skipped"]
    w = max(len(k) for k in r)
    print(f"{'file':<{w}}  {args.input}")
    for k, v in r.items():
        if isinstance(v, float):
            v = f"{v:.6g}"
        print(f"{k:<{w}}  {v}")
    return 0


def plot(args) -> int:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise CliError("plot needs matplotlib: pip install 'quatkit[plot]'") from None
    qk = _qk()
    fmt, log, _ = _load_all(args)
    if not len(log):
        raise CliError(f"{args.input}: no rows to plot")
    r, gaps, gim, _ = _analyse(log, args.gap, args.gimbal_deg)
    t = (log.t - log.t[0]) / 1e9
    q = log.q
    norm = np.linalg.norm(q, axis=1, keepdims=True)
    ang = qk.as_euler(q / norm, args.euler, degrees=True)
    ang = np.unwrap(ang, axis=0, period=360.0)
    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(11, 7))
    for k in range(3):
        a1.plot(t, ang[:, k], lw=0.8, label=f"{args.euler[k]} (angle {k + 1})")
    a1.set_ylabel(f"Euler {args.euler} [deg, unwrapped]")
    for k, name in enumerate("wxyz"):
        a2.plot(t, q[:, k], lw=0.8, label=f"q{name}")
    a2.set_ylabel("quaternion")
    a2.set_xlabel(f"time [s] from {r['start_s']}")
    for ax in (a1, a2):
        for g in gaps:
            ax.axvspan(t[g], t[g + 1], color="red", alpha=0.15, lw=0)
        if gim.any():
            edges = np.flatnonzero(np.diff(np.concatenate([[0], gim.astype(int), [0]])))
            for s, e in zip(edges[::2], edges[1::2]):
                ax.axvspan(t[s], t[min(e, len(t) - 1)], color="orange", alpha=0.3, lw=0)
        ax.legend(loc="upper right", fontsize=8)
        ax.grid(alpha=0.3)
    a1.set_title(f"{os.path.basename(args.input)}: {r['rows']} rows, {r['gaps']} gaps (red), "
                 f"{r['gimbal_rows']} gimbal-lock rows (orange), {r['sign_flips']} sign flips")
    fig.tight_layout()
    d = os.path.dirname(os.path.abspath(args.output))
    import tempfile

    ext = os.path.splitext(args.output)[1] or ".png"
    fd, tmp = tempfile.mkstemp(prefix=".plot.", suffix=ext, dir=d)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=110)
        os.replace(tmp, args.output)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    print(f"quatkit: wrote {args.output}", file=sys.stderr)
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    ap = build_parser()
    args = ap.parse_args(argv)
    if args.cmd is None:
        ap.print_help()
        return 2
    try:
        return {"convert": convert, "info": info, "plot": plot}[args.cmd](args)
    except (CliError, qio.LogFormatError, ValueError, ImportError, FileNotFoundError) as e:
        _err(str(e))
        return 2
    except BrokenPipeError:
        return 1


if __name__ == "__main__":
    sys.exit(main())
