"""The ``quatkit compare`` parser: its options, and the per-side input options both the
one-run and the many-run comparisons read (kept apart from the command, which imports numpy and
the comparison only when it runs)."""

from __future__ import annotations

import argparse

from .._names import choices
from ._common import add_fleet_arguments

EPILOG = """\
examples:
  # evo_ape/evo_rpe's defaults side by side: nearest stamps within 10 ms, se3 alignment
  quatkit compare groundtruth.txt estimate.txt --from tum --sync nearest
  # several estimates, one row each; monocular: sim3
  quatkit compare gt.tum orb.tum dso.tum --align sim3
  # KITTI poses without stamps: by index, with the leaderboard's segment metric
  quatkit compare 00_gt.txt 00_est.txt --from kitti --sync index --segments
  # a ground-truth CSV against a bag topic, the clock offset found from the rotation
  quatkit compare gt.csv run.bag --ref-from euroc --est-topic /odom --estimate-offset
  # RPE over 1 m of path, the whole result as JSON, per-pose errors and a figure
  quatkit compare gt.tum est.tum --delta 1 --delta-unit m --json r.json --errors e.csv \\
      --plot r.png
  # a fleet: every run folder's estimate against the ground truth beside it, on 4 processes
  # (or --scheduler ADDRESS for a Dask cluster), one JSON per run and a table of all
  quatkit compare '{dir}/groundtruth.txt' runs/*/estimate.txt --out-dir results \\
      --name-pattern '{parent}.json' --jobs 4

association (--sync): interpolate (default) takes the reference at each estimate stamp (slerp,
linear position; not across gaps wider than --max-gap); nearest takes the closest reference
stamp within --max-diff (evo's rule, on exact int64 ns); index pairs row i with row i.
alignment (--align) moves the estimate onto the reference: se3 (default; Horn), sim3 (with
scale; Umeyama), yaw (rotation about z + translation: VIO), origin (first poses), none.
APE: per pair, the position distance (m) and rotation angle (deg) after alignment. RPE: per
pose pair delta apart, the error of the relative motion, (Q_i^-1 Q_j)^-1 (P_i^-1 P_j).
"""

#: The input options, per side: the flag (without ``--``), its help and add_argument's keywords.
_SIDE = (
    (
        "from",
        "input format (default: from the extension)",
        dict(choices=choices("format"), dest="src"),
    ),
    ("times", "KITTI: the times file (seconds, one per line)", {}),
    ("topic", "rosbag: topic (default: the only one of a decoded type)", {}),
    ("tf", "rosbag: the transform PARENT<-CHILD through the tf tree", dict(metavar="P:C")),
    (
        "stamp",
        "rosbag: header.stamp (default) or the bag's receive time",
        dict(choices=choices("stamp")),
    ),
    ("columns", "csv: t=COL,w=COL,x=COL,y=COL,z=COL,px=COL,py=COL,pz=COL", {}),
    ("time-unit", "csv: unit of the time column", dict(choices=choices("time_unit"))),
    ("sep", "csv: delimiter (default ,)", {}),
    ("in-order", "override the format's quaternion order", dict(choices=choices("order"))),
    (
        "in-convention",
        "quaternion convention (default hamilton)",
        dict(choices=choices("convention")),
    ),
    (
        "in-direction",
        "direction (default body->world)",
        dict(choices=choices("direction")),
    ),
    ("frame-in", "frames WORLD/BODY of the poses (px4 default NED/FRD)", {}),
    ("on-error", "a malformed line: error (default) or skip it", dict(choices=choices("on_error"))),
    ("block-bytes", "bytes read per block (default 8 MiB)", dict(type=int, metavar="N")),
)


def _dest(flag: str) -> str:
    return flag.replace("-", "_")


#: The per-side names, and those of them quat-io's reader takes as they are.
SIDE_NAMES = tuple(kw.get("dest", _dest(f)) for f, _, kw in _SIDE)
SIDE_READ = (
    "times",
    "columns",
    "time_unit",
    "sep",
    "on_error",
    "block_bytes",
    "in_convention",
    "in_direction",
    "frame_in",
)


