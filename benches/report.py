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


#: PYTHON_RESULTS.md is written by three scripts: python_bench.py writes the file, and
#: transform_bench.py and interop_bench.py their sections between these lines, which
#: python_bench.py keeps.
TRANSFORM_BEGIN = "<!-- quatkit.transform: begin (written by benches/transform_bench.py) -->"
TRANSFORM_END = "<!-- quatkit.transform: end -->"
INTEROP_BEGIN = "<!-- torch tensors: begin (written by benches/interop_bench.py) -->"
INTEROP_END = "<!-- torch tensors: end -->"


def transform_section(text: str, begin: str = TRANSFORM_BEGIN, end: str = TRANSFORM_END) -> str:
    """The section of a results file's text between ``begin`` and ``end`` (with its marker
    lines; the quatkit.transform section by default), or ""."""
    if begin in text and end in text:
        return text[text.index(begin) : text.index(end) + len(end)]
    return ""


def write_with_section(
    path: str, text: str, section: str, begin: str = TRANSFORM_BEGIN, end: str = TRANSFORM_END
) -> None:
    """Write ``text`` to ``path`` with ``section`` in place of its own section between ``begin``
    and ``end`` (at the end when it has none)."""
    old = transform_section(text, begin, end)
    if old:
        text = text.replace(old, section.rstrip("\n"))
    elif section:
        text = text.rstrip("\n") + "\n\n" + section
    with open(path, "w") as f:
        f.write(text.rstrip("\n") + "\n")


def read_text(path: str) -> str:
    try:
        with open(path) as f:
            return f.read()
    except FileNotFoundError:
        return ""
