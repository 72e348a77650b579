"""The Rust engine writes, byte for byte, what the Python text engine of quatkit 0.1.0 wrote.

The expected files were made by data/engine/generate.py with that release's Python engine on the
bundled sample and a corpus with tiny and huge numbers, signed zeros, flips, duplicate and
out-of-order stamps, a PX4 reset, KITTI matrices and a phone CSV; every case names its policies,
which is what 0.1.0 required. Where quat-core's maths has changed since (each such case says why),
the times and positions stay byte for byte and the rotations agree within a few eps.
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
        if "numeric" in case:
            same_numbers(got, want, case["numeric"])
        else:
            assert got == want, f"{name}: first difference at byte {first_difference(got, want)}"


def first_difference(a: bytes, b: bytes) -> int:
    return next(i for i, (x, y) in enumerate(zip(a + b"~", b + b"~")) if x != y)


def same_numbers(got: bytes, want: bytes, how: dict):
    """Where the maths changed since 0.1.0 (``how["why"]``): the same header, the first
    ``how["exact"]`` columns byte for byte (times, positions), and the rest within a few eps:
    quaternion columns ``how["rotation"]`` as rotations (8 eps, the norm within 2 eps), or value
    columns ``how["values"]`` within 8 eps of ``max(how["scale"], |value|)``: the angles' bounds
    are absolute in radians, so an angle in degrees is compared at the scale of one radian."""
    eps = np.finfo(float).eps
    g, w = (f.decode().splitlines() for f in (got, want))
    assert g[0] == w[0] and len(g) == len(w)
    sep = "," if "," in w[1] else " "
    g, w = (np.array([line.split(sep) for line in rows[1:]]) for rows in (g, w))
    k = how["exact"]
    assert (g[:, :k] == w[:, :k]).all()
    if "rotation" in how:
        a, b = how["rotation"]
        qg, qw = g[:, a:b].astype(float), w[:, a:b].astype(float)
        qw = qw * np.where(np.sum(qg * qw, axis=1) < 0, -1.0, 1.0)[:, None]
        angle = 4 * np.arctan2(np.linalg.norm(qg - qw, axis=1), np.linalg.norm(qg + qw, axis=1))
        assert angle.max() <= 8 * eps
        # The norm of the expected row (1 for normalised output; interpolated rounded input is
        # not unit, and its norm must be kept too).
        ng, nw = np.linalg.norm(qg, axis=1), np.linalg.norm(qw, axis=1)
        assert np.abs(ng - nw).max() <= 2 * eps * nw.max()
    else:
        a, b = how["values"]
        vg, vw = g[:, a:b].astype(float), w[:, a:b].astype(float)
        scale = how.get("scale", 1.0)
        assert (np.abs(vg - vw) <= 8 * eps * np.maximum(scale, np.abs(vw))).all()
