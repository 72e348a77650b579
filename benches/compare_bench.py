"""Benchmark of `quatkit compare` against evo (writes benches/COMPARE_RESULTS.md), in one run.

1. evo's fr2/desk pair (its test data: groundtruth 20,957 poses, ORB 2,893), APE + RPE end to
   end, process start included: `quatkit compare` once against `evo_ape` then `evo_rpe`, both
   with nearest association (max diff 0.01 s) and se3 alignment, timed by farm-bench (A and B in
   turn, the ratio pair by pair).
2. A generated 1e6-pose pair (a smooth 100 Hz trajectory; the estimate drifting, noisy and on a
   jittered clock), the same commands: quatkit --repeat times, evo once (it takes minutes).
3. A 1e7-pose pair: `quatkit compare` with its peak RSS (/usr/bin/time -v).

    python benches/compare_bench.py [--rows 1000000] [--big 10000000] [--repeat 3]
                                    [--skip-evo] [--skip-big]
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import shlex
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "python", "tests"))

QUATKIT = [sys.executable, "-m", "quatkit", "compare"]
FLAGS = ["--from", "tum", "--sync", "nearest", "--max-diff", "0.01", "--align", "se3", "-q"]
EVO_FLAGS = ["-a", "--t_max_diff", "0.01", "--no_warnings", "--silent"]


def evo_bin(name: str) -> str:
    return os.path.join(os.path.dirname(sys.executable), name)


def evo_command(ref: str, est: str) -> str:
    """evo_ape then evo_rpe, as one shell command (farm-bench's B)."""
    ape = " ".join(map(shlex.quote, [evo_bin("evo_ape"), "tum", ref, est, *EVO_FLAGS]))
    rpe = " ".join(map(shlex.quote, [evo_bin("evo_rpe"), "tum", ref, est, *EVO_FLAGS]))
    return f"sh -c {shlex.quote(ape + ' && ' + rpe)}"


def farm_bench(a: list, b: str, runs: int, timeout: int) -> str:
    cmd = ["farm-bench", "-n", str(runs), "--timeout", str(timeout), "--vs", b, "--", *a]
    return subprocess.run(cmd, capture_output=True, text=True, check=True).stdout


def make_pair(folder: str, n: int, seed: int = 3):
    """A reference and an estimate of ``n`` poses at 100 Hz (TUM), written by quatkit.io."""
    import quatkit as qk
    import quatkit.io as qio

    rng = np.random.default_rng(seed)
    ref, est = os.path.join(folder, f"ref_{n}.tum"), os.path.join(folder, f"est_{n}.tum")
    block = 1 << 20
    with qio.FormatWriter(ref, "tum") as wr, qio.FormatWriter(est, "tum") as we:
        for a in range(0, n, block):
            i = np.arange(a, min(a + block, n), dtype=np.int64)
            s = i * 0.01
            t = 1_600_000_000_000_000_000 + i * 10_000_000
            p = np.stack([10 * np.sin(s / 30), 10 * np.cos(s / 40), 0.5 * np.sin(s / 7)], axis=1)
            yaw = s / 30
            rv = np.stack([0.1 * np.sin(s / 5), 0.1 * np.cos(s / 6), yaw], axis=1)
            q = qk.from_rotvec(rv)
            wr.write(t, q=q, p=np.round(p, 6))
            drift = 1e-4 * s[:, None] + rng.normal(scale=0.01, size=p.shape)
            qe = qk.multiply(q, qk.from_rotvec(rng.normal(scale=0.005, size=rv.shape)))
            jitter = rng.integers(-2_000_000, 2_000_000, size=len(t))
            we.write(t + jitter, q=np.round(qe, 9), p=np.round(p + drift, 6))
    return ref, est


def timed(argv, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(argv, check=True, stdout=subprocess.DEVNULL)
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def peak_rss(argv):
    r = subprocess.run(["/usr/bin/time", "-v", *argv], capture_output=True, text=True, check=True)
    m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", r.stderr)
    w = re.search(r"Elapsed \(wall clock\) time.*: (\S+)", r.stderr)
    return int(m.group(1)) / 1024, w.group(1)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rows", type=int, default=1_000_000)
    ap.add_argument("--big", type=int, default=10_000_000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--skip-evo", action="store_true")
    ap.add_argument("--skip-big", action="store_true")
    args = ap.parse_args()

    import evo_data

    import quatkit

    out = ["# quatkit compare: benchmark results", ""]
    load = os.getloadavg()[0]
    out.append(
        f"One run of `python benches/compare_bench.py` on {platform.machine()} "
        f"({os.cpu_count()} cores), Python {platform.python_version()}, numpy {np.__version__}, "
        f"quatkit {quatkit.__version__}, evo {evo_data.evo_version()}; load average {load:.1f} "
        "at the start. Whole commands, process start included."
    )
    out.append("")
    gt, orb = evo_data.path("fr2_desk_groundtruth.txt"), evo_data.path("fr2_desk_ORB.txt")
    report = farm_bench([*QUATKIT, gt, orb, *FLAGS], evo_command(gt, orb), 5, 600)
    out += [
        "## evo's fr2/desk pair, APE + RPE (target: 5x evo_ape + evo_rpe)",
        "",
        f"`farm-bench -n 5 --vs '{evo_command('GT', 'ORB')}' -- quatkit compare GT ORB "
        f"{' '.join(FLAGS)}`:",
        "",
        "```text",
        report.strip(),
        "```",
        "",
    ]
    with tempfile.TemporaryDirectory(dir=os.environ.get("BENCH_TMP")) as tmp:
        ref, est = make_pair(tmp, args.rows)
        q = timed([*QUATKIT, ref, est, *FLAGS], args.repeat)
        line = f"| {args.rows:,} poses | {q:.2f} s (median of {args.repeat}) |"
        if not args.skip_evo:
            e = timed(["sh", "-c", shlex.split(evo_command(ref, est))[2]], 1)
            line += f" {e:.1f} s (one run) | {e / q:.0f}x |"
        else:
            line += " - | - |"
        out += [
            "## A generated pair (target: 100x evo at 1e6 poses)",
            "",
            "| pair | quatkit compare | evo_ape + evo_rpe | speed-up |",
            "|---|---|---|---|",
            line,
            "",
        ]
        for f in (ref, est):
            os.unlink(f)
        if not args.skip_big:
            ref, est = make_pair(tmp, args.big)
            mb, wall = peak_rss([*QUATKIT, ref, est, *FLAGS])
            size = (os.path.getsize(ref) + os.path.getsize(est)) / 1e9
            out += [
                f"## {args.big:,} poses in bounded memory",
                "",
                f"`/usr/bin/time -v quatkit compare REF EST {' '.join(FLAGS)}` on two TUM files "
                f"of {args.big:,} poses ({size:.2f} GB together): peak RSS {mb:.0f} MB, wall "
                f"{wall}.",
                "",
            ]
    text = "\n".join(out)
    with open(os.path.join(HERE, "COMPARE_RESULTS.md"), "w") as f:
        f.write(text)
    print(text)


if __name__ == "__main__":
    main()
