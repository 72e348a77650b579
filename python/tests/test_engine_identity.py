"""The Rust engine writes, byte for byte, what the Python text engine of quatkit 0.1.0 wrote.

The expected files were made by data/engine/generate.py with that release's Python engine on the
bundled sample and a corpus with tiny and huge numbers, signed zeros, flips, duplicate and
out-of-order stamps, a PX4 reset, KITTI matrices and a phone CSV; every case names its policies,
which is what 0.1.0 required.
"""

import json
import os

import numpy as np
import pytest

import quatkit.io as qio
from quatkit.cli import main

HERE = os.path.join(os.path.dirname(__file__), "data", "engine")
CASES = json.load(open(os.path.join(HERE, "cases.json")))


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_same_bytes_as_the_python_engine(case, tmp_path):
    args = [a.format(data=HERE, sample=qio.sample_path()) for a in case["args"]]
    out = tmp_path / (case["name"] + ".out")
    args += ["-o", str(out), "--quiet"]
    files = [case["name"] + ".out"]
    if case.get("times"):
        args += ["--times-out", str(tmp_path / (case["name"] + ".times"))]
        files.append(case["name"] + ".times")
    assert main(["convert", *args]) == 0
    for name in files:
        want = open(os.path.join(HERE, "expected", name), "rb").read()
        got = (tmp_path / name).read_bytes()
        if "same_rotations" in case:
            same_rotations(got, want)
        else:
            assert got == want, f"{name}: first difference at byte {first_difference(got, want)}"


def first_difference(a: bytes, b: bytes) -> int:
    return next(i for i, (x, y) in enumerate(zip(a + b"~", b + b"~")) if x != y)


def same_rotations(got: bytes, want: bytes):
    """EuRoC rows: the same stamps and positions, rotations within 8 eps, norms 1 within 2 eps."""
    g, w = (
        np.array([line.split(",") for line in f.decode().splitlines()[1:]]) for f in (got, want)
    )
    assert g.shape == w.shape
    assert (g[:, :4] == w[:, :4]).all()
    qg, qw = g[:, 4:].astype(float), w[:, 4:].astype(float)
    qw = qw * np.where(np.sum(qg * qw, axis=1) < 0, -1.0, 1.0)[:, None]
    angle = 4 * np.arctan2(np.linalg.norm(qg - qw, axis=1), np.linalg.norm(qg + qw, axis=1))
    assert angle.max() <= 8 * np.finfo(float).eps
    assert np.abs(np.linalg.norm(qg, axis=1) - 1).max() <= 2 * np.finfo(float).eps
