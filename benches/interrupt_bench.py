"""How fast each long job stops on SIGINT and SIGTERM (writes benches/INTERRUPT_RESULTS.md).

The jobs of tests/test_interrupts.py, each started as a `quatkit` process and sent the signal 1 s
after it is under way: a long upsampling, a bag conversion (1e6 PoseStamped messages in bz2
chunks), a fleet of two short and four endless files on two workers (the signal to the main
process alone and to the process group), and a comparison of two 3e6-pose TUM files. Each is
timed from the signal to the exit, --repeat times; the median and the largest are reported with
the exit codes seen, and whether any output or temporary file was left.

    python benches/interrupt_bench.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
QUATKIT = [sys.executable, "-m", "quatkit"]


def walk(path, n, gap_after=None):
    """A 100 Hz log of small rotation steps; a one-day gap after row ``gap_after`` if given."""
    import quatkit.io as qio

    t = 1305031102_000_000_000 + np.arange(n, dtype=np.int64) * 10_000_000
    if gap_after is not None:
        t[gap_after:] += 86_400_000_000_000
    a = np.arange(n) * 0.01
    q = np.column_stack([np.cos(a / 2), np.sin(a / 2), np.zeros(n), np.zeros(n)])
    qio.write(str(path), "tum", qio.Log(t=t, q=q, p=np.ones((n, 3))))


def inputs(d):
    """The inputs of every job, in folder ``d``; the jobs as ``(name, argv, out dir, started,
    group)``."""
    import quatkit.io as qio

    walk(os.path.join(d, "walk.tum"), 20_000)
    n = 1_000_000
    t = 1_700_000_000_000_000_000 + np.arange(n, dtype=np.int64) * 10_000_000
    a = np.arange(n) * 1e-3
    q = np.column_stack([np.cos(a / 2), np.sin(a / 2), np.zeros(n), np.zeros(n)])
    bag = os.path.join(d, "poses.bag")
    qio.write_rosbag(bag, qio.Log(t=t, q=q, p=np.ones((n, 3))), compression="bz2")
    fleet = os.path.join(d, "fleet")
    os.mkdir(fleet)
    for i in range(2):
        walk(os.path.join(fleet, f"a{i}.tum"), 1000)
    for i in range(4):
        walk(os.path.join(fleet, f"b{i}.tum"), 10, gap_after=5)
    n = 3_000_000
    t = 1_700_000_000_000_000_000 + np.arange(n, dtype=np.int64) * 10_000_000
    a = np.arange(n) * 0.01
    p = np.round(np.column_stack([np.cos(a), np.sin(a), 0.01 * np.sin(a / 7)]), 3)
    q = np.tile([1.0, 0.0, 0.0, 0.0], (n, 1))
    qio.write(os.path.join(d, "ref.tum"), "tum", qio.Log(t=t, q=q, p=p))
    qio.write(os.path.join(d, "est.tum"), "tum", qio.Log(t=t + 3_000_000, q=q, p=p + 0.01))


def jobs(d, out):
    fleet = ["--resample", "100000", "--max-gap", "1", "--out-dir", out, "--jobs", "2"]
    temp = lambda: bool(os.listdir(out))  # noqa: E731
    manifest = os.path.join(out, "quatkit-manifest.jsonl")

    def two_done():
        return os.path.exists(manifest) and open(manifest).read().count("\n") == 2

    upsample = ["--from", "tum", "--to", "euroc", "--resample", "100000"]
    return [
        ("upsampling (--resample 100000)",
         ["convert", os.path.join(d, "walk.tum"), *upsample, "-o", os.path.join(out, "o.csv")],
         temp, False),
        ("bag conversion (1e6 messages, bz2)",
         ["convert", os.path.join(d, "poses.bag"), "--topic", "/pose", "--to", "tum", "-o",
          os.path.join(out, "o.tum")], temp, False),
        ("fleet, signal to the main process",
         ["convert", os.path.join(d, "fleet"), "--from", "tum", "--to", "euroc", *fleet],
         two_done, False),
        ("fleet, signal to the process group",
         ["convert", os.path.join(d, "fleet"), "--from", "tum", "--to", "euroc", *fleet],
         two_done, True),
        ("comparison (3e6 poses, --json, --errors)",
         ["compare", os.path.join(d, "ref.tum"), os.path.join(d, "est.tum"), "--json",
          os.path.join(out, "r.json"), "--errors", os.path.join(out, "e.csv")],
         lambda: True, False),
    ]  # fmt: skip


def once(argv, started, group, sig):
    """Seconds from the signal to the exit, the exit code, and the files left in the output
    folder that no finished job recorded."""
    p = subprocess.Popen(
        QUATKIT + argv + ["-q"],
        stderr=subprocess.PIPE,
        stdout=subprocess.DEVNULL,
        start_new_session=group,
    )
    deadline = time.monotonic() + 60
    while not started() and p.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    time.sleep(1.0)
    if p.poll() is not None:
        raise SystemExit(f"{argv[:2]} finished before the signal")
    t0 = time.perf_counter()
    if group:
        os.killpg(p.pid, sig)
    else:
        p.send_signal(sig)
    p.communicate(timeout=60)
    return time.perf_counter() - t0, p.returncode


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as d:
        inputs(d)
        out = os.path.join(d, "out")
        for name, argv, started, group in jobs(d, out):
            for sig in (signal.SIGINT, signal.SIGTERM):
                took, codes, left = [], set(), set()
                for _ in range(a.repeat):
                    shutil.rmtree(out, ignore_errors=True)
                    os.mkdir(out)
                    s, code = once(argv, started, group, sig)
                    took.append(s)
                    codes.add(code)
                    kept = {"a0.csv", "a1.csv", "quatkit-manifest.jsonl"}
                    left |= set(os.listdir(out)) - kept
                rows.append((name, sig.name, statistics.median(took), max(took), codes, left))
                print(rows[-1], file=sys.stderr)
    cpu = platform.processor() or platform.machine()
    md = [
        "# Interrupts: from the signal to the exit",
        "",
        f"`python benches/interrupt_bench.py --repeat {a.repeat}` on {os.cpu_count()} cores "
        f"({cpu}), Python {platform.python_version()}. Each job is sent the signal 1 s after it "
        "is under way (its temporary output exists, or a fleet has finished its two short "
        "files); seconds from the signal to the process's exit, median and largest of "
        f"{a.repeat} runs. Target: half a second.",
        "",
        "| job | signal | median | largest | exit codes | files left |",
        "|---|---|---:|---:|---|---|",
    ]
    for name, sig, med, worst, codes, left in rows:
        files = ", ".join(sorted(left)) or "none"
        md.append(
            f"| {name} | {sig} | {med:.2f} s | {worst:.2f} s | "
            f"{', '.join(map(str, sorted(codes)))} | {files} |"
        )
    md.append("")
    with open(os.path.join(HERE, "INTERRUPT_RESULTS.md"), "w") as f:
        f.write("\n".join(md))
    print("\n".join(md))


if __name__ == "__main__":
    main()
