"""quatkit beside scipy.spatial.transform.Rotation, numpy-quaternion and quaternionic (numba):
ns per element at
N = 1, 1e3 and 1e6, float64 and float32, quatkit on 1 thread and on all threads; medians over
repeats, all in one run. Writes benches/PYTHON_RESULTS.md.

    pip install ".[test,bench]"    # scipy, numpy-quaternion, quaternionic
    python benches/python_bench.py [--quick] [--out benches/PYTHON_RESULTS.md]

Conventions of the measurement:

* Inputs are prepared once per size (uniform random rotations, C-contiguous); every timed call
  allocates its output as a user's call would, unless the row says ``out=``.
* scipy's operations that need a ``Rotation`` object are timed with its construction
  (``from_quat``) when the quatkit call starts from a quaternion array, and without it where the
  row says "prebuilt" (as_euler, as_rotvec, Slerp evaluation: the stricter comparison).
* numpy-quaternion (``import quaternion``) works on its own dtype; the zero-copy view
  ``as_quat_array`` is made outside the timing. quaternionic (``import quaternionic``, numba
  kernels) works on its float64 ``quaternionic.array`` view, also made outside the timing, and
  is timed after a warm-up call (its JIT compilation excluded).
* float32: quatkit computes and returns float32; scipy computes in float64 (its rows at float32
  time it on the float32 input, conversion included); numpy-quaternion and quaternionic get a
  float64 copy made outside the timing.
* The load average is read before and after the run and printed in the header: the machine may
  be shared, and a load above the CPU count slows every column.
* Below 65536 rows quatkit runs on the calling thread whatever the thread setting, so "all
  threads" is only measured at N = 1e6.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import statistics
import sys
import timeit

import numpy as np
import scipy
from scipy.spatial.transform import Rotation, Slerp

import quatkit as qk
import report
from report import cpu_model, figure

try:
    import quaternion as npq
except ImportError:  # pragma: no cover
    npq = None
try:
    import quaternionic as qn
except ImportError:  # pragma: no cover
    qn = None

SIZES = (1, 1000, 1_000_000)


def counts(n: int, quick: bool):
    """(calls per repeat, repeats) for a call on n rows."""
    if n == 1:
        return (2000, 5) if quick else (20000, 7)
    if n <= 1000:
        return (50, 5) if quick else (300, 7)
    return 1, (3 if quick else 5)


def med_time(f, n: int, quick: bool) -> float:
    """Median seconds per call of f()."""
    return med_times({"f": f}, n, quick)["f"]


def med_times(fs, n: int, quick: bool):
    """{name: median seconds per call} of the functions fs ({name: f}), their repeats
    alternating (one repeat of each in turn), so that a slow spell of a shared machine falls on
    every column of a row alike rather than on one."""
    number, repeat = counts(n, quick)
    for f in fs.values():
        f()  # warm up (page faults of the first allocation, thread pool start, JIT)
    ts = {k: [] for k in fs}
    for _ in range(repeat):
        for k, f in fs.items():
            ts[k].append(timeit.timeit(f, number=number))
    return {k: statistics.median(v) / number for k, v in ts.items()}


def inputs(n: int, dt):
    rng = np.random.default_rng(n)
    r = Rotation.random(n, rng=rng)
    q_xyzw = r.as_quat()
    q = np.ascontiguousarray(np.roll(q_xyzw, 1, axis=-1)).astype(dt)  # wxyz
    p = np.ascontiguousarray(np.roll(Rotation.random(n, rng=rng).as_quat(), 1, axis=-1)).astype(dt)
    m = r.as_matrix().astype(dt)
    e = r.as_euler("ZYX").astype(dt)
    v = r.as_rotvec().astype(dt)
    t = rng.uniform(0, 1, n).astype(dt)
    times = np.cumsum(rng.uniform(0.5, 1.5, n))
    new_times = np.sort(rng.uniform(times[0], times[-1], n))
    # A series with random sign flips (for unflip).
    series = q * np.where(rng.uniform(size=(n, 1)) < 0.5, -1, 1).astype(dt)
    if n == 1:
        one = lambda a: np.ascontiguousarray(a[0])  # noqa: E731  single rotation, shape (4,)
        return dict(
            q=one(q),
            p=one(p),
            m=one(m),
            e=one(e),
            v=one(v),
            t=float(t[0]),
            q2=q,
            p2=p,
            m2=m,
            e2=e,
            v2=v,
            t2=t,
            times=times,
            new_times=new_times,
            series=series,
        )
    # The small steps of a real log: keys a random walk (about 0.035 rad per step), and partners
    # about 0.05 rad from q (the batch slerp's small-angle path).
    walk = qk.from_euler(np.cumsum(rng.normal(0, 0.02, (n, 3)), axis=0), "ZYX").astype(dt)
    near = qk.multiply(q, qk.from_rotvec(rng.normal(0, 0.03, (n, 3)).astype(dt)))
    return dict(
        q=q,
        p=p,
        m=m,
        e=e,
        v=v,
        t=t,
        times=times,
        new_times=new_times,
        series=series,
        walk=walk,
        near=near,
    )


def cases(d, n, dt):
    """(name, quatkit fn, scipy fn or None, npq fn or None, note)."""
    q, p, m, e, v, t = d["q"], d["p"], d["m"], d["e"], d["v"], d["t"]
    # Batch forms (scipy's constructors at N = 1 still take (4,)/(3,3)).
    qx = np.roll(q, -1, axis=-1)
    px = np.roll(p, -1, axis=-1)
    r = Rotation.from_quat(qx)
    rp = Rotation.from_quat(px)
    out_m = np.empty(q.shape[:-1] + (3, 3), dt)
    c = []
    c.append(
        (
            "as_matrix",
            lambda: qk.as_matrix(q),
            lambda: Rotation.from_quat(qx).as_matrix(),
            None,
            "scipy: from_quat + as_matrix",
        )
    )
    c.append(
        ("as_matrix out=", lambda: qk.as_matrix(q, out=out_m), None, None, "preallocated output")
    )
    c.append(
        (
            "from_matrix (validated)",
            lambda: qk.from_matrix(m),
            lambda: Rotation.from_matrix(m),
            None,
            "quatkit: orthogonality + det test per row; scipy: its default checks/orthogonalisation",
        )
    )
    c.append(
        (
            "from_euler ZYX",
            lambda: qk.from_euler(e, "ZYX"),
            lambda: Rotation.from_euler("ZYX", e),
            None,
            "",
        )
    )
    c.append(
        (
            "as_euler ZYX",
            lambda: qk.as_euler(q, "ZYX", return_gimbal=True),
            lambda: r.as_euler("ZYX"),
            None,
            "scipy prebuilt Rotation",
        )
    )
    c.append(
        ("multiply", lambda: qk.multiply(p, q), lambda: rp * r, None, "scipy: prebuilt r1 * r2")
    )
    c.append(
        ("rotate (N x N)", lambda: qk.rotate(q, v), lambda: r.apply(v), None, "scipy prebuilt")
    )
    c.append(("as_rotvec", lambda: qk.as_rotvec(q), lambda: r.as_rotvec(), None, "scipy prebuilt"))
    c.append(("from_rotvec", lambda: qk.from_rotvec(v), lambda: Rotation.from_rotvec(v), None, ""))
    c.append(("as_mrp", lambda: qk.as_mrp(q), lambda: r.as_mrp(), None, "scipy prebuilt"))
    if npq is not None and n > 1:
        qa, pa = npq.as_quat_array(q.astype(np.float64)), npq.as_quat_array(p.astype(np.float64))
        c[0] = c[0][:3] + (lambda: npq.as_rotation_matrix(qa), c[0][4])
        c[2] = c[2][:3] + (lambda: npq.from_rotation_matrix(m, nonorthogonal=False), c[2][4])
        c[5] = c[5][:3] + (lambda: pa * qa, c[5][4])
        c[7] = c[7][:3] + (lambda: npq.as_rotation_vector(qa), c[7][4])
        c[8] = c[8][:3] + (lambda: npq.from_rotation_vector(v), c[8][4])
    if n > 1:
        s0, s1 = Rotation.from_quat(qx), Rotation.from_quat(px)  # noqa: F841
        c.append(
            (
                "slerp (pairwise, per-row t)",
                lambda: qk.slerp(p, q, t),
                None,
                (lambda: np.slerp_vectorized(pa, qa, t)) if npq is not None else None,
                "",
            )
        )
        times, new_times = d["times"], d["new_times"]
        sl = Slerp(times, r)
        c.append(
            (
                "resample (N keys, N times)",
                lambda: qk.resample(times, q, new_times),
                lambda: sl(new_times),
                None,
                "scipy: prebuilt Slerp, evaluation only",
            )
        )
        c.append(
            (
                "resample vs Slerp build+eval",
                lambda: qk.resample(times, q, new_times),
                lambda: Slerp(times, r)(new_times),
                None,
                "scipy: Slerp(times, r)(new_times)",
            )
        )
        near, walk = d["near"], d["walk"]
        c.append(
            (
                "slerp (pairwise, pairs ~0.05 rad apart)",
                lambda: qk.slerp(q, near, t),
                None,
                None,
                "not a target row: the pairs of a smooth log",
            )
        )
        sw = Slerp(times, Rotation.from_quat(np.roll(walk.astype(np.float64), -1, axis=-1)))
        c.append(
            (
                "resample (smooth log keys)",
                lambda: qk.resample(times, walk, new_times),
                lambda: sw(new_times),
                None,
                "not a target row: keys a random walk of ~0.035 rad steps; scipy prebuilt",
            )
        )
        series = d["series"]
        sa = npq.as_quat_array(series.astype(np.float64)) if npq is not None else None
        c.append(
            (
                "unflip",
                lambda: qk.unflip(series),
                None,
                (lambda: npq.unflip_rotors(sa)) if npq is not None else None,
                "",
            )
        )
        c.append(("mean", lambda: qk.mean(q), lambda: r.mean(), None, "scipy prebuilt"))
    else:
        c.append(
            (
                "slerp (one pair, scalar t)",
                lambda: qk.slerp(p, q, t),
                lambda: Slerp([0.0, 1.0], Rotation.from_quat(np.stack([px, qx])))(t),
                None,
                "scipy: Slerp of two keys",
            )
        )
    return c


def quaternionic_cases(d, n):
    """{operation name: quaternionic fn} for the operations quaternionic has in the same
    convention (its Euler angles are zyz only, so none), on float64 views made here."""
    if qn is None:
        return {}
    f64 = lambda a: np.ascontiguousarray(a, dtype=np.float64)  # noqa: E731
    qa, pa = qn.array(f64(d["q"])), qn.array(f64(d["p"]))
    m, v = f64(d["m"]), f64(d["v"])
    t = d["t"] if n == 1 else f64(d["t"])
    c = {
        "as_matrix": lambda: qa.to_rotation_matrix,
        "from_matrix (validated)": lambda: qn.array.from_rotation_matrix(m, nonorthogonal=False),
        "multiply": lambda: pa * qa,
        "as_rotvec": lambda: qa.to_axis_angle,
        "from_rotvec": lambda: qn.array.from_axis_angle(v),
    }
    if n > 1:
        sa = qn.array(f64(d["series"]))
        c["slerp (pairwise, per-row t)"] = lambda: qn.slerp(pa, qa, t)
        na = qn.array(f64(d["near"]))
        c["slerp (pairwise, pairs ~0.05 rad apart)"] = lambda: qn.slerp(qa, na, t)
        c["unflip"] = lambda: qn.unflip_rotors(sa)
    else:
        c["slerp (one pair, scalar t)"] = lambda: qn.slerp(pa, qa, t)
    return c


def fmt(x):
    return figure(x, "–")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "PYTHON_RESULTS.md"))
    args = ap.parse_args()
    all_threads = qk._quatkit.default_num_threads()
    load_before = os.getloadavg()
    res = {}  # (dtype, op) -> dict of columns
    notes = {}
    floor = {}
    for dt in (np.float64, np.float32):
        dn = np.dtype(dt).name
        for n in SIZES:
            d = inputs(n, dt)
            qnc = quaternionic_cases(d, n)
            for name, fq, fs, fn, note in cases(d, n, dt):
                notes[name] = note
                row = res.setdefault((dn, name), {})
                qk.set_num_threads(1)
                peers = {"scipy": fs, "npq": fn, "qn": qnc.get(name)}
                fns = {"qk1": fq} | {k: f for k, f in peers.items() if f is not None}
                for k, sec in med_times(fns, n, args.quick).items():
                    row[(n, k)] = sec / n * 1e9
                if n == SIZES[-1] and all_threads > 1:
                    qk.set_num_threads(0)
                    row[(n, "qkall")] = med_time(fq, n, args.quick) / n * 1e9
                    qk.set_num_threads(1)
                print(
                    f"{dn} N={n} {name}: "
                    + ", ".join(f"{k[1]} {fmt(v)}" for k, v in row.items() if k[0] == n),
                    flush=True,
                )
            if n == SIZES[-1]:
                src = np.empty((n, 3, 3), dt)
                src.fill(1)
                dst = np.empty_like(src)
                tcopy = med_time(lambda: np.copyto(dst, src), n, args.quick) / n * 1e9
                floor[dn] = tcopy
            del d
    qk.set_num_threads(0)
    load_after = os.getloadavg()

    # ------------------------------------------------------------------------------------------
    lines = []
    w = lines.append
    w("# quatkit Python benchmark results\n")
    w(f"- Date: {datetime.datetime.now().strftime('%Y-%m-%d %H:%M')}")
    w(
        f"- Machine: {cpu_model()}, {os.cpu_count()} logical CPUs, {platform.system()} {platform.release()}"
    )
    w(
        f"- Python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}, "
        f"numpy-quaternion {getattr(npq, '__version__', 'absent')}, "
        f"quaternionic {getattr(qn, '__version__', 'absent')}, quatkit {qk.__version__} "
        f"(kernels on `{qk._quatkit.simd_path()}`)"
    )
    w(f"- Command: `python benches/python_bench.py{' --quick' if args.quick else ''}`")
    cpus = os.cpu_count() or 1
    busy = max(load_before[0], load_after[0]) > cpus
    w(
        f"- Load average (1, 5, 15 min) before the run {', '.join(f'{x:.2f}' for x in load_before)}, "
        f"after {', '.join(f'{x:.2f}' for x in load_after)}, on {cpus} logical CPUs"
        + (
            ": **the load was above the CPU count (other jobs on the machine), so every column is "
            "slowed and noisier than on an idle machine; ratios from one run are fairer than the "
            "absolute figures.**"
            if busy
            else "."
        )
    )
    w(
        "- **One run on a 2-vCPU VM: figures vary by 10-20 % between runs.** Medians over repeats "
        "(N = 1: 7 x 20000 calls; N = 1e3: 7 x 300; N = 1e6: 5 single calls), the repeats of a "
        "row's implementations alternating (one of each in turn), so that a slow spell of the "
        "shared host falls on all of a row's columns, not on one; `qk all` is timed after them."
    )
    w("")
    w(
        "Figures: ns per element (N = 1: microseconds per call). `qk 1t` = quatkit on 1 thread, "
        f"`qk all` = on all {all_threads} threads (only at N = 1e6: smaller calls stay on one thread), "
        "`npq` = numpy-quaternion, `qn` = quaternionic (numba). Outputs freshly allocated on each "
        "call unless the row says `out=`; a fresh 72 MB output costs page faults (several ns/elem)."
        "\n"
    )
    for dn in ("float64", "float32"):
        w(f"## {dn}\n")
        if dn == "float32":
            w(
                "quatkit computes in float32 (Euler -> quat and the mean in float64 internally); scipy "
                "converts to float64 inside its timing; numpy-quaternion and quaternionic are timed "
                "on a float64 copy (so their float32 rows repeat their float64 work).\n"
            )
        w(
            "| operation | N=1 qk (µs) | N=1 scipy (µs) | N=1 qn (µs) | N=1e3 qk | N=1e3 scipy | "
            "N=1e3 npq | N=1e3 qn | N=1e6 qk 1t | N=1e6 qk all | N=1e6 scipy | N=1e6 npq | "
            "N=1e6 qn | note |"
        )
        w("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|")
        names = [k[1] for k in res if k[0] == dn]
        for name in names:
            row = res[(dn, name)]
            us = lambda k: row[k] / 1000 if k in row else None  # noqa: E731
            w(
                f"| {name} | {fmt(us((1, 'qk1')))} | {fmt(us((1, 'scipy')))} | {fmt(us((1, 'qn')))} | "
                f"{fmt(row.get((1000, 'qk1')))} | {fmt(row.get((1000, 'scipy')))} | "
                f"{fmt(row.get((1000, 'npq')))} | {fmt(row.get((1000, 'qn')))} | "
                f"{fmt(row.get((1_000_000, 'qk1')))} | "
                f"{fmt(row.get((1_000_000, 'qkall')))} | {fmt(row.get((1_000_000, 'scipy')))} | "
                f"{fmt(row.get((1_000_000, 'npq')))} | {fmt(row.get((1_000_000, 'qn')))} | "
                f"{notes.get(name, '')} |"
            )
        w("")
        w(
            f"numpy copy floor, {dn}: `np.copyto` of an (N, 3, 3) array at N = 1e6: "
            f"{fmt(floor[dn])} ns/elem.\n"
        )

    # ------------------------------------------------------------------------------------------
    w("## Targets: float64, one thread, N = 1e6, ratios from this run\n")
    r64 = {k[1]: v for k, v in res.items() if k[0] == "float64"}
    big = 1_000_000

    def ratio(name, key="scipy"):
        row = r64.get(name, {})
        a, b = row.get((big, "qk1")), row.get((big, key))
        return (b / a) if a and b else None

    w("| target | measured | met |")
    w("|---|---|---|")
    for label, name, need in [
        ("from_euler >= 30x scipy", "from_euler ZYX", 30),
        ("from_matrix (validated) >= 15x scipy", "from_matrix (validated)", 15),
        ("multiply >= 30x scipy", "multiply", 30),
        ("as_euler >= 8x scipy (prebuilt Rotation)", "as_euler ZYX", 8),
        (
            "resample >= 25x scipy Slerp (evaluation only, prebuilt)",
            "resample (N keys, N times)",
            25,
        ),
        ("resample >= 25x scipy Slerp (build + evaluation)", "resample vs Slerp build+eval", 25),
    ]:
        x = ratio(name)
        w(f"| {label} | {fmt(x)}x | {'met' if x is not None and x >= need else 'NOT met'} |")
    x = ratio("slerp (pairwise, per-row t)", "qn")
    w(
        f"| pairwise slerp >= 10x quaternionic.slerp | {fmt(x)}x | "
        f"{'met' if x is not None and x >= 10 else 'NOT met'} |"
    )
    # as_matrix vs the copy of the same bytes: it reads 32 B and writes 72 B per element; the
    # np.copyto of (N, 3, 3) moves 72 + 72 B, so the floor for 104 B is scaled by 104/144.
    cp = floor["float64"]
    same_bytes = cp * 104 / 144
    for label, name in [
        ("as_matrix (fresh output)", "as_matrix"),
        ("as_matrix out=", "as_matrix out="),
    ]:
        t = r64[name][(big, "qk1")]
        w(
            f"| {label} within 1.5x of a numpy copy of the same bytes | {fmt(t)} ns vs copy "
            f"{fmt(same_bytes)} ns (104 B read+written; np.copyto (N,3,3) {fmt(cp)} ns for 144 B): "
            f"{fmt(t / same_bytes)}x | {'met' if t <= 1.5 * same_bytes else 'NOT met'} |"
        )
    for dn in ("float64", "float32"):
        ones = [
            (name, row[(1, "qk1")])
            for (d, name), row in res.items()
            if d == dn and (1, "qk1") in row and "out=" not in name
        ]
        fast = [o for o in ones if not o[0].startswith("slerp")]
        worst = max(fast, key=lambda x: x[1])
        w(
            f"| {dn} single-rotation call < 1 µs (the {len(fast)} conversions and products) | "
            f"slowest {worst[0]} {worst[1] / 1000:.2f} µs, fastest "
            f"{min(o[1] for o in fast) / 1000:.2f} µs | {'met' if worst[1] < 1000 else 'NOT met'} |"
        )
        for name, t in ones:
            if name.startswith("slerp"):
                met = "met" if t < 1000 else "NOT met"
                w(f"| {dn} {name} < 1 µs | {t / 1000:.2f} µs | {met} |")
    w("")
    w(
        "Single calls: a C-contiguous float64 or float32 ndarray of one rotation (shape (4,), (3,) "
        "or (3, 3)), every argument of one dtype, goes straight to a compiled function (no broadcasting "
        "or dtype work, the GIL kept) and returns its dtype; a list, mixed dtypes or a strided input "
        "takes the general path (a few µs). Axis-angle has no fast path."
    )
    text = "\n".join(lines) + "\n"
    old = report.read_text(args.out)
    report.write_with_section(args.out, text, report.transform_section(old))
    interop = report.transform_section(old, report.INTEROP_BEGIN, report.INTEROP_END)
    if interop:
        marks = (report.INTEROP_BEGIN, report.INTEROP_END)
        report.write_with_section(args.out, report.read_text(args.out), interop, *marks)
    print(text)


if __name__ == "__main__":
    sys.exit(main())
