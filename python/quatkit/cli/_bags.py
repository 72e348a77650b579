"""Bags, Parquet and Foxglove MCAP in ``quatkit convert`` and ``info``: whole logs read into
arrays, and outputs written from the pipeline's result.

Outputs: the Rust pipeline writes its result to a temporary EuRoC file (int64 ns, w x y z,
positions, every number the shortest decimal that reads back to the same bits, so the hand-off
is lossless), which is read back and stored as a bag, as Parquet or as Foxglove's messages;
for a Parquet output in another representation a second run writes that representation as a
temporary CSV (time in ns), read with pyarrow. The temporary files live beside the output and
are removed.
"""

from __future__ import annotations

import os
import tempfile

from .. import _quatkit as _rs
from ..io.bags import read_rosbag, topics, write_rosbag
from ..io.formats import read
from ..io.foxglove import read_foxglove, write_foxglove
from ..io.log import Log
from ..io.parquet import read_parquet_meta, write_parquet
from ..io.rrd import read_rerun, write_rerun
from ._common import CliError

LOADED = ("rosbag", "parquet", "mcap", "rerun")


def load(args, src: str):
    """(the log, the meaning options it implies) of a bag or Parquet input."""
    if src == "rosbag":
        return read_rosbag(args.input, args.topic, args.tf, args.stamp), {}
    if src == "mcap":
        return read_foxglove(args.input, args.topic), {}
    if src == "rerun":
        return read_rerun(args.input), {}
    log, meta = read_parquet_meta(args.input)
    implied = dict(
        in_convention=meta.get("convention"),
        in_direction=meta.get("direction"),
        frame_in=meta.get("frames"),
    )
    return log, implied


def _meaning(args, opts: dict, implied: dict) -> dict:
    o = dict(opts)
    for k, v in implied.items():
        if o.get(k) is None:
            o[k] = v
    return o


def convert_loaded(args, src: str, opts: dict, progress) -> dict:
    """Runs the pipeline over a bag or Parquet input: one bag topic as quat-io decodes it, in
    blocks (a transform of the tf tree, and the other inputs, loaded first)."""
    if src == "rosbag" and args.tf is None:
        return _rs.io_convert_bag(
            args.input,
            opts,
            topic=args.topic,
            stamp=args.stamp,
            frames=opts.get("frame_in"),
            progress=progress,
        )
    log, implied = load(args, src)
    o = _meaning(args, opts, implied)
    return _rs.io_convert_arrays(
        args.input, log.t, log.q, o.get("frame_in"), o, p=log.p, progress=progress
    )


def write_output(args, opts: dict, rep: str, run) -> dict:
    """Runs ``run(opts)`` (the pipeline) into temporary files, then writes ``args.output`` as a
    bag or Parquet file; returns the summary."""
    if args.output in (None, "-"):
        raise CliError(f"--to {args.dst} needs -o FILE")
    where = os.path.dirname(os.path.abspath(args.output))
    with tempfile.TemporaryDirectory(prefix=".quatkit-", dir=where) as tmp:
        euroc = os.path.join(tmp, "out.csv")
        s = run(dict(opts, to="euroc", output=euroc, repr="quat"))
        log = read(euroc, "euroc")
        if args.dst == "rosbag":
            write_rosbag(
                args.output,
                log,
                topic=args.out_topic or "/pose",
                frame_id=args.frame_id or "map",
                storage=args.bag_storage,
            )
            return s
        if args.dst == "mcap":
            parent, _, child = (args.frame_ids or "world:body").partition(":")
            if not parent or not child:
                raise CliError(f"--frame-ids takes PARENT:CHILD, not {args.frame_ids!r}")
            write_foxglove(
                args.output, log, frame_id=parent, child_frame_id=child, as_tf=args.as_tf
            )
            return s
        if args.dst == "rerun":
            write_rerun(args.output, log, stride=args.stride)
            return s
        meta = dict(
            convention=opts.get("out_convention") or "hamilton",
            direction=opts.get("out_direction") or "body->world",
            frames=opts.get("frame_out") or opts.get("frame_in"),
        )
        kind = rep.split(":")[0]
        if kind == "quat":
            order = rep.split(":")[1] if ":" in rep else "wxyz"
            write_parquet(args.output, log, order=order, **meta)
            return s
        import numpy as np
        import pyarrow.csv as pacsv

        values = os.path.join(tmp, "values.csv")
        run(dict(opts, to="csv", output=values, repr=rep, out_time_unit="ns"))
        table = pacsv.read_csv(values)
        cols = table.column_names[1:]
        v = np.stack([table.column(c).to_numpy().astype(np.float64) for c in cols], axis=1)
        write_parquet(args.output, Log(t=log.t, q=log.q, p=log.p), values=v, repr=rep, **meta)
        return s


def at_stamps(args, fmt: str):
    """The stamps of ``--at`` in a bag or Parquet file."""
    if fmt == "rosbag":
        return read_rosbag(args.at, args.topic, args.tf, args.stamp).t
    if fmt == "mcap":
        return read_foxglove(args.at, args.topic).t
    if fmt == "rerun":
        return read_rerun(args.at).t
    return read_parquet_meta(args.at)[0].t


def decoded_topics(path: str) -> int:
    """How many topics of a decoded single-orientation type the bag has."""
    return sum(r["decoded"] and r["type"] != "tf2_msgs/TFMessage" for r in topics(path))


def print_topics(path: str) -> None:
    """The topic table of ``quatkit info BAG``."""
    rows = topics(path)
    w = max([len(r["topic"]) for r in rows] + [5])
    wt = max([len(r["type"]) for r in rows] + [4])
    print(f"{'topic':<{w}}  {'type':<{wt}}  {'count':>9}  {'rate_hz':>9}  decoded")
    for r in rows:
        span = r["last"] - r["first"]
        rate = (r["count"] - 1) * 1e9 / span if span > 0 else float("nan")
        print(
            f"{r['topic']:<{w}}  {r['type']:<{wt}}  {r['count']:>9}  {rate:>9.6g}  "
            f"{'yes' if r['decoded'] else 'via rosbags'}"
        )
    print()
