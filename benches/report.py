"""What the benchmark results files share: the machine they name, and how they print a figure
(standard library only)."""

from __future__ import annotations

import platform
from typing import Optional

#: The instruction-set flags the kernels' paths depend on, in the order the results list them.
SIMD_FLAGS = ("sse4_2", "avx2", "fma", "avx512f", "avx512vl", "avx512dq", "avx512bw")


def cpuinfo(field: str) -> Optional[str]:
    """The value of the first ``field`` line of /proc/cpuinfo; None without the file or the line."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith(field):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return None


def cpu_model() -> str:
    """The CPU's model name, else what ``platform`` knows of it."""
    return cpuinfo("model name") or platform.processor() or "unknown"


def simd_flags() -> str:
    """The flags of ``SIMD_FLAGS`` this CPU has, space-separated ("" when unknown)."""
    have = set((cpuinfo("flags") or "").split())
    return " ".join(x for x in SIMD_FLAGS if x in have)


def figure(x: Optional[float], missing: str = "n/a") -> str:
    """``x`` with three significant digits at most (none after the point from 100 on)."""
    if x is None:
        return missing
    if x >= 100:
        return f"{x:.0f}"
    if x >= 10:
        return f"{x:.1f}"
    return f"{x:.2f}"
