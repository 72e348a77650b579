"""The argument parser of the ``quatkit`` command."""

from __future__ import annotations

import argparse

from .. import _quatkit as _rs
from .._names import LOG_FORMATS, choices
from ._common import add_fleet_arguments
from .compare_args import add_parser as add_compare_parser

EPILOG_MAIN = """\
examples:
  quatkit convert sample.tum --from tum --to euroc -o sample.csv
  quatkit convert poses.txt --from kitti --times times.txt --to tum -o poses.tum
  quatkit convert log.ulg --from ulog --to csv --repr euler:ZYX:deg:unwrap -o rpy.csv
  quatkit info sample.tum --from tum
  quatkit convert run.bag --topic /pose --to tum -o run.tum
  quatkit convert run_ros2/ --tf map:base_link --to parquet -o base.parquet
  quatkit plot sample.tum --from tum -o sample.png

Run 'quatkit COMMAND --help' for each command's options. The bundled sample log:
  python -c "import quatkit.io; print(quatkit.io.sample_path())"

exit status: 0 done; 1 some files of an --out-dir run failed (each named); 2 bad input or
options (one line on stderr, nothing written); 130 Ctrl-C, 143 SIGTERM: stopped within a
fraction of a second, nothing written (an --out-dir run keeps the files it finished, in its
manifest, and --resume does the rest). Outputs are written to a temporary file and renamed into
place when complete; a device or FIFO (-o /dev/null) is written directly.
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
  # rounded quaternions: renormalise within 1e-3, report rows beyond; average repeated stamps
  quatkit convert gt.tum --from tum --to euroc --renormalize 1e-3 --duplicates mean -o gt.csv

representations (--repr, for --to csv): quat[:wxyz|:xyzw], euler:SEQ[:deg][:unwrap] (SEQ as scipy:
ZYX intrinsic, zyx extrinsic), matrix (r11..r33 row-major), rotvec[:deg] (axis * angle), mrp,
axis_angle[:deg].
policies: a plain conversion keeps every row; repeated and out-of-order stamps are written as they
are and counted. Resampling (--resample, --at) needs increasing time: choose --duplicates and
--unsorted then.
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

EPILOG_VIEW = """\
examples:
  quatkit view run.tum --from tum           # opens Rerun's viewer, or writes run.rrd
  quatkit view run.bag --topic /pose -o run.rrd --stride 50
