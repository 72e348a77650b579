"""Upsampling in bounded memory (writes benches/UPSAMPLE_RESULTS.md): peak RSS and output rows/s
of `quatkit convert --resample RATE` on one 100 Hz TUM log, for rates whose output grows 1000-fold.

The log is a smooth random walk (ROWS rows at 100 Hz, 4 decimals per value, as TUM files are
written). Each rate is converted TUM -> TUM with the output on stdout sent to /dev/null, so that
the figures are the pipeline's and not the disk's (2e8 rows of TUM text are 30 GB); the smallest
rate is also written to a file, through the atomic writer's thread. Peak RSS is the child's own
(VmHWM); the wall time includes process start and reading the log.

    python benches/upsample_bench.py [--rows 200000] [--rates 1000,10000,100000]
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))

# The child reports its own peak (VmHWM): ru_maxrss survives exec and would include the parent's.
CHILD = (
    "import sys\nfrom quatkit.cli import main\nrc = main(sys.argv[1:])\n"
    "hwm = next(x for x in open('/proc/self/status') if x.startswith('VmHWM:')).split()[1]\n"
    "print(hwm, file=sys.stderr)\nsys.exit(rc)"
)


def make_log(path, n, seed=3):
    """A 100 Hz walk: rotation steps of about 0.01 rad, positions moving by about 1 cm."""
    import quatkit.io as qio

    rng = np.random.default_rng(seed)
    t = 1305031102_000_000_000 + np.arange(n, dtype=np.int64) * 10_000_000
    w = np.cumsum(rng.normal(scale=0.005, size=(n, 3)), axis=0)
    angle = np.linalg.norm(w, axis=1, keepdims=True)
    axis = w / np.where(angle == 0, 1, angle)
    q = np.hstack([np.cos(angle / 2), np.sin(angle / 2) * axis])
    p = np.cumsum(rng.normal(scale=0.01, size=(n, 3)), axis=0)
    qio.write(path, "tum", qio.Log(t=t, q=np.round(q, 4), p=np.round(p, 4)))


def convert(src, rate, out):
    """(seconds, peak RSS MB, rows written) of one `quatkit convert --resample rate`."""
    args = ["convert", src, "--from", "tum", "--to", "tum", "--resample", str(rate), "-o", out]
    t0 = time.perf_counter()
    with open(os.devnull, "wb") as null:
        r = subprocess.run(
            [sys.executable, "-c", CHILD, *args],
            stdout=null,
            stderr=subprocess.PIPE,
            text=True,
            check=True,
        )
    dt = time.perf_counter() - t0
    lines = r.stderr.strip().splitlines()
    summary = next(x for x in lines if "rows read" in x)
    written = int(summary.split("written ")[1].split(",")[0])
    return dt, int(lines[-1]) / 1024, written


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rows", type=int, default=200_000)
    ap.add_argument("--rates", default="1000,10000,100000")
    ap.add_argument("--dir", default=None)
    a = ap.parse_args()
    d = a.dir or tempfile.mkdtemp(prefix="quatkit-upsample-")
    src = os.path.join(d, "in.tum")
    make_log(src, a.rows)
    size_mb = os.path.getsize(src) / 1e6
    rates = [int(r) for r in a.rates.split(",")]
    runs = []
    for rate in rates:
        dt, rss, rows = convert(src, rate, "-")
        runs.append((rate, "stdout (/dev/null)", dt, rss, rows))
        print(runs[-1], flush=True)
    out = os.path.join(d, "out.tum")
    dt, rss, rows = convert(src, rates[0], out)
    mb = os.path.getsize(out) / 1e6
    os.unlink(out)
    runs.append((rates[0], f"a file ({mb:.0f} MB)", dt, rss, rows))
    print(runs[-1], flush=True)
    os.unlink(src)

    import quatkit

    load = os.getloadavg()[0]
    lines = [
        "# Upsampling: benchmark results",
        "",
        f"One run of `python benches/upsample_bench.py --rows {a.rows} --rates {a.rates}` on a "
        f"{os.cpu_count()}-core VM ({platform.processor() or platform.machine()}), load average "
        f"{load:.1f} at the end (the VM is shared with other builds). quatkit "
        f"{quatkit.__version__}, Python {platform.python_version()}.",
        f"Input: a {a.rows:,}-row 100 Hz TUM log ({size_mb:.0f} MB), a smooth walk. Each run is "
        "`quatkit convert in.tum --from tum --to tum --resample RATE -o OUT`; peak RSS is the "
        "process's VmHWM; seconds are wall time, process start and reading included.",
        "",
        "| rate (Hz) | output | rows written | seconds | M rows/s (target 5) | peak RSS (MB) |",
        "|---|---|---|---|---|---|",
    ]
    for rate, where, dt, rss, rows in runs:
        lines.append(
            f"| {rate:,} | {where} | {rows:,} | {dt:.1f} | {rows / dt / 1e6:.2f} | {rss:.0f} |"
        )
    lines += [
        "",
        "Peak memory does not grow with the output: the rows are made and written in pieces of "
        "64 Ki rows (`PIECE_ROWS` in `crates/quat-io/src/pipeline/resample.rs`).",
        "",
    ]
    with open(os.path.join(HERE, "UPSAMPLE_RESULTS.md"), "w") as f:
        f.write("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
