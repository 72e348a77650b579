#!/usr/bin/env python3
"""Checks one built quatkit wheel before it is shipped; exits non-zero naming every failure.

Usage: python3 scripts/check_wheel.py WHEEL --tag PLATFORM_TAG [--auditwheel PATH]

Every wheel:
- it is tagged cp39-abi3-PLATFORM_TAG (one wheel for every CPython from 3.9), its file name too;
- it holds one extension module, named for abi3 (``_quatkit.abi3.so`` on Linux and macOS,
  ``_quatkit.pyd`` on Windows), whose binary is of the tag's architecture, exports
  ``PyInit__quatkit``, is stripped, and links no libpython (abi3 modules take the symbols from
  the running interpreter; on Windows from ``python3.dll``, never a versioned ``python3X.dll``);
- the metadata carries the workspace version and the classifiers, and the bundled sample is in.

Per platform:
- manylinux: auditwheel finds the wheel consistent with PLATFORM_TAG (no symbol newer than glibc
  2.17, no library outside the manylinux set);
- musllinux: musl's ``libc.so`` is the only library needed (a wheel built with zig names it so, and
  auditwheel on a glibc machine would resolve it to the host's linker script; maturin's own audit
  has applied the musllinux_1_2 policy);
- macOS: a thin Mach-O of the tag's architecture whose minimum macOS version (LC_BUILD_VERSION or
  LC_VERSION_MIN_MACOSX) is the tag's, linking only the system's libraries (/usr/lib,
  /System/Library);
- Windows: a PE32+ DLL for AMD64 importing only python3.dll and Windows' own DLLs.
Runs with the python of scripts/wheels' tool venv: pyelftools comes with auditwheel, lief is
installed there.
"""

from __future__ import annotations

import argparse
import io
import re
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EXPORT = "PyInit__quatkit"
ELF_MACHINES = {"x86_64": "EM_X86_64", "aarch64": "EM_AARCH64"}
# Windows' own DLLs a Rust cdylib of the windows-gnu target may import (the C runtime msvcrt.dll
# ships with every Windows since XP), and the stable-ABI Python DLL.
WINDOWS_DLLS = {
    "python3.dll",
    "kernel32.dll",
    "ntdll.dll",
    "msvcrt.dll",
    "advapi32.dll",
    "bcrypt.dll",
    "bcryptprimitives.dll",
    "userenv.dll",
    "ws2_32.dll",
    "shell32.dll",
    "ole32.dll",
    "synchronization.dll",
}


def workspace_version() -> str:
    text = (ROOT / "Cargo.toml").read_text()
    section = text.split("[workspace.package]", 1)[1]
    return re.search(r'^version\s*=\s*"([^"]+)"', section, re.MULTILINE).group(1)


def audit_tag(wheel: Path, auditwheel: str) -> str:
    run = subprocess.run(
        [auditwheel, "show", str(wheel)], check=False, capture_output=True, text=True
    )
    text = " ".join(run.stdout.split())
    m = re.search(r'consistent with the following platform tag: "([^"]+)"', text)
    if run.returncode != 0 or not m:
        raise SystemExit(f"auditwheel show failed on {wheel.name}:\n{run.stdout}{run.stderr}")
    return m.group(1)


def check_elf(data: bytes, tag: str) -> list:
    from elftools.elf.dynamic import DynamicSection
    from elftools.elf.elffile import ELFFile
    from elftools.elf.sections import SymbolTableSection

    failures = []
    elf = ELFFile(io.BytesIO(data))
    arch = "aarch64" if tag.endswith("aarch64") else "x86_64"
    if elf.header.e_machine != ELF_MACHINES[arch]:
        failures.append(f"ELF machine {elf.header.e_machine}, expected {arch}")
    if any(s.header.sh_type == "SHT_SYMTAB" for s in elf.iter_sections()):
        failures.append("not stripped (an ELF symbol table)")
    dynsym = elf.get_section_by_name(".dynsym")
    exported = (
        {s.name for s in dynsym.iter_symbols() if s["st_shndx"] != "SHN_UNDEF"}
        if isinstance(dynsym, SymbolTableSection)
        else set()
    )
    if EXPORT not in exported:
        failures.append(f"{EXPORT} is not exported")
    needed = [
        t.needed
        for s in elf.iter_sections()
        if isinstance(s, DynamicSection)
        for t in s.iter_tags()
        if t.entry.d_tag == "DT_NEEDED"
    ]
    if any(n.startswith("libpython") for n in needed):
        failures.append(f"links libpython ({needed})")
    if tag.startswith("musllinux") and needed != ["libc.so"]:
        failures.append(f"needs {needed}, expected musl's libc.so alone")
    return failures


