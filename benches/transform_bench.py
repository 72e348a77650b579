"""quatkit.transform.Rotation beside scipy.spatial.transform.Rotation: every method at N = 1, 1e3
and 1e6 rotations, in one run, with the memory floor (a copy of the same bytes). Writes its
section of benches/PYTHON_RESULTS.md (between the marker lines of ``report.py``; the rest is
kept, and python_bench.py keeps the section).

    python benches/transform_bench.py [--quick] [--out benches/PYTHON_RESULTS.md]

* The same float64 inputs for both (uniform random rotations); Rotation objects are built
  outside the timing where the method is called on one; each call allocates its result.
* Figures are medians of repeats: microseconds per call at N = 1, nanoseconds per rotation at
  N = 1e3 and 1e6. quatkit runs on all cores from 65536 rows (as by default); its 1-thread time
  at 1e6 is given too.
* The floor is ``np.copyto`` of an array as large as the method's input and output together
  (the bytes it must read and write), preallocated: no method can beat it by much.
* Targets (at N = 1e6 unless said): from_euler, from_matrix and multiply at least 30x scipy; 10x
  wherever scipy spends over 50 ns per rotation; elsewhere within 1.5x of the floor; every call
  on a single rotation 2 us or less.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys

import numpy as np
import report
import scipy
from python_bench import med_time as med
from scipy.spatial.transform import Rotation as SR
from scipy.spatial.transform import Slerp as SSlerp

import quatkit as qk
from quatkit.transform import Rotation as QR
from quatkit.transform import Slerp as QSlerp

SIZES = (1, 1000, 1_000_000)


def data(n: int) -> dict:
    rng = np.random.default_rng(n)
    r = SR.random(n, rng=rng)
    one = n == 1
    pick = (lambda a: np.ascontiguousarray(a[0])) if one else (lambda a: a)
    d = dict(
        q=pick(r.as_quat()),
        p=pick(SR.random(n, rng=rng).as_quat()),
        m=pick(r.as_matrix()),
        e=pick(r.as_euler("ZYX")),
        v=pick(r.as_rotvec()),
        mrp=pick(r.as_mrp()),
        vec=pick(rng.normal(size=(n, 3))),
        w=rng.uniform(0.5, 1.5, n),
    )
    d["times"] = np.arange(max(n, 2), dtype=float)
    d["keys"] = SR.random(max(n, 2), rng=rng).as_quat()
    d["at"] = np.sort(rng.uniform(0, max(n, 2) - 1, n))
    return d


def cases(d: dict):
    """(name, bytes moved per rotation, f(R, r, p, slerp), note)."""
    q, m, e, v, mrp, vec = d["q"], d["m"], d["e"], d["v"], d["mrp"], d["vec"]
    axes = np.eye(3)[[2, 1, 0]]
    return [
        ("from_quat", 64, lambda R, r, o, s: R.from_quat(q), ""),
        ("from_matrix", 104, lambda R, r, o, s: R.from_matrix(m), ""),
        ("from_rotvec", 56, lambda R, r, o, s: R.from_rotvec(v), ""),
        ("from_mrp", 56, lambda R, r, o, s: R.from_mrp(mrp), ""),
        ("from_euler ZYX", 56, lambda R, r, o, s: R.from_euler("ZYX", e), ""),
        ("from_davenport", 56, lambda R, r, o, s: R.from_davenport(axes, "e", e), ""),
        ("as_quat", 64, lambda R, r, o, s: r.as_quat(), ""),
        ("as_quat canonical", 64, lambda R, r, o, s: r.as_quat(canonical=True), ""),
        ("as_matrix", 104, lambda R, r, o, s: r.as_matrix(), ""),
        ("as_rotvec", 56, lambda R, r, o, s: r.as_rotvec(), ""),
        ("as_mrp", 56, lambda R, r, o, s: r.as_mrp(), ""),
        ("as_euler ZYX", 56, lambda R, r, o, s: r.as_euler("ZYX"), ""),
        ("as_davenport", 56, lambda R, r, o, s: r.as_davenport(axes, "e"), ""),
        ("multiply r * p", 96, lambda R, r, o, s: r * o, ""),
        ("apply", 80, lambda R, r, o, s: r.apply(vec), "one vector per rotation"),
        ("apply inverse", 80, lambda R, r, o, s: r.apply(vec, inverse=True), ""),
        ("inv", 64, lambda R, r, o, s: r.inv(), ""),
        ("pow 0.5", 64, lambda R, r, o, s: r**0.5, ""),
        ("magnitude", 40, lambda R, r, o, s: r.magnitude(), ""),
        ("approx_equal", 72, lambda R, r, o, s: r.approx_equal(o), ""),
        ("mean", 32, lambda R, r, o, s: r.mean(), "a (4,) result"),
        ("Slerp call", 40, lambda R, r, o, s: s(d["at"]), "prebuilt Slerp, sorted times"),
    ]


def fmt(x: float) -> str:
    return f"{x:.3g}" if x < 100 else f"{x:.0f}"


def run(quick: bool) -> list:
    rows = []
    for n in SIZES:
        d = data(n)
        objs = {}
        for name, R, S in (("qk", QR, QSlerp), ("scipy", SR, SSlerp)):
            objs[name] = (
                R,
                R.from_quat(d["q"]),
                R.from_quat(d["p"]),
                S(d["times"], R.from_quat(d["keys"])),
            )
        for name, nbytes, f, note in cases(d):
            if n == 1 and name in ("mean", "Slerp call"):
                continue
            t = {}
            for lib, args in objs.items():
                t[lib] = med(lambda f=f, args=args: f(*args), n, quick)
            t1 = None
            if n >= 65536:
                threads = qk.get_num_threads()
                qk.set_num_threads(1)
                t1 = med(lambda f=f, args=objs["qk"]: f(*args), n, quick)
                qk.set_num_threads(threads)
            src = np.ones(n * nbytes // 8)
            dst = np.empty_like(src)
            floor = med(lambda dst=dst, src=src: np.copyto(dst, src), n, quick)
            rows.append((name, n, t["qk"], t1, t["scipy"], floor, note))
            print(
                name,
                n,
                *(fmt(x * (1e6 if n == 1 else 1e9 / n)) for x in (t["qk"], t["scipy"])),
                file=sys.stderr,
            )
    return rows


def table(rows: list, load: tuple) -> str:
    out = [report.TRANSFORM_BEGIN, "", "## quatkit.transform.Rotation beside scipy's Rotation", ""]
    out.append(
        f"`python benches/transform_bench.py`: one run on {platform.machine()} "
        f"({os.cpu_count()} logical CPUs), Python {platform.python_version()}, numpy "
        f"{np.__version__}, scipy {scipy.__version__}, quatkit kernels on "
        f"`{qk._quatkit.simd_path()}`; load average before and after: "
        f"{load[0]:.2f} / {load[1]:.2f}. N = 1: microseconds per call; otherwise ns per rotation. "
        "`qk` on all threads (from 65536 rows), `qk 1t` on one; `floor`: a copy of the bytes the "
        "method reads and writes."
    )
    out += [
        "",
        "| method | N | qk | qk 1t | scipy | scipy / qk | floor | qk / floor | note |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name, n, tq, t1, ts, fl, note in rows:
        scale = 1e6 if n == 1 else 1e9 / n
        out.append(
            f"| {name} | {n:g} | {fmt(tq * scale)} | {'' if t1 is None else fmt(t1 * scale)} | "
            f"{fmt(ts * scale)} | {ts / tq:.1f}x | {'' if n == 1 else fmt(fl * scale)} | "
            f"{'' if n == 1 else f'{tq / fl:.2f}'} | {note} |"
        )
    out += ["", "Targets:", ""]
    big = [r for r in rows if r[1] == 1_000_000]
    for name, _, tq, _, ts, fl, _ in big:
        per = ts * 1e9 / 1_000_000
        if name.split()[0] in ("from_euler", "from_matrix", "multiply"):
            goal, ok = "30x scipy", ts / tq >= 30
        elif per > 50:
            goal, ok = "10x scipy", ts / tq >= 10
        else:
            goal, ok = "1.5x floor", tq / fl <= 1.5
        out.append(
            f"- {name} at 1e6: {goal}: {'met' if ok else 'NOT met'} "
            f"({ts / tq:.1f}x scipy, {tq / fl:.2f}x floor)"
        )
    single = [r for r in rows if r[1] == 1]
    slow = [f"{r[0]} {r[2] * 1e6:.2f} us" for r in single if r[2] * 1e6 > 2.0]
    out.append(
        "- single rotation 2 us or less: " + ("met" if not slow else "NOT met: " + ", ".join(slow))
    )
    out += ["", report.TRANSFORM_END]
    return "\n".join(out) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "PYTHON_RESULTS.md"))
    a = ap.parse_args()
    before = os.getloadavg()[0]
    rows = run(a.quick)
    section = table(rows, (before, os.getloadavg()[0]))
    report.write_with_section(a.out, report.read_text(a.out), section)


if __name__ == "__main__":
    main()
