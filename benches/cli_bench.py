"""Benchmark of `quatkit convert` (writes benches/CLI_RESULTS.md), all tools in one run.

1e6-row TUM -> KITTI and -> Euler CSV: quatkit (the CLI, as a subprocess, process start included)
vs np.loadtxt + scipy + np.savetxt, and vs evo's readers and writers when evo is installed; the
median of --repeat runs each (evo: one run, it takes half a minute). Then a 1e7-row TUM -> KITTI
conversion's peak memory (/usr/bin/time -v, or getrusage of the child).

    python benches/cli_bench.py [--rows 1000000] [--big 10000000] [--repeat 5]
                                [--skip-evo] [--skip-big]
"""

from __future__ import annotations

import argparse
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def make_tum(path, n, seed=1):
    from scipy.spatial.transform import Rotation as Rot

    import quatkit.io as qio

    rng = np.random.default_rng(seed)
    B = 1 << 20
    with qio.FormatWriter(path, "tum") as w:
        for a in range(0, n, B):
            m = min(B, n - a)
            t = 1305031102_000_000_000 + (np.arange(a, a + m, dtype=np.int64) * 3_333_333)
            q = np.round(np.roll(Rot.random(m, rng=rng).as_quat(), 1, axis=1), 6)
            p = np.round(rng.normal(size=(m, 3)), 4)
            w.write(t, q=q, p=p)


