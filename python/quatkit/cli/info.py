"""``quatkit info``: the statistics of a log, computed in one streaming pass in Rust."""

from __future__ import annotations

from .. import _quatkit as _rs
from ..io.formats import FORMAT_DEFAULTS, format_time_scalar, read_ulog
from . import _bags
from ._common import meaning_opts, reader_opts, src_format


def gap_ns(args):
    return None if args.gap is None else _rs.parse_time(str(args.gap), "s")


def statistics(args, fmt: str) -> dict:
    """The raw statistics (times in ns) of the input named by ``args``."""
    opts = dict(reader_opts(args), **meaning_opts(args))
    if fmt == "ulog":
        t, q, reset = read_ulog(args.input, args.topic, args.instance)
        opts["frame_in"] = opts["frame_in"] or FORMAT_DEFAULTS["ulog"]["frame"]
        return _rs.io_info_arrays(t, q, reset, opts, args.gimbal_deg, gap_ns(args))
    if fmt in _bags.LOADED:
        log, implied = _bags.load(args, fmt)
        opts.update({k: v for k, v in implied.items() if opts.get(k) is None})
        return _rs.io_info_arrays(log.t, log.q, None, opts, args.gimbal_deg, gap_ns(args))
    return _rs.io_info(args.input, fmt, opts, args.gimbal_deg, gap_ns(args))


def report(r: dict, fmt: str) -> dict:
    """The statistics as ``quatkit info`` prints them (seconds, Hz)."""
    out = {"rows": r["rows"]}
    if r["rows"]:
        med = r["median_dt"]
        out.update(
            start_s=format_time_scalar(r["start"], 9),
            duration_s=r["duration"] / 1e9,
            median_dt_s=med / 1e9,
            rate_hz=1e9 / med if med else float("nan"),
            gap_threshold_s=r["gap_threshold"] / 1e9,
            gaps=r["gaps"],
            longest_gap_s=r["longest_gap"] / 1e9,
        )
        for k in (
            "duplicates",
            "unsorted",
            "nan_rows",
            "zero_rows",
            "norm_error_max",
            "norm_error_rms",
            "sign_flips",
            "w_negative_rows",
            "gimbal_rows",
        ):
            out[k] = r[k]
        if r["quat_resets"] is not None:
            out["quat_resets"] = r["quat_resets"]
    out["format"] = fmt
    out["skipped_lines"] = r["skipped"]
    return out


def info(args) -> int:
    fmt = src_format(args)
    if fmt == "rosbag":
        _bags.print_topics(args.input)
        if args.topic is None and args.tf is None and _bags.decoded_topics(args.input) != 1:
            print("give --topic TOPIC (or --tf PARENT:CHILD) for the statistics of one")
            return 0
    r = report(statistics(args, fmt), fmt)
    w = max(len(k) for k in r)
    print(f"{'file':<{w}}  {args.input}")
    for k, v in r.items():
        if isinstance(v, float):
            v = f"{v:.6g}"
        print(f"{k:<{w}}  {v}")
    return 0
