#!/usr/bin/env python3
"""Checks one built quatkit wheel before it is shipped; exits non-zero naming the first failure.

Usage: python3 scripts/check_wheel.py WHEEL --tag PLATFORM_TAG [--auditwheel PATH]

- auditwheel finds the wheel consistent with PLATFORM_TAG (for example manylinux_2_17_x86_64:
  no symbol newer than glibc 2.17, no library outside the manylinux set). A musllinux wheel built
  with zig names musl's libc `libc.so`, which auditwheel on a glibc machine resolves to the host's
  linker script: there the check is that musl's libc is the only library needed (maturin's own
  audit, `--auditwheel check`, has already applied the musllinux_1_2 policy);
- the wheel is tagged cp39-abi3 (one wheel for every CPython from 3.9) and PLATFORM_TAG;
- the extension module is stripped (no ELF symbol table);
- the metadata carries the workspace version and the classifiers, and the bundled sample is in.
Runs with the python of scripts/wheels' tool venv: pyelftools comes with auditwheel.
"""

import argparse
import io
import re
import subprocess
import sys
import zipfile
from pathlib import Path

from elftools.elf.dynamic import DynamicSection
from elftools.elf.elffile import ELFFile

ROOT = Path(__file__).resolve().parent.parent


def workspace_version() -> str:
    text = (ROOT / "Cargo.toml").read_text()
    section = text.split("[workspace.package]", 1)[1]
    return re.search(r'^version\s*=\s*"([^"]+)"', section, re.MULTILINE).group(1)


def elf_facts(data: bytes):
    """(has a symbol table, i.e. not stripped; the DT_NEEDED libraries) of an ELF shared object."""
    elf = ELFFile(io.BytesIO(data))
    symtab = any(s.header.sh_type == "SHT_SYMTAB" for s in elf.iter_sections())
    needed = [t.needed for s in elf.iter_sections() if isinstance(s, DynamicSection)
              for t in s.iter_tags() if t.entry.d_tag == "DT_NEEDED"]
    return symtab, needed


def audit_tag(wheel: Path, auditwheel: str) -> str:
    run = subprocess.run([auditwheel, "show", str(wheel)], check=False, capture_output=True, text=True)
    text = " ".join(run.stdout.split())
    m = re.search(r'consistent with the following platform tag: "([^"]+)"', text)
    if run.returncode != 0 or not m:
        raise SystemExit(f"auditwheel show failed on {wheel.name}:\n{run.stdout}{run.stderr}")
    return m.group(1)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("wheel", type=Path)
    ap.add_argument("--tag", required=True, help="expected platform tag, e.g. manylinux_2_17_x86_64")
    ap.add_argument("--auditwheel", default="auditwheel")
    a = ap.parse_args()

    failures = []
    musl = a.tag.startswith("musllinux")
    found = a.tag if musl else audit_tag(a.wheel, a.auditwheel)
    if found != a.tag:
        failures.append(f"auditwheel: platform tag {found}, expected {a.tag}")

    with zipfile.ZipFile(a.wheel) as z:
        names = z.namelist()
        info = next(n for n in names if n.endswith(".dist-info/WHEEL"))
        tags = re.findall(r"^Tag: (\S+)$", z.read(info).decode(), re.MULTILINE)
        if f"cp39-abi3-{a.tag}" not in tags:
            failures.append(f"WHEEL tags {tags} lack cp39-abi3-{a.tag}")
        modules = [n for n in names if n.startswith("quatkit/_quatkit") and n.endswith(".so")]
        if modules != ["quatkit/_quatkit.abi3.so"]:
            failures.append(f"extension modules {modules}, expected quatkit/_quatkit.abi3.so")
        for m in modules:
            symtab, needed = elf_facts(z.read(m))
            if symtab:
                failures.append(f"{m} is not stripped")
            if musl and needed != ["libc.so"]:
                failures.append(f"{m} needs {needed}, expected musl's libc.so alone")
        meta = z.read(next(n for n in names if n.endswith(".dist-info/METADATA"))).decode()
        version = re.search(r"^Version: (\S+)$", meta, re.MULTILINE).group(1)
        if version != workspace_version():
            failures.append(f"version {version}, the workspace says {workspace_version()}")
        if "Classifier: " not in meta:
            failures.append("no classifiers in METADATA")
        if "quatkit/data/sample.tum" not in names:
            failures.append("the bundled sample log is missing")

    size = a.wheel.stat().st_size / 1e6
    if failures:
        print(f"{a.wheel.name}: FAILED", *failures, sep="\n  ", file=sys.stderr)
        return 1
    how = "maturin's audit, needs libc.so only" if musl else "auditwheel"
    print(f"{a.wheel.name}: ok ({found} by {how}, abi3, stripped, {size:.1f} MB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