def timed(fn, repeat=1):
    """The median wall time of ``repeat`` calls."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def run_cli(argv):
    return subprocess.run([sys.executable, "-m", "quatkit", *argv, "-q"], check=True)


def peak_rss_mb(argv):
    """Peak RSS of a CLI run (MB), with /usr/bin/time -v when present."""
    cmd = [sys.executable, "-m", "quatkit", *argv, "-q"]
    if os.path.exists("/usr/bin/time"):
        t0 = time.perf_counter()
        r = subprocess.run(
            ["/usr/bin/time", "-v", *cmd], capture_output=True, text=True, check=True
        )
        dt = time.perf_counter() - t0
        for line in r.stderr.splitlines():
            if "Maximum resident set size" in line:
                return int(line.split(":")[1]) / 1024, dt
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True)
    dt = time.perf_counter() - t0
    return resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024, dt


def reader_section():
    """The reader alone, from the last `cargo bench -p quat-io --bench reader` (criterion medians),
    when it has been run."""
    import json

    root = os.path.join(HERE, "..", "target", "criterion", "read_tum")
    names = ["quat_io_1_threads", "quat_io_2_threads", "csv_crate_str_parse"]
    rates = {}
    for n in names:
        try:
            with open(os.path.join(root, n, "new", "estimates.json")) as f:
                ns = json.load(f)["median"]["point_estimate"]
            with open(os.path.join(root, n, "new", "benchmark.json")) as f:
                size = json.load(f)["throughput"]["Bytes"]
        except (OSError, KeyError, ValueError):
            return []
        rates[n] = size / ns * 1e3  # MB/s
    one, two, base = (rates[n] for n in names)
    return [
        "The TUM reader alone (`cargo bench -p quat-io --bench reader`, criterion medians, file in "
        "the page cache): "
        f"{one:.0f} MB/s on 1 thread (target 300 MB/s per core), {two:.0f} MB/s on 2 threads "
        f"({two / one:.2f}x; target 1.7x); the `csv` crate with `str::parse` on the same file: "
        f"{base:.0f} MB/s.",
        "",
    ]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rows", type=int, default=1_000_000)
    ap.add_argument("--big", type=int, default=10_000_000)
    ap.add_argument("--skip-evo", action="store_true")
    ap.add_argument("--skip-big", action="store_true")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--dir", default=None)
    a = ap.parse_args()
    from scipy.spatial.transform import Rotation as Rot

    d = a.dir or tempfile.mkdtemp(prefix="quatkit-bench-")
    src = os.path.join(d, "in.tum")
    print(f"generating {a.rows} rows in {src}", flush=True)
    make_tum(src, a.rows)
    size_mb = os.path.getsize(src) / 1e6
    res = {}

    res["quatkit kitti"] = timed(
        lambda: run_cli(
            ["convert", src, "--from", "tum", "--to", "kitti", "-o", os.path.join(d, "qk.kitti")]
        ),
        a.repeat,
    )
    res["quatkit euler"] = timed(
        lambda: run_cli(
            [
                "convert",
                src,
                "--from",
                "tum",
                "--to",
                "csv",
                "--repr",
                "euler:ZYX",
                "-o",
                os.path.join(d, "qk_euler.csv"),
            ]
        ),
        a.repeat,
    )
    print(res, flush=True)

    def np_kitti():
        A = np.loadtxt(src)
        R = Rot.from_quat(A[:, 4:8]).as_matrix()
        M = np.concatenate([R, A[:, 1:4, None]], axis=2).reshape(-1, 12)
        np.savetxt(os.path.join(d, "np.kitti"), M)

    def np_euler():
        A = np.loadtxt(src)
        e = Rot.from_quat(A[:, 4:8]).as_euler("ZYX")
        np.savetxt(os.path.join(d, "np_euler.csv"), np.column_stack([A[:, 0], e]), delimiter=",")

    res["numpy+scipy kitti"] = timed(np_kitti, max(1, a.repeat // 2))
    res["numpy+scipy euler"] = timed(np_euler, max(1, a.repeat // 2))
    print(res, flush=True)

    evo_ver = None
    if not a.skip_evo:
        try:
            import evo
            from evo.tools import file_interface

            evo_ver = getattr(evo, "__version__", "?")

            def evo_kitti():
                traj = file_interface.read_tum_trajectory_file(src)
                file_interface.write_kitti_poses_file(os.path.join(d, "evo.kitti"), traj)

            def evo_euler():
                traj = file_interface.read_tum_trajectory_file(src)
                e = traj.get_orientations_euler()
                np.savetxt(
                    os.path.join(d, "evo_euler.csv"),
                    np.column_stack([traj.timestamps, e]),
                    delimiter=",",
                )

            res["evo kitti"] = timed(evo_kitti)
            res["evo euler"] = timed(evo_euler)
        except ImportError:
            pass
    print(res, flush=True)

    # correctness of what was timed: quatkit's KITTI equals scipy's to 1e-15
    qk_m = np.loadtxt(os.path.join(d, "qk.kitti"), max_rows=10000)
    np_m = np.loadtxt(os.path.join(d, "np.kitti"), max_rows=10000)
    agree = float(np.abs(qk_m - np_m).max())

    big = None
    if not a.skip_big:
        bsrc = os.path.join(d, "big.tum")
        print(f"generating {a.big} rows in {bsrc}", flush=True)
        make_tum(bsrc, a.big, seed=2)
        bsize = os.path.getsize(bsrc) / 1e9
        rss, dt = peak_rss_mb(
            ["convert", bsrc, "--from", "tum", "--to", "kitti", "-o", os.path.join(d, "big.kitti")]
        )
        big = (a.big, bsize, rss, dt)
        for f in ("big.tum", "big.kitti", "big_times.txt"):
            try:
                os.unlink(os.path.join(d, f))
            except OSError:
                pass

    import quatkit

    load = os.getloadavg()[0]
    lines = [
        "# quatkit convert: benchmark results",
        "",
        f"One run of `python benches/cli_bench.py` on a {os.cpu_count()}-core VM "
        f"({platform.processor() or platform.machine()}), load average {load:.1f} at the end. "
        f"quatkit {quatkit.__version__} from a bare `pip install .` (no extras), "
        f"Python {platform.python_version()}, numpy {np.__version__}"
        + (f", evo {evo_ver}" if evo_ver else ", evo not installed")
        + ".",
        f"{a.rows:,}-row TUM file ({size_mb:.0f} MB); quatkit timed as a "
        "`python -m quatkit convert` subprocess, process start included; medians of "
        f"{a.repeat} runs (numpy + scipy: {max(1, a.repeat // 2)}, evo: 1).",
        "",
        "| task (1e6 rows) | quatkit | np.loadtxt + scipy + np.savetxt | speed-up (target 10x) "
        "| evo | speed-up (target 100x) |",
        "|---|---|---|---|---|---|",
    ]
    for task in ("kitti", "euler"):
        q = res[f"quatkit {task}"]
        n = res[f"numpy+scipy {task}"]
        e = res.get(f"evo {task}")
        lines.append(
            f"| TUM -> {'KITTI' if task == 'kitti' else 'Euler ZYX CSV'} | {q:.2f} s | {n:.2f} s | "
            f"{n / q:.1f}x | " + (f"{e:.2f} s | {e / q:.0f}x |" if e else "- | - |")
        )
    lines += [
        "",
        f"quatkit's KITTI matrices vs scipy's (first 10k rows): max abs difference {agree:.1e}.",
        "",
    ]
    if big:
        n, gb, rss, dt = big
        lines += [
            f"1e7-row conversion: {n:,} rows ({gb:.2f} GB TUM) -> KITTI in {dt:.1f} s, "
            f"peak RSS {rss:.0f} MB (target < 150 MB).",
            "",
        ]
    lines += reader_section()
    lines += [
        "Bags (1e6 PoseStamped messages -> TUM, beside evo): `benches/BAG_RESULTS.md`. "
        "Pathological inputs (a 1 GB line, 1e8 columns, 1e9 rows): "
        "`benches/PATHOLOGICAL_RESULTS.md`. Fleets (200 logs on 1 and 2 local workers and a Dask "
        "LocalCluster): `benches/FLEET_RESULTS.md`.",
        "",
    ]
    out = os.path.join(HERE, "CLI_RESULTS.md")
    with open(out, "w") as f:
        f.write("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
