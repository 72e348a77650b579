"""``quatkit convert``: one call per file into the Rust pipeline, then the summary."""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass
from typing import Optional

from .. import _quatkit as _rs
from .._names import parse_representation
from ..io.formats import FORMAT_DEFAULTS, read, read_ulog
from . import _bags
from ._common import CliError, Progress, meaning_opts, note, reader_kwargs, reader_opts, src_format


def _repr(args, dst: str) -> str:
    if dst not in ("csv", "parquet"):
        if args.repr != "quat":
            raise CliError(f"--repr is for --to csv; {dst} has a fixed layout")
        return "quat"
    rep = args.repr
    if args.out_order:
        if rep.split(":")[0] != "quat":
            raise CliError("--out-order applies to --repr quat")
        rep = f"quat:{args.out_order}"
    parse_representation(rep, "--repr", series=True)  # checks it before anything is read
    return rep


def _at_stamps(args, src: str):
    if args.at is None:
        return None
    fmt = args.at_from or src
    if fmt == "ulog":
        return read_ulog(args.at, args.topic, args.instance)[0]
    if fmt in _bags.LOADED:
        return _bags.at_stamps(args, fmt)
    return read(args.at, fmt, **reader_kwargs(args)).t


SAME_NAMES = (
    "out_time_unit",
    "out_convention",
    "out_direction",
    "frame_out",
    "invalid",
    "duplicates",
    "unsorted",
    "renormalize",
    "resample",
    "method",
    "max_gap",
    "gap_policy",
)


def _options(args, src: str, rep: str, times_out) -> dict:
    if args.unflip and args.canonical:
        raise CliError("--unflip and --canonical contradict each other: give one")
    o = dict(reader_opts(args), **meaning_opts(args))
    # The options the pipeline takes under the names of their arguments.
    o.update({k: getattr(args, k) for k in SAME_NAMES})
    o.update(
        to=args.dst,
        output=args.output,
        times_out=times_out,
        repr=rep,
        signs="unflip" if args.unflip else "canonical" if args.canonical else "keep",
        at=_at_stamps(args, src),
    )
    return o


def _summary(args, s: dict, rep: str) -> str:
    parts = [
        f"rows read {s['read']}",
        f"written {s['written']}",
        f"skipped (malformed) {s['skipped']}",
        f"invalid {s['invalid']} ({args.invalid})",
    ]
    if args.renormalize is not None:
        parts.append(
            f"renormalised {s['renormalised']} "
            f"(beyond {args.renormalize:g}: {s['beyond_tolerance']})"
        )
    if args.duplicates == "keep":
        hint = " kept: --duplicates first|last|mean to resolve" if s["duplicates"] else ""
        parts.append(f"duplicate stamps {s['duplicates']}{hint}")
    else:
        parts.append(f"duplicate stamps {s['duplicates']} ({args.duplicates})")
    if args.unsorted == "keep":
        hint = " kept: --unsorted drop to remove" if s["unsorted"] else ""
        parts.append(f"stamps going backwards {s['unsorted']}{hint}")
    else:
        parts.append(f"stamps going backwards {s['unsorted']} (dropped {s['unsorted_dropped']})")
    if args.unflip:
        parts.append(f"sign flips repaired {s['flipped']}")
    if args.canonical:
        parts.append(f"rows negated (canonical) {s['negated']}")
    if rep.startswith("euler"):
        parts.append(f"gimbal-lock rows {s['gimbal']} (within {_rs.GIMBAL_BAND_DEG:g} deg)")
    if args.resample or args.at:
        parts.append(
            f"queries in gaps {s['in_gap']} ({args.gap_policy}), outside the log {s['outside']}"
        )
    return "quatkit: " + ", ".join(parts)


@dataclass
class Prepared:
    """One file's conversion, checked and ready for the pipeline: the input format, the
    representation written, the input frames and the pipeline's options."""

    src: str
    rep: str
    frame_in: Optional[str]
    opts: dict


def prepare(args) -> Prepared:
    """The checks and options of one file's conversion, shared by one-file and many-file runs
    (before anything is read)."""
    src = src_format(args)
    rep = _repr(args, args.dst)
    frame_in = args.frame_in or FORMAT_DEFAULTS[src].get("frame")
    times_out = args.times_out
    if args.dst == "kitti" and times_out is None:
        if args.output in (None, "-"):
            raise CliError("--to kitti on stdout: give --times-out FILE for the stamps")
        times_out = os.path.splitext(args.output)[0] + "_times.txt"
    return Prepared(src, rep, frame_in, _options(args, src, rep, times_out))


def convert_file(args, p: Prepared, progress=None) -> dict:
    """One file through the Rust pipeline (a ULog topic read by pyulog, a bag or Parquet file
    loaded first; a bag or Parquet output written from the pipeline's): the counts."""
    src, frame_in = p.src, p.frame_in

    def run(opts):
        if src == "ulog":
            t, q, reset = read_ulog(args.input, args.topic, args.instance)
            return _rs.io_convert_arrays(
                args.input, t, q, frame_in, opts, reset=reset, progress=progress
            )
        if src in _bags.LOADED:
            return _bags.convert_loaded(args, src, opts, progress)
        return _rs.io_convert(args.input, src, opts, progress)

    if args.dst in _bags.LOADED:
        return _bags.write_output(args, p.opts, p.rep, run)
    return run(p.opts)


def convert(args) -> int:
    """``quatkit convert`` of one file: the conventions it uses, the conversion, the summary."""
    args.input = args.input[0]
    p = prepare(args)
    d = FORMAT_DEFAULTS[p.src]
    note(
        args,
        f"quatkit: input {p.src}: order {args.in_order or d['order']}, convention "
        f"{args.in_convention or d['convention']}, "
        f"direction {args.in_direction or d['direction']}, "
        f"frames {p.frame_in or 'as in the file (unnamed)'}, time {d['time']}",
    )
    note(
        args,
        f"quatkit: output {args.dst}: {p.rep if args.dst == 'csv' else 'native layout'}, "
        f"convention {args.out_convention or 'hamilton'}, "
        f"direction {args.out_direction or 'body->world'}, "
        f"frames {args.frame_out or p.frame_in or 'unchanged'}",
    )
    progress = Progress(not args.quiet and args.output not in (None, "-"))
    try:
        s = convert_file(args, p, progress)
    finally:
        progress.done()
    if s["read"] == 0:
        print(f"quatkit: {args.input}: no data rows", file=sys.stderr)
    if not args.quiet:
        print(_summary(args, s, p.rep), file=sys.stderr)
    return 0
