"""quatkit.transform on torch CPU tensors beside scipy's Rotation on the same tensors
(``SCIPY_ARRAY_API=1``), at N = 1e6: from_euler, apply and multiply, float64 and float32, tensors
in and out; and the numpy call on one rotation, the path the dispatch must not slow. Writes its
section of benches/PYTHON_RESULTS.md (between the marker lines of ``report.py``).

    pip install torch    # the CPU build is enough
    python benches/interop_bench.py [--quick] [--out benches/PYTHON_RESULTS.md]

* The same inputs for both, made once as torch tensors (uniform random rotations); Rotation
  objects for apply and multiply are built outside the timing; each call allocates its result,
  a tensor of the input's dtype for both (scipy on torch keeps float32 too).
* Medians of repeats alternating between the columns (``python_bench.med_times``): ns per
  rotation at 1e6 (quatkit on all cores, as by default), microseconds per call at N = 1.
"""

from __future__ import annotations

import argparse
import os
import platform

os.environ["SCIPY_ARRAY_API"] = "1"  # before scipy is imported: its Rotation then takes tensors

import numpy as np  # noqa: E402
import report  # noqa: E402
import scipy  # noqa: E402
import torch  # noqa: E402
from python_bench import med_times  # noqa: E402
from scipy.spatial.transform import Rotation as SR  # noqa: E402

import quatkit as qk  # noqa: E402
from quatkit.transform import Rotation as QR  # noqa: E402

N = 1_000_000


def rows(quick: bool):
    rng = np.random.default_rng(0)
    out = []
    for dt in (torch.float64, torch.float32):
        e = torch.asarray(rng.uniform(-3, 3, (N, 3)), dtype=dt)
        quat = SR.random(N, rng=1).as_quat()
        q = torch.asarray(quat, dtype=dt)
        v = torch.asarray(rng.normal(size=(N, 3)), dtype=dt)
        sa, qa = SR.from_quat(q), QR.from_quat(q)
        sb, qb = SR.from_quat(torch.flip(q, (0,))), QR.from_quat(torch.flip(q, (0,)))
        assert isinstance(qa.apply(v), torch.Tensor) and qa.apply(v).dtype == dt
        cases = {
            "from_euler ZYX": (
                lambda e=e: QR.from_euler("ZYX", e),
                lambda e=e: SR.from_euler("ZYX", e),
            ),
            "apply": (lambda r=qa, v=v: r.apply(v), lambda r=sa, v=v: r.apply(v)),
            "multiply": (lambda a=qa, b=qb: a * b, lambda a=sa, b=sb: a * b),
        }
        for name, (fq, fs) in cases.items():
            t = med_times({"qk": fq, "scipy": fs}, N, quick)
            out.append((name, str(dt).split(".")[-1], t["qk"] / N * 1e9, t["scipy"] / N * 1e9))
    return out


def single(quick: bool):
    e = np.array([0.1, 0.2, 0.3])
    q = np.array([1.0, 0.0, 0.0, 0.0])
    fs = {
        "Rotation.from_euler": lambda: QR.from_euler("ZYX", e),
        "Rotation.from_euler (no dispatch)": lambda: QR.from_euler.__wrapped__("ZYX", e),
        "qk.as_matrix": lambda: qk.as_matrix(q),
        "qk.as_matrix (no dispatch)": lambda: qk.as_matrix.__wrapped__(q),
    }
    t = med_times(fs, 1, quick)
    return [(k, v * 1e6) for k, v in t.items()]


def section(big, one, load) -> str:
    out = [report.INTEROP_BEGIN, "", "## torch tensors in and out", ""]
    out.append(
        f"`python benches/interop_bench.py`: one run on {platform.machine()} "
        f"({os.cpu_count()} logical CPUs), Python {platform.python_version()}, numpy "
        f"{np.__version__}, scipy {scipy.__version__} (SCIPY_ARRAY_API=1), torch "
        f"{torch.__version__}; load average before and after: {load[0]:.2f} / {load[1]:.2f}. "
        "N = 1e6 CPU tensors in, tensors of the same dtype out; ns per rotation."
    )
    out += ["", "| method | dtype | qk | scipy | scipy / qk |", "|---|---|---|---|---|"]
    for name, dt, q, s in big:
        out.append(f"| {name} | {dt} | {report.figure(q)} | {report.figure(s)} | {s / q:.1f}x |")
    out += [
        "",
        "The numpy path on one rotation (microseconds per call), with the dispatch wrapper and "
        "without it (the undecorated function, `__wrapped__`):",
        "",
        "| call | us |",
        "|---|---|",
    ]
    out += [f"| {k} | {report.figure(v)} |" for k, v in one]
    out += ["", report.INTEROP_END]
    return "\n".join(out) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "PYTHON_RESULTS.md"))
    a = ap.parse_args()
    before = os.getloadavg()[0]
    big, one = rows(a.quick), single(a.quick)
    text = section(big, one, (before, os.getloadavg()[0]))
    report.write_with_section(
        a.out, report.read_text(a.out), text, report.INTEROP_BEGIN, report.INTEROP_END
    )


if __name__ == "__main__":
    main()
