"""``quatkit compare REF EST [EST...]``: how far each estimate is from the reference.

Python reads the arguments and each input (the readers of ``convert``), hands each pair to one
Rust call (association, alignment, APE, RPE, segments) and prints the table; the outputs
(``--json``, ``--errors``, ``--plot``) are written only when every estimate has been measured,
each one atomically, so bad input writes nothing.
"""

from __future__ import annotations

import os
from typing import List, Tuple

from .. import compare as qc
from ._common import FORMATS, CliError, Progress, guess_format, note
from .compare_args import SIDE_NAMES, SIDE_READ


def _side(args, side: str, name: str):
    v = getattr(args, f"{side}_{name}")
    return getattr(args, name) if v is None else v


_MEANING = ("in_convention", "in_direction", "frame_in")


def _source(args, path: str, side: str):
    """What reads one input: ``(path, fmt, read options)`` for a text log, which quat-io
    reads, or the trajectory of a bag or a Parquet file, loaded here (Hamilton, body -> world,
    w x y z, sorted)."""
    s = {name: _side(args, side, name) for name in SIDE_NAMES}
    fmt = s["src"] or guess_format(path)
    if fmt is None:
        raise CliError(
            f"the format of {path} is ambiguous: give --{side}-from ({'|'.join(FORMATS)})"
        )
    if fmt == "ulog":
        raise CliError(f"{path}: a ULog attitude topic has no positions; compare needs poses")
    if fmt in ("rosbag", "parquet"):
        given = [f"--{n.replace('_', '-')}" for n in _MEANING if s[n] is not None]
        if given:
            raise CliError(f"{path}: {', '.join(given)} is for text logs; {fmt} says its own")
        if fmt == "rosbag":
            from ..io.bags import read_rosbag

            log = read_rosbag(path, s["topic"], s["tf"], s["stamp"] or "header")
        else:
            from ..io.parquet import read_parquet

            log = read_parquet(path)
        if log.p is None:
            raise CliError(f"{path}: the log has no positions; compare needs them")
        return qc.trajectory(log)
    opts = {k: s[k] for k in SIDE_READ if s[k] is not None}
    return path, fmt, dict(opts, invalid=args.invalid, order=s["in_order"])


def _load(source, progress: Progress) -> qc.Trajectory:
    if isinstance(source, qc.Trajectory):
        return source
    path, fmt, opts = source
    name = os.path.basename(path)
    return qc.read(path, fmt, progress=lambda rows: progress.show(f"{name}: {rows:,} rows"), **opts)


def _first_pair(args, progress: Progress) -> Tuple[qc.Trajectory, qc.Trajectory]:
    """The reference and the first estimate; two text logs are read at once."""
    ref, est = _source(args, args.ref, "ref"), _source(args, args.est[0], "est")
    if isinstance(ref, tuple) and isinstance(est, tuple):
        return qc.read_pair(ref, est, progress=lambda rows: progress.show(f"{rows:,} rows"))
    return _load(ref, progress), _load(est, progress)


def _window(text):
    if text is None:
        return None
    try:
        a, b = text.split(":")
        return int(a), int(b)
    except ValueError:
        raise CliError(f"--align-window must be START:END (pair indices), got {text!r}") from None


def run(args) -> Tuple[List[qc.Comparison], qc.Trajectory]:
    """Every estimate measured against the reference (nothing written)."""
    progress = Progress(not args.quiet)
    try:
        ref, est = _first_pair(args, progress)
        results = []
        for k, path in enumerate(args.est):
            if k > 0:
                est = _load(_source(args, path, "est"), progress)
            results.append(
                qc.compare(
                    ref,
                    est,
                    sync=args.sync,
                    max_diff=args.max_diff,
                    max_gap=args.max_gap,
                    offset=args.offset,
                    estimate_offset=args.estimate_offset,
                    max_offset=args.max_offset,
                    align=args.align,
                    align_first=args.align_first,
                    align_window=_window(args.align_window),
                    delta=args.delta,
                    delta_unit=args.delta_unit,
                    all_pairs=args.all_pairs,
                    delta_tol=args.delta_tol,
                    segments=args.segments,
                    names=(args.ref, path),
                )
            )
    except ValueError as e:
        raise CliError(_named(e, args)) from None
    finally:
        progress.done()
    return results, ref


def _named(e: ValueError, args) -> str:
    msg = str(e)
    return msg if len(args.est) == 1 else f"{msg} (estimates: {', '.join(args.est)})"


def compare(args) -> int:
    from . import compare_out as out

    if args.align_first is not None and args.align_window is not None:
        raise CliError("--align-first and --align-window: give one")
    results, ref = run(args)
    print(out.table(args, results))
    written = out.write_all(args, results, ref)
    for path in written:
        note(args, f"quatkit: wrote {path}")
    return 0
