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

CMD = [
    "cargo",
    "test",
    "--release",
    "-p",
    "quat-core",
    "--test",
    "accuracy",
    "--",
    "--nocapture",
    "--test-threads",
    "1",
]
ROW = re.compile(r"ACCURACY\t([^\t]+)\t([^\t]+)\t(f32|f64)\t(\d+)\t([0-9.]+)\t([0-9.e+-]+)")


NOTES = [
    "",
    "## Where a bound differs from the 2 eps contract",
    "",
    "- slerp, theta in [2, pi] (scalar and batch): the bound is 2.5 eps, not 2 (long runs,",
    "  SLERP_N=20000 with 100,000 cases per band: f64 2.28, f32 2.12; below 2 rad at most 1.5).",
    "  Why it must be higher: relative errors da, db of the two weights move the result off the arc",
    "  by sin((1 - t) alpha) sin(t alpha) / sin(alpha) (db - da), at most tan(alpha/2)/2 |db - da|",
    "  (at t = 1/2; alpha = theta/2): 0.5 near theta = pi, 0.27 at theta = 2. Each weight carries a",
    "  sine (0.5 to 1 ulp), a division (0.5 ulp) and its input's norm (|q| - 1 up to about 1 eps",
    "  after rounding), so |db - da| reaches about 2.5 eps, and the rotation metric doubles the",
    "  quaternion's angle: about 2.5 eps near pi, 1.4 at theta = 2. Meeting 2 eps near pi needs the",
    "  weights to about 0.7 ulp each: double-word sines and an exact |q|^2 - 1 correction, left out.",
    "- slerp |norm - 1| is measured beyond the inputs' own norm error (the larger of the two",
    "  inputs' | |q| - 1 |, which reaches about 1 eps after rounding): to first order the result's",
    "  |r| - 1 is a convex combination of the inputs', which no formula can remove.",
    "- angle_between: 2 atan2(|a ^ b|, |a . b|) with exact differences of products is relative at",
    "  every angle (no normalisation); the bound is 2.5 eps relative, not 2: each wedge term is",
    "  within 1.5 ulp, the sum of squares and square root add about 1 ulp to |a ^ b|, and atan2",
    "  another 0.5 to 1; long runs (20,000 cases per band) reach 2.12 eps.",
    "- from_euler, f64 (scalar and batch): the bound is 2.5 eps, not 2 (2.43 eps with EULER_N=300,",
    "  7,200 cases per band; under 2 in the default bands). Why: each component is a sum of two",
    "  products of three half-angle sines or cosines, i.e. three sin/cos roundings (0.5 ulp each),",
    "  two product roundings and one sum, about 3 ulp of a component in the worst case, with no",
    "  wider type to absorb them (f32 works in f64 and stays near 0.7 eps). Compensated products",
    "  would meet 2 eps at about twice the cost.",
    "- Matrices that pass as rotations but are not exactly orthogonal (drift, noise within the",
    "  tolerance 1e-12 in f64, 1e-5 in f32): from_matrix is O(noise) from their nearest rotation (up",
    "  to 2,000 eps measured at 1e-12), so the checked conversion (`batch::matrix_to_quat_checked`)",
    "  uses from_matrix_refined, one power step more, within 2.5 eps of the nearest rotation (row",
    "  `from_matrix_refined vs nearest rotation`). On exact rotations that step costs a little",
    "  accuracy (2.2 eps in long runs, hence 2.5), so from_matrix itself keeps the plain column.",
    "- align (Horn se3, Umeyama sim3, yaw) on noise-free data is measured in units of the data's",
    "  own rounding against its extent, u = eps max|coordinate| / extent, times the conditioning",
    "  k = 1 + l1/l2 of the source scatter (its two largest eigenvalues): a cloud far from the origin",
    "  carries that rounding in its input, which no method removes; the sums are shifted by the first",
    "  pair and compensated, so the fit adds no error of the offset's size (band offset 1e3 x extent).",
    "  Translation is measured against eps times the largest of |dst|, |t| and s |src|, same units.",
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
    # The batch rows name the SIMD path they ran on; the CPU decides which paths exist.
    paths = sorted({m for op, _ in table for m in re.findall(r"\[([^\]]+)\]", op)})
    lines = [
        "# quat-core accuracy",
        "",
        "Maximum error of each operation per input band, in units of the machine epsilon of the type",
        "(f32: 1.19e-7, f64: 2.22e-16), against a 192-bit reference computed from the same rounded",
        "inputs. Rotation results are measured as the angle of the relative rotation; other metrics are",
        "named in the operation column. Every row is also an assertion: the tests fail above the bound.",
        "",
        f"Produced by `python3 scripts/accuracy_table.py`, which runs `{' '.join(CMD)}`",
        f"({datetime.date.today().isoformat()}, {platform.machine()}; batch paths this CPU ran: "
        f"{', '.join(paths) or 'none'}).",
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
