"""A picture of a Rerun recording written by quatkit (``quatkit view`` / ``--to rerun``), drawn
with matplotlib from what rerun's dataframe API reads out of it: the poses of ``world/body``
(the path) and the arrows of ``world/axes`` (the body's x, y, z in their recorded colours). For
the docs, where no viewer can take a screenshot.

    python scripts/render_recording.py FILE.rrd OUT.png
"""

from __future__ import annotations

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import rerun as rr  # noqa: E402

import quatkit.io as qio  # noqa: E402


def arrows(path: str):
    """(origins, vectors, colours 0-1) of the recording's ``world/axes``."""
    with rr.server.Server(datasets={"d": [path]}) as server:
        ds = server.client().get_dataset("d")
        t = ds.filter_contents(["/world/axes"]).reader(index=None).to_arrow_table()

    def col(name, dtype):
        c = t.column(f"/world/axes:Arrows3D:{name}").combine_chunks().flatten()
        return (c.flatten() if name != "colors" else c).to_numpy().astype(dtype)

    rgba = col("colors", np.uint32)
    colours = np.stack([(rgba >> s) & 255 for s in (24, 16, 8)], axis=1) / 255.0
    return col("origins", float).reshape(-1, 3), col("vectors", float).reshape(-1, 3), colours


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("rrd")
    ap.add_argument("out")
    a = ap.parse_args()
    log = qio.read_rerun(a.rrd)
    p = log.p
    o, v, c = arrows(a.rrd)
    fig = plt.figure(figsize=(8, 6))
    ax = fig.add_subplot(projection="3d")
    ax.plot(p[:, 0], p[:, 1], p[:, 2], color="0.35", lw=1.0, label="world/body over time")
    ax.quiver(*o.T, *v.T, colors=c, lw=0.9, arrow_length_ratio=0.15)
    ax.scatter(*p[-1], color="k", s=12, label="world/body at the last stamp")
    span = (p.max(axis=0) - p.min(axis=0)).max() / 2
    mid = (p.max(axis=0) + p.min(axis=0)) / 2
    ax.set_xlim(mid[0] - span, mid[0] + span)
    ax.set_ylim(mid[1] - span, mid[1] + span)
    ax.set_zlim(mid[2] - span, mid[2] + span)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.set_title(f"{a.rrd.split('/')[-1]}: {len(log)} poses; world/axes: {len(o) // 3} sets")
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=90)


if __name__ == "__main__":
    main()
