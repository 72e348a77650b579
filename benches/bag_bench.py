"""Benchmark of reading bags (writes benches/BAG_RESULTS.md): a PoseStamped bag -> TUM.

quatkit (the CLI as a subprocess, process start included: Rust decodes the records, the pipeline
writes the TUM file) vs evo (`evo_traj bag|bag2 BAG TOPIC --save_as_tum`: rosbags' reader, a
Python deserialisation per message, evo's TUM writer), one run each, on the same bag, for a ROS 1
bag (plain chunks and bz2 chunks) and a ROS 2 MCAP bag. The bags are written once with rosbags'
writers (the messages serialised in bulk by quatkit.io.write_rosbag); the time that took is
reported too.

    python benches/bag_bench.py [--rows 1000000] [--skip-evo]
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


# (kind, file name, ROS 1 chunk compression)
BAGS = (("ros1", "poses.bag", None), ("ros1", "poses_bz2.bag", "bz2"), ("mcap", "poses_ros2", None))


def make_log(n, seed=1):
    import quatkit.io as qio

    rng = np.random.default_rng(seed)
    t = (
        1_700_000_000_000_000_000
        + np.arange(n, dtype=np.int64) * 4_000_000
        + rng.integers(0, 1000, n)
    )
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return qio.Log(t=t, q=q, p=rng.normal(size=(n, 3)))


def timed(argv, cwd=None):
    t0 = time.perf_counter()
    subprocess.run(argv, check=True, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rows", type=int, default=1_000_000)
    ap.add_argument("--skip-evo", action="store_true")
    a = ap.parse_args()
    import quatkit.io as qio

    quatkit = [sys.executable, "-c", "import sys; from quatkit.cli import main; sys.exit(main())"]
    evo_traj = shutil.which("evo_traj")
    lines = []
    with tempfile.TemporaryDirectory() as tmp:
        log = make_log(a.rows)
        load = os.getloadavg()[0]
        for kind, name, compression in BAGS:
            bag = os.path.join(tmp, name)
            t0 = time.perf_counter()
            storage = "mcap" if kind == "mcap" else None
            qio.write_rosbag(bag, log, storage=storage, compression=compression)
            t_write = time.perf_counter() - t0
            size = _size(bag)
            out = os.path.join(tmp, f"{kind}.tum")
            t_q = timed(
                quatkit + ["convert", bag, "--topic", "/pose", "--to", "tum", "-o", out, "-q"]
            )
            back = qio.read(out, "tum")
            assert np.array_equal(back.t, log.t) and np.array_equal(back.q, log.q)
            row = dict(kind=kind, compression=compression, write=t_write, quatkit=t_q, evo=None)
            row["mb"] = size / 1e6
            if evo_traj and not a.skip_evo:
                evo_dir = os.path.join(tmp, f"evo_{name}")
                os.mkdir(evo_dir)
                sub = "bag" if kind == "ros1" else "bag2"
                row["evo"] = timed([evo_traj, sub, bag, "/pose", "--save_as_tum"], cwd=evo_dir)
                (tum,) = [f for f in os.listdir(evo_dir) if f.endswith(".tum")]
                evo_t = np.loadtxt(os.path.join(evo_dir, tum), usecols=0)
                assert len(evo_t) == a.rows, "evo wrote every pose"
            lines.append(row)
            print(row, file=sys.stderr)
    cpu = platform.processor() or platform.machine()
    md = [
        "# Bags -> TUM: benchmark results",
        "",
        f"`python benches/bag_bench.py --rows {a.rows}` on {os.cpu_count()} cores ({cpu}), "
        f"load average {load:.1f} at the start (a machine shared with other builds: noisy), "
        "one run each. A geometry_msgs/PoseStamped bag of "
        f"{a.rows:,} messages (written with rosbags' writers) converted to TUM; quatkit's output "
        "checked equal to the bag's stamps and quaternions.",
        "",
        "MB/s is the bag's size over quatkit's wall time, process start included; chunks are "
        "decompressed on all cores.",
        "",
        "| bag | size | write (rosbags) | quatkit convert | MB/s | evo_traj --save_as_tum | "
        "speed-up |",
        "|---|---:|---|---|---:|---|---|",
    ]
    for r in lines:
        evo = f"{r['evo']:.2f} s" if r["evo"] else "not run"
        up = f"{r['evo'] / r['quatkit']:.1f}x" if r["evo"] else "-"
        name = "ROS 2 MCAP" if r["kind"] == "mcap" else "ROS 1 .bag"
        if r["compression"]:
            name += f", {r['compression']} chunks"
        md.append(
            f"| {name} | {r['mb']:.0f} MB | {r['write']:.2f} s | {r['quatkit']:.2f} s | "
            f"{r['mb'] / r['quatkit']:.0f} | {evo} | {up} |"
        )
    md.append("")
    out = os.path.join(HERE, "BAG_RESULTS.md")
    # The sections measured by hand (peak memory) follow the table: kept as they are.
    kept = ""
    if os.path.exists(out):
        with open(out) as f:
            old = f.read()
        if "\n## " in old:
            kept = old[old.index("\n## ") + 1 :]
    with open(out, "w") as f:
        f.write("\n".join(md) + ("\n" + kept if kept else ""))
    print("\n".join(md))


def _size(path):
    if os.path.isfile(path):
        return os.path.getsize(path)
    return sum(os.path.getsize(os.path.join(d, f)) for d, _, fs in os.walk(path) for f in fs)


if __name__ == "__main__":
    main()
