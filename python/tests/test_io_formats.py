"""quatkit.io: exact parsing and formatting, every format, bad input (over the Rust quat-io)."""

import os

import numpy as np
import pytest
from ulog_samples import ULOGS

import quatkit.io as qio


def synth(n=1000, seed=0):
    rng = np.random.default_rng(seed)
    t = 1305031102_000_000_000 + np.cumsum(rng.integers(1, 10_000_000, n)).astype(np.int64)
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    p = rng.normal(size=(n, 3)) * 10.0 ** rng.integers(-8, 8, (n, 1))
    q[3] = [1.0, 0.0, -0.0, 5e-324]  # awkward floats survive too
    return t, q, p


def test_time_parse_exact():
    assert qio.parse_time_scalar("1305031102.175304", 9) == 1305031102175304000
    assert qio.parse_time_scalar("-0.5", 9) == -500000000
    assert qio.parse_time_scalar("1.036224e-01", 9) == 103622400
    assert qio.parse_time_scalar("1700000000123456789", 0) == 1700000000123456789
    with pytest.raises(ValueError):
        qio.parse_time_scalar("1.0000000001", 9)
    assert qio.format_time_scalar(1305031102175304000, 9) == "1305031102.175304"
    assert qio.format_time_scalar(-500000000, 9) == "-0.5"
    assert qio.format_time_scalar(7_000_000_000, 9) == "7"


def test_file_times_match_scalar_parse(tmp_path):
    strs = [
        "1305031102.175304",
        "0.000000001",
        "-3.25",
        "42",
        "1.",
        "9223372036.854775807",
        "+7.5",
        "1.5e-3",
    ]
    f = tmp_path / "t.tum"
    f.write_text("\n".join(f"{s} 0 0 0 0 0 0 1" for s in strs) + "\n")
    assert qio.read(str(f), "tum").t.tolist() == [qio.parse_time_scalar(s, 9) for s in strs]


def test_format_times_vector():
    t = np.array([1305031102175304000, -500000000, 0, 7_000_000_000, 1], dtype=np.int64)
    assert list(qio.format_times(t, 9)) == ["1305031102.175304", "-0.5", "0", "7", "0.000000001"]


def test_tum_euroc_tum_exact(tmp_path):
    t, q, p = synth()
    a, b, c = tmp_path / "a.tum", tmp_path / "b.csv", tmp_path / "c.tum"
    qio.write(str(a), "tum", qio.Log(t=t, q=q, p=p))
    la = qio.read(str(a), "tum")
    np.testing.assert_array_equal(la.t, t)
    np.testing.assert_array_equal(la.q, q)  # bit for bit: shortest round-trip floats
    np.testing.assert_array_equal(la.p, p)
    qio.write(str(b), "euroc", la)
    lb = qio.read(str(b), "euroc")
    qio.write(str(c), "tum", lb)
    lc = qio.read(str(c), "tum")
    for x in (lb, lc):
        np.testing.assert_array_equal(x.t, t)
        np.testing.assert_array_equal(x.q, q)
    assert a.read_text() == c.read_text()
    assert "0000000000e" not in a.read_text()  # no %.18e padding


def test_kitti_times_round_trip(tmp_path):
    rng = np.random.default_rng(3)
    n = 50
    R = rng.normal(size=(n, 9))
    p = rng.normal(size=(n, 3))
    t = np.cumsum(rng.integers(1, 10**8, n)).astype(np.int64)
    qio.write(
        str(tmp_path / "k.txt"), "kitti", qio.Log(t=t, R=R, p=p), times=str(tmp_path / "times.txt")
    )
    lk = qio.read(str(tmp_path / "k.txt"), "kitti", times=str(tmp_path / "times.txt"))
    np.testing.assert_array_equal(lk.t, t)
    np.testing.assert_array_equal(lk.R, R)
    np.testing.assert_array_equal(lk.p, p)