def check_macho(data: bytes, tag: str) -> list:
    import lief

    failures = []
    fat = lief.MachO.parse(list(data))
    if fat is None or fat.size != 1:
        return [f"not a thin Mach-O ({0 if fat is None else fat.size} architectures)"]
    binary = fat.at(0)
    m = re.fullmatch(r"macosx_(\d+)_(\d+)_(x86_64|arm64)", tag)
    major, minor, arch = int(m.group(1)), int(m.group(2)), m.group(3)
    cpu = {"x86_64": lief.MachO.Header.CPU_TYPE.X86_64, "arm64": lief.MachO.Header.CPU_TYPE.ARM64}
    if binary.header.cpu_type != cpu[arch]:
        failures.append(f"Mach-O for {binary.header.cpu_type}, expected {arch}")
    if binary.header.file_type != lief.MachO.Header.FILE_TYPE.BUNDLE and (
        binary.header.file_type != lief.MachO.Header.FILE_TYPE.DYLIB
    ):
        failures.append(f"Mach-O file type {binary.header.file_type}, expected a dylib or bundle")
    exported = {s.name for s in binary.exported_symbols}
    if "_" + EXPORT not in exported:
        failures.append(f"{EXPORT} is not exported")
    if binary.has_build_version:
        minos = binary.build_version.minos
    elif binary.has_version_min:
        minos = binary.version_min.version
    else:
        minos = None
    if minos is None or (minos[0], minos[1]) != (major, minor):
        failures.append(f"minimum macOS {minos}, the tag says {major}.{minor}")
    # lief lists the module's own install name (LC_ID_DYLIB, "@rpath/quatkit._quatkit...") among
    # the libraries; it is not a dependency.
    libraries = [lib.name for lib in binary.libraries if not lib.name.startswith("@rpath/quatkit.")]
    foreign = [n for n in libraries if not n.startswith(("/usr/lib/", "/System/Library/"))]
    if foreign or any("python" in n.lower() for n in libraries):
        failures.append(f"links {libraries}: only the system's libraries may be linked")
    if any(s.name.startswith("ltmp") or s.name.startswith("l_") for s in binary.symbols):
        failures.append("not stripped (local symbols)")
    return failures


def check_pe(data: bytes) -> list:
    import lief

    failures = []
    binary = lief.PE.parse(list(data))
    if binary is None:
        return ["not a PE file"]
    if binary.header.machine != lief.PE.Header.MACHINE_TYPES.AMD64:
        failures.append(f"PE machine {binary.header.machine}, expected AMD64")
    if not binary.header.has_characteristic(lief.PE.Header.CHARACTERISTICS.DLL):
        failures.append("the PE file is not a DLL")
    if binary.header.numberof_symbols != 0:
        failures.append(f"not stripped ({binary.header.numberof_symbols} COFF symbols)")
    exported = {f.name for f in binary.exported_functions}
    if EXPORT not in exported:
        failures.append(f"{EXPORT} is not exported")
    imports = sorted(i.name.lower() for i in binary.imports)
    if "python3.dll" not in imports:
        failures.append(f"imports {imports}: no python3.dll (the stable ABI's DLL)")
    other = [
        n for n in imports if n not in WINDOWS_DLLS and not n.startswith(("api-ms-win-", "ext-ms-"))
    ]
    if other:
        failures.append(f"imports {other} beyond python3.dll and Windows' own DLLs")
    return failures


def main() -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("wheel", type=Path)
    ap.add_argument(
        "--tag", required=True, help="expected platform tag, e.g. manylinux_2_17_x86_64"
    )
    ap.add_argument("--auditwheel", default="auditwheel")
    a = ap.parse_args()

    failures = []
    linux, windows = "linux" in a.tag, a.tag.startswith("win")
    how = "auditwheel"
    if a.tag.startswith("manylinux"):
        found = audit_tag(a.wheel, a.auditwheel)
        if found != a.tag:
            failures.append(f"auditwheel: platform tag {found}, expected {a.tag}")
    elif a.tag.startswith("musllinux"):
        how = "maturin's audit, needs libc.so only"
    elif windows:
        how = "PE: AMD64, python3.dll and Windows' DLLs"
    else:
        how = "Mach-O: architecture, minimum macOS, system libraries"
    if not a.wheel.name.endswith(f"-cp39-abi3-{a.tag}.whl") and f".{a.tag}." not in a.wheel.name:
        failures.append(f"file name {a.wheel.name} lacks cp39-abi3 and {a.tag}")

    with zipfile.ZipFile(a.wheel) as z:
        names = z.namelist()
        info = next(n for n in names if n.endswith(".dist-info/WHEEL"))
        tags = re.findall(r"^Tag: (\S+)$", z.read(info).decode(), re.MULTILINE)
        if f"cp39-abi3-{a.tag}" not in tags:
            failures.append(f"WHEEL tags {tags} lack cp39-abi3-{a.tag}")
        expected = "quatkit/_quatkit.pyd" if windows else "quatkit/_quatkit.abi3.so"
        modules = [n for n in names if n.startswith("quatkit/_quatkit") and not n.endswith(".pyi")]
        if modules != [expected]:
            failures.append(f"extension modules {modules}, expected {expected}")
        for m in modules:
            data = z.read(m)
            if linux:
                failures += [f"{m}: {f}" for f in check_elf(data, a.tag)]
            elif windows:
                failures += [f"{m}: {f}" for f in check_pe(data)]
            else:
                failures += [f"{m}: {f}" for f in check_macho(data, a.tag)]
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
    print(
        f"{a.wheel.name}: ok ({a.tag} by {how}; abi3, {EXPORT} exported, stripped, {size:.1f} MB)"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
