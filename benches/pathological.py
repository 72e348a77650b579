"""Pathological inputs, timed (writes benches/PATHOLOGICAL_RESULTS.md): memory stays bounded and
each ends in a result or a clear error.

- ROWS rows of one repeated TUM line (1e9 by default: 48 GB, streamed through a FIFO, so nothing
  that size is ever on disk) converted to EuRoC on stdout (sent to /dev/null);
- a 1 GB line;
- a line of 1e8 columns, with the default block and with a block big enough to hold it.

    python benches/pathological.py [--rows 1000000000]
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
LINE = b"1305031102.175304 1.25 -0.5 3.0 0.0 0.0 0.6 0.8\n"


def feed(path, chunk: bytes, count: int, tail: bytes = b""):
    def run():
        try:
            with open(path, "wb") as f:
                for _ in range(count):
                    f.write(chunk)
                f.write(tail)
        except BrokenPipeError:
            pass

    t = threading.Thread(target=run)
    t.start()
    return t


def quatkit(args):
    """(seconds, peak RSS MB, exit status, last stderr line) of one CLI run."""
    # The child's own peak (VmHWM): ru_maxrss survives exec and would include the parent's size.
    code = (
        "import sys\nfrom quatkit.cli import main\nrc = main(sys.argv[1:])\n"
        "hwm = next(x for x in open('/proc/self/status') if x.startswith('VmHWM:')).split()[1]\n"
        "print(hwm, file=sys.stderr)\nsys.exit(rc)"
    )
    t0 = time.perf_counter()
    with open(os.devnull, "wb") as null:
        r = subprocess.run(
            [sys.executable, "-c", code, *args], stdout=null, stderr=subprocess.PIPE, text=True
        )
    dt = time.perf_counter() - t0
    lines = r.stderr.strip().splitlines()
    return dt, int(lines[-1]) / 1024, r.returncode, lines[-2] if len(lines) > 1 else ""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rows", type=int, default=1_000_000_000)
    a = ap.parse_args()
    d = tempfile.mkdtemp(prefix="quatkit-patho-")
    rows = []

    fifo = os.path.join(d, "rows.tum")
    os.mkfifo(fifo)
    per = 1 << 14
    f = feed(fifo, LINE * per, a.rows // per, LINE * (a.rows % per))
    dt, rss, rc, last = quatkit(["convert", fifo, "--from", "tum", "--to", "euroc", "-o", "-"])
    f.join()
    gb = a.rows * len(LINE) / 1e9
    rows.append(
        (
            f"{a.rows:,} rows of one line ({gb:.1f} GB) -> EuRoC",
            dt,
            rss,
            rc,
            f"{a.rows / dt / 1e6:.2f} M rows/s, {gb * 1e3 / dt:.0f} MB/s; {last}",
        )
    )

    for name, chunk, count, tail, extra in [
        ("a 1 GB line", b"9" * (1 << 20), 1024, b"\n", []),
        ("1e8 columns (200 MB line), default 8 MiB block", b"0 " * (1 << 19), 191, b"\n", []),
        (
            "1e8 columns (200 MB line), --block-bytes 256 MiB",
            b"0 " * (1 << 19),
            191,
            b"\n",
            ["--block-bytes", str(256 << 20)],
        ),
    ]:
        fifo = os.path.join(d, f"f{len(rows)}.tum")
        os.mkfifo(fifo)
        f = feed(fifo, chunk, count, tail)
        dt, rss, rc, last = quatkit(
            [
                "convert",
                fifo,
                "--from",
                "tum",
                "--to",
                "euroc",
                "-q",
                "-o",
                os.path.join(d, "o.csv"),
                *extra,
            ]
        )
        f.join()
        rows.append((name, dt, rss, rc, last.replace(d + "/", "")[:100]))

    out = [
        "# Pathological inputs: results",
        "",
        f"One run of `python benches/pathological.py --rows {a.rows}` on a "
        f"{os.cpu_count()}-core VM ({platform.machine()}), load average "
        f"{os.getloadavg()[0]:.1f} at the end. Inputs are streamed through FIFOs; peak RSS is the "
        "quatkit process's.",
        "",
        "| input | seconds | peak RSS (MB) | exit | outcome |",
        "|---|---|---|---|---|",
    ]
    out += [
        f"| {n} | {dt:.1f} | {rss:.0f} | {rc} | {msg.replace('|', '/')} |"
        for n, dt, rss, rc, msg in rows
    ]
    text = "\n".join(out) + "\n"
    with open(os.path.join(HERE, "PATHOLOGICAL_RESULTS.md"), "w") as fh:
        fh.write(text)
    print(text)


if __name__ == "__main__":
    main()
