"""``quatkit`` command line: convert, check, plot and view orientation logs, exactly, at any size.

Python parses the arguments and presents the results; each file is one call into the Rust
pipeline (quat-io), which reads, converts and writes it block by block.
"""

from __future__ import annotations

import signal
import sys
from typing import List, Optional

from .. import io as qio
from ._args import build_parser
from ._common import CliError, err


class _Terminated(KeyboardInterrupt):
    """SIGTERM, raised where Ctrl-C would be, so that it stops a conversion the same way."""


def _terminate(signum, frame):
    raise _Terminated


def _command(args):
    """The function of the command: one file or many for ``convert``. Imported here, not at the
    top, so that each command loads only its own modules (start-up time)."""
    if args.cmd == "convert":
        from .convert import convert
        from .fleet import is_fleet, run

        return run if is_fleet(args) else convert
    if args.cmd == "info":
        from .info import info

        return info
    if args.cmd == "compare":
        if args.out_dir is not None:
            from .compare_fleet import run as run_compare_fleet

            return run_compare_fleet
        from .compare import compare

        return compare
    if args.cmd == "view":
        from .view import view

        return view
    from .plot import plot

    return plot


def main(argv: Optional[List[str]] = None) -> int:
    """The ``quatkit`` command on ``argv`` (``sys.argv`` when None: run as the program, which then
    keeps the memory it frees for reuse, see ``keep_freed_memory``); the exit code."""
    if argv is None:
        from .._quatkit import keep_freed_memory

        keep_freed_memory()
    ap = build_parser()
    args = ap.parse_args(argv)
    if args.cmd is None:
        ap.print_help()
        return 2
    # SIGTERM stops a conversion like Ctrl-C: the partial output is removed, not left behind.
    previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        try:
            return _command(args)(args)
        finally:  # a signal still pending is raised here at the latest, and reported below
            signal.signal(signal.SIGTERM, previous)
    except KeyboardInterrupt as e:  # what was kept, if anything: a fleet keeps finished files
        what = e.args[0] if e.args else "no output written"
        if isinstance(e, _Terminated):
            err(f"terminated; {what}")
            return 143
        err(f"interrupted; {what}")
        return 130
    except (CliError, qio.LogFormatError, ValueError, ImportError, OSError) as e:
        if isinstance(e, BrokenPipeError):
            return 1
        err(str(e))
        return 2


if __name__ == "__main__":
    sys.exit(main())