def test_kitti_scientific_times(tmp_path):
    (tmp_path / "k.txt").write_text("1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 1 0 1 0 0 0 0 1 0\n")
    (tmp_path / "t.txt").write_text("0.000000e+00\n1.036224e-01\n")
    lk = qio.read(str(tmp_path / "k.txt"), "kitti", times=str(tmp_path / "t.txt"))
    assert list(lk.t) == [0, 103622400]
    with pytest.raises(qio.LogFormatError, match="`read.times`"):
        qio.read(str(tmp_path / "k.txt"), "kitti")
    (tmp_path / "t1.txt").write_text("0\n")
    with pytest.raises(qio.LogFormatError, match="fewer timestamps"):
        qio.read(str(tmp_path / "k.txt"), "kitti", times=str(tmp_path / "t1.txt"))


def test_tum_lenient_whitespace_comments_headers(tmp_path):
    text = (
        "# ground truth\n"
        "timestamp tx ty tz qx qy qz qw\n"
        "1.5 1 2 3 0 0 0 1\n"
        "1.6\t1  2   3 0 0 0.5 0.5  \n"
        "# a comment in the middle\n"
        "\n"
        "  1.7 1 2 3 0 0 0 1\n"
    )
    f = tmp_path / "w.tum"
    f.write_text(text)
    log = qio.read(str(f), "tum")
    assert list(log.t) == [1_500_000_000, 1_600_000_000, 1_700_000_000]
    np.testing.assert_array_equal(log.q[1], [0.5, 0, 0, 0.5])


