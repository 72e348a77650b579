"""What the commands share: errors, notes on stderr, progress, the input's format and options."""

from __future__ import annotations

import re
import sys
import time

from .. import _quatkit as _rs
from .._names import VOCABULARIES

FORMATS = VOCABULARIES["format"]


class CliError(Exception):
    """A usage error, printed as one line."""


#: The flag of each option that quat-io's messages name by its field (`` `read.order` ``): the
#: one place where the library's names become the command line's.
FIELD_FLAGS = {
    "read.order": "--in-order",
    "read.times": "--times",
    "read.columns": "--columns",
    "read.time_unit": "--time-unit",
    "read.delim": "--sep",
    "input.frames": "--frame-in",
    "output.times": "--times-out",
    "output.repr": "--repr",
    "output.meaning.convention": "--out-convention",
    "output.meaning.frames": "--frame-out",
    "invalid": "--invalid",
    "duplicates": "--duplicates",
    "unsorted": "--unsorted",
    "renormalize": "--renormalize",
    "resample.rate": "--resample",
    "resample.at": "--at",
    "resample.max_gap": "--max-gap",
    "topic": "--topic",
    "tf": "--tf",
    "stamp": "--stamp",
    "rpe.delta": "--delta",
    "rpe.rel_tol": "--delta-tol",
    "align_on": "--align-window",
    "max_offset_ns": "--max-offset",
    "max_diff_ns": "--max-diff",
    "offset_ns": "--offset",
    "estimate_offset": "--estimate-offset",
}


def flags_in(message: str) -> str:
    """A library message with each `` `field` `` it names spelled as its command-line flag."""
    return re.sub(r"`([a-z_.]+)`", lambda m: FIELD_FLAGS.get(m[1], m[0]), message)


def err(msg: str) -> None:
    print(f"quatkit: {flags_in(msg)}", file=sys.stderr)


def note(args, msg: str) -> None:
    if not getattr(args, "quiet", False):
        print(msg, file=sys.stderr)


def guess_format(path: str):
    """The format a path's name makes certain (quat-io's rule), or None."""
    return _rs.guess_format(path)


def src_format(args) -> str:
    fmt = args.src or guess_format(args.input)
    if fmt is None:
        raise CliError(
            f"the format of {args.input} is ambiguous: give --from ({'|'.join(FORMATS)})"
        )
    return fmt


def reader_kwargs(args) -> dict:
    """The reader options of the input arguments, as ``quatkit.io.read`` takes them."""
    names = ("times", "columns", "time_unit", "sep", "on_error", "block_bytes")
    return dict({k: getattr(args, k) for k in names}, order=args.in_order)


def reader_opts(args) -> dict:
    """The same, as the Rust pipeline takes them."""
    from ..io.formats import read_options  # not at start-up: the parser does not need it

    return read_options(**reader_kwargs(args))


def meaning_opts(args) -> dict:
    return dict(
        in_convention=args.in_convention, in_direction=args.in_direction, frame_in=args.frame_in
    )


class Progress:
    """A one-line progress report on a terminal only (nothing when stderr is piped)."""

    def __init__(self, enabled: bool):
        self.on = enabled and sys.stderr.isatty()
        self.t0 = time.time()

    def show(self, text: str) -> None:
        """Rewrites the report's line: ``text`` and the seconds since the start."""
        if self.on:
            line = f"\r  {text}  {time.time() - self.t0:.1f} s"
            print(line, end="", file=sys.stderr, flush=True)

    def __call__(self, rows: int) -> None:
        self.show(f"{rows:,} rows")

    def done(self) -> None:
        if self.on:
            print("\r" + " " * 70 + "\r", end="", file=sys.stderr, flush=True)


def add_fleet_arguments(c, mode: str, outputs: str, name_default: str) -> None:
    """The options of the many-file mode (``convert`` and ``compare``): ``mode`` says when it
    applies, ``outputs`` what goes into DIR, ``name_default`` is the default ``--name-pattern``."""
    g = c.add_argument_group(f"many files (the mode of {mode})")
    g.add_argument("--out-dir", metavar="DIR", help=f"write {outputs}")
    g.add_argument(
        "--recursive", "-r", action="store_true", help="take the logs under folders given as inputs"
    )
    g.add_argument(
        "--name-pattern",
        default=name_default,
        metavar="PATTERN",
        help="output name in DIR from {stem} {name} {ext} {parent} {rel} (the folder under the "
        f"input folder); default {name_default}",
    )
    g.add_argument(
        "--jobs", "-j", type=int, metavar="N", help="local worker processes (default: the cores)"
    )
    g.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run the files on this Dask cluster (needs quatkit[dask])",
    )
    g.add_argument(
        "--resume",
        action="store_true",
        help="skip the inputs whose outputs DIR's manifest records as complete",
    )
