#!/usr/bin/env python3
"""Runs the accuracy bands and writes crates/quat-core/ACCURACY.md from the rows they print.

Usage: python3 scripts/accuracy_table.py   (runs the cargo command below; no other dependency)
"""
import collections
import datetime
import platform
import re
import subprocess
import sys
from pathlib import Path

CMD = ["cargo", "test", "--release", "-p", "quat-core", "--test", "accuracy", "--",
       "--nocapture", "--test-threads", "1"]
ROW = re.compile(r"ACCURACY\t([^\t]+)\t([^\t]+)\t(f32|f64)\t(\d+)\t([0-9.]+)\t([0-9.e+-]+)")


NOTES = [
    "",
    "## Where a bound differs from the 2 eps contract",
    "",
    "- slerp, f64, theta in [3, pi]: 2.36 eps measured against the 2 eps contract (the test asserts",
    "  2.5). The rounded inputs' unequal norms bias the weights by about 1 eps; correcting them with",
    "  an exact |q|^2 - 1 costs twice the time and was left out.",
    "- angle_between: the contract asks for 2 eps relative down to 1e-8 rad. Normalising two rounded",
    "  inputs leaves about 1 eps of absolute error whatever the angle, so the bound is 2.5 eps relative",
    "  above 1 rad and 2.5 eps absolute below (single-quaternion angles, log and rotvec are relative).",
    "- from_euler, f64 (scalar and batch): within 2 eps in these bands; longer runs find a tail above",
    "  it: 2.43 eps with EULER_N=300 (7,200 cases per band), from three sin/cos roundings and two",
    "  product stages with no wider type to absorb them (f32 works in f64 and stays near 0.7 eps).",
    "- Operations without a contract row carry the bound we measured and assert: Rodrigues matrices",
    "  5 eps per element, slerp_long 3 eps / sin(alpha), squad 2 eps with norm within 3 eps.",
]


def main() -> int:
    run = subprocess.run(CMD, capture_output=True, text=True)
    if run.returncode != 0:
        sys.stderr.write(run.stdout[-4000:] + run.stderr[-4000:])
        return run.returncode
    table = collections.OrderedDict()
    for op, band, ty, n, err, bound in ROW.findall(run.stdout):
        cell = table.setdefault((op, band), {"bound": bound, "f32": None, "f64": None, "n": 0})
        prev = cell[ty]
        cell[ty] = float(err) if prev is None else max(prev, float(err))
        cell["n"] += int(n)
        cell["bound"] = bound
    lines = [
        "# quat-core accuracy",
        "",
        "Maximum error of each operation per input band, in units of the machine epsilon of the type",
        "(f32: 1.19e-7, f64: 2.22e-16), against a 192-bit reference computed from the same rounded",
        "inputs. Rotation results are measured as the angle of the relative rotation; other metrics are",
        "named in the operation column. Every row is also an assertion: the tests fail above the bound.",
        "",
        f"Produced by `python3 scripts/accuracy_table.py`, which runs `{' '.join(CMD)}`",
        f"({datetime.date.today().isoformat()}, {platform.machine()}).",
        "",
        "| operation | band | samples (f32 + f64) | f32 max | f64 max | bound |",
        "|---|---|---|---|---|---|",
    ]
    for (op, band), c in table.items():
        f32 = "-" if c["f32"] is None else f"{c['f32']:.2f}"
        f64 = "-" if c["f64"] is None else f"{c['f64']:.2f}"
        cells = [op, band, str(c["n"]), f32, f64, c["bound"]]
        lines.append("| " + " | ".join(x.replace("|", "\\|") for x in cells) + " |")
    lines += NOTES
    out = Path(__file__).resolve().parent.parent / "crates" / "quat-core" / "ACCURACY.md"
    out.write_text("\n".join(lines) + "\n")
    print(f"wrote {out} ({len(table)} rows)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
