"""Parquet logs: columns, the conventions in the metadata, exact round trips through the CLI."""

import json

import numpy as np
import pytest

pa = pytest.importorskip("pyarrow")
import pyarrow.parquet as pq  # noqa: E402

import quatkit.io as qio  # noqa: E402
from quatkit.cli import main  # noqa: E402


def run(*argv):
    return main([str(a) for a in argv])


def _log(n=50, seed=1):
    rng = np.random.default_rng(seed)
    t = 1_600_000_000_123_456_789 + np.cumsum(rng.integers(1, 10**7, n))
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return qio.Log(t=t.astype(np.int64), q=q, p=rng.normal(size=(n, 3)))


def test_api_round_trip_and_columns(tmp_path):
    log = _log()
    path = tmp_path / "a.parquet"
    assert qio.write_parquet(path, log, order="xyzw", frames="ENU/FLU") == len(log)
    table = pq.read_table(path)
    assert table.column_names == ["t", "px", "py", "pz", "qx", "qy", "qz", "qw"]
    assert table.schema.field("t").type == pa.int64()
    meta = json.loads(table.schema.metadata[b"quatkit"])
    assert meta == {
        "repr": "quat:xyzw",
        "convention": "hamilton",
        "direction": "body->world",
        "frames": "ENU/FLU",
        "time": "int64 ns",
    }
    back = qio.read_parquet(path)
    assert np.array_equal(back.t, log.t) and np.array_equal(back.q, log.q)
    assert np.array_equal(back.p, log.p)


def _euroc_to_parquet(tmp_path, *options):
    """`_log()` written as EuRoC, then converted by the CLI to Parquet with `options`."""
    log = _log()
    src = tmp_path / "in.csv"
    qio.write(str(src), "euroc", log)
    pqf = tmp_path / "out.parquet"
    assert run("convert", src, "--from", "euroc", "--to", "parquet", *options, "-o", pqf, "-q") == 0
    return log, src, pqf


def test_cli_round_trip_exact(tmp_path):
    _, src, pqf = _euroc_to_parquet(tmp_path, "--out-order", "xyzw")
    again = tmp_path / "again.csv"
    assert run("convert", pqf, "--to", "euroc", "-o", again, "-q") == 0
    assert again.read_bytes() == src.read_bytes()


def test_conventions_are_read_back(tmp_path):
    log, src, jpl = _euroc_to_parquet(tmp_path, "--out-convention", "jpl")
    stored = qio.read_parquet(jpl).q
    assert np.array_equal(stored[:, 1:], -log.q[:, 1:])
    assert np.array_equal(stored[:, 0], log.q[:, 0])
    back = tmp_path / "back.csv"
    assert run("convert", jpl, "--to", "euroc", "-o", back, "-q") == 0
    assert back.read_bytes() == src.read_bytes()


@pytest.mark.parametrize(
    "rep", ["euler:ZYX:deg", "matrix", "rotvec", "mrp", "axis_angle", "axis_angle:deg"]
)
def test_other_representations(tmp_path, rep):
    log = _log()
    src = tmp_path / "in.csv"
    qio.write(str(src), "euroc", log)
    pqf = tmp_path / "r.parquet"
    base = ("convert", src, "--from", "euroc", "--repr", rep, "-q")
    assert run(*base, "--to", "parquet", "-o", pqf) == 0
    csv = tmp_path / "r.csv"
    assert run(*base, "--to", "csv", "--out-time-unit", "ns", "-o", csv) == 0
    table = pq.read_table(pqf)
    want = np.loadtxt(csv, delimiter=",", skiprows=1)
    names = table.column_names[4:]
    assert np.array_equal(np.stack([table.column(c).to_numpy() for c in names], 1), want[:, 1:])
    back = qio.read_parquet(pqf)
    d = np.abs(np.sum(back.q * log.q, axis=1))
    assert np.all(d > 1 - 1e-12)


def test_bad_parquet(tmp_path):
    bad = tmp_path / "bad.parquet"
    bad.write_bytes(b"PAR1 not really")
    with pytest.raises(qio.LogFormatError, match="bad.parquet"):
        qio.read_parquet(bad)
