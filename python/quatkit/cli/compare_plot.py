"""``quatkit compare --plot``: the trajectories from above and in 3D, the aligned estimates
coloured by their APE, and the errors over time (matplotlib)."""

from __future__ import annotations

import os

import numpy as np

from ._common import CliError


def _gaps(t: np.ndarray) -> np.ndarray:
    """Where the pairs jump over a gap (a step over 5 x the median): no line is drawn there."""
    dt = np.diff(t)
    return dt > 5 * np.median(dt) if len(dt) else np.zeros(0, bool)


def _broken(t: np.ndarray, v: np.ndarray, gaps: np.ndarray):
    """``t, v`` with NaN inserted after each gap, so that matplotlib breaks the line there."""
    at = np.flatnonzero(gaps) + 1
    return np.insert(t.astype(float), at, np.nan), np.insert(v.astype(float), at, np.nan)


def plot(args, results, ref, path: str) -> None:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.collections import LineCollection
    except ImportError:
        raise CliError("--plot needs matplotlib: pip install 'quatkit[plot]'") from None

    fig = plt.figure(figsize=(14, 9))
    top = fig.add_subplot(2, 2, 1)
    d3 = fig.add_subplot(2, 2, 2, projection="3d")
    et = fig.add_subplot(2, 2, 3)
    er = fig.add_subplot(2, 2, 4, sharex=et)
    top.plot(ref.p[:, 0], ref.p[:, 1], color="0.8", lw=3.0, label="reference", zorder=1)
    d3.plot(ref.p[:, 0], ref.p[:, 1], ref.p[:, 2], color="0.7", lw=1.5)
    errs = np.concatenate([r.ape.translation_errors for r in results])
    norm = matplotlib.colors.Normalize(float(errs.min()), float(errs.max()))
    cmap = matplotlib.colormaps["viridis"]
    t0 = ref.t[0]
    for name, r in zip(args.est, results):
        p = r.alignment.apply(r.association.est).p
        e = r.ape.translation_errors
        gaps = _gaps(r.association.est_t)
        seg = np.stack([p[:-1, :2], p[1:, :2]], axis=1)[~gaps]
        lc = LineCollection(seg, cmap=cmap, norm=norm, lw=1.5, zorder=2)
        lc.set_array(0.5 * (e[:-1] + e[1:])[~gaps])
        top.add_collection(lc)
        d3.scatter(p[:, 0], p[:, 1], p[:, 2], c=e, cmap=cmap, norm=norm, s=2)
        t = (r.association.est_t - t0) / 1e9
        label = os.path.basename(name)
        et.plot(*_broken(t, e, gaps), lw=0.8, label=label)
        er.plot(*_broken(t, r.ape.rotation_errors, gaps), lw=0.8, label=label)
    top.set_aspect("equal", adjustable="datalim")
    top.autoscale_view()
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.set_title(
        f"top view: reference (grey), estimates after {args.align} alignment coloured by APE",
        fontsize=10,
    )
    top.legend(loc="best", fontsize=8)
    fig.colorbar(matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap), ax=top, label="APE [m]")
    d3.set_xlabel("x [m]")
    d3.set_ylabel("y [m]")
    d3.set_zlabel("z [m]")
    d3.set_title("3D")
    et.set_ylabel("APE translation [m]")
    er.set_ylabel("APE rotation [deg]")
    for ax in (et, er):
        ax.set_xlabel("time [s] from the reference's first stamp")
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    fig.suptitle(f"{os.path.basename(args.ref)}: {len(results)} estimate(s)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
