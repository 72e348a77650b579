"""A Log as Arrow, polars and pandas tables: shared buffers, exact round trips, conventions kept."""

import json

import numpy as np
import pytest

pa = pytest.importorskip("pyarrow")
import pyarrow.parquet as pq  # noqa: E402

import quatkit.io as qio  # noqa: E402


def _log(n=50, seed=1, **kw):
    rng = np.random.default_rng(seed)
    t = 1_600_000_000_123_456_789 + np.cumsum(rng.integers(1, 10**7, n))
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return qio.Log(t=t.astype(np.int64), q=q, p=rng.normal(size=(n, 3)), **kw)


def _same(a, b):
    assert np.array_equal(a.t, b.t) and a.t.dtype == np.int64
    assert np.array_equal(a.q, b.q) and np.array_equal(a.p, b.p)


def _column_numpy(table, name, k=None):
    col = table.column(name).chunk(0)
    if k is None:
        return col.to_numpy()
    return col.flatten().to_numpy().reshape(-1, k)


def test_to_arrow_shares_every_buffer():
    log = _log()
    table = log.to_arrow()
    assert table.column_names == ["t", "q", "p"]
    assert table.schema.field("t").type == pa.int64()
    assert table.schema.field("q").type == pa.list_(pa.float64(), 4)
    for name, k in (("t", None), ("q", 4), ("p", 3)):
        assert np.shares_memory(_column_numpy(table, name, k), getattr(log, name)), name
    back = qio.from_arrow(table)
    _same(back, log)
    assert np.shares_memory(back.q, log.q) and np.shares_memory(back.t, log.t)


def test_the_shared_table_is_the_log_itself():
    """A write through the Log is seen in the table: the same memory, not a copy of it."""
    log = _log()
    table = log.to_arrow()
    log.q[3, 2] = 7.5
    assert _column_numpy(table, "q", 4)[3, 2] == 7.5


def test_metadata_is_the_parquet_writers(tmp_path):
    log = _log(meta={"convention": "jpl", "direction": "world->body", "frames": "ENU/FLU"})
    table = log.to_arrow()
    written = tmp_path / "w.parquet"
    qio.write_parquet(written, log, convention="jpl", direction="world->body", frames="ENU/FLU")
    assert json.loads(table.schema.metadata[b"quatkit"]) == json.loads(
        pq.read_schema(written).metadata[b"quatkit"]
    )
    assert log.to_arrow(flat=True).column_names == pq.read_table(written).column_names


@pytest.mark.parametrize("flat", [False, True])
def test_arrow_parquet_log_is_exact_with_conventions(tmp_path, flat):
    log = _log(meta={"convention": "jpl", "direction": "world->body", "frames": "NED/FRD"})
    path = tmp_path / "a.parquet"
    pq.write_table(log.to_arrow(flat=flat), path)
    back = qio.read_parquet(path)
    _same(back, log)
    assert back.meta["convention"] == "jpl" and back.meta["direction"] == "world->body"
    assert back.meta["frames"] == "NED/FRD"


def test_conventions_given_override_the_logs():
    table = _log(meta={"convention": "jpl"}).to_arrow(convention="hamilton", frames="ENU/FLU")
    meta = json.loads(table.schema.metadata[b"quatkit"])
    assert meta["convention"] == "hamilton" and meta["frames"] == "ENU/FLU"


def test_flat_layout_reads_in_other_representations():
    log = _log()
    table = log.to_arrow(flat=True)
    assert table.column_names == ["t", "px", "py", "pz", "qw", "qx", "qy", "qz"]
    assert np.shares_memory(_column_numpy(table, "t"), log.t)
    xyzw = pa.table(
        {"t": log.t, "qx": log.q[:, 1], "qy": log.q[:, 2], "qz": log.q[:, 3], "qw": log.q[:, 0]}
    ).replace_schema_metadata({b"quatkit": json.dumps({"repr": "quat:xyzw"}).encode()})
    assert np.array_equal(qio.from_arrow(xyzw).q, log.q)


def test_matrix_logs_and_resets_round_trip(tmp_path):
    rng = np.random.default_rng(3)
    R = np.linalg.qr(rng.normal(size=(20, 3, 3)))[0].reshape(20, 9)
    log = qio.Log(t=np.arange(20, dtype=np.int64), R=R, reset=np.arange(20) % 3)
    back = qio.from_arrow(log.to_arrow())
    assert back.q is None and np.array_equal(back.R, R) and np.array_equal(back.reset, log.reset)
    path = tmp_path / "r.parquet"
    pq.write_table(log.to_arrow(), path)
    q = qio.read_parquet(path).q
    assert np.allclose(np.abs(np.sum(q * qio.read_parquet(path).q, 1)), 1)
    import quatkit as qk

    assert np.allclose(qk.as_matrix(q).reshape(20, 9), R, atol=1e-12)


