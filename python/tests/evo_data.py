"""evo's public test data (its sdist's ``test/data``), fetched at test time, never vendored.

evo is GPL-3, so its files are not copied into this repository: the source distribution of the
installed evo version is downloaded once with ``pip download`` into a cache folder
(``$QUATKIT_TEST_CACHE``, else ``~/.cache/quatkit-tests``) and its ``test/data`` extracted
there. The wheel does not ship that folder. ``QUATKIT_EVO_DATA=DIR`` names an existing copy
instead (an unpacked sdist's ``test/data``), for machines without network.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tarfile
from importlib import metadata

import pytest


def _cache() -> str:
    root = os.environ.get("QUATKIT_TEST_CACHE") or os.path.join(
        os.path.expanduser("~"), ".cache", "quatkit-tests"
    )
    os.makedirs(root, exist_ok=True)
    return root


def evo_version() -> str:
    """The installed evo's version; a skip, saying why, where evo is not installed."""
    try:
        return metadata.version("evo")
    except metadata.PackageNotFoundError:
        pytest.skip("evo (a test dependency, Python 3.11+) is not installed")


def data_dir() -> str:
    """The folder of evo's test data for the installed evo; downloaded on first use."""
    given = os.environ.get("QUATKIT_EVO_DATA")
    if given:
        return given
    version = evo_version()
    where = os.path.join(_cache(), f"evo-{version}")
    data = os.path.join(where, "test", "data")
    if os.path.isfile(os.path.join(data, "KITTI_00_gt.txt")):
        return data
    sdist = os.path.join(_cache(), f"evo-{version}.tar.gz")
    if not os.path.isfile(sdist):
        r = subprocess.run(
            [sys.executable, "-m", "pip", "download", "--no-binary", ":all:", "--no-deps"]
            + ["-q", "-d", _cache(), f"evo=={version}"],
            capture_output=True,
            text=True,
        )
        if r.returncode != 0 or not os.path.isfile(sdist):
            pytest.skip(
                f"evo {version}'s sdist could not be downloaded (no network?); set "
                f"QUATKIT_EVO_DATA to its test/data: {r.stderr.strip()[-200:]}"
            )
    prefix = f"evo-{version}/test/data/"
    tmp = where + ".part"
    with tarfile.open(sdist) as tar:
        for m in tar.getmembers():
            if m.name.startswith(prefix) and m.isfile():
                m.name = m.name[len(f"evo-{version}/") :]
                tar.extract(m, tmp)
    os.replace(tmp, where)
    return data


def path(name: str) -> str:
    return os.path.join(data_dir(), name)