def add_parser(sub) -> argparse.ArgumentParser:
    """The ``compare`` subcommand on the ``quatkit`` parser's subparsers."""
    c = sub.add_parser(
        "compare",
        help="APE, RPE and KITTI segments of estimates against a reference trajectory",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    c.add_argument(
        "ref",
        metavar="REF",
        help="the reference (ground truth); with --out-dir it may name each estimate's own "
        "from the fields {dir} {parent} {stem} {name} of the estimate's path",
    )
    c.add_argument("est", metavar="EST", nargs="+", help="the estimates")
    g = c.add_argument_group("inputs (--X for both sides, --ref-X / --est-X for one)")
    for flag, help, kw in _SIDE:
        dest = kw.get("dest", _dest(flag))
        extra = {k: v for k, v in kw.items() if k != "dest"}
        g.add_argument(f"--{flag}", dest=dest, help=help, **extra)
        for side in ("ref", "est"):
            g.add_argument(
                f"--{side}-{flag}", dest=f"{side}_{dest}", help=argparse.SUPPRESS, **extra
            )
    g.add_argument(
        "--invalid",
        choices=choices("invalid"),
        default="error",
        help="rows with a NaN, infinite or zero value: an error naming the line (default), or "
        "left out",
    )
    a = c.add_argument_group("association")
    a.add_argument(
        "--sync", choices=choices("sync"), default="interpolate", help="default interpolate"
    )
    a.add_argument(
        "--max-diff",
        type=float,
        default=0.01,
        metavar="SECONDS",
        help="nearest: the largest |dt| (default 0.01)",
    )
    a.add_argument(
        "--max-gap",
        type=float,
        metavar="SECONDS",
        help="interpolate: never across a wider gap of the reference (default: any gap)",
    )
    a.add_argument(
        "--offset",
        type=float,
        default=0.0,
        metavar="SECONDS",
        help="added to the estimate's stamps",
    )
    a.add_argument(
        "--max-offset",
        type=float,
        default=5.0,
        metavar="SECONDS",
        help="--estimate-offset: the largest offset searched (default 5)",
    )
    a.add_argument(
        "--estimate-offset",
        action="store_true",
        help="find the clock offset from the angular speeds and use it",
    )
    al = c.add_argument_group("alignment")
    al.add_argument("--align", choices=choices("align"), default="se3", help="default se3")
    al.add_argument("--align-first", type=int, metavar="N", help="fit on the first N pairs only")
    al.add_argument("--align-window", metavar="START:END", help="fit on the pairs START..END-1")
    m = c.add_argument_group("metrics")
    m.add_argument("--delta", type=float, default=1, help="RPE step (default 1)")
    m.add_argument(
        "--delta-unit",
        choices=choices("delta_unit"),
        default="f",
        help="f frames (default), m metres, deg degrees (evo: d), rad radians (evo: r), s seconds",
    )
    m.add_argument(
        "--delta-tol",
        type=float,
        default=0.1,
        help="--all-pairs: relative tolerance of delta (default 0.1)",
    )
    m.add_argument(
        "--all-pairs", action="store_true", help="RPE from every pose, not consecutive pairs"
    )
    m.add_argument("--segments", action="store_true", help="the KITTI segment metric (100..800 m)")
    o = c.add_argument_group("outputs")
    o.add_argument("--json", metavar="FILE", help="the whole result, with its options")
    o.add_argument(
        "--errors", metavar="FILE", help="per-pose errors with int64 stamps (.csv or .parquet)"
    )
    o.add_argument(
        "--plot", metavar="FILE", help="trajectories coloured by error, errors over time"
    )
    o.add_argument("--quiet", "-q", action="store_true", help="no notes or progress on stderr")
    add_fleet_arguments(
        c, "--out-dir", "each estimate's result (the --json document) into DIR", "{stem}.json"
    )
    return c