def test_timestamp_time_is_taken_as_int64():
    log = _log()
    table = log.to_arrow()
    ts = table.set_column(0, "t", table.column("t").cast(pa.timestamp("ns")))
    assert np.array_equal(qio.from_arrow(ts).t, log.t)
    us = table.set_column(0, "t", table.column("t").cast(pa.timestamp("us"), safe=False))
    with pytest.raises(qio.LogFormatError, match="the table: time must be in ns"):
        qio.from_arrow(us)


def test_bad_tables_are_one_line_errors():
    with pytest.raises(qio.LogFormatError, match="the table: no column t"):
        qio.from_arrow(pa.table({"x": [1]}))
    with pytest.raises(qio.LogFormatError, match="no column qw, qx, qy, qz"):
        qio.from_arrow(pa.table({"t": [1], "qa": [1.0]}))
    nulls = pa.table({"t": pa.array([1, None]), "q": _log(2).to_arrow().column("q")})
    with pytest.raises(qio.LogFormatError, match="1 nulls"):
        qio.from_arrow(nulls)
    with pytest.raises(ValueError, match="no rotation"):
        qio.Log(t=np.zeros(1, np.int64)).to_arrow()


def test_sliced_tables_read_their_own_rows():
    log = _log()
    back = qio.from_arrow(log.to_arrow().slice(10, 5))
    assert np.array_equal(back.q, log.q[10:15]) and np.shares_memory(back.q, log.q)


def test_polars_shares_buffers_and_round_trips():
    pl = pytest.importorskip("polars")
    log = _log(meta={"convention": "jpl", "direction": "world->body", "frames": None})
    df = log.to_polars()
    assert df.schema["t"] == pl.Int64 and df.schema["q"] == pl.Array(pl.Float64, 4)
    assert np.shares_memory(df["t"].to_numpy(), log.t)
    assert np.shares_memory(df["q"].to_numpy(), log.q)
    back = qio.from_polars(df, meta=log.meta)
    _same(back, log)
    assert back.meta["convention"] == "jpl"
    flat = log.to_polars(flat=True)
    assert flat.columns == ["t", "px", "py", "pz", "qw", "qx", "qy", "qz"]
    _same(qio.from_polars(flat), log)


def test_pandas_round_trip_keeps_the_conventions():
    pytest.importorskip("pandas")
    log = _log(meta={"convention": "jpl", "direction": "world->body", "frames": "ENU/FLU"})
    df = log.to_pandas()
    assert list(df.columns) == ["t", "px", "py", "pz", "qw", "qx", "qy", "qz"]
    assert df["t"].dtype == np.int64 and df.attrs["quatkit"]["convention"] == "jpl"
    back = qio.from_pandas(df)
    _same(back, log)
    assert back.meta["frames"] == "ENU/FLU"


def test_read_many_has_a_source_column(tmp_path):
    logs = [_log(30, seed=s) for s in range(3)]
    paths = []
    for k, log in enumerate(logs):
        paths.append(str(tmp_path / f"{k}.parquet"))
        qio.write_parquet(paths[-1], log)
    table = qio.read_many(paths)
    assert table.column_names == ["source", "t", "q", "p"]
    assert table.num_rows == 90 and table.column("q").num_chunks == 3
    assert table.column("source").to_pylist() == [p for p in paths for _ in range(30)]
    back = qio.from_arrow(table.filter(pa.compute.equal(table.column("source"), paths[1])))
    _same(back, logs[1])
    tum = tmp_path / "s.tum"
    qio.write(str(tum), "tum", logs[0])
    pytest.importorskip("polars")
    df = qio.read_many([paths[0], tum], kind="polars")
    # polars leaves the order of unique() open
    assert df.height == 60 and sorted(df["source"].unique().to_list()) == sorted(
        [paths[0], str(tum)]
    )


def test_read_many_refuses_mixed_conventions(tmp_path):
    a, b = tmp_path / "a.parquet", tmp_path / "b.parquet"
    qio.write_parquet(a, _log())
    qio.write_parquet(b, _log(), convention="jpl")
    with pytest.raises(ValueError, match=f"{b} has conventions"):
        qio.read_many([a, b])