(needs rerun-sdk: pip install 'quatkit[rerun]')
"""


#: The input options of every command, after ``--from`` and ``--times``: the flag, its help,
#: and ``add_argument``'s other keywords.
_INPUT_OPTIONS = (
    (
        "--topic",
        "ulog: topic (default vehicle_attitude); rosbag: topic (default: the only one of a "
        "decoded type)",
        {},
    ),
    (
        "--tf",
        "rosbag: the transform PARENT<-CHILD through the tf tree (/tf, /tf_static)",
        dict(metavar="PARENT:CHILD"),
    ),
    (
        "--stamp",
        "rosbag: time from header.stamp (default) or the bag's receive time",
        dict(choices=choices("stamp"), default="header"),
    ),
    ("--instance", "ulog: topic instance (multi_id, default 0)", dict(type=int, default=0)),
    ("--columns", "csv: mapping t=COL,w=COL,x=COL,y=COL,z=COL[,px=,py=,pz=,reset=]", {}),
    ("--time-unit", "csv: unit of the time column", dict(choices=choices("time_unit"))),
    ("--sep", "csv: delimiter (default ,)", dict(default=",")),
    (
        "--block-bytes",
        "bytes read per block (default 8 MiB): the memory per stage, and the longest line",
        dict(type=int, metavar="N"),
    ),
    (
        "--on-error",
        "a malformed line: error naming file:line (default), or skip and count it",
        dict(choices=choices("on_error"), default="error"),
    ),
    ("--in-order", "override the format's quaternion column order", dict(choices=choices("order"))),
    (
        "--in-convention",
        "input quaternion convention (default hamilton)",
        dict(choices=choices("convention")),
    ),
    ("--in-direction", "input direction (default body->world)", dict(choices=choices("direction"))),
    ("--frame-in", "input frames WORLD/BODY (px4/ulog default NED/FRD)", {}),
)


#: The convert options for invalid, repeated and out-of-order rows: the flag and its help (the
#: choices are the vocabulary of the same name; the first is the default).
_ROW_POLICIES = (
    ("--invalid", "NaN/inf/all-zero quaternions: error (default), drop the row, or write NaN"),
    (
        "--duplicates",
        "rows with the same stamp: keep and count them (default), error, or keep the first, the "
        "last or the mean (Markley) of each group",
    ),
    (
        "--unsorted",
        "a stamp earlier than an earlier one: keep and count it (default), error, or drop it",
    ),
)


def _add_input(p, many=False):
    if many:
        p.add_argument("input", metavar="IN", nargs="+", help="input logs, globs or folders")
    else:
        p.add_argument("input", metavar="IN", help="input log")
    p.add_argument(
        "--from",
        dest="src",
        choices=choices("format"),
        help="input format (default: from the extension, .ulg/.tum/.bag/.mcap/.db3/.parquet, "
        "or a ROS 2 bag folder)",
    )
    p.add_argument("--times", help="KITTI: the times file (seconds, one per line)")
    for flag, help, options in _INPUT_OPTIONS:
        p.add_argument(flag, help=help, **options)


#: ``--gap`` of ``info`` and ``plot``.
_GAP = dict(type=float, metavar="SECONDS", help="gap threshold (default 5 x median dt)")


def _command(sub, name, help, epilog, many=False):
    """The parser of the command ``name``, with the input options."""
    p = sub.add_parser(
        name, help=help, epilog=epilog, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    _add_input(p, many=many)
    return p


class _Version(argparse.Action):
    """``--version``, with the version read only when asked (reading it costs start-up time)."""

    def __call__(self, parser, namespace, values, option_string=None):
        from .. import __version__

        print(f"quatkit {__version__}")
        parser.exit()


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="quatkit",
        description="Convert, check and plot orientation logs exactly (int64 ns times, "
        "shortest round-trip numbers), in constant memory.",
        epilog=EPILOG_MAIN,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("--version", action=_Version, nargs=0, help="show the version and exit")
    sub = ap.add_subparsers(dest="cmd", metavar="COMMAND")

    c = _command(
        sub,
        "convert",
        "convert a log between formats, conventions and representations",
        EPILOG_CONVERT,
        many=True,
    )
    c.add_argument("-o", "--output", help="output file (default: stdout); written atomically")
    c.add_argument(
        "--to",
        dest="dst",
        choices=[f for f, facts in LOG_FORMATS.items() if facts["writable"]],
        required=True,
        help="output format",
    )
    c.add_argument(
        "--bag-storage",
        choices=["mcap", "sqlite3"],
        help="rosbag output not ending in .bag: a ROS 2 bag folder in mcap (default) or sqlite3",
    )
    c.add_argument(
        "--out-topic",
        metavar="TOPIC",
        help="rosbag output: the topic of the PoseStamped messages (default /pose; --topic names "
        "an input's)",
    )
    c.add_argument(
        "--frame-id",
        metavar="ID",
        help="rosbag output: the messages' header.frame_id (default map)",
    )
    c.add_argument(
        "--as-tf",
        action="store_true",
        help="mcap output: foxglove.FrameTransform messages (default foxglove.PoseInFrame)",
    )
    c.add_argument(
        "--frame-ids",
        metavar="PARENT:CHILD",
        help="mcap output: the frame ids of the messages (default world:body)",
    )
    c.add_argument(
        "--stride",
        type=int,
        metavar="N",
        help="rerun output: orientation axes every N rows (default: about 100 along the path)",
    )
    c.add_argument("--times-out", help="kitti output: the times file (default OUT with _times.txt)")
    c.add_argument(
        "--repr", default="quat", help="csv output representation (see below; default quat)"
    )
    c.add_argument(
        "--out-order", choices=choices("order"), help="csv quaternion order (default wxyz)"
    )
    c.add_argument(
        "--out-time-unit",
        choices=choices("time_unit"),
        default=None,
        help="csv output time unit (default s)",
    )
    c.add_argument(
        "--out-convention",
        choices=choices("convention"),
        help="output quaternion convention (default hamilton)",
    )
    c.add_argument(
        "--out-direction",
        choices=choices("direction"),
        help="output direction (default body->world)",
    )
    c.add_argument(
        "--frame-out", help="output frames WORLD/BODY, e.g. ENU/FLU (needs known input frames)"
    )
    c.add_argument(
        "--unflip", action="store_true", help="sign continuity (q.q_prev >= 0), across chunks"
    )
    c.add_argument(
        "--canonical", action="store_true", help="w >= 0 on every row (scipy's canonical form)"
    )
    c.add_argument(
        "--renormalize",
        type=float,
        metavar="TOL",
        help="normalise every quaternion; count the rows with ||q|-1| > TOL",
    )
    for flag, help in _ROW_POLICIES:
        names = choices(flag[2:])
        c.add_argument(flag, choices=names, default=names[0], help=help)
    c.add_argument(
        "--resample",
        metavar="RATE",
        help="resample at RATE Hz, a decimal (an exact grid from the first stamp)",
    )
    c.add_argument("--at", metavar="OTHER_FILE", help="resample at the stamps of another log")
    c.add_argument(
        "--at-from", choices=choices("format"), help="format of --at (default: the input format)"
    )
    c.add_argument("--method", choices=choices("method"), default="slerp", help="interpolation")
    c.add_argument(
        "--max-gap",
        metavar="SECONDS",
        help="no interpolation across a gap longer than this (or a PX4 reset)",
    )
    c.add_argument(
        "--gap-policy",
        choices=choices("gap_policy"),
        default="split",
        help="queries inside a gap: no rows (split, default) or NaN rows",
    )
    c.add_argument("--quiet", "-q", action="store_true", help="no defaults/summary on stderr")
    add_fleet_arguments(
        c, "several IN or of --out-dir", "one output per input into DIR", "{stem}.{ext}"
    )

    i = _command(
        sub,
        "info",
        "rows, duration, rate, gaps, duplicates, flips, norm error, NaN and gimbal rows",
        EPILOG_INFO,
    )
    i.add_argument("--gap", **_GAP)
    i.add_argument(
        "--gimbal-deg",
        type=float,
        default=_rs.GIMBAL_BAND_DEG,
        help=f"gimbal-lock band around ZYX pitch +-90 (degrees, default {_rs.GIMBAL_BAND_DEG:g}; "
        "convert counts with this default)",
    )

    p = _command(
        sub, "plot", "Euler angles and quaternion components over time (matplotlib)", EPILOG_PLOT
    )
    p.add_argument("-o", "--output", required=True, help="figure file (png, pdf, svg)")
    p.add_argument("--euler", default="ZYX", help="Euler sequence (default ZYX: yaw, pitch, roll)")
    p.add_argument("--gap", **_GAP)
    p.add_argument(
        "--gimbal-deg",
        type=float,
        default=_rs.GIMBAL_BAND_DEG,
        help=f"gimbal band (degrees, default {_rs.GIMBAL_BAND_DEG:g})",
    )
    v = _command(
        sub,
        "view",
        "the trajectory in Rerun's 3D viewer (rerun-sdk), or its .rrd and how to open it",
        EPILOG_VIEW,
    )
    v.add_argument("-o", "--output", help="the recording (default: the input's name with .rrd)")
    v.add_argument("--stride", type=int, metavar="N", help="orientation axes every N rows")
    v.add_argument("--no-viewer", action="store_true", help="write the recording only")
    add_compare_parser(sub)
    return ap
