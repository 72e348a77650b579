"""``quatkit view``: a log in Rerun's 3D viewer (rerun-sdk), or its ``.rrd`` and how to open it."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

from ..io.formats import read, read_ulog
from ..io.log import Log
from ..io.rrd import write_rerun
from . import _bags
from ._common import CliError, reader_kwargs, src_format


def load_log(args) -> Log:
    """The input of a command as a Log of Hamilton body->world rotations."""
    import quatkit as qk

    fmt = src_format(args)
    if fmt == "ulog":
        t, q, _ = read_ulog(args.input, args.topic, args.instance)
        log = Log(t=t, q=q)
    elif fmt in _bags.LOADED:
        log = _bags.load(args, fmt)[0]
    else:
        log = read(args.input, fmt, **reader_kwargs(args))
    if log.q is None:
        log.q = qk.from_matrix(log.R.reshape(-1, 3, 3))
    if (args.in_convention == "jpl") != (args.in_direction == "world->body"):
        log.q = qk.conjugate(log.q)  # JPL and world->body each conjugate; together they cancel
    if not len(log):
        raise CliError(f"{args.input}: no rows to view")
    return log


def _viewer():
    """The command that opens a recording, when this machine can show one (None otherwise)."""
    exe = shutil.which("rerun") or shutil.which("rerun", path=os.path.dirname(sys.executable))
    shown = sys.platform in ("darwin", "win32") or os.environ.get("DISPLAY")
    shown = shown or os.environ.get("WAYLAND_DISPLAY")
    return exe if exe and shown else None


def view(args) -> int:
    log = load_log(args)
    out = args.output or os.path.splitext(os.path.basename(args.input.rstrip("/")))[0] + ".rrd"
    write_rerun(out, log, stride=args.stride)
    exe = _viewer()
    if exe and not args.no_viewer:
        subprocess.Popen([exe, out], start_new_session=True)
        print(f"quatkit: wrote {out}; opened it in the Rerun viewer", file=sys.stderr)
    elif args.no_viewer:
        msg = f"quatkit: wrote {out} ({len(log)} rows); open it with `rerun {out}`"
        print(msg, file=sys.stderr)
    else:
        print(
            f"quatkit: wrote {out} ({len(log)} rows); no viewer here (no display, or no `rerun`): "
            f"open it where there is one with `rerun {out}` (pip install rerun-sdk)",
            file=sys.stderr,
        )
    return 0
