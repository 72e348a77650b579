"""Many-file conversion throughput: 200 TUM logs x 1e5 rows -> EuRoC, written to FLEET_RESULTS.md.

Runs ``quatkit convert DIR --out-dir OUT`` with 1 and 2 local worker processes and on a 2-worker
``distributed.LocalCluster`` (one thread each), each configuration once, in one run, and reports
files/s and rows/s with the load average before and after. Usage:

    python benches/fleet_bench.py [--files 200] [--rows 100000] [--work DIR]
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
import tempfile
import time

import numpy as np

import quatkit.io as qio
from quatkit.cli import main


def make_logs(folder: str, files: int, rows: int) -> None:
    """One generated log, hard-linked ``files`` times (the conversion cost is the same)."""
    os.makedirs(folder, exist_ok=True)
    rng = np.random.default_rng(0)
    t = 1_700_000_000_000_000_000 + np.arange(rows, dtype=np.int64) * 5_000_000
    q = rng.normal(size=(rows, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    first = os.path.join(folder, "log0000.tum")
    qio.write(first, "tum", qio.Log(t=t, q=q, p=rng.normal(size=(rows, 3))))
    for i in range(1, files):
        os.link(first, os.path.join(folder, f"log{i:04d}.tum"))


def timed(argv) -> float:
    t0 = time.perf_counter()
    rc = main(argv)
    secs = time.perf_counter() - t0
    if rc != 0:
        raise SystemExit(f"quatkit {' '.join(argv)} failed ({rc})")
    return secs


def main_bench() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--files", type=int, default=200)
    ap.add_argument("--rows", type=int, default=100_000)
    ap.add_argument("--work", default=None, help="scratch folder (default: a temporary one)")
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp(prefix="quatkit-fleet-")
    src, out = os.path.join(work, "in"), os.path.join(work, "out")
    make_logs(src, a.files, a.rows)
    base = ["convert", src, "--from", "tum", "--to", "euroc", "-q", "--out-dir", out]
    load0 = os.getloadavg()
    results = []
    for label, extra in (("1 local process", ["--jobs", "1"]), ("2 local processes", ["-j", "2"])):
        shutil.rmtree(out, ignore_errors=True)
        results.append((label, timed(base + extra)))
    from distributed import LocalCluster

    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        shutil.rmtree(out, ignore_errors=True)
        results.append(
            ("2-worker LocalCluster", timed(base + ["--scheduler", cluster.scheduler_address]))
        )
    load1 = os.getloadavg()
    shutil.rmtree(work, ignore_errors=True)

    rows = a.files * a.rows
    lines = [
        "# Many-file conversion throughput",
        "",
        f"`python benches/fleet_bench.py --files {a.files} --rows {a.rows}`: {a.files} TUM logs of "
        f"{a.rows:,} rows ({rows:,} rows) converted to EuRoC by "
        "`quatkit convert DIR --out-dir OUT`,"
        " one run per configuration, all in one run of the script.",
        "",
        f"Machine: {platform.machine()}, {os.cpu_count()} cores, {platform.python_version()}; "
        f"load average (1, 5, 15 min) {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f} before, "
        f"{load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f} after (a machine shared with other jobs: "
        "the figures are noisy).",
        "",
        "| workers | seconds | files/s | rows/s |",
        "|---|---:|---:|---:|",
    ]
    for label, secs in results:
        lines.append(f"| {label} | {secs:.2f} | {a.files / secs:.1f} | {rows / secs:,.0f} |")
    text = "\n".join(lines) + "\n"
    with open(
        os.path.join(os.path.dirname(os.path.abspath(__file__)), "FLEET_RESULTS.md"), "w"
    ) as f:
        f.write(text)
    print(text)


if __name__ == "__main__":
    main_bench()
