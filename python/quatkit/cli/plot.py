"""``quatkit plot``: Euler angles and quaternion components over time (matplotlib)."""

from __future__ import annotations

import os
import sys
import tempfile

import numpy as np

from .. import _quatkit as _rs
from .._files import put_in_place
from ..io.formats import read, read_ulog
from . import _bags
from ._common import CliError, reader_kwargs, src_format
from .info import gap_ns


def _spans(mask: np.ndarray):
    """(start, end) index pairs of the runs of True in ``mask``."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(np.int8), [0]])))
    return zip(edges[::2], edges[1::2])


def plot(args) -> int:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise CliError("plot needs matplotlib: pip install 'quatkit[plot]'") from None
    import quatkit as qk

    fmt = src_format(args)
    if fmt == "ulog":
        t_ns, q, reset = read_ulog(args.input, args.topic, args.instance)
    elif fmt in _bags.LOADED:
        log = _bags.load(args, fmt)[0]
        t_ns, q, reset = log.t, log.q, None
    else:
        log = read(args.input, fmt, **reader_kwargs(args))
        t_ns, reset = log.t, log.reset
        q = log.q if log.q is not None else qk.from_matrix(log.R.reshape(-1, 3, 3))
    if (args.in_convention == "jpl") != (args.in_direction == "world->body"):
        q = qk.conjugate(q)  # JPL and world->body each conjugate; together they cancel
    if not len(t_ns):
        raise CliError(f"{args.input}: no rows to plot")
    q = np.ascontiguousarray(q, dtype=np.float64)
    stats = _rs.io_info_arrays(t_ns, q, reset, {}, args.gimbal_deg, gap_ns(args))
    t = (t_ns - t_ns[0]) / 1e9
    ang = np.unwrap(qk.as_euler(qk.normalize(q), args.euler, degrees=True), axis=0, period=360.0)
    pitch = np.ascontiguousarray(qk.as_euler(qk.normalize(q), "ZYX")[:, 1])
    gim = _rs.gimbal_mask(pitch, "ZYX", args.gimbal_deg)
    gaps = np.flatnonzero(np.diff(t_ns) > stats["gap_threshold"]) if stats["median_dt"] else []
    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(11, 7))
    for k in range(3):
        a1.plot(t, ang[:, k], lw=0.8, label=f"{args.euler[k]} (angle {k + 1})")
    a1.set_ylabel(f"Euler {args.euler} [deg, unwrapped]")
    for k, name in enumerate("wxyz"):
        a2.plot(t, q[:, k], lw=0.8, label=f"q{name}")
    a2.set_ylabel("quaternion")
    a2.set_xlabel(f"time [s] from {_rs.format_time(int(t_ns[0]), 's')}")
    for ax in (a1, a2):
        for g in gaps:
            ax.axvspan(t[g], t[g + 1], color="red", alpha=0.15, lw=0)
        for s, e in _spans(gim):
            ax.axvspan(t[s], t[min(e, len(t) - 1)], color="orange", alpha=0.3, lw=0)
        ax.legend(loc="upper right", fontsize=8)
        ax.grid(alpha=0.3)
    a1.set_title(
        f"{os.path.basename(args.input)}: {stats['rows']} rows, {stats['gaps']} gaps (red), "
        f"{stats['gimbal_rows']} gimbal-lock rows (orange), {stats['sign_flips']} sign flips"
    )
    fig.tight_layout()
    out = os.path.abspath(args.output)
    ext = os.path.splitext(out)[1] or ".png"
    fd, tmp = tempfile.mkstemp(prefix=".plot.", suffix=ext, dir=os.path.dirname(out))
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=110)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp's 0600 is for secrets, not figures
        put_in_place(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    print(f"quatkit: wrote {args.output}", file=sys.stderr)
    return 0