def test_malformed_line_names_file_and_line(tmp_path):
    f = tmp_path / "bad.tum"
    f.write_text(
        "# h\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n3 0 0 0 0 0 oops 1\n"
        "4 0 0 0 0 0 0\n5 0 0 0 0 0 0 1\n"
    )
    with pytest.raises(qio.LogFormatError, match=r"bad\.tum:4:"):
        qio.read(str(f), "tum")
    log = qio.read(str(f), "tum", on_error="skip")
    assert list(log.t // 10**9) == [1, 2, 5]
    assert log.skipped == 2


def test_malformed_line_number_in_later_block(tmp_path):
    lines = [f"{i} 0 0 0 0 0 0 1" for i in range(1, 3001)]
    lines[2500] = "2501 0 0 0 x 0 0 1"
    f = tmp_path / "big.tum"
    f.write_text("# header\n" + "\n".join(lines) + "\n")
    with pytest.raises(qio.LogFormatError, match=r"big\.tum:2502:"):
        qio.read(str(f), "tum", block_bytes=4096)


def test_streaming_chunks_equal_whole(tmp_path):
    t, q, p = synth(3000)
    f = tmp_path / "s.tum"
    qio.write(str(f), "tum", qio.Log(t=t, q=q, p=p))
    chunks = list(qio.iter_chunks(str(f), "tum", block_bytes=10_000))
    assert len(chunks) > 10
    assert max(len(c) for c in chunks) < 200
    whole = qio.collect(chunks)
    np.testing.assert_array_equal(whole.t, t)
    np.testing.assert_array_equal(whole.q, q)


def test_atomic_output(tmp_path):
    out = tmp_path / "out.tum"
    out.write_text("old contents\n")
    t, q, p = synth(10)
    with pytest.raises(RuntimeError):
        with qio.FormatWriter(str(out), "tum") as w:
            w.write(t, q=q, p=p)
            raise RuntimeError("boom")
    assert out.read_text() == "old contents\n"
    assert sorted(os.listdir(tmp_path)) == ["out.tum"]  # no temp file left
    with qio.FormatWriter(str(out), "tum") as w:
        w.write(t, q=q, p=p)
    assert qio.read(str(out), "tum").t.tolist() == t.tolist()
    mask = os.umask(0o027)
    try:
        qio.write(str(out), "tum", qio.Log(t=t, q=q, p=p))
    finally:
        os.umask(mask)
    assert os.stat(out).st_mode & 0o777 == 0o640  # 0666 less the umask, as for any new file


def test_csv_column_mapping_reversed(tmp_path):
    f = tmp_path / "Orientation.csv"
    f.write_text(
        "time,seconds_elapsed,qz,qy,qx,qw,roll,pitch,yaw\n"
        "1700000000123456789,0.0,0.3,0.2,0.1,0.9,0,0,0\n"
        "1700000000133456789,0.01,0.31,0.21,0.11,0.89,0,0,0\n"
    )
    log = qio.read(str(f), "csv", columns="t=time,w=qw,x=qx,y=qy,z=qz", time_unit="ns")
    assert log.t.tolist() == [1700000000123456789, 1700000000133456789]
    np.testing.assert_array_equal(log.q[0], [0.9, 0.1, 0.2, 0.3])
    with pytest.raises(qio.LogFormatError, match="`read.time_unit`"):
        qio.read(str(f), "csv", columns="t=time,w=qw,x=qx,y=qy,z=qz")
    log2 = qio.read(str(f), "csv", columns="t=seconds_elapsed,w=qw,x=qx,y=qy,z=qz", time_unit="s")
    assert log2.t.tolist() == [0, 10_000_000]


def test_csv_time_units(tmp_path):
    f = tmp_path / "u.csv"
    f.write_text("t,qw,qx,qy,qz\n1.5,1,0,0,0\n")
    for unit, ns in (("s", 1_500_000_000), ("ms", 1_500_000), ("us", 1_500)):
        assert qio.read(str(f), "csv", time_unit=unit).t.tolist() == [ns]
    with pytest.raises(qio.LogFormatError, match=":2:"):
        qio.read(str(f), "csv", time_unit="ns")  # 1.5 ns is not an integer


def test_px4_csv(tmp_path):
    f = tmp_path / "log_vehicle_attitude_0.csv"
    f.write_text(
        "timestamp,timestamp_sample,q[0],q[1],q[2],q[3],delta_q_reset[0],delta_q_reset[1],"
        "delta_q_reset[2],delta_q_reset[3],quat_reset_counter\n"
        "1000004,1000000,0.7071068,0,0,0.7071068,0,0,0,0,0\n"
        "1004004,1004000,0.7071068,0,0,0.7071068,0,0,0,0,1\n"
    )
    log = qio.read(str(f), "px4")
    assert log.t.tolist() == [1_000_004_000, 1_004_004_000]
    assert log.reset.tolist() == [0, 1]
    out = tmp_path / "o.csv"
    qio.write(str(out), "px4", log)
    back = qio.read(str(out), "px4")
    np.testing.assert_array_equal(back.t, log.t)
    np.testing.assert_array_equal(back.q, log.q)


@pytest.mark.parametrize("path", ULOGS, ids=os.path.basename)
def test_ulog_matches_pyulog(path, tmp_path):
    pyulog = pytest.importorskip("pyulog")
    u = pyulog.ULog(path, ["vehicle_attitude"])
    ds = [d for d in u.data_list if d.name == "vehicle_attitude"]
    if not ds:
        pytest.skip("no vehicle_attitude in this log")
    d = ds[0].data
    log = qio.read(path, "ulog")
    np.testing.assert_array_equal(log.t, d["timestamp"].astype(np.int64) * 1000)
    np.testing.assert_array_equal(log.q[:, 0], d["q[0]"].astype(np.float64))
    # px4 csv round trip keeps every value
    out = tmp_path / "va.csv"
    qio.write(str(out), "px4", log)
    back = qio.read(str(out), "px4")
    np.testing.assert_array_equal(back.t, log.t)
    np.testing.assert_array_equal(back.q, log.q)
    if log.reset is not None:
        np.testing.assert_array_equal(back.reset, log.reset)


def test_ulog_bad_topic():
    pytest.importorskip("pyulog")
    with pytest.raises(qio.LogFormatError, match="no topic"):
        qio.read(ULOGS[0], "ulog", topic="no_such_topic")


def test_sample_log_has_quirks():
    log = qio.read(qio.sample_path(), "tum")
    assert len(log) == 2000
    dt = np.diff(log.t)
    assert (dt == 0).sum() == 1  # a duplicate stamp
    assert (dt < 0).sum() == 1  # an unsorted pair
    assert dt.max() > 1_000_000_000  # a gap
    norm_err = np.abs(np.linalg.norm(log.q, axis=1) - 1)
    assert 1e-6 < norm_err.max() < 1e-3  # rounded quaternions
    dots = np.sum(log.q[1:] * log.q[:-1], axis=1)
    assert (dots < 0).sum() >= 5  # sign flips


def test_sample_generator_deterministic(tmp_path):
    from quatkit.data import make_sample

    make_sample.write(str(tmp_path / "s.tum"))
    with open(qio.sample_path()) as f:
        assert (tmp_path / "s.tum").read_text() == f.read()


def test_non_finite_positions_and_times_name_the_line(tmp_path):
    f = tmp_path / "n.tum"
    for bad, what in (
        ("1 inf 0 0 0 0 0 1", "is infinite"),
        ("1 " + "9" * 400 + " 0 0 0 0 0 1", "is infinite"),
        ("inf 0 0 0 0 0 0 1", "not a finite time"),
        ("1e400 0 0 0 0 0 0 1", "overflows"),
    ):
        f.write_text("0 0 0 0 0 0 0 1\n" + bad + "\n")
        with pytest.raises(qio.LogFormatError, match=rf"n\.tum:2: .*{what}"):
            qio.read(str(f), "tum")
    f.write_text(
        "0 nan 0 0 nan 0 0 1\n"
    )  # nan marks a missing value; a NaN quaternion is the pipeline's policy
    log = qio.read(str(f), "tum")
    assert np.isnan(log.q[0, 1]) and np.isnan(log.p[0, 0])


def test_a_line_longer_than_a_block_is_an_error(tmp_path):
    f = tmp_path / "long.tum"
    f.write_text("1 0 0 0 0 0 0 1\n" + "2 " + "0" * 5000 + " 0 0 0 0 0 1\n")
    with pytest.raises(
        qio.LogFormatError, match=r"long\.tum:2: the line is longer than 4096 bytes"
    ):
        qio.read(str(f), "tum", block_bytes=4096)


def test_folders_and_missing_files(tmp_path):
    with pytest.raises(qio.LogFormatError, match="is a folder"):
        qio.read(str(tmp_path), "tum")
    with pytest.raises(FileNotFoundError, match="nope.tum: No such file"):
        qio.read(str(tmp_path / "nope.tum"), "tum")
    with pytest.raises(qio.LogFormatError, match="is a folder"):
        qio.write(
            str(tmp_path), "tum", qio.Log(t=np.zeros(1, np.int64), q=np.array([[1.0, 0, 0, 0]]))
        )


def test_empty_and_comment_only_files(tmp_path):
    f = tmp_path / "e.tum"
    for text in ("", "# only a comment\n", "\n\n"):
        f.write_text(text)
        log = qio.read(str(f), "tum")
        assert len(log) == 0 and log.t.dtype == np.int64


def test_floats_round_trip_bit_for_bit_in_python_repr_layout(tmp_path):
    rng = np.random.default_rng(5)
    bits = rng.integers(0, 2**63, 2000, dtype=np.int64).view(np.float64)
    bits = bits[np.isfinite(bits)]
    q = np.zeros((len(bits), 4))
    q[:, 0] = bits
    t = np.arange(len(bits), dtype=np.int64)
    out = tmp_path / "b.csv"
    qio.write(str(out), "euroc", qio.Log(t=t, q=q))
    back = qio.read(str(out), "euroc")
    assert back.q[:, 0].view(np.int64).tolist() == bits.view(np.int64).tolist()
    col = [line.split(",")[4] for line in out.read_text().splitlines()[1:]]
    assert col == [repr(float(x)) for x in bits]
